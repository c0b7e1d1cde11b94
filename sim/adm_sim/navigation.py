"""The twin's navigation: a grid A* on the map and a path follower for an omnidirectional or a
differential base, behind
move_base's action interface (move_base_msgs/MoveBaseAction). move_base and TEB are not packaged for
Debian, so twin.launch runs this in their place; jetrover.launch runs the real ones.
ROS-free and unit-tested; adm_sim.move_base_node puts it on ROS."""
from __future__ import annotations

import heapq
import math
from typing import List, Optional, Tuple

import numpy as np

Point = Tuple[float, float]


def inflate(occupied: np.ndarray, cells: int) -> np.ndarray:
    """Every cell within `cells` (Euclidean, in cells) of an occupied one is occupied."""
    out = occupied.copy()
    height, width = occupied.shape
    ys, xs = np.nonzero(occupied)
    for dy in range(-cells, cells + 1):
        for dx in range(-cells, cells + 1):
            if dx * dx + dy * dy > cells * cells:
                continue
            y, x = ys + dy, xs + dx
            keep = (y >= 0) & (y < height) & (x >= 0) & (x < width)
            out[y[keep], x[keep]] = True
    return out


def mark_discs(blocked: np.ndarray, centres: List[Point], radius: float, resolution: float,
               origin: Point) -> np.ndarray:
    """A copy of `blocked` with every cell whose centre lies within `radius` of a centre
    marked: the obstacle layer of containers on the floor, which the 2-D LiDAR passes over."""
    out = blocked.copy()
    if not centres:
        return out
    rows, cols = np.indices(blocked.shape)
    xs = origin[0] + (cols + 0.5) * resolution
    ys = origin[1] + (rows + 0.5) * resolution
    for cx, cy in centres:
        out |= (xs - cx) ** 2 + (ys - cy) ** 2 <= radius * radius
    return out


def occupied_centres(data, width: int, height: int, resolution: float, origin: Point,
                     threshold: int = 65) -> List[Point]:
    """The centres of the cells of an OccupancyGrid's `data` (row-major) at or above
    `threshold`: what the depth camera saw below the LiDAR's plane, as discs to block."""
    rows, cols = np.nonzero(np.asarray(data, dtype=np.int16).reshape(height, width) >= threshold)
    return [(origin[0] + (c + 0.5) * resolution, origin[1] + (r + 0.5) * resolution)
            for r, c in zip(rows, cols)]


def plan_path(blocked: np.ndarray, start: Tuple[int, int], goal: Tuple[int, int]
              ) -> Optional[List[Tuple[int, int]]]:
    """8-connected A* over free cells, (row, col) from start to goal; None without a path.
    A start inside the inflation (the robot brushing a wall) may leave it, at ten times the
    cost per cell."""
    height, width = blocked.shape
    if blocked[goal]:
        return None
    steps = [(-1, 0, 1.0), (1, 0, 1.0), (0, -1, 1.0), (0, 1, 1.0),
             (-1, -1, math.sqrt(2)), (-1, 1, math.sqrt(2)), (1, -1, math.sqrt(2)), (1, 1, math.sqrt(2))]
    came = {start: start}
    cost = {start: 0.0}
    frontier = [(0.0, start)]
    while frontier:
        _, cell = heapq.heappop(frontier)
        if cell == goal:
            path = [cell]
            while path[-1] != start:
                path.append(came[path[-1]])
            return path[::-1]
        for dr, dc, length in steps:
            nxt = (cell[0] + dr, cell[1] + dc)
            if not (0 <= nxt[0] < height and 0 <= nxt[1] < width):
                continue
            if blocked[nxt] and not blocked[cell]:
                continue  # into the inflation only while escaping it
            if blocked[nxt]:
                length *= 10.0
            new = cost[cell] + length
            if new < cost.get(nxt, math.inf):
                cost[nxt] = new
                came[nxt] = cell
                heapq.heappush(frontier, (new + math.hypot(goal[0] - nxt[0], goal[1] - nxt[1]), nxt))
    return None


def simplify(points: List[Point], blocked_at, spacing: float = 0.05) -> List[Point]:
    """Drop every waypoint that the straight segment from the previous kept one to the next
    passes without touching a blocked cell (`blocked_at(x, y)`)."""
    if len(points) <= 2:
        return points
    kept = [points[0]]
    i = 0
    while i < len(points) - 1:
        j = len(points) - 1
        while j > i + 1 and not segment_free(points[i], points[j], blocked_at, spacing):
            j -= 1
        kept.append(points[j])
        i = j
    return kept


def segment_free(a: Point, b: Point, blocked_at, spacing: float) -> bool:
    n = max(1, int(math.hypot(b[0] - a[0], b[1] - a[1]) / spacing))
    return not any(blocked_at(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n)
                   for k in range(1, n))


def follow(robot: Tuple[float, float, float], waypoint: Point, goal_yaw: float, last: bool,
           speed: float, gain: float = 1.5, turn_gain: float = 2.0) -> Tuple[float, float, float]:
    """A holonomic follower's body-frame command (vx, vy, wz) toward a waypoint: straight at
    `speed`, slowing within speed / gain of the last one, yaw turned toward goal_yaw."""
    x, y, yaw = robot
    dx, dy = waypoint[0] - x, waypoint[1] - y
    distance = math.hypot(dx, dy)
    v = min(speed, gain * distance) if last else speed
    if distance > 1e-9:
        wx, wy = dx / distance * v, dy / distance * v
    else:
        wx = wy = 0.0
    c, s = math.cos(yaw), math.sin(yaw)
    turn = math.atan2(math.sin(goal_yaw - yaw), math.cos(goal_yaw - yaw))
    return c * wx + s * wy, -s * wx + c * wy, turn_gain * turn



# Beyond this bearing to its waypoint a differential base turns in place before it drives.
DRIVE_BEARING = 0.3  # rad


def wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


def follow_differential(robot: Tuple[float, float, float], waypoint: Point, goal_yaw: float,
                        last: bool, arrived: bool, speed: float, gain: float = 1.5,
                        turn_gain: float = 2.0) -> Tuple[float, float, float]:
    """A differential base's body-frame command (vx, 0, wz): turn toward the waypoint, drive
    (at speed times the cosine of the bearing, slowing near the last one) only while the
    bearing is under DRIVE_BEARING; once `arrived` at the goal, turn in place to goal_yaw."""
    x, y, yaw = robot
    if arrived:
        return 0.0, 0.0, turn_gain * wrap(goal_yaw - yaw)
    dx, dy = waypoint[0] - x, waypoint[1] - y
    distance = math.hypot(dx, dy)
    bearing = wrap(math.atan2(dy, dx) - yaw)
    v = min(speed, gain * distance) if last else speed
    vx = v * math.cos(bearing) if abs(bearing) < DRIVE_BEARING else 0.0
    return vx, 0.0, turn_gain * bearing
