"""The twin's physics (adm_sim.twin) without ROS: the camera model it publishes, the
holonomic base, the contact-gated grasp, a slip, a blocked joint, delivery into a bin, and
the scripted drone. Numbers are worked out by hand in the comments."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest
import yaml

from adm_sim.twin import Camera, CanSpec, Twin, TwinConfig, landing_spot, steps_per_tick
from adm_sim.twin_flight import DroneFlight

ROOT = Path(__file__).resolve().parents[2]
URDF = str(ROOT / "sim" / "urdf" / "jetrover_twin.urdf")
POSES = yaml.safe_load((ROOT / "config" / "twin" / "executor.yaml").read_text())["arm_poses"]
# The executor solves the grasp at run time (levelGraspIk); at the nominal point (0.35, 0,
# 0.06), where the approach leaves a can, it gives these joints (test_executor.cpp checks).
POSES["grasp"] = [0.0, 1.3929, 1.4193, -1.2414, 0.0]


def run(twin: Twin, seconds: float) -> None:
    for _ in range(int(round(seconds * 120))):
        twin.step()


def drive_for(twin: Twin, vx: float, vy: float, seconds: float) -> None:
    """A controller at 20 Hz: the command sent again every 0.05 s for `seconds`."""
    for _ in range(int(round(seconds * 20))):
        twin.drive(vx, vy, 0.0)
        run(twin, 0.05)


@pytest.fixture
def twin():
    world = Twin(TwinConfig(cans=[CanSpec("c1", "red_can", 0.35, 0.0)],
                            bins=[("bin_red", 1.3, 0.0, "red_can")]), URDF)
    yield world
    world.close()


@pytest.mark.parametrize("width,height,vfov", [(960, 720, 55.0), (640, 480, 42.0), (424, 240, 42.0)])
def test_the_published_principal_point_is_where_the_renderer_puts_the_axis(width, height, vfov):
    client = pb.connect(pb.DIRECT)
    try:
        # A flat red square 3 m straight ahead of a camera at (0, 0, 1) looking along +x.
        visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=[0.001, 0.03, 0.03],
                                      rgbaColor=[1, 0, 0, 1], physicsClientId=client)
        pb.createMultiBody(0, -1, visual, [3, 0, 1], physicsClientId=client)
        camera = Camera(width, height, vfov)
        view = pb.computeViewMatrix([0, 0, 1], [1, 0, 1], [0, 0, 1], physicsClientId=client)
        _, _, rgba, _, _ = pb.getCameraImage(width, height, view, camera.projection(),
                                             renderer=pb.ER_TINY_RENDERER, physicsClientId=client)
        image = np.asarray(rgba, np.uint8).reshape(height, width, 4).astype(int)
        ys, xs = np.nonzero(image[:, :, 0] > image[:, :, 1] + 60)
        assert (xs.mean(), ys.mean()) == pytest.approx(camera.principal_point, abs=0.26)
        assert camera.principal_point == (width / 2, height / 2 - 1)
    finally:
        pb.disconnect(client)


def test_the_base_moves_as_cmd_vel_says(twin):
    run(twin, 0.5)
    drive_for(twin, 0.0, 0.2, 1.0)  # 0.2 m/s to the left for 1 s: y = 0.2
    twin.drive(0.0, 0.0, 0.0)
    run(twin, 0.2)
    x, y, yaw = twin.robot_pose()
    assert (x, y, yaw) == pytest.approx((0.0, 0.2, 0.0), abs=0.01)
    assert twin.path_length == pytest.approx(0.2, abs=0.01)  # the path is what it drove
    twin.drive(2.0, 0.0, 0.0)  # clamped to max_speed 0.5
    assert twin.velocity == (0.5, 0.0, 0.0)


def test_a_differential_base_drops_the_sideways_command_as_diff_drive_controller_does():
    world = Twin(TwinConfig(base="differential"), URDF)
    try:
        run(world, 0.5)
        drive_for(world, 0.1, 0.2, 1.0)  # linear.y is not read: 0.1 m ahead, none to the left
        world.drive(0.0, 0.0, 0.0)
        run(world, 0.2)
        assert world.robot_pose() == pytest.approx((0.1, 0.0, 0.0), abs=0.01)
    finally:
        world.close()
    with pytest.raises(ValueError, match="omnidirectional, differential, not 'mecanum'"):
        Twin(TwinConfig(base="mecanum"), URDF)


def test_the_base_stops_when_commands_stop_coming(twin):
    run(twin, 0.5)
    twin.drive(0.2, 0.0, 0.0)  # one command, then silence: 0.5 s at 0.2 m/s is 0.1 m
    run(twin, 2.0)
    assert twin.robot_pose()[0] == pytest.approx(0.1, abs=0.01)
    assert twin.velocity == (0.0, 0.0, 0.0)


def test_a_base_told_to_stand_still_stays_put_while_the_arm_swings(twin):
    run(twin, 0.5)
    before = twin.robot_pose()
    for pose in ("carry", "place", "carry", "place"):  # the arm swings 2.3 rad at the shoulder
        twin.set_arm(POSES[pose], 0.5)
        run(twin, 1.0)
    assert twin.robot_pose() == pytest.approx(before, abs=1e-6)


def grasp(twin: Twin) -> None:
    for pose in ("pre_grasp", "grasp"):
        twin.set_arm(POSES[pose], 1.5)
        run(twin, 2.0)
    twin.set_gripper(0.045)
    run(twin, 1.0)


def test_a_grasp_holds_only_while_both_fingers_touch(twin):
    run(twin, 0.5)
    grasp(twin)
    assert twin.held == "c1"
    # A 66 mm can stops each finger after (0.090 - 0.066) / 2 = 12 mm.
    assert twin.joint_positions()["r_joint"] == pytest.approx(0.012, abs=0.004)
    twin.set_arm(POSES["carry"], 1.5)
    run(twin, 2.0)
    assert twin.can_pose("c1")[0][2] > 0.25  # lifted with the arm
    assert twin.slip() == "c1"
    run(twin, 1.5)
    assert twin.held is None
    # Landed upright 0.32 m to the left of the robot, which stands at the origin facing +x.
    assert twin.can_pose("c1")[0] == pytest.approx((0.0, 0.32, 0.06), abs=0.01)
    assert not twin.can_lying("c1")


def test_a_slipped_can_lands_beside_the_robot_on_the_first_clear_side():
    config = TwinConfig(arena=(-0.5, -1.75, 3.0, 1.75), obstacles=[(1.0, 1.32, 0.1)],
                        bins=[("bin_red", 2.7, 1.3, "red_can")])
    # Facing +y at (0, 0): the left is (-0.32, 0), clear.
    assert landing_spot((0.0, 0.0, math.pi / 2), config, []) == pytest.approx((-0.32, 0.0))
    # At (1, 1) facing +x: the left (1, 1.32) is on the pillar; the right (1, 0.68) is clear.
    assert landing_spot((1.0, 1.0, 0.0), config, []) == pytest.approx((1.0, 0.68))
    # At (0, 1.5) facing +x: the left (0, 1.82) is past the wall, the right (0, 1.18) is by a
    # can at (0.05, 1.2) (0.054 apart, under 0.033 + 0.053); behind, (-0.32, 1.5), is clear.
    assert landing_spot((0.0, 1.5, 0.0), config, [(0.05, 1.2)]) == pytest.approx((-0.32, 1.5))
    # At (2.7, 1.0) facing -y: the left (3.02, 1.0) is past the wall; the right (2.38, 1.0) is
    # 0.44 from bin_red's centre, clear of its 0.253; it lands there.
    assert landing_spot((2.7, 1.0, -math.pi / 2), config, []) == pytest.approx((2.38, 1.0))
    # Boxed in on every side: the left, as before.
    boxed = TwinConfig(arena=(-0.2, -0.2, 0.2, 0.2))
    assert landing_spot((0.0, 0.0, 0.0), boxed, []) == pytest.approx((0.0, 0.32))


def test_closing_on_nothing_holds_nothing(twin):
    twin.set_arm(POSES["carry"], 1.0)
    run(twin, 1.5)
    twin.set_gripper(0.045)
    run(twin, 1.5)
    assert twin.held is None
    assert twin.joint_positions()["r_joint"] == pytest.approx(0.045, abs=0.002)


def test_a_blocked_joint_stays_where_it_is(twin):
    run(twin, 0.5)
    twin.block_joint("joint2")
    twin.set_arm(POSES["carry"], 1.0)
    run(twin, 2.0)
    positions = twin.joint_positions()
    assert positions["joint2"] == pytest.approx(0.0, abs=0.02)
    assert positions["joint3"] == pytest.approx(POSES["carry"][2], abs=0.02)


def test_a_can_released_over_a_bin_is_delivered(twin):
    run(twin, 0.5)
    grasp(twin)
    twin.set_arm(POSES["carry"], 1.5)
    run(twin, 2.0)
    drive_for(twin, 0.25, 0.0, 3.52)  # 3.52 s at 0.25 m/s: 0.88 m, to 0.42 m short of the bin
    twin.drive(0.0, 0.0, 0.0)
    twin.set_arm(POSES["place"], 1.5)
    run(twin, 2.0)
    twin.set_gripper(0.0)
    run(twin, 0.3)
    # Released and falling in, not counted yet: a scheduled push leaves it be.
    assert twin.held is None and not twin.delivered
    assert not twin.push_can("c1", 0.5, 0.5)
    run(twin, 1.7)
    assert twin.delivered == {"c1": "bin_red"}
    assert twin.correct_deliveries() == 1


def test_a_knocked_over_can_lies(twin):
    assert not twin.can_lying("c1")
    twin.knock_over("c1")
    run(twin, 0.5)
    assert twin.can_lying("c1")


def test_the_drone_hovers_then_flies_straight():
    # Hover 2 s at A, fly 2 m at 0.5 m/s (4 s) to B, hover 1 s, fly back 4 s: period 11 s.
    flight = DroneFlight([[0, 0, 2, 0, 2.0], [2, 0, 2, math.pi / 2, 1.0]], 0.5)
    assert flight.period == pytest.approx(11.0)
    position, yaw = flight.pose(1.0)
    assert list(position) == [0, 0, 2] and yaw == 0
    position, yaw = flight.pose(4.0)  # half way
    assert list(position) == pytest.approx([1.0, 0.0, 2.0])
    assert yaw == pytest.approx(math.pi / 4)
    position, _ = flight.pose(6.5)
    assert list(position) == [2, 0, 2]
    position, _ = flight.pose(11.0 + 1.0)  # the loop repeats
    assert list(position) == [0, 0, 2]


def test_the_clock_ticks_every_whole_number_of_physics_steps():
    assert steps_per_tick(120.0) == 1
    assert steps_per_tick(60.0) == 2   # the default: one tick per 16.7 ms
    assert steps_per_tick(40.0) == 3
    for rate in (50.0, 240.0, 0.0, -60.0):  # 2.4 steps; half a step; no clock
        with pytest.raises(ValueError, match="must divide"):
            steps_per_tick(rate)
