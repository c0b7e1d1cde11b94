"""The floor the drone's camera has seen, and the sweeps cut from its frames
(adm_drone.coverage), on hand-worked views."""
from __future__ import annotations

import numpy as np
import pytest

from adm_drone.coverage import FloorCoverage, Sweep, SweepTracker, cells_seen_in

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


# The box of the first test: from T the camera sees its left half (50 of 100 cells), and from
# T_RIGHT, 1 m further on, x [1.04, 2.954) by y (-0.22, 1.22]: all of it.
BOX = (1.5, 0.0, 2.5, 1.0)
T_RIGHT = np.array([2.0, 0.5, 1.5])


def view(tracker: SweepTracker, time: float, position: np.ndarray):
    return tracker.add_view(time, K, 320, 240, DOWN, position, max_range=10.0)


def test_a_sweep_ends_when_it_stops_growing_for_a_window():
    tracker = SweepTracker(BOX, 0.1, window=2.0, min_gain=0.05)
    assert view(tracker, 0.0, T) is None  # share 0.5, nothing a window old yet
    assert view(tracker, 1.0, T) is None  # 1 s after the first frame: less than a window
    # 2 s after a frame of share 0.5 it is still 0.5: a gain of 0 < 0.05 ends the sweep.
    assert view(tracker, 2.0, T) == Sweep(0.0, 2.0, 0.5)
    # The next begins with the next frame, with nothing covered.
    assert view(tracker, 3.0, T) is None
    assert tracker.started == 3.0 and tracker.share() == pytest.approx(0.5)


def test_a_sweep_that_grows_goes_on_and_is_measured_from_a_window_back():
    tracker = SweepTracker(BOX, 0.1, window=2.0, min_gain=0.05)
    assert view(tracker, 0.0, T) is None  # 0.5
    assert view(tracker, 1.0, T_RIGHT) is None  # 1.0
    assert view(tracker, 2.0, T_RIGHT) is None  # 1.0 - 0.5 (at 0 s) = 0.5 >= 0.05
    # At 3 s the share a window back is that of 1 s, 1.0: no gain.
    assert view(tracker, 3.0, T_RIGHT) == Sweep(0.0, 3.0, 1.0)


def test_the_robot_fills_the_drones_blind_spots_and_nothing_else():
    tracker = SweepTracker(BOX, 0.1, window=2.0, min_gain=0.05)
    right_half = (np.arange(100) % 10) >= 5  # FloorCoverage's order: row-major, x fastest
    tracker.set_robot_seen(right_half)
    # No frame of the drone has covered the right half: what the robot saw there counts.
    assert tracker.share() == pytest.approx(0.5)
    view(tracker, 0.0, T)
    view(tracker, 1.0, T)
    assert view(tracker, 2.0, T) == Sweep(0.0, 2.0, 1.0)
    # Once the drone has covered the right half (from T_RIGHT), the robot's old look there
    # no longer stands in for it: a sweep that sees only the left half covers 0.5.
    view(tracker, 3.0, T_RIGHT)
    view(tracker, 4.0, T_RIGHT)
    assert view(tracker, 5.0, T_RIGHT) == Sweep(3.0, 5.0, 1.0)
    view(tracker, 6.0, T)
    view(tracker, 7.0, T)
    assert view(tracker, 8.0, T) == Sweep(6.0, 8.0, 0.5)


def test_a_clock_that_goes_back_starts_the_sweep_over():
    tracker = SweepTracker(BOX, 0.1, window=2.0, min_gain=0.05)
    view(tracker, 10.0, T_RIGHT)
    view(tracker, 11.0, T_RIGHT)
    assert view(tracker, 1.0, T) is None  # a bag played again: not a sweep of 10 s
    assert tracker.started == 1.0 and tracker.share() == pytest.approx(0.5)


def test_a_sweep_rule_that_cannot_end_is_refused():
    with pytest.raises(ValueError):
        SweepTracker(BOX, 0.1, window=0.0, min_gain=0.05)
    with pytest.raises(ValueError):
        SweepTracker(BOX, 0.1, window=2.0, min_gain=0.0)


def test_cells_seen_in_a_grid_are_those_that_hold_zero():
    # A 2 x 2 grid of 0.5 m from (0, 0): row 0 holds 0 (seen), -1 (unknown); row 1 holds 100
    # (occupied, not 0), 0.
    data = np.array([0, -1, 100, 0], dtype=np.int8)
    points = np.array([[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75], [1.2, 0.2],
                       [-0.1, 0.2]])
    seen = cells_seen_in(data, 2, 2, 0.5, (0.0, 0.0), points)
    assert seen.tolist() == [True, False, False, True, False, False]
