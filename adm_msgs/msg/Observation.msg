# One detection of a task entity, or verified evidence that it is absent, as a sensor saw it.
# The pose may be in any frame that tf2 can bring to `map` at pose.header.stamp.
string class_name            # must name a class of the static memory (config/static_memory.yaml)
geometry_msgs/PoseStamped pose  # a container's pose: its axis is the pose's z axis
                                 # (identity: standing; z horizontal: lying on its side)
float32 confidence           # sigma-hat in [0, 1]
string source                # evidence source with a configured weight: aerial, onboard, ...
string sensor_id             # e.g. tello0, d435i
bool absent                  # true: verified absence of class_name at pose (onboard only)
