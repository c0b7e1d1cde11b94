"""The floor the drone's camera has seen, ROS-free: each frame's footprint on the floor,
accumulated on a grid over the arena."""
from __future__ import annotations

from typing import Tuple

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
