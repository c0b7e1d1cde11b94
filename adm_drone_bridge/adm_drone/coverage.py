"""The floor the drone's camera has seen, ROS-free: each frame's footprint on the floor,
accumulated on a grid over the arena, and the sweeps of the arena cut from those frames."""
from __future__ import annotations

from collections import deque
from typing import Deque, NamedTuple, Optional, Tuple

import numpy as np

Box = Tuple[float, float, float, float]  # x0, y0, x1, y1 in the map


class FloorCoverage:
    """A grid of `cell` m over `box`, nav_msgs/OccupancyGrid's layout (row-major from the
    box's corner): -1 where no frame's footprint has reached the floor, 0 where one has."""

    def __init__(self, box: Box, cell: float) -> None:
        x0, y0, x1, y1 = box
        if not (x1 > x0 and y1 > y0 and cell > 0.0):
            raise ValueError(f"a floor box x0 < x1, y0 < y1 and a positive cell, not {box}, {cell}")
        self.origin = (x0, y0)
        self.cell = cell
        self.width = int(np.ceil((x1 - x0) / cell - 1e-9))
        self.height = int(np.ceil((y1 - y0) / cell - 1e-9))
        cols, rows = np.meshgrid(np.arange(self.width), np.arange(self.height))
        self.centres = np.stack([x0 + (cols.ravel() + 0.5) * cell,
                                 y0 + (rows.ravel() + 0.5) * cell,
                                 np.zeros(cols.size)], axis=1)
        self.seen = np.zeros(cols.size, dtype=bool)

    def add_view(self, K: np.ndarray, width: int, height: int, R: np.ndarray, t: np.ndarray,
                 max_range: float) -> int:
        """Marks the cells whose centre the camera (R, t: optical frame into map) sees within
        the image and at most `max_range` m away; returns how many were new."""
        in_camera = (self.centres - t) @ R  # R^T (c - t) for every centre
        depth = in_camera[:, 2]
        ahead = depth > 1e-6
        u = np.full(depth.shape, -1.0)
        v = np.full(depth.shape, -1.0)
        u[ahead] = K[0, 0] * in_camera[ahead, 0] / depth[ahead] + K[0, 2]
        v[ahead] = K[1, 1] * in_camera[ahead, 1] / depth[ahead] + K[1, 2]
        distance = np.linalg.norm(self.centres - t, axis=1)
        view = ahead & (u >= 0) & (u < width) & (v >= 0) & (v < height) & (distance <= max_range)
        new = int(np.count_nonzero(view & ~self.seen))
        self.seen |= view
        return new

    def share(self) -> float:
        """The share of the box's cells seen."""
        return float(np.count_nonzero(self.seen)) / max(1, self.seen.size)

    def grid(self) -> np.ndarray:
        """The OccupancyGrid data: -1 not seen, 0 seen."""
        return np.where(self.seen, 0, -1).astype(np.int8)


def cells_seen_in(data: np.ndarray, width: int, height: int, resolution: float,
                  origin: Tuple[float, float], points: np.ndarray) -> np.ndarray:
    """For each point (x, y, ...), whether the OccupancyGrid cell it falls in holds 0 (seen);
    a point outside the grid is not seen."""
    cols = np.floor((points[:, 0] - origin[0]) / resolution).astype(int)
    rows = np.floor((points[:, 1] - origin[1]) / resolution).astype(int)
    inside = (cols >= 0) & (cols < width) & (rows >= 0) & (rows < height)
    seen = np.zeros(len(points), dtype=bool)
    seen[inside] = data[rows[inside] * width + cols[inside]] == 0
    return seen


class Sweep(NamedTuple):
    started: float  # s, the first frame's time
    ended: float  # s, the frame that ended it
    coverage: float  # share of the box covered, 0..1


class SweepTracker:
    """The drone's sweeps of the arena, cut from its frames. Nothing tells the bridge how the
    drone is flown (an operator, a script, a lap or none), so a sweep ends when it stops
    growing: when the floor it covers grew by less than `min_gain` of the box over the last
    `window` seconds. What it covers is its own frames' footprints since it began, and the
    drone's blind spots: floor no frame of the drone has ever covered but the robot's camera
    has seen (`robot_seen`), where the robot's exploration looked because the drone could not.
    Floor the drone has covered before counts only when this sweep covers it again: what the
    robot once saw there says nothing of now. The next sweep begins with the next frame."""

    def __init__(self, box: Box, cell: float, window: float, min_gain: float) -> None:
        if not (window > 0.0 and 0.0 < min_gain <= 1.0):
            raise ValueError(f"a sweep window > 0 s and a minimum gain in (0, 1], not {window}, "
                             f"{min_gain}")
        self.box, self.cell, self.window, self.min_gain = box, cell, window, min_gain
        self.footprint = FloorCoverage(box, cell)
        self.ever = np.zeros(self.footprint.seen.size, dtype=bool)  # by any of the drone's frames
        self.robot_seen = np.zeros(self.footprint.seen.size, dtype=bool)
        self.started: Optional[float] = None
        self.history: Deque[Tuple[float, float]] = deque()  # (time, share) of this sweep

    def set_robot_seen(self, seen: np.ndarray) -> None:
        """The box's cells (FloorCoverage's order) that the robot's camera has seen."""
        self.robot_seen = seen.astype(bool)

    def share(self) -> float:
        covered = self.footprint.seen | (self.robot_seen & ~self.ever)
        return float(np.count_nonzero(covered)) / max(1, covered.size)

    def add_view(self, time: float, K: np.ndarray, width: int, height: int, R: np.ndarray,
                 t: np.ndarray, max_range: float) -> Optional[Sweep]:
        """Adds one frame's view at `time`; returns the sweep it ended, or None."""
        if self.history and time < self.history[-1][0]:
            # The clock went back: a bag or a simulation started over, with nothing seen.
            self.ever[:] = False
            self.restart()
        if self.started is None:
            self.started = time
        self.footprint.add_view(K, width, height, R, t, max_range)
        self.ever |= self.footprint.seen
        share = self.share()
        self.history.append((time, share))
        # Keep the newest entry at least a window old: the share the gain is measured from.
        while len(self.history) > 1 and self.history[1][0] <= time - self.window:
            self.history.popleft()
        then, share_then = self.history[0]
        if time - then < self.window or share - share_then >= self.min_gain:
            return None
        sweep = Sweep(self.started, time, share)
        self.restart()
        return sweep

    def restart(self) -> None:
        self.footprint = FloorCoverage(self.box, self.cell)
        self.started = None
        self.history.clear()
