"""The twin's move_base stand-in (adm_sim.navigation): inflation, A* around an obstacle,
path simplification and the followers of an omnidirectional and a differential base, on grids
small enough to check by hand."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "sim"))
from adm_sim.navigation import (follow, follow_differential, inflate, mark_discs,  # noqa: E402
                                occupied_centres, plan_path, simplify)


def test_inflation_marks_the_disc_around_each_occupied_cell():
    grid = np.zeros((5, 5), bool)
    grid[2, 2] = True
    inflated = inflate(grid, 1)
    # Radius 1 cell: the cell and its four neighbours, not the diagonals (sqrt 2 > 1).
    assert inflated.sum() == 5
    assert inflated[1, 2] and inflated[2, 1] and not inflated[1, 1]


def test_containers_block_a_disc_of_cells():
    # 0.1 m cells from the origin: cell (row 1, col 2) has its centre at (0.25, 0.15).
    marked = mark_discs(np.zeros((4, 4), bool), [(0.25, 0.15)], 0.105, 0.1, (0.0, 0.0))
    assert marked[1, 2] and marked[0, 2] and marked[2, 2] and marked[1, 1] and marked[1, 3]
    assert marked.sum() == 5  # the diagonals are 0.141 m away
    assert not mark_discs(np.zeros((2, 2), bool), [], 0.1, 0.1, (0.0, 0.0)).any()


def test_the_low_obstacle_grid_gives_the_centres_of_its_occupied_cells():
    # 3 x 2 cells of 0.05 m from (1.0, -0.5), row-major: cell (row 1, col 2) is index 5, its
    # centre (1.0 + 2.5 * 0.05, -0.5 + 1.5 * 0.05) = (1.125, -0.425); 64 is below the threshold.
    centres = occupied_centres([0, 0, 64, 0, 0, 100], 3, 2, 0.05, (1.0, -0.5))
    assert centres == [pytest.approx((1.125, -0.425))]
    assert occupied_centres([0] * 6, 3, 2, 0.05, (1.0, -0.5)) == []


def test_a_star_goes_around_a_wall_and_refuses_a_blocked_goal():
    grid = np.zeros((7, 7), bool)
    grid[1:7, 3] = True  # a wall in column 3, open only in row 0
    path = plan_path(grid, (6, 0), (6, 6))
    assert path[0] == (6, 0) and path[-1] == (6, 6)
    assert (0, 3) in path  # through the only gap
    assert not any(grid[cell] for cell in path)
    assert plan_path(grid, (6, 0), (3, 3)) is None


def test_a_start_inside_the_inflation_may_leave_it():
    grid = np.zeros((5, 5), bool)
    grid[0:3, 0:3] = True  # the robot starts brushing an obstacle's inflation
    path = plan_path(grid, (1, 1), (4, 4))
    assert path is not None and path[-1] == (4, 4)


def test_simplify_keeps_only_the_corners():
    blocked = lambda x, y: 0.9 < x < 1.1 and y < 0.9  # noqa: E731  a wall at x = 1 up to y = 0.9
    points = [(0.0, 0.0), (0.5, 0.5), (1.0, 1.0), (1.5, 0.5), (2.0, 0.0)]
    assert simplify(points, blocked) == [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]
    assert simplify([(0.0, 0.0), (0.5, 2.0), (1.0, 0.0)], lambda x, y: False) == [(0.0, 0.0), (1.0, 0.0)]


def test_the_follower_commands_body_frame_velocities():
    # Facing +y (yaw 90 degrees), a waypoint 1 m ahead in +x of the map is to the robot's right.
    vx, vy, wz = follow((0.0, 0.0, math.pi / 2), (1.0, 0.0), math.pi / 2, False, 0.4)
    assert (vx, vy, wz) == pytest.approx((0.0, -0.4, 0.0), abs=1e-12)
    # The last waypoint 0.1 m away: gain 1.5 gives 0.15 m/s; a yaw error of 0.1 gives 0.2 rad/s.
    vx, vy, wz = follow((0.0, 0.0, 0.0), (0.1, 0.0), 0.1, True, 0.4)
    assert (vx, vy, wz) == pytest.approx((0.15, 0.0, 0.2))


def test_a_differential_base_turns_toward_its_waypoint_and_drives_only_once_it_nearly_faces_it():
    # (1, 0.1) from the origin facing +x: bearing atan2(0.1, 1) = 0.09967, under 0.3 rad, so it
    # drives at 0.4 cos 0.09967 = 0.39801 m/s and turns at 2 x 0.09967, never sideways
    vx, vy, wz = follow_differential((0.0, 0.0, 0.0), (1.0, 0.1), 0.0, False, False, 0.4)
    assert (vx, vy, wz) == pytest.approx((0.39801, 0.0, 0.19934), abs=1e-5)
    # (0, 1): bearing pi / 2, beyond 0.3 rad: it turns in place
    assert follow_differential((0.0, 0.0, 0.0), (0.0, 1.0), 0.0, False, False, 0.4) == \
        pytest.approx((0.0, 0.0, math.pi))
    # arrived at the goal facing 0, the goal's yaw 0.5: it turns in place at 2 x 0.5
    assert follow_differential((1.0, 0.0, 0.0), (1.0, 0.0), 0.5, True, True, 0.4) == \
        pytest.approx((0.0, 0.0, 1.0))


def test_a_differential_base_reaches_the_goal_and_its_heading_without_going_sideways():
    # A unicycle at 20 Hz, as move_base's stand-in runs, with the xy tolerance latched: from
    # (0, 0) facing +x to (1, 1) facing -x, its speed and turn clipped as the twin's base.
    x, y, yaw, arrived = 0.0, 0.0, 0.0, False
    goal, goal_yaw, dt = (1.0, 1.0), math.pi, 0.05
    for _ in range(400):
        arrived = arrived or math.dist((x, y), goal) < 0.03
        if arrived and abs(math.atan2(math.sin(goal_yaw - yaw), math.cos(goal_yaw - yaw))) < 0.05:
            break
        vx, vy, wz = follow_differential((x, y, yaw), goal, goal_yaw, True, arrived, 0.4)
        assert vy == 0.0
        wz = max(-1.5, min(1.5, wz))
        x, y, yaw = x + vx * math.cos(yaw) * dt, y + vx * math.sin(yaw) * dt, yaw + wz * dt
    else:
        pytest.fail(f"not at the goal after 20 s: ({x:.3f}, {y:.3f}, {yaw:.3f})")
    assert math.dist((x, y), goal) < 0.03
