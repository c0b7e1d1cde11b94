"""The floor the drone's camera has seen (adm_drone.coverage), on hand-worked views."""
from __future__ import annotations

import numpy as np
import pytest

from adm_drone.coverage import FloorCoverage

K = np.array([[250.0, 0, 160], [0, 250.0, 120], [0, 0, 1]])  # a 320 x 240 image
DOWN = np.diag([1.0, -1.0, -1.0])  # looking straight down
T = np.array([1.0, 0.5, 1.5])


def test_a_camera_looking_down_sees_its_footprint_on_the_floor():
    # From 1.5 m the image spans x 1 + (u - 160) / 250 * 1.5, u in [0, 320): [0.04, 1.954),
    # and y 0.5 - (v - 120) / 250 * 1.5, v in [0, 240): (-0.22, 1.22]. Of the cells of a box
    # x 1.5-2.5 by y 0-1 (0.1 m), the columns centred 1.55 .. 1.95 are in it: 5 x 10.
    floor = FloorCoverage((1.5, 0.0, 2.5, 1.0), 0.1)
    assert (floor.width, floor.height) == (10, 10)
    assert floor.add_view(K, 320, 240, DOWN, T, max_range=10.0) == 50
    assert floor.share() == pytest.approx(0.5)
    grid = floor.grid().reshape(10, 10)
    assert (grid[:, :5] == 0).all() and (grid[:, 5:] == -1).all()
    assert floor.add_view(K, 320, 240, DOWN, T, max_range=10.0) == 0  # nothing new


def test_beyond_its_range_or_behind_it_the_camera_sees_nothing():
    # The cell centred (1.05, 0.55) is sqrt(0.05^2 + 0.05^2 + 1.5^2) = 1.5017 m away.
    assert FloorCoverage((1.0, 0.5, 1.1, 0.6), 0.1).add_view(K, 320, 240, DOWN, T, 1.5) == 0
    assert FloorCoverage((1.0, 0.5, 1.1, 0.6), 0.1).add_view(K, 320, 240, DOWN, T, 1.51) == 1
    up = np.eye(3)  # optical z along map z: the floor is behind the camera
    assert FloorCoverage((0.0, 0.0, 2.0, 1.0), 0.1).add_view(K, 320, 240, up, T, 10.0) == 0


def test_a_box_that_is_no_box_is_refused():
    with pytest.raises(ValueError):
        FloorCoverage((1.0, 0.0, 1.0, 1.0), 0.1)
    with pytest.raises(ValueError):
        FloorCoverage((0.0, 0.0, 1.0, 1.0), 0.0)
