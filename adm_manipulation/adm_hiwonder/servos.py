"""Hiwonder bus servos as joints: radians <-> raw pulses, the gripper's pulses, and the sign
that the servo driver echoes its goals (`fake_read`). ROS-free.

Facts from Hiwonder's ROS 1 stack (../shared/JETROVER.md): a servo's raw position runs
0..1000 over 240 degrees (0.24 degree a unit) with the centre at 500; the driver clamps
positions to 0..1000 and durations to 0..30 s. Which way each joint turns against the
executor's angles, and the pulse at its zero, are not confirmed on a robot: each joint has a
sign and a centre of its own, and a mapping that lacks one is refused, never guessed."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

PULSE_MIN = 0
PULSE_MAX = 1000
RADIANS_PER_PULSE = math.radians(0.24)
DURATION_MAX_MS = 30000


class MappingError(ValueError):
    """A joint <-> servo mapping that is incomplete or inconsistent; names every problem."""


class CommandError(ValueError):
    """A command that cannot be sent to the servos; `reason` is the counter it is filed under."""

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class JointServo:
    """One arm joint on one bus servo: angle = sign * (pulse - centre) * 0.24 degree."""
    joint: str
    servo_id: int
    sign: int
    centre: float

    def to_pulse(self, angle: float) -> int:
        """The raw position for `angle` (rad); CommandError when it lies outside 0..1000."""
        if not math.isfinite(angle):
            raise CommandError("not_finite", f"{self.joint}: angle {angle} is not a number")
        pulse = round(self.centre + self.sign * angle / RADIANS_PER_PULSE)
        if not PULSE_MIN <= pulse <= PULSE_MAX:
            raise CommandError("out_of_range", f"{self.joint}: {angle:.4f} rad is pulse {pulse}, "
                               f"outside {PULSE_MIN}..{PULSE_MAX}")
        return pulse

    def to_angle(self, pulse: float) -> float:
        """The joint angle (rad) at raw position `pulse`."""
        return self.sign * (pulse - self.centre) * RADIANS_PER_PULSE


@dataclass(frozen=True)
class GripperServo:
    """The gripper as a closure from 0 (open) to 1 (closed on nothing), linear in pulses
    between `open_pulse` and `closed_pulse`: the unit the executor's capture window uses."""
    joint: str
    servo_id: int
    open_pulse: float
    closed_pulse: float

    def to_pulse(self, closure: float) -> int:
        if not math.isfinite(closure) or not 0.0 <= closure <= 1.0:
            raise CommandError("gripper_out_of_range",
                               f"{self.joint}: closure {closure} is outside 0 (open)..1 (closed)")
        return round(self.open_pulse + closure * (self.closed_pulse - self.open_pulse))

    def to_closure(self, pulse: float) -> float:
        return (pulse - self.open_pulse) / (self.closed_pulse - self.open_pulse)


@dataclass(frozen=True)
class ArmMapping:
    joints: Tuple[JointServo, ...]
    gripper: GripperServo

    def by_id(self) -> Dict[int, object]:
        servos: Dict[int, object] = {j.servo_id: j for j in self.joints}
        servos[self.gripper.servo_id] = self.gripper
        return servos


def load_mapping(params: Mapping[str, object]) -> ArmMapping:
    """The mapping from the node's parameters: `joints` (joint name -> {id, sign, centre})
    and `gripper` ({joint, id, open_pulse, closed_pulse}). MappingError lists every field that
    is missing or wrong, so one start names all of them."""
    problems: List[str] = []
    joints: List[JointServo] = []
    table = params.get("joints")
    if not isinstance(table, Mapping) or not table:
        problems.append("joints: missing (joint name -> {id, sign, centre})")
        table = {}
    for name, entry in table.items():
        entry = entry if isinstance(entry, Mapping) else {}
        missing = [k for k in ("id", "sign", "centre") if k not in entry]
        if missing:
            problems.append(f"joints/{name}: missing {', '.join(missing)}")
            continue
        if entry["sign"] not in (1, -1):
            problems.append(f"joints/{name}/sign: {entry['sign']} is neither 1 nor -1")
            continue
        if not PULSE_MIN <= float(entry["centre"]) <= PULSE_MAX:
            problems.append(f"joints/{name}/centre: {entry['centre']} is outside 0..1000")
            continue
        joints.append(JointServo(str(name), int(entry["id"]), int(entry["sign"]),
                                 float(entry["centre"])))
    grip = params.get("gripper")
    grip = grip if isinstance(grip, Mapping) else {}
    missing = [k for k in ("joint", "id", "open_pulse", "closed_pulse") if k not in grip]
    gripper = None
    if missing:
        problems.append(f"gripper: missing {', '.join(missing)}")
    elif float(grip["open_pulse"]) == float(grip["closed_pulse"]):
        problems.append("gripper: open_pulse equals closed_pulse")
    else:
        gripper = GripperServo(str(grip["joint"]), int(grip["id"]), float(grip["open_pulse"]),
                               float(grip["closed_pulse"]))
    ids = [j.servo_id for j in joints] + ([gripper.servo_id] if gripper else [])
    for servo_id in sorted({i for i in ids if ids.count(i) > 1}):
        problems.append(f"servo id {servo_id} is given to more than one joint")
    if problems:
        raise MappingError("; ".join(problems))
    return ArmMapping(tuple(joints), gripper)


def duration_ms(seconds: float) -> int:
    """A move's duration as the servo driver takes it (ms, 0..30 s)."""
    if not math.isfinite(seconds) or seconds < 0.0:
        raise CommandError("bad_duration", f"duration {seconds} s is not a time")
    if seconds * 1000.0 > DURATION_MAX_MS:
        raise CommandError("bad_duration", f"duration {seconds} s is past the driver's 30 s")
    return round(seconds * 1000.0)


def trajectory_pulses(mapping: ArmMapping, names: Sequence[str], positions: Sequence[float],
                      seconds: float) -> List[Tuple[int, int, int]]:
    """(servo id, pulse, duration ms) for one trajectory point: every named joint must be
    mapped, and every angle must land within the servos' range, or nothing is sent."""
    if len(names) != len(positions):
        raise CommandError("bad_trajectory",
                           f"{len(names)} joint names for {len(positions)} positions")
    joints = {j.joint: j for j in mapping.joints}
    unknown = [n for n in names if n not in joints]
    if unknown:
        raise CommandError("unknown_joint", f"no servo for joint(s) {', '.join(unknown)}")
    ms = duration_ms(seconds)
    return [(joints[n].servo_id, joints[n].to_pulse(q), ms) for n, q in zip(names, positions)]


def reading_echoes_goal(start: float, goal: float, reported_goal: float, position: float,
                        elapsed: float, duration: float, min_move: float) -> Optional[bool]:
    """Whether one servo reading shows the driver echoing its goal: the servo was sent from
    `start` to `goal` over `duration` seconds, `elapsed` seconds ago, and the reading gives
    the driver's goal and the servo's position. A real servo is still on its way in the first
    half of a move of at least `min_move` pulses; a driver with `fake_read` reports the goal
    at once. None: the reading says nothing either way (the driver has not taken the command
    yet, the move is short, or late enough that the servo may really be there)."""
    if reported_goal != goal or abs(goal - start) < min_move or elapsed >= duration / 2.0:
        return None
    return position == goal


def fake_read_suspected(echoes: int, genuine: int, needed: int = 3) -> bool:
    """Fake reads are suspected once `needed` informative readings echoed their goal and none
    showed a servo on its way."""
    return echoes >= needed and genuine == 0



def driver_health(ready: bool, ready_param: str, heard: bool, silent_for: float,
                  timeout: float, fake_read: bool) -> Tuple[str, str]:
    """The bridge's verdict on its driver, as a (level, message) pair, level one of "ok",
    "warn", "error". `ready` is whether the driver has set `ready_param`; `silent_for` is the time since the last servo_states, or since the driver
    said it was ready when none has come yet: the first reading is due `timeout` after
    readiness, as each next one is after the last (the vendor sets init_finish and starts
    reporting at about the same moment)."""
    if not ready:
        return "warn", f"waiting for {ready_param}"
    if silent_for > timeout:
        return "error", (f"no servo_states for {silent_for:.1f} s (is the driver up, and its "
                         "message the same?)")
    if not heard:
        return "warn", "driver ready, no servo_states yet"
    if fake_read:
        return "error", "the driver echoes goals as positions (fake_read): servo checks prove nothing"
    return "ok", "servos reporting"
