# One pass of the drone over the arena, published when it ends: by tello_bridge, which cuts
# sweeps from the drone's frames (adm_drone.coverage.SweepTracker), or by what stands in for
# the drone's camera (the twin's synthetic sensors, sim_world's sensor model). The planner's
# completion rule needs sweeps that began after the last pickup: only then has the drone
# looked everywhere since the robot last changed the world.
Header header                # stamp: when the sweep ended; frame_id: the arena's frame
time started
float32 coverage             # share of the arena the sweep's camera footprints covered, and
                             # the drone's blind spots the robot's camera has seen, 0..1
