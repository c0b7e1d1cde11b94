# The result of one executed skill, written to memory by the executor.
string skill                 # navigate, approach, grasp, deliver, verify, ...
uint32 entity_id             # 0 when the skill targets no entity
string station_id            # deliver: the station the entity was placed at
bool success
bool verified                # the outcome was checked by a sensor (gripper, camera)
string reason                # why it failed, or how it was verified
time stamp
