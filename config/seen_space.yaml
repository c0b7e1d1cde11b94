# onboard_detector's SeenSpace: the OctoMap octree of what the depth camera has seen, on which
# verified absences are judged (adm_perception/include/adm/perception/seen_space.hpp).
# Loaded under ~seen_space by launch/stack.launch; any value left out keeps the default below.
resolution: 0.02     # m, the voxel edge: a 0.066 m can's volume is 4 to 16 whole voxels at 2 cm,
                     # none at 3 cm (only the voxels it fills whole count)
max_range: 2.0       # m: depth beyond it clears space up to it and marks nothing occupied;
                     # no absence is judged farther (absence_range)
prob_hit: 0.7        # OctoMap's defaults
prob_miss: 0.4
clamp_min: 0.12
clamp_max: 0.97
rays_per_frame: 6400 # about so many rays a frame: every 4th pixel of a 424x240 D435i frame,
                     # every 6th of the Dabai's 640x360
max_height: 0.3      # m: no voxel above it is kept (a can is 0.12 m, the LiDAR's plane 0.157)
