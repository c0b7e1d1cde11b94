# One pass of the drone over the arena, published when it ends by whatever flies the drone
# (bullet_world's scripted flight, sim_world's sensor model). The planner's completion rule
# needs a sweep that began after the last pickup: only then has the drone looked everywhere
# since the robot last changed the world.
Header header                # stamp: when the sweep ended; frame_id: the arena's frame
time started
float32 coverage             # share of the arena the sweep's camera footprints covered, 0..1
