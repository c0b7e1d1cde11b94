#!/usr/bin/python3
"""The jetrover backend end to end on stand-ins: move_base (an action server that moves the
robot to the goal), the RGB-D target (the can's position in base_link as the robot moves
under cmd_vel, with a closer can of the wrong class), and the arm and gripper through
hiwonder_arm_bridge to a stand-in of Hiwonder's servo driver (test/hiwonder_servo_standin.py),
as on the stock robot."""
from __future__ import annotations

import math
import os
import subprocess
import sys
import threading
import unittest

import actionlib
import rospy
import rospkg
import rostest
import tf2_ros
from catkin.find_in_workspaces import find_in_workspaces
from adm.msg import (EntityRecord, ExecuteSkillAction, ExecuteSkillGoal, MemorySnapshot,
                     Observation, ObservationArray, PlanStep, SkillOutcome)
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TransformStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult
from nav_msgs.msg import OccupancyGrid
from trajectory_msgs.msg import JointTrajectory

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import MemoryClient, observation, wait_for  # noqa: E402

CAN = (1.5, 0.4)
# A blue can right in front: nearer than the red one (grasp_distance 0.30), never it, and
# within the arm's reach for the grasp that closes on nothing.
DECOY_IN_BASE = (0.28, 0.05)
DRIVER = "/hiwonder_servo_controller"  # the stand-in's knobs
# A red can standing in bin_red (config/static_memory.yaml: a point station at (3, 1), judged by
# memory_server's station_radius, 0.15 m): delivered, never a target, even when nearest.
IN_BIN = (3.0, 1.05)


class FakeJetrover:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.x = self.y = self.yaw = 0.0
        self.vx = self.vy = 0.0
        self.trajectories = 0
        self.last_arm = []
        self.goals = []
        self.tf = tf2_ros.TransformBroadcaster()
        # perception/targets as onboard_detector publishes it: every detection with its class
        # in the base frame. A blue can always sits closer than the red one the robot fetches.
        self.target = rospy.Publisher("perception/targets", ObservationArray, queue_size=10)
        grid = OccupancyGrid()
        grid.header.frame_id = "map"
        grid.info.resolution, grid.info.width, grid.info.height = 0.05, 100, 100
        grid.info.origin.position.x = grid.info.origin.position.y = -1.0
        grid.info.origin.orientation.w = 1.0
        grid.data = [0] * 10000
        self.map = rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True)
        self.map.publish(grid)
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd_vel)
        rospy.Subscriber("arm_controller/command", JointTrajectory, self.on_arm)
        self.move_base = actionlib.SimpleActionServer("move_base", MoveBaseAction, self.on_goal, False)
        self.move_base.start()
        rospy.Timer(rospy.Duration(0.02), self.tick)

    def on_goal(self, goal) -> None:
        p, q = goal.target_pose.pose.position, goal.target_pose.pose.orientation
        with self.lock:
            self.goals.append((p.x, p.y))
            self.x, self.y = p.x, p.y
            self.yaw = 2 * math.atan2(q.z, q.w)
        rospy.sleep(0.2)
        self.move_base.set_succeeded(MoveBaseResult())

    def on_cmd_vel(self, msg: Twist) -> None:
        with self.lock:
            self.vx, self.vy = msg.linear.x, msg.linear.y

    def on_arm(self, msg: JointTrajectory) -> None:
        with self.lock:
            self.trajectories += 1
            self.last_arm = list(msg.points[-1].positions) if msg.points else []

    def tick(self, _event) -> None:
        with self.lock:
            c, s = math.cos(self.yaw), math.sin(self.yaw)
            self.x += (c * self.vx - s * self.vy) * 0.02
            self.y += (s * self.vx + c * self.vy) * 0.02
            now = rospy.Time.now()
            t = TransformStamped()
            t.header.stamp, t.header.frame_id, t.child_frame_id = now, "map", "base_link"
            t.transform.translation.x, t.transform.translation.y = self.x, self.y
            t.transform.rotation.z, t.transform.rotation.w = math.sin(self.yaw / 2), math.cos(self.yaw / 2)
            self.tf.sendTransform(t)
            dx, dy = CAN[0] - self.x, CAN[1] - self.y
            target = ObservationArray()
            target.header.stamp = now
            bin_dx, bin_dy = IN_BIN[0] - self.x, IN_BIN[1] - self.y
            for cls, (bx, by) in (("red_can", (c * dx + s * dy, -s * dx + c * dy)),
                                  ("red_can", (c * bin_dx + s * bin_dy, -s * bin_dx + c * bin_dy)),
                                  ("blue_can", DECOY_IN_BASE)):
                o = Observation(class_name=cls, confidence=0.9, source="onboard")
                o.pose.header.stamp, o.pose.header.frame_id = now, "base_link"
                o.pose.pose.position.x, o.pose.pose.position.y = bx, by
                o.pose.pose.orientation.w = 1.0
                target.observations.append(o)
        self.target.publish(target)


class JetroverBackend(unittest.TestCase):
    def test_bad_start_parameters_refuse_the_start_and_say_why(self) -> None:
        # The devel-space binary itself, with the robot's parameters and a bad ~place_slots.
        binary = find_in_workspaces(search_dirs=["libexec"], project="adm",
                                    path="skill_executor", first_match_only=True)[0]
        config = os.path.join(rospkg.RosPack().get_path("adm"), "config")
        cases = [([0.0, 0.09], "entry 0 is not an [x, y] pair"),
                 ([[0.1, 0.0], [0.1, "left"]], "not a number"),
                 ("centre", "must be a list of [x, y] pairs"),
                 (None, "parameter `skills_file` (config/skills.yaml: what each skill runs) is "
                        "missing")]
        for n, (slots, fragment) in enumerate(cases):
            ns = f"/bad_slots{n}"
            subprocess.run(["rosparam", "load", os.path.join(config, "jetrover", "executor.yaml"),
                            f"{ns}/skill_executor"], check=True)
            rospy.set_param(f"{ns}/skill_executor/static_memory",
                            os.path.join(config, "static_memory.yaml"))
            rospy.set_param(f"{ns}/skill_executor/skills_file", os.path.join(config, "skills.yaml"))
            if slots is None:  # and without what each skill runs
                rospy.delete_param(f"{ns}/skill_executor/skills_file")
            else:
                rospy.set_param(f"{ns}/skill_executor/place_slots", slots)
            # rosconsole writes the fatal line to the console stream it picks: read both.
            process = subprocess.Popen([binary, f"__ns:={ns}"], stdout=subprocess.PIPE,
                                       stderr=subprocess.STDOUT, text=True, errors="replace")
            try:
                output, _ = process.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
                self.fail(f"place_slots {slots!r}: skill_executor did not exit")
            self.assertEqual(process.returncode, 1, slots)
            self.assertIn("refusing to start", output, slots)
            self.assertIn(fragment, output, slots)

    def test_fetch_and_deliver(self) -> None:
        rospy.init_node("test_jetrover_backend")
        robot = FakeJetrover()
        memory = MemoryClient()
        memory.publish([observation("red_can", CAN[0], CAN[1], confidence=0.9)])
        self.assertTrue(wait_for(lambda: len(memory.snapshot().records) == 1))
        entity = memory.snapshot().records[0].id
        client = actionlib.SimpleActionClient("execute_skill", ExecuteSkillAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30)))

        def run(skill: str, entity_id: int = 0, station: str = ""):
            client.send_goal(ExecuteSkillGoal(step=PlanStep(skill=skill, entity_id=entity_id,
                                                            station_id=station)))
            self.assertTrue(client.wait_for_result(rospy.Duration(30)), skill)
            outcome = client.get_result().outcome
            self.assertTrue(outcome.success and outcome.verified, f"{skill}: {outcome.reason}")
            self.assertEqual(outcome.failure, SkillOutcome.NONE)
            return outcome

        run("navigate", entity)
        gx, gy = robot.goals[-1]
        self.assertAlmostEqual(math.hypot(CAN[0] - gx, CAN[1] - gy), 0.45, places=3)  # standoff
        run("approach", entity)
        with robot.lock:
            ahead = math.hypot(CAN[0] - robot.x, CAN[1] - robot.y)
        self.assertAlmostEqual(ahead, rospy.get_param("skill_executor/grasp_distance"), delta=0.03)
        self.assertIn("gripper servo", run("grasp", entity).reason)
        status = {r.id: r.status for r in memory.snapshot().records}
        self.assertEqual(status[entity], EntityRecord.GRASPED)
        run("deliver", 0, "bin_red")
        record = {r.id: r for r in memory.snapshot().records}[entity]
        self.assertEqual(record.status, EntityRecord.DELIVERED)
        self.assertEqual(record.station_id, "bin_red")
        self.assertGreaterEqual(robot.trajectories, 5)  # pre-grasp, grasp, carry, place, carry

        # A gripper that closes on nothing is a verified failure, and memory marks it.
        memory.publish([observation("blue_can", 0.5, -1.0, confidence=0.9)])
        self.assertTrue(wait_for(lambda: len(memory.snapshot().records) == 2))
        other = max(r.id for r in memory.snapshot().records)
        rospy.set_param(f"{DRIVER}/gripper_stop", 0)  # nothing between the fingers
        # Away from the bin first: at bin_red's standoff the decoy right in front would stand
        # in the bin, and the executor never aims at a can in a bin.
        run("navigate", other)
        client.send_goal(ExecuteSkillGoal(step=PlanStep(skill="grasp", entity_id=other)))
        client.wait_for_result(rospy.Duration(30))
        outcome = client.get_result().outcome
        self.assertFalse(outcome.success)
        self.assertEqual(outcome.failure, SkillOutcome.GRASP_MISSED, outcome.reason)
        self.assertTrue(outcome.reason.startswith("gripper closed on nothing"), outcome.reason)
        status = {r.id: r.status for r in memory.snapshot().records}
        self.assertEqual(status[other], EntityRecord.FAILED)

        # The live pilot's arm skills: the poses of ~arm_poses (config/jetrover/executor.yaml),
        # verified by the joints' feedback.
        poses = rospy.get_param("skill_executor/arm_poses")
        for skill, entity_id, station, pose in (("extend_arm", entity, "", "pre_grasp"),
                                                ("extend_arm", 0, "bin_red", "place"),
                                                ("retract_arm", 0, "", "carry")):
            client.send_goal(ExecuteSkillGoal(step=PlanStep(skill=skill, entity_id=entity_id,
                                                            station_id=station)))
            self.assertTrue(client.wait_for_result(rospy.Duration(30)), skill)
            outcome = client.get_result().outcome
            self.assertTrue(outcome.success, f"{skill}: {outcome.reason}")
            self.assertTrue(outcome.verified)
            self.assertEqual(outcome.reason, f"arm at {pose}")
            with robot.lock:
                self.assertEqual(robot.last_arm, poses[pose])

        def attempt(skill: str, station: str = ""):
            client.send_goal(ExecuteSkillGoal(step=PlanStep(skill=skill, entity_id=0 if station else entity,
                                                            station_id=station)))
            self.assertTrue(client.wait_for_result(rospy.Duration(30)), skill)
            return client.get_result().outcome

        # A blocked joint never reaches its goal: a failure that names it.
        rospy.set_param(f"{DRIVER}/blocked_id", 2)  # servo 2 drives joint2
        outcome = attempt("extend_arm", "bin_red")
        self.assertEqual(outcome.failure, SkillOutcome.ARM_FAILED, outcome.reason)
        self.assertIn("arm did not reach place", outcome.reason)
        self.assertIn("joint2 at", outcome.reason)
        rospy.set_param(f"{DRIVER}/blocked_id", -1)
        # No servo state at all is a failure, never a pass: not the arm, not the gripper.
        rospy.set_param(f"{DRIVER}/silent", True)
        outcome = attempt("extend_arm")
        self.assertEqual(outcome.failure, SkillOutcome.ARM_FAILED, outcome.reason)
        self.assertIn("reported no position since the command", outcome.reason)
        outcome = attempt("grasp")
        self.assertEqual(outcome.failure, SkillOutcome.UNAVAILABLE, outcome.reason)
        self.assertIn("no gripper servo state", outcome.reason)
        rospy.set_param(f"{DRIVER}/silent", False)

        # Beside bin_red, the can standing in it is the nearest red one in view: the approach
        # never centres on it, but on the red can on the floor.
        run("navigate", 0, "bin_red")
        with robot.lock:
            self.assertLess(math.hypot(IN_BIN[0] - robot.x, IN_BIN[1] - robot.y),
                            math.hypot(CAN[0] - robot.x, CAN[1] - robot.y))
        memory.publish([observation("red_can", CAN[0], CAN[1], confidence=0.9)])
        self.assertTrue(wait_for(lambda: len(memory.snapshot().records) == 3))
        third = max(r.id for r in memory.snapshot().records)
        run("approach", third)
        with robot.lock:
            ahead = math.hypot(CAN[0] - robot.x, CAN[1] - robot.y)
        self.assertAlmostEqual(ahead, rospy.get_param("skill_executor/grasp_distance"), delta=0.03)

        # Malformed inputs are refused and counted by reason; the last good map still plans.
        counters = {}

        def on_diagnostics(msg: DiagnosticArray) -> None:
            for status in msg.status:
                if status.name == "skill_executor: inputs":
                    counters.update({kv.key: int(kv.value) for kv in status.values})

        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diagnostics)
        bad_map = OccupancyGrid()
        bad_map.info.resolution, bad_map.info.width, bad_map.info.height = 0.05, 100, 100
        bad_map.data = [0] * 99  # 99 cells for 100 x 100
        robot.map.publish(bad_map)
        targets = rospy.Publisher("perception/targets", ObservationArray, queue_size=10)
        records = rospy.Publisher("memory/records", MemorySnapshot, queue_size=1)
        self.assertTrue(wait_for(lambda: records.get_num_connections() > 0))
        bad = ObservationArray()
        bad.header.stamp = rospy.Time.now()
        in_map = Observation(class_name="red_can", confidence=0.9, source="onboard")
        in_map.pose.header.frame_id = "map"
        in_map.pose.pose.orientation.w = 1.0
        not_finite = Observation(class_name="red_can", confidence=0.9, source="onboard")
        not_finite.pose.header.frame_id = "base_link"
        not_finite.pose.pose.position.x = float("nan")
        not_finite.pose.pose.orientation.w = 1.0
        bad.observations = [in_map, not_finite]
        targets.publish(bad)
        records.publish(MemorySnapshot(records=[EntityRecord(id=99, status=250,
                                                             class_name="red_can")]))
        expected = ("rejected/bad_map", "rejected/target_frame", "rejected/target_not_finite",
                    "rejected/record_status", "targets/in_station")
        self.assertTrue(wait_for(lambda: all(counters.get(k, 0) >= 1 for k in expected), 10),
                        counters)
        run("navigate", third)  # the standoff is still checked on the last good map


if __name__ == "__main__":
    rostest.rosrun("adm", "jetrover_backend", JetroverBackend, sys.argv)
