# The result of one executed skill, written to memory by the executor.
string skill                 # navigate, approach, grasp, deliver, verify, ...
uint32 entity_id             # 0 when the skill targets no entity
string station_id            # deliver: the station the entity was placed at
bool success
bool verified                # the outcome was checked by a sensor (gripper, camera)
uint8 failure                # why it failed, one of the kinds below (NONE when it succeeded)
string reason                # what happened, for a person: how it failed, or was verified
time stamp

# The kinds of failure (adm::manipulation::SkillFailure). Read the kind, never the reason.
uint8 NONE=0
uint8 PREEMPTED=1            # the planner cancelled the goal
uint8 REFUSED=2              # the step could not be resolved: an unknown skill, entity or station
uint8 NOT_LOCALIZED=3        # no robot pose (map -> base_link)
uint8 UNAVAILABLE=4          # a driver or service the skill needs did not answer
uint8 NAVIGATION_FAILED=5    # the base did not get where it was sent, or not in time
uint8 TARGET_NOT_IN_VIEW=6   # no container of the target's class in view where memory put it
uint8 TARGET_NOT_CENTRED=7   # the target was seen, but not centred in time
uint8 OUT_OF_REACH=8         # the arm cannot reach the target from where the base stands
uint8 ARM_FAILED=9           # the arm did not reach its pose (blocked, silent, not configured)
uint8 GRASP_MISSED=10        # the gripper closed on nothing, or on the wrong container
uint8 LOST_IN_TRANSIT=11     # the container left the gripper before the bin
uint8 PLACE_FAILED=12        # the container was not put into the bin
