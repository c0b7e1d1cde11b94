"""The twin's scripted Tello flight and its camera's mount, ROS-free."""
from __future__ import annotations

import math
from typing import List, Tuple

import numpy as np


class DroneFlight:
    """The scripted Tello: hover at each waypoint, then fly straight to the next."""

    def __init__(self, waypoints: List[List[float]], speed: float) -> None:
        self.legs: List[Tuple[float, np.ndarray, float, float]] = []  # start time, pose, yaw, hover
        self.period = 0.0
        for i, w in enumerate(waypoints):
            nxt = waypoints[(i + 1) % len(waypoints)]
            self.legs.append((self.period, np.array(w[:3], dtype=float), float(w[3]), float(w[4])))
            self.period += float(w[4]) + math.dist(w[:3], nxt[:3]) / speed

    def pose(self, t: float) -> Tuple[np.ndarray, float]:
        t = t % self.period
        for i, (start, position, yaw, hover) in enumerate(self.legs):
            end = self.legs[i + 1][0] if i + 1 < len(self.legs) else self.period
            if t >= end:
                continue
            if t < start + hover:
                return position, yaw
            _, target, target_yaw, _ = self.legs[(i + 1) % len(self.legs)]
            share = (t - start - hover) / max(end - start - hover, 1e-9)
            turn = math.atan2(math.sin(target_yaw - yaw), math.cos(target_yaw - yaw))
            return position + (target - position) * share, yaw + turn * share
        return self.legs[0][1], self.legs[0][2]


MOUNT_OFFSET = 0.05  # m: the camera ahead of the drone's centre (the lab's calibration)


def mount_rotation(pitch: float) -> np.ndarray:
    """Optical axes of the Tello camera in the drone's body frame: z forward and pitched down
    by `pitch`, x to the drone's right."""
    forward = np.array([math.cos(pitch), 0.0, -math.sin(pitch)])
    right = np.array([0.0, -1.0, 0.0])
    down = np.cross(forward, right)
    return np.stack([right, down, forward], axis=1)


def camera_pose(position: np.ndarray, yaw: float, pitch: float) -> Tuple[np.ndarray, np.ndarray]:
    """The camera's optical axes and position in the map, for the drone at `position`, `yaw`."""
    body = np.array([[math.cos(yaw), -math.sin(yaw), 0.0], [math.sin(yaw), math.cos(yaw), 0.0],
                     [0.0, 0.0, 1.0]])
    return body @ mount_rotation(pitch), position + body @ np.array([MOUNT_OFFSET, 0.0, 0.0])
