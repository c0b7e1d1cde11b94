# The twin's arena (launch/twin.launch): the paper's physical mission in a 3.5 m square.
# Five cans to deliver (one in the drone's first view, four revealed as it flies on), a
# brown paper cup that is no recyclable class, two type-specific bins
# (config/twin/static_memory.yaml), a pillar, and one can pushed mid-mission.
# Positions in map, metres; the map origin is where the robot starts.
arena: [-0.5, -1.75, 3.0, 1.75]        # x0, y0, x1, y1: walls 0.3 m high
robot_start: [0.0, 0.0, 0.0]
cans:
  - {name: c1, class: red_can,  position: [1.0, 0.9]}
  - {name: c2, class: blue_can, position: [1.5, -1.1]}
  - {name: c3, class: red_can,  position: [0.6, -0.8]}
  - {name: c4, class: blue_can, position: [2.0, 0.35]}
  - {name: c5, class: red_can,  position: [0.2, 1.25]}
  - {name: cup, class: brown_cup, position: [1.9, 1.35]}
relocations:                            # someone pushes a can, standing, to a new place
  - {at: 40.0, name: c4, to: [2.1, -0.15]}
obstacles:                              # (x, y, half size): square pillars 0.5 m high
  - [1.35, 0.0, 0.1]
# The Tello: a loop at 1.8-2.2 m around the arena, camera on the nose pitched down; it
# hovers at each waypoint (x, y, z, yaw, hover seconds) and flies 0.4 m/s between them.
drone:
  camera_pitch: 0.75                    # rad below the horizon (the mount of the real Tello is 0)
  speed: 0.4
  waypoints:
    - [-0.3, 0.0, 2.0, 0.0, 3.0]
    - [1.2, -1.5, 2.2, 1.5708, 3.0]
    - [2.8, 0.0, 2.0, 3.1416, 3.0]
    - [1.2, 1.5, 1.8, -1.5708, 3.0]
# Synthetic sensors (sensors:=synthetic) use sim_world's noise model with these values, and
# reveal the cans at these times instead of the drone's rendered view.
synthetic:
  reveal_at: {c1: 0.0, c2: 6.0, c3: 12.0, c4: 18.0, c5: 24.0}
  sensors:
    aerial_period: 1.0
    aerial_detection: 0.8
    aerial_noise: 0.04
    aerial_latency: 0.3
    aerial_false_rate: 0.05
