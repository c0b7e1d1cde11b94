"""adm_hiwonder.servos and .messages on numbers worked out by hand (0.24 degree a pulse,
centre 500: one pulse is 0.0041888 rad)."""
from __future__ import annotations

import math

import pytest

from adm_hiwonder.messages import servo_command_classes, servo_states_class
from adm_hiwonder.servos import (CommandError, GripperServo, JointServo, MappingError,
                                 driver_health, duration_ms, fake_read_suspected, load_mapping,
                                 reading_echoes_goal, trajectory_pulses)

STOCK = {"joints": {"joint1": {"id": 1, "sign": 1, "centre": 500},
                    "joint2": {"id": 2, "sign": -1, "centre": 500}},
         "gripper": {"joint": "r_joint", "id": 10, "open_pulse": 200, "closed_pulse": 600}}


def test_a_joint_maps_radians_to_pulses_with_its_sign_and_centre():
    shoulder = JointServo("joint2", 2, -1, 500.0)
    # 0.5 rad is 28.648 degrees, 119.37 pulses, turned the other way: 500 - 119.37 = 380.63.
    assert shoulder.to_pulse(0.5) == 381
    assert shoulder.to_angle(381) == pytest.approx(0.49847, abs=1e-5)
    # The stock ready pose's 720: 220 pulses are 52.8 degrees, leaning back.
    assert shoulder.to_angle(720) == pytest.approx(-math.radians(52.8), abs=1e-9)
    offset = JointServo("joint1", 1, 1, 480.0)
    assert offset.to_pulse(0.0) == 480


def test_an_angle_past_the_servos_range_is_refused_not_clamped():
    yaw = JointServo("joint1", 1, 1, 500.0)
    assert yaw.to_pulse(2.09) == 999  # 119.75 degrees: 498.95 pulses from the centre
    with pytest.raises(CommandError) as e:
        yaw.to_pulse(2.2)  # 525.2 pulses from the centre: 1025
    assert e.value.reason == "out_of_range" and "1025" in str(e.value)
    with pytest.raises(CommandError) as e:
        yaw.to_pulse(float("nan"))
    assert e.value.reason == "not_finite"


def test_the_gripper_is_a_closure_linear_in_pulses():
    gripper = GripperServo("r_joint", 10, 200.0, 600.0)
    assert gripper.to_pulse(0.0) == 200 and gripper.to_pulse(1.0) == 600
    assert gripper.to_closure(540) == pytest.approx(0.85)  # closed on a can
    with pytest.raises(CommandError) as e:
        gripper.to_pulse(1.5)  # the executor's old radians would land here
    assert e.value.reason == "gripper_out_of_range"


def test_an_incomplete_mapping_names_every_problem():
    with pytest.raises(MappingError) as e:
        load_mapping({"joints": None, "gripper": None})
    assert "joints: missing" in str(e.value) and "gripper: missing" in str(e.value)
    bad = {"joints": {"joint1": {"id": 1, "sign": 2, "centre": 500},
                      "joint2": {"id": 2, "centre": 500},
                      "joint3": {"id": 10, "sign": 1, "centre": 500}},
           "gripper": STOCK["gripper"]}
    with pytest.raises(MappingError) as e:
        load_mapping(bad)
    message = str(e.value)
    assert "joints/joint1/sign: 2 is neither 1 nor -1" in message
    assert "joints/joint2: missing sign" in message
    assert "servo id 10 is given to more than one joint" in message
    mapping = load_mapping(STOCK)
    assert [j.joint for j in mapping.joints] == ["joint1", "joint2"]
    assert mapping.gripper.servo_id == 10


def test_a_trajectory_point_is_sent_whole_or_not_at_all():
    mapping = load_mapping(STOCK)
    assert trajectory_pulses(mapping, ["joint1", "joint2"], [0.0, 0.5], 1.5) == [
        (1, 500, 1500), (2, 381, 1500)]
    with pytest.raises(CommandError) as e:
        trajectory_pulses(mapping, ["joint1", "joint9"], [0.0, 0.0], 1.0)
    assert e.value.reason == "unknown_joint" and "joint9" in str(e.value)
    with pytest.raises(CommandError) as e:
        trajectory_pulses(mapping, ["joint1"], [0.0, 0.1], 1.0)
    assert e.value.reason == "bad_trajectory"
    with pytest.raises(CommandError) as e:
        trajectory_pulses(mapping, ["joint1", "joint2"], [0.0, 2.5], 1.0)
    assert e.value.reason == "out_of_range"


def test_durations_are_milliseconds_up_to_the_drivers_30_s():
    assert duration_ms(1.5) == 1500 and duration_ms(30.0) == 30000
    for seconds in (30.5, -0.1, float("inf")):
        with pytest.raises(CommandError):
            duration_ms(seconds)


def test_a_reading_of_the_goal_mid_move_is_an_echo():
    # 500 -> 700 over 1 s: 0.1 s after the command a real servo is near 520.
    assert reading_echoes_goal(500, 700, 700, 700, 0.1, 1.0, 30) is True
    assert reading_echoes_goal(500, 700, 700, 520, 0.1, 1.0, 30) is False
    assert reading_echoes_goal(500, 700, 700, 700, 0.6, 1.0, 30) is None  # may really be there
    assert reading_echoes_goal(500, 510, 510, 510, 0.1, 1.0, 30) is None  # too short to tell
    # A reading the driver made before it took the command (its goal is still the old one)
    # is no evidence that the servo lags.
    assert reading_echoes_goal(500, 700, 500, 500, 0.1, 1.0, 30) is None
    assert fake_read_suspected(3, 0) and not fake_read_suspected(3, 1)
    assert not fake_read_suspected(2, 0)


def test_generated_classes_have_the_vendors_wire_format():
    command, raw, _ = servo_command_classes()
    states, _ = servo_states_class()
    # The md5sums of hiwonder_servo_msgs' generated code in public Hiwonder workspaces.
    assert command._md5sum == "219f46020f0bb7e7755eb26cd4b971ed"
    assert raw._md5sum == "ee63665fa0c79998dcae740d86109b84"
    assert states._md5sum == "9a071e2c8f2c9207110dcfde37177dda"
    assert command._type == "hiwonder_servo_msgs/MultiRawIdPosDur"


def test_the_drivers_health_counts_silence_from_readiness_until_its_first_reading():
    ready = "/hiwonder_servo_manager/init_finish"
    assert driver_health(False, ready, False, 99.0, 1.0, False) == (
        "warn", "waiting for /hiwonder_servo_manager/init_finish")
    # Ready 0.4 s ago and nothing yet: the first reading is not late until 1 s has passed.
    assert driver_health(True, ready, False, 0.4, 1.0, False) == (
        "warn", "driver ready, no servo_states yet")
    level, message = driver_health(True, ready, False, 1.5, 1.0, False)
    assert (level, message[:26]) == ("error", "no servo_states for 1.5 s ")
    # A reading 0.2 s ago is a driver reporting; 1.2 s ago is a silent one.
    assert driver_health(True, ready, True, 0.2, 1.0, False) == ("ok", "servos reporting")
    assert driver_health(True, ready, True, 1.2, 1.0, False)[0] == "error"
    # Silence outranks fake reads: a silent driver echoes nothing.
    assert driver_health(True, ready, True, 0.2, 1.0, True)[1].startswith("the driver echoes")
    assert driver_health(True, ready, True, 3.0, 1.0, True)[1].startswith("no servo_states")
