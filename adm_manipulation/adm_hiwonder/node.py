"""hiwonder_arm_bridge: the skill executor's arm interfaces (trajectory_msgs/JointTrajectory
on arm_controller/command, a Float64 gripper closure on gripper_controller/command, and
sensor_msgs/JointState feedback) on the stock JetRover's Hiwonder servo driver
(`/servo_controllers/port_id_1/multi_id_pos_dur`, hiwonder_servo_msgs/MultiRawIdPosDur, and
`.../servo_states`). Radians <-> pulses per joint by adm_hiwonder.servos.

- It refuses to start while a joint's mapping is missing, and names what is missing.
- Commands wait for the driver's readiness (`~ready_param`, the vendor's
  /hiwonder_servo_manager/init_finish): before it, a command is refused and counted.
- A command that cannot be sent whole (an unknown joint, an angle past the servo's range, a
  malformed trajectory) is refused and counted by reason; nothing of it reaches the servos.
- The servo bus takes one goal a servo: of a trajectory, the last point is sent, over its
  time_from_start.
- Feedback is the driver's servo_states, converted back: `~joint_states_topic` carries the
  executor's angles and the gripper's closure (0 open, 1 closed on nothing). The vendor's
  own /joint_states, in the URDF's convention, is left to robot_state_publisher.
- A driver started with `fake_read` reports each goal as the servo's position, so a servo
  check then proves nothing: readings that show the goal while a real servo would still be
  moving are counted, and the diagnostics say so."""
from __future__ import annotations

import sys
import threading
from typing import Dict, List

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from trajectory_msgs.msg import JointTrajectory

from adm_hiwonder.messages import servo_command_classes, servo_states_class
from adm_hiwonder.servos import (ArmMapping, CommandError, GripperServo, MappingError,
                                 driver_health, duration_ms, fake_read_suspected, load_mapping,
                                 reading_echoes_goal, trajectory_pulses)

LEVELS = {"ok": DiagnosticStatus.OK, "warn": DiagnosticStatus.WARN,
          "error": DiagnosticStatus.ERROR}


class ServoMove:
    """The last goal sent to one servo, to judge its readings against."""

    def __init__(self, start: float, goal: float, seconds: float, sent: float) -> None:
        self.start, self.goal, self.seconds, self.sent = start, goal, seconds, sent


class HiwonderArmBridge:
    def __init__(self, mapping: ArmMapping) -> None:
        self.mapping = mapping
        self.servos = mapping.by_id()
        self.ready_param = rospy.get_param("~ready_param", "/hiwonder_servo_manager/init_finish")
        self.default_move_time = float(rospy.get_param("~default_move_time", 1.0))
        self.gripper_move_time = float(rospy.get_param("~gripper_move_time", 0.5))
        self.echo_min_move = float(rospy.get_param("~echo_min_move", 30.0))
        self.states_timeout = float(rospy.get_param("~states_timeout", 1.0))
        self.lock = threading.Lock()
        self.ready = not self.ready_param
        self.positions: Dict[int, float] = {}
        self.moves: Dict[int, ServoMove] = {}
        self.last_states = rospy.Time(0)
        # When the driver said it was ready: its first servo_states are due states_timeout
        # after it, as a gap between two readings is (init_finish and the first reading race).
        self.ready_at = rospy.Time(0)
        self.echoes = self.genuine = 0
        self.fake_read_logged = False
        self.counters: Dict[str, int] = {"commands": 0, "sent": 0, "readings": 0}
        self.rejected: Dict[str, int] = {}
        command_class, self.raw_class, origin = servo_command_classes()
        states_class, _ = servo_states_class()
        self.command_class = command_class
        rospy.loginfo("hiwonder_arm_bridge: hiwonder_servo_msgs classes %s; joints %s, gripper "
                      "%s on servo %d", origin, ", ".join(j.joint for j in mapping.joints),
                      mapping.gripper.joint, mapping.gripper.servo_id)
        self.servo_pub = rospy.Publisher(
            rospy.get_param("~command_topic", "/servo_controllers/port_id_1/multi_id_pos_dur"),
            command_class, queue_size=10)
        self.joint_pub = rospy.Publisher(rospy.get_param("~joint_states_topic", "arm/joint_states"),
                                         JointState, queue_size=10)
        self.diagnostics = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=1)
        rospy.Subscriber(rospy.get_param("~states_topic", "/servo_controllers/port_id_1/servo_states"),
                         states_class, self.on_states, queue_size=10)
        rospy.Subscriber("arm_controller/command", JointTrajectory, self.on_trajectory,
                         queue_size=10)
        rospy.Subscriber("gripper_controller/command", Float64, self.on_gripper, queue_size=10)
        rospy.Timer(rospy.Duration(1.0), self.on_timer)

    def reject(self, reason: str, message: str) -> None:
        with self.lock:
            self.rejected[reason] = self.rejected.get(reason, 0) + 1
        rospy.logerr_throttle(2.0, f"hiwonder_arm_bridge: refused ({reason}): {message}")

    def send(self, goals: List[tuple]) -> None:
        """(servo id, pulse, ms) goals to the driver, and each remembered for its readings."""
        now = rospy.get_time()
        with self.lock:
            for servo_id, pulse, ms in goals:
                start = self.positions.get(servo_id, pulse)
                self.moves[servo_id] = ServoMove(start, pulse, ms / 1000.0, now)
            self.counters["sent"] += 1
        self.servo_pub.publish(self.command_class(id_pos_dur_list=[
            self.raw_class(id=servo_id, position=pulse, duration=ms)
            for servo_id, pulse, ms in goals]))

    def accept_command(self) -> bool:
        """Counts a command; refuses it (and counts why) while the driver is not ready."""
        with self.lock:
            self.counters["commands"] += 1
            ready = self.ready
        if not ready:
            self.reject("not_ready", f"the servo driver is not ready ({self.ready_param})")
        return ready

    def on_trajectory(self, msg: JointTrajectory) -> None:
        if not self.accept_command():
            return
        if not msg.points:
            self.reject("bad_trajectory", "a trajectory with no points")
            return
        last = msg.points[-1]
        seconds = last.time_from_start.to_sec() or self.default_move_time
        try:
            self.send(trajectory_pulses(self.mapping, msg.joint_names, last.positions, seconds))
        except CommandError as e:
            self.reject(e.reason, str(e))

    def on_gripper(self, msg: Float64) -> None:
        gripper: GripperServo = self.mapping.gripper
        if not self.accept_command():
            return
        try:
            self.send([(gripper.servo_id, gripper.to_pulse(msg.data),
                        duration_ms(self.gripper_move_time))])
        except CommandError as e:
            self.reject(e.reason, str(e))

    def on_states(self, msg) -> None:
        now = rospy.get_time()
        names: List[str] = []
        angles: List[float] = []
        with self.lock:
            self.last_states = rospy.Time.now()
            self.counters["readings"] += 1
            for state in msg.servo_states:
                servo = self.servos.get(state.id)
                if servo is None:
                    continue
                self.positions[state.id] = state.position
                move = self.moves.get(state.id)
                if move is not None:
                    verdict = reading_echoes_goal(move.start, move.goal, state.goal,
                                                  state.position, now - move.sent,
                                                  move.seconds, self.echo_min_move)
                    self.echoes += verdict is True
                    self.genuine += verdict is False
                names.append(servo.joint)
                angles.append(servo.to_closure(state.position) if isinstance(servo, GripperServo)
                              else servo.to_angle(state.position))
            suspected = fake_read_suspected(self.echoes, self.genuine)
            ready = self.ready
        if suspected and not self.fake_read_logged:
            self.fake_read_logged = True
            rospy.logerr("hiwonder_arm_bridge: the servo driver reports each goal as the "
                         "servo's position (fake_read?): %d readings showed the goal while the "
                         "servo was still moving, none showed it on its way. Arm and gripper "
                         "checks prove nothing until the driver reads the servos.", self.echoes)
        if ready and names:
            self.joint_pub.publish(JointState(name=names, position=angles))

    def on_timer(self, _event) -> None:
        if not self.ready:
            try:
                ready = bool(rospy.get_param(self.ready_param, False))
            except (KeyError, rospy.ROSException):
                ready = False
            if ready:
                rospy.loginfo("hiwonder_arm_bridge: the servo driver is ready (%s)",
                              self.ready_param)
            with self.lock:
                self.ready = ready
        with self.lock:
            if self.ready and self.ready_at.is_zero():
                self.ready_at = rospy.Time.now()
        self.publish_diagnostics()

    def publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name=f"hiwonder_arm_bridge: {rospy.get_name()}",
                                  hardware_id="hiwonder_servos")
        with self.lock:
            now = rospy.Time.now()
            heard = not self.last_states.is_zero()
            # Silence is counted from the last reading, or from readiness before the first.
            silent_for = (now - (self.last_states if heard else self.ready_at)).to_sec()
            fake = fake_read_suspected(self.echoes, self.genuine)
            values = dict(self.counters)
            values.update({f"rejected {k}": v for k, v in sorted(self.rejected.items())})
            values.update({"readings echoing the goal": self.echoes,
                           "readings on the way": self.genuine})
            ready = self.ready
        if heard:
            values["servo_states age s"] = round(silent_for, 2)
        level, status.message = driver_health(ready, self.ready_param, heard, silent_for,
                                              self.states_timeout, fake)
        status.level = LEVELS[level]
        status.values = [KeyValue(k, str(v)) for k, v in values.items()]
        self.diagnostics.publish(DiagnosticArray(header=rospy.Header(stamp=rospy.Time.now()),
                                                 status=[status]))


def main() -> int:
    rospy.init_node("hiwonder_arm_bridge")
    try:
        mapping = load_mapping({"joints": rospy.get_param("~joints", None),
                                "gripper": rospy.get_param("~gripper", None)})
    except MappingError as e:
        rospy.logfatal("hiwonder_arm_bridge: not started, the servo mapping is incomplete: %s "
                       "(config/jetrover/hiwonder_servos.yaml has the stock robot's)", e)
        return 2
    HiwonderArmBridge(mapping)
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
