# Static memory M^s of the twin's arena (config/twin/mission.yaml). Poses in map, metres.
classes: [red_can, blue_can]
stations:
  - id: bin_red
    position: [2.65, 1.3]
    yaw: 0.0
    size: [0.31, 0.31]   # the walls' outer extent (bullet_world: BIN_HALF + half a wall)
    accepts: [red_can]
  - id: bin_blue
    position: [2.65, -1.3]
    yaw: 0.0
    size: [0.31, 0.31]
    accepts: [blue_can]
regions:
  - name: arena
    polygon: [[-0.5, -1.75], [3.0, -1.75], [3.0, 1.75], [-0.5, 1.75]]
rules:
  - Carry at most one container at a time.
  - Deliver each container to the station that accepts its class.
