"""onboard_detector's core on twin scenes: the robot's D435i view rendered by PyBullet as
bullet_world publishes it, through the real detector (the detect_frame tool), checked
against the physics' truth. One scene per failure mode of issue 11: upright, lying, partly
occluded and split cans; dim, backlit and warm light; no false absence, no duplicate.

Light levels (TwinConfig.light scales the ambient and direct light; 1.0 is the mission's):
found from 1.0 down to 0.1; at 0.05 segmentation breaks the can into fragments that fail
the size check, and at 0.02 nothing segments. In neither is the can judged absent."""
from __future__ import annotations

import math

import numpy as np
import pytest

from adm_sim.twin import CanSpec
from scenes import Frame, add_box, axis_point, detect_frame_tool, light, look, make_twin, view

TOOL = detect_frame_tool()
pytestmark = pytest.mark.skipif(TOOL is None, reason="build the workspace first (detect_frame)")

UPRIGHT = [CanSpec("c1", "red_can", 0.55, 0.05), CanSpec("c2", "blue_can", 0.6, -0.12)]


def scene(cans, boxes=(), candidates=(), **lighting) -> tuple:
    twin = make_twin(cans, **lighting)
    try:
        for half, position in boxes:
            add_box(twin, half, position)
        frame = look(twin, TOOL, candidates)
        truth = {spec.name: (spec.cls, axis_point(twin, spec.name)) for spec in cans}
    finally:
        twin.close()
    return frame, truth


def errors_by_can(frame: Frame, truth: dict) -> dict:
    """For each can, the horizontal errors of the detections of its class nearest to it."""
    found = {name: [] for name in truth}
    for seen in frame.detections:
        name = min(truth, key=lambda n: np.linalg.norm((truth[n][1] - seen.world)[:2]))
        assert truth[name][0] == seen.cls, f"{seen.cls} reported at {truth[name][0]} {name}"
        found[name].append(float(np.linalg.norm((truth[name][1] - seen.world)[:2])))
    return found


def test_upright_cans_are_found_once_each_on_their_axis():
    frame, truth = scene(UPRIGHT)
    found = errors_by_can(frame, truth)
    # Within 1 cm: the axis lies pi/4 of the radius behind the visible surface, not a whole
    # radius (that was a +0.3 to +1.5 cm outward bias).
    assert all(len(e) == 1 and e[0] < 0.01 for e in found.values()), found
    assert frame.rejections == []
    assert [seen.lying_yaw for seen in frame.detections] == [None, None]  # standing


@pytest.mark.parametrize("yaw", [0.3, 0.8, 1.5, 2.3],
                         ids=["across", "oblique", "end_on", "oblique_other_way"])
def test_a_lying_can_passes_the_size_check_and_shows_its_axis(yaw):
    cans = [CanSpec("c1", "red_can", 0.6, 0.0, lying=True, yaw=yaw)]
    twin = make_twin(cans)
    try:
        axis = twin.lying_axis_yaw("c1")
        frame = look(twin, TOOL)
        truth = {"c1": ("red_can", axis_point(twin, "c1"))}
    finally:
        twin.close()
    found = errors_by_can(frame, truth)
    # End on, the camera sees the can's end, 6 cm in front of its centre: within 3 cm.
    assert len(found["c1"]) == 1 and found["c1"][0] < 0.03, (found, frame.rejections)
    # The axis the grasp from above turns the wrist across (an axis has no head). Oblique,
    # the round end joins the side in the visible surface and pulls the estimate 0.22 rad
    # off. 0.3 rad is well within the grasp's margin: fingers 0.3 rad off square close on
    # 0.066 / cos(0.3) = 0.069 m of can, and they open to 0.09 m.
    seen = frame.detections[0].lying_yaw
    assert axis is not None and seen is not None, frame.detections
    assert abs(math.remainder(seen - axis, math.pi)) < 0.3, (seen, axis)


def test_a_can_a_third_visible_behind_a_box_is_found():
    # The box's edge at y = -0.015 leaves the can (y -0.033 .. 0.033) about a quarter to a
    # third visible from the camera.
    frame, truth = scene([CanSpec("c1", "red_can", 0.9, 0.0)],
                         boxes=[([0.05, 0.05, 0.1], [0.7, 0.035, 0.1])])
    found = errors_by_can(frame, truth)
    assert len(found["c1"]) == 1 and found["c1"][0] < 0.04, (found, frame.rejections)


def test_a_can_split_in_two_blobs_is_one_detection():
    # A thin pole in front cuts the can in two, as a highlight or a shadow band in backlight
    # does on a real can.
    frame, truth = scene([CanSpec("c1", "red_can", 0.6, 0.0)],
                         boxes=[([0.05, 0.006, 0.2], [0.45, 0.0, 0.2])])
    found = errors_by_can(frame, truth)
    assert len(found["c1"]) == 1 and found["c1"][0] < 0.02, found


def test_backlit_cans_give_no_duplicate():
    frame, truth = scene(UPRIGHT, **light(1.0, direction=(1.0, 0.0, 0.2)))
    found = errors_by_can(frame, truth)
    assert all(len(e) == 1 for e in found.values()), found


@pytest.mark.parametrize("level", [1.0, 0.6, 0.35, 0.2, 0.1])
def test_dim_light_down_to_a_tenth(level):
    frame, truth = scene(UPRIGHT, candidates=[("red_can", 0.55, 0.05), ("blue_can", 0.6, -0.12)],
                         **light(level))
    found = errors_by_can(frame, truth)
    assert all(len(e) == 1 and e[0] < 0.01 for e in found.values()), (level, found)
    assert frame.seen_empty == [False, False]


@pytest.mark.parametrize("level", [0.05, 0.02])
def test_darker_still_the_can_is_missed_but_never_judged_absent(level):
    frame, _ = scene(UPRIGHT, candidates=[("red_can", 0.55, 0.05), ("blue_can", 0.6, -0.12)],
                     **light(level))
    assert frame.seen_empty == [False, False], frame.detections


def test_an_empty_spot_in_view_is_seen_empty():
    # The absence check can say "not there": a candidate on bare floor 0.15 m from the cans.
    frame, _ = scene(UPRIGHT, candidates=[("red_can", 0.55, 0.2)])
    assert frame.seen_empty == [True]


# A spot on a corner of the 2 cm voxel grid, so that the can's volume is 2 x 2 columns of
# voxels (16, from 3 to 12 cm), and the robot's views turned so that it lies at their edges,
# found by rendering: turned TURN_LEFT radians the camera's rays cross 13 of the 16,
# TURN_RIGHT 12, and the two together all of them.
SPOT = ("red_can", 0.56, 0.06)
TURN_LEFT, TURN_RIGHT = 0.76, -0.48


def test_a_can_pushed_out_of_view_is_judged_absent_from_several_frames():
    twin = make_twin([CanSpec("c1", *SPOT)])
    try:
        there = view(twin)
        assert twin.push_can("c1", 0.55, 0.9)  # out of every view below
        for _ in range(30):
            twin.step()
        spot = [SPOT]
        left = view(twin, turn=TURN_LEFT)
        # Neither turned view alone sees the whole volume the can stood in, nor do both
        # together with the view that saw the can: the can's inside is what it hid.
        assert look(twin, TOOL, spot, turn=TURN_RIGHT).seen_empty == [False]
        assert look(twin, TOOL, spot, turn=TURN_LEFT).seen_empty == [False]
        assert look(twin, TOOL, spot, turn=TURN_RIGHT, priors=[there]).seen_empty == [False]
        assert look(twin, TOOL, spot, priors=[there]).seen_empty == [True]  # straight on
        # The two halves together, after the view that saw it there: absent.
        assert look(twin, TOOL, spot, turn=TURN_RIGHT, priors=[there, left]).seen_empty == [True]
    finally:
        twin.close()


@pytest.mark.parametrize("level", [0.05, 0.02])
def test_a_can_missed_in_dim_light_is_never_absent_over_several_views(level):
    twin = make_twin(UPRIGHT, **light(level))
    try:
        views = [view(twin, turn=t) for t in (TURN_LEFT, 0.0, TURN_RIGHT)]
        frame = look(twin, TOOL, [("red_can", 0.55, 0.05), ("blue_can", 0.6, -0.12)],
                     priors=views)
        assert frame.seen_empty == [False, False], frame.detections
    finally:
        twin.close()


@pytest.mark.parametrize("colour", [(1.0, 0.75, 0.45), (1.0, 0.6, 0.3), (1.0, 0.5, 0.2)],
                         ids=["warm", "warmer", "candle"])
def test_warm_light_does_not_turn_a_brown_cup_into_a_red_can(colour):
    frame, truth = scene([CanSpec("c1", "red_can", 0.55, 0.0), CanSpec("c3", "brown_cup", 0.6, 0.15)],
                         **light(1.0, colour=colour))
    reds = [s for s in frame.detections if s.cls == "red_can"]
    assert len(reds) == 1, [(s.cls, s.world) for s in frame.detections]
    assert np.linalg.norm((reds[0].world - truth["c1"][1])[:2]) < 0.01
