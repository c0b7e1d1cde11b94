#!/usr/bin/python3
"""hiwonder_arm_bridge against the stand-in of Hiwonder's servo driver: the executor's
radians reach the bus as the pulses worked out by hand, the feedback comes back as angles
and a gripper closure, bad commands are refused and counted with nothing sent, a driver that
echoes its goals is named, a driver that is not ready gets no command, a bridge with no
mapping does not start, and a driver gone silent is an error until it reports again."""
from __future__ import annotations

import os
import subprocess
import sys
import threading
import unittest
from typing import Dict, List

import genpy.dynamic
import rospy
import rostest
from catkin.find_in_workspaces import find_in_workspaces
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import wait_for  # noqa: E402

# The vendor's command type, built here from its definition as the stand-in does.
COMMAND = genpy.dynamic.generate_dynamic(
    "hiwonder_servo_msgs/MultiRawIdPosDur",
    "RawIdPosDur[] id_pos_dur_list\n" + "=" * 80 + "\nMSG: hiwonder_servo_msgs/RawIdPosDur\n"
    "uint8 id\nuint16 position\nuint16 duration\n")["hiwonder_servo_msgs/MultiRawIdPosDur"]
JOINTS = ["joint1", "joint2", "joint3", "joint4", "joint5"]


class Watcher:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.commands: List[list] = []
        self.joints: Dict[str, float] = {}
        self.status: Dict[str, object] = {}
        rospy.Subscriber("/servo_controllers/port_id_1/multi_id_pos_dur", COMMAND,
                         self.on_command)
        rospy.Subscriber("/unready/multi_id_pos_dur", COMMAND, self.on_command)
        rospy.Subscriber("arm/joint_states", JointState, self.on_joints)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics)

    def on_command(self, msg) -> None:
        with self.lock:
            self.commands.append([(i.id, i.position, i.duration) for i in msg.id_pos_dur_list])

    def on_joints(self, msg: JointState) -> None:
        with self.lock:
            self.joints.update(zip(msg.name, msg.position))

    def on_diagnostics(self, msg: DiagnosticArray) -> None:
        with self.lock:
            for s in msg.status:
                self.status[s.name] = s

    def value(self, bridge: str, key: str) -> int:
        with self.lock:
            status = self.status.get(f"hiwonder_arm_bridge: {bridge}")
        values = {v.key: v.value for v in status.values} if status else {}
        return int(values.get(key, 0))

    def message(self, bridge: str) -> str:
        with self.lock:
            status = self.status.get(f"hiwonder_arm_bridge: {bridge}")
        return status.message if status else ""

    def joint(self, name: str) -> float:
        with self.lock:
            return self.joints.get(name, float("nan"))

    def sent(self) -> int:
        with self.lock:
            return len(self.commands)


def trajectory(names: List[str], positions: List[float], seconds: float) -> JointTrajectory:
    return JointTrajectory(joint_names=names, points=[JointTrajectoryPoint(
        positions=positions, time_from_start=rospy.Duration(seconds))])


class HiwonderArmBridgeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_hiwonder_arm_bridge")
        cls.watch = Watcher()
        cls.arm = rospy.Publisher("arm_controller/command", JointTrajectory, queue_size=10)
        cls.gripper = rospy.Publisher("gripper_controller/command", Float64, queue_size=10)
        cls.unready = rospy.Publisher("unready/arm_controller/command", JointTrajectory,
                                      queue_size=10)
        # The bridge publishes feedback only once the driver is ready and reporting.
        assert wait_for(lambda: len(cls.watch.joints) == 6, 20.0), "no arm/joint_states"
        assert wait_for(lambda: cls.arm.get_num_connections() and
                        cls.gripper.get_num_connections() and
                        cls.unready.get_num_connections(), 10.0)

    def test_1_radians_reach_the_bus_as_pulses_and_come_back(self) -> None:
        before = self.watch.sent()
        self.arm.publish(trajectory(JOINTS, [0.0, 0.5, 0.3, 0.2, 0.0], 0.5))
        self.assertTrue(wait_for(lambda: self.watch.sent() > before, 5.0))
        # Signs -1 on joint2..4, centre 500, 0.0041888 rad a pulse: 500 - 119.37, 500 - 71.62,
        # 500 - 47.75; 0.5 s is 500 ms.
        self.assertEqual(self.watch.commands[before],
                         [(1, 500, 500), (2, 381, 500), (3, 428, 500), (4, 452, 500),
                          (5, 500, 500)])
        # Back as angles once the servos arrive: 381 is 0.49847 rad, within a pulse of 0.5.
        self.assertTrue(wait_for(lambda: abs(self.watch.joint("joint2") - 0.5) < 0.005, 5.0))
        self.assertTrue(wait_for(lambda: abs(self.watch.joint("joint4") - 0.2) < 0.005, 5.0))

    def test_2_the_gripper_closes_on_a_can_as_a_closure(self) -> None:
        self.gripper.publish(Float64(1.0))
        # Closing to 600, the stand-in's can stops the servo at 540: (540 - 200) / 400.
        self.assertTrue(wait_for(lambda: abs(self.watch.joint("r_joint") - 0.85) < 1e-6, 5.0))
        self.gripper.publish(Float64(0.0))
        self.assertTrue(wait_for(lambda: abs(self.watch.joint("r_joint")) < 1e-6, 5.0))

    def test_3_bad_commands_are_refused_counted_and_never_sent(self) -> None:
        bridge = "/hiwonder_arm_bridge"
        before = self.watch.sent()
        self.arm.publish(trajectory(["joint1", "joint9"], [0.0, 0.0], 1.0))
        self.arm.publish(trajectory(JOINTS, [0.0, 2.5, 0.0, 0.0, 0.0], 1.0))
        self.arm.publish(JointTrajectory(joint_names=JOINTS))
        self.gripper.publish(Float64(1.5))
        self.assertTrue(wait_for(lambda: self.watch.value(bridge, "rejected unknown_joint") == 1
                                 and self.watch.value(bridge, "rejected out_of_range") == 1
                                 and self.watch.value(bridge, "rejected bad_trajectory") == 1
                                 and self.watch.value(bridge, "rejected gripper_out_of_range")
                                 == 1, 5.0), str(self.watch.status.get(f"hiwonder_arm_bridge: {bridge}")))
        # A good command after them goes through, and nothing of the four was sent.
        self.arm.publish(trajectory(JOINTS, [0.0] * 5, 0.2))
        self.assertTrue(wait_for(lambda: self.watch.sent() == before + 1, 5.0))
        self.assertEqual(self.watch.sent(), before + 1)
        self.assertEqual(self.watch.message(bridge), "servos reporting")

    def test_4_a_driver_that_echoes_its_goals_is_named(self) -> None:
        pub = rospy.Publisher("echoing/arm_controller/command", JointTrajectory, queue_size=10)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0, 5.0))
        for k in range(4):  # each move of 0.6 rad is 143 pulses over 1 s
            pub.publish(trajectory(JOINTS, [0.6 * (k % 2 == 0), 0.6 * (k % 2 == 0), 0, 0, 0], 1.0))
            rospy.sleep(0.3)
        self.assertTrue(wait_for(lambda: "fake_read" in self.watch.message(
            "/echoing/hiwonder_arm_bridge"), 5.0))
        self.assertGreaterEqual(self.watch.value("/echoing/hiwonder_arm_bridge",
                                                 "readings echoing the goal"), 3)
        self.assertEqual(self.watch.value("/echoing/hiwonder_arm_bridge",
                                          "readings on the way"), 0)
        # The driver that reads its servos showed them on their way.
        self.assertGreater(self.watch.value("/hiwonder_arm_bridge", "readings on the way"), 0)
        self.assertNotIn("fake_read", self.watch.message("/hiwonder_arm_bridge"))

    def test_5_a_driver_that_is_not_ready_gets_nothing(self) -> None:
        before = self.watch.sent()
        self.unready.publish(trajectory(JOINTS, [0.0] * 5, 1.0))
        self.assertTrue(wait_for(lambda: self.watch.value("/unready/hiwonder_arm_bridge",
                                                          "rejected not_ready") == 1, 5.0))
        self.assertIn("waiting for /unready/init_finish",
                      self.watch.message("/unready/hiwonder_arm_bridge"))
        self.assertEqual(self.watch.sent(), before)

    def test_7_a_silent_driver_is_an_error_until_it_reports_again(self) -> None:
        bridge = "/hiwonder_arm_bridge"
        rospy.set_param("/hiwonder_servo_controller/silent", True)
        try:
            # The bridge's states_timeout is 1 s; its diagnostics come once a second.
            self.assertTrue(wait_for(lambda: self.watch.message(bridge).startswith(
                "no servo_states for"), 5.0), self.watch.message(bridge))
        finally:
            rospy.set_param("/hiwonder_servo_controller/silent", False)
        self.assertTrue(wait_for(lambda: self.watch.message(bridge) == "servos reporting", 5.0),
                        self.watch.message(bridge))

    def test_6_no_mapping_no_start(self) -> None:
        binary = find_in_workspaces(search_dirs=["libexec"], project="adm",
                                    path="hiwonder_arm_bridge", first_match_only=True)
        self.assertTrue(binary, "hiwonder_arm_bridge is not built")
        run = subprocess.run([binary[0], "__name:=unmapped"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=30,
                             universal_newlines=True)
        self.assertEqual(run.returncode, 2, run.stdout)
        self.assertIn("joints: missing", run.stdout)
        self.assertIn("gripper: missing", run.stdout)


if __name__ == "__main__":
    rostest.rosrun("adm", "hiwonder_arm_bridge", HiwonderArmBridgeTest)
