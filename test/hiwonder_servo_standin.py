#!/usr/bin/python3
"""A stand-in for Hiwonder's ROS 1 bus-servo driver (hiwonder_servo_controllers with its
serial proxy), built from its public interface as ../shared/JETROVER.md records it, not from
what our bridge expects:
- it takes hiwonder_servo_msgs/MultiRawIdPosDur on /servo_controllers/port_id_1/multi_id_pos_dur,
  clamps each position to 0..1000 and each duration to 0..30 s (ms on the wire);
- it reports hiwonder_servo_msgs/ServoStateList (timestamp, id, goal, position, error,
  voltage) on /servo_controllers/port_id_1/servo_states;
- it sets /hiwonder_servo_manager/init_finish once it is up;
- with ~fake_read, as the vendor's option does, it reports each goal as the position.
The message classes are built from the definitions in hiwonder_servo_msgs' generated code
(md5sums 219f46020f0bb7e7755eb26cd4b971ed and 9a071e2c8f2c9207110dcfde37177dda).
Beyond the driver, knobs a test turns while it runs (read every cycle): ~gripper_stop, a
pulse the gripper servo stops at when it closes past it (a can between the fingers; 0: none),
~blocked_id, a servo that no longer moves, and ~silent, no servo_states at all; and
~start_delay before init_finish."""
from __future__ import annotations

import threading

import genpy.dynamic
import rospy

SEP = "=" * 80 + "\n"
COMMAND = genpy.dynamic.generate_dynamic(
    "hiwonder_servo_msgs/MultiRawIdPosDur",
    "RawIdPosDur[] id_pos_dur_list\n" + SEP + "MSG: hiwonder_servo_msgs/RawIdPosDur\n"
    "uint8 id\nuint16 position\nuint16 duration\n")
STATES = genpy.dynamic.generate_dynamic(
    "hiwonder_servo_msgs/ServoStateList",
    "ServoState[] servo_states\n" + SEP + "MSG: hiwonder_servo_msgs/ServoState\n"
    "float64 timestamp\nint32 id\nint32 goal\nint32 position\nint32 error\nint32 voltage\n")


class Servo:
    def __init__(self, position: float) -> None:
        self.start = self.goal = self.position = position
        self.t0 = 0.0
        self.seconds = 0.0


def main() -> None:
    rospy.init_node("hiwonder_servo_controller")
    fake_read = bool(rospy.get_param("~fake_read", False))
    gripper_id = int(rospy.get_param("~gripper_id", 10))
    ids = [1, 2, 3, 4, 5, gripper_id]
    lock = threading.Lock()
    servos = {i: Servo(500.0) for i in ids}
    state_type = STATES["hiwonder_servo_msgs/ServoState"]
    pub = rospy.Publisher("/servo_controllers/port_id_1/servo_states",
                          STATES["hiwonder_servo_msgs/ServoStateList"], queue_size=10)

    def on_command(msg) -> None:
        now = rospy.get_time()
        with lock:
            for item in msg.id_pos_dur_list:
                servo = servos.get(item.id)
                if servo is None:
                    continue
                servo.start, servo.t0 = servo.position, now
                servo.goal = min(max(float(item.position), 0.0), 1000.0)
                servo.seconds = min(max(item.duration / 1000.0, 0.0), 30.0)

    rospy.Subscriber("/servo_controllers/port_id_1/multi_id_pos_dur",
                     COMMAND["hiwonder_servo_msgs/MultiRawIdPosDur"], on_command, queue_size=10)
    rospy.sleep(float(rospy.get_param("~start_delay", 0.5)))
    rospy.set_param("/hiwonder_servo_manager/init_finish", True)
    rate = rospy.Rate(20)
    while not rospy.is_shutdown():
        now = rospy.get_time()
        gripper_stop = float(rospy.get_param("~gripper_stop", 0.0))
        blocked = int(rospy.get_param("~blocked_id", -1))
        states = []
        with lock:
            for servo_id, s in servos.items():
                share = 1.0 if s.seconds <= 0 else min(1.0, (now - s.t0) / s.seconds)
                if servo_id != blocked:
                    s.position = s.start + share * (s.goal - s.start)
                if (servo_id == gripper_id and gripper_stop and s.goal > gripper_stop and
                        s.position > gripper_stop):
                    s.position = gripper_stop
                reported = s.goal if fake_read else round(s.position)
                states.append(state_type(timestamp=now, id=servo_id, goal=int(s.goal),
                                         position=int(reported), error=int(reported - s.goal),
                                         voltage=11800))
        if not rospy.get_param("~silent", False):
            pub.publish(servo_states=states)
        rate.sleep()


if __name__ == "__main__":
    main()
