# The simulated recycling mission of the main job (launch/sim.launch): five containers, one
# known at the start and four revealed online by the drone, two stations
# (config/static_memory.yaml), one obstacle and one relocation. Positions in map, metres.
# The drone sweeps the arena every aerial_period; until the last reveal_at a sweep covers
# only the revealed share of it (adm/AerialSweep coverage).
robot_start: [0.0, 0.0, 0.0]
robot_speed: 1.0            # m/s; tests run faster
containers:
  - {name: c1, class: red_can,  position: [1.0, 1.2],  reveal_at: 0.0}
  - {name: c2, class: blue_can, position: [1.6, -1.4], reveal_at: 4.0}
  - {name: c3, class: red_can,  position: [0.4, -0.9], reveal_at: 8.0}
  - {name: c4, class: blue_can, position: [2.2, 0.3],  reveal_at: 12.0}
  - {name: c5, class: red_can,  position: [-0.6, 1.6], reveal_at: 16.0}
# A relocation happens `at` a time, or `when: approached`: as soon as the robot sets off
# toward the container (its goal within 1 m of it, the robot farther). c5 is pushed 0.45 m
# (inside the association radius: the same record moves) under the plan that targets it,
# which the robot reaches from a bin 3.6 m away: the drone reports the move while the
# navigate is in flight, memory announces it, the plan's D(P) holds c5's pose, and the
# planner preempts and replans (the summary's `memory_change`).
relocations:
  - {when: approached, name: c5, to: [-0.2, 1.4]}
obstacles:
  - [1.3, 0.0, 0.2]         # (x, y, radius): a pillar
sensors:
  aerial_period: 1.0
  aerial_detection: 0.8
  aerial_noise: 0.04
  aerial_latency: 0.3
  aerial_false_rate: 0.05
