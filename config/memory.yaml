# memory_server parameters (loaded into its private namespace by launch/memory.launch).
# Where the paper gives a value it is used; the rest are chosen once and explained here.

# Eq. 3 association radius r_assoc, metres. Two containers on the JetRover arena are never
# closer than about 0.5 m; the drone's ground-projection error is about 0.2 m at 1.5 m altitude.
association_radius: 0.5
# Eq. 4 decay horizon beta, seconds on the robot (the task-level study counts steps: 18). Its
# one home: the planner reads it here (memory_server/decay_horizon) to decay the records.
decay_horizon: 18.0
# Remote (aerial) observations below this confidence are rejected (paper: 0.55).
acceptance_threshold: 0.55
# Onboard observations at or above this confidence are verified and reset the belief.
verified_threshold: 0.55
# Same-candidate radius and pose-change filter of C_t, metres: the D435i centroid noise at 1 m
# is about 0.02 m; 0.10 m is well above it and below the approach skill's capture margin.
pose_tolerance: 0.10
# Confidence-change filter of C_t.
confidence_tolerance: 0.05
# Candidates whose decayed support falls below this are pruned (about 4 beta after a
# single 0.9 aerial report).
prune_threshold: 0.05
max_candidates: 8
# A container seen in a station (bin) is one already delivered there, not a candidate to
# pick up. A station with a `size` in static memory is judged by its footprint (the twin's
# bins: 0.31 m squares); one without, by this radius around its position.
station_radius: 0.15
# Stamp window, seconds relative to the node's clock.
max_stamp_future: 1.0
max_stamp_age: 60.0
# Source reliability w(o) and whether the source is remote (filtered, never verifying).
sources:
  aerial: {weight: 0.8, remote: true}
  onboard: {weight: 1.0, remote: false}
# Which skills' verified successes advance the status is the skills file's `effect` (pick:
# grasped, place: delivered), read from memory_server's ~skills_file (launch/memory.launch).

# ROS side.
map_frame: map
tf_timeout: 0.05            # seconds to wait for a transform at an observation's stamp
max_transform_lag: 0.5      # a frame whose newest transform is older than this is stale: no wait
max_array_size: 256         # larger ObservationArrays are rejected whole
queue_size: 1000            # per observation topic; drops beyond it are counted from header.seq gaps
observation_topics: [observations/aerial, observations/onboard]
outcome_topic: skill_outcomes
records_max_rate: 20.0      # Hz: the latched snapshot coalesces bursts of changes
marker_rate: 2.0            # Hz
journal_path: ""            # empty: no persistence
journal_compact_every: 10000  # entries between snapshots: bounds the journal and the restart time
# When journal entries reach the disk: none (a power cut may lose the page cache), group (synced
# within group_commit_interval), per_entry. Outcomes are synced before they are acknowledged
# whatever the mode.
journal_durability: group
group_commit_interval: 0.05  # seconds
max_entities: 5000          # records; a new entity beyond it is refused (entity_limit)
