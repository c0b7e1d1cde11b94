# One candidate pose of an entity's belief and its support b(p) at the record's stamp.
geometry_msgs/Point position
float32 support
