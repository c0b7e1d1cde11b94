# Static memory M^s: what does not change during a mission. Poses are in `map`, metres.
# Loaded by memory_server at start (~static_memory) or through ~load_static_memory.
classes: [red_can, blue_can]
# Each station: id, position [x, y], yaw, accepts, and optionally size [width, depth] (m),
# its footprint, by which memory tells a can in the bin from one beside it.
stations:
  - id: bin_red
    position: [3.0, 1.0]
    yaw: 0.0
    accepts: [red_can]
  - id: bin_blue
    position: [3.0, -1.0]
    yaw: 0.0
    accepts: [blue_can]
regions:
  - name: arena
    polygon: [[-1.0, -2.5], [4.0, -2.5], [4.0, 2.5], [-1.0, 2.5]]
rules:
  - Carry at most one container at a time.
  - Deliver each container to the station that accepts its class.
