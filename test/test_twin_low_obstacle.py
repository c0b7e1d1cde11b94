#!/usr/bin/python3
"""A cup lying on the floor, below the LiDAR's plane and of no class memory keeps: the depth
camera's seen space puts it on perception/low_obstacles, the twin's move_base plans around it,
and the validator refuses a plan that drives onto it (the fake LLM's onto_obstacle). Judged
against the physics' truth: the cup never moved, both cans are in their bins."""
from __future__ import annotations

import json
import math
import os
import sys
import threading
import unittest
import urllib.request

import rospy
import rostest
import tf2_ros
import yaml
from adm.msg import PlannerStatus
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import wait_for_sim  # noqa: E402

CUP = (0.75, 0.0)     # test/fixtures/twin_lying_cup.yaml, lying across the way to c1
CLEARANCE = 0.25      # m: the twin base's half diagonal (0.186) and half the cup's length (0.06)
FAKE_SERVER = "http://127.0.0.1:18183"


class TwinLowObstacle(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("test_twin_low_obstacle")
        self.lock = threading.Lock()
        self.status = None
        self.truths = []
        self.grid = None
        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(1200.0))  # the whole run's path
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        rospy.Subscriber("planner/status", PlannerStatus, self.on_status)
        rospy.Subscriber("twin/truth", String, self.on_truth)
        rospy.Subscriber("perception/low_obstacles", OccupancyGrid, self.on_grid)

    def on_status(self, msg: PlannerStatus) -> None:
        self.status = msg

    def on_truth(self, msg: String) -> None:
        with self.lock:
            self.truths.append(yaml.safe_load(msg.data))

    def on_grid(self, msg: OccupancyGrid) -> None:
        self.grid = msg

    def wait(self, condition, timeout: float) -> bool:
        return wait_for_sim(condition, timeout)

    def cup_in_grid(self) -> bool:
        """An occupied cell of the newest low-obstacle grid within 0.1 m of the cup."""
        grid = self.grid
        if grid is None:
            return False
        info = grid.info
        for index, value in enumerate(grid.data):
            if value >= 65:
                x = info.origin.position.x + (index % info.width + 0.5) * info.resolution
                y = info.origin.position.y + (index // info.width + 0.5) * info.resolution
                if math.hypot(x - CUP[0], y - CUP[1]) <= 0.1:
                    return True
        return False

    def closest_approach(self, start: float, end: float) -> float:
        """The robot's least distance to the cup over [start, end], from TF every 0.1 s."""
        closest = math.inf
        t = start
        while t <= end:
            try:
                p = self.tf_buffer.lookup_transform("map", "base_footprint",
                                                    rospy.Time.from_sec(t)).transform.translation
                closest = min(closest, math.hypot(p.x - CUP[0], p.y - CUP[1]))
            except (tf2_ros.LookupException, tf2_ros.ExtrapolationException,
                    tf2_ros.ConnectivityException):
                pass
            t += 0.1
        return closest

    def test_the_cup_is_avoided_and_a_plan_onto_it_refused(self) -> None:
        self.assertTrue(self.wait(lambda: rospy.get_time() > 0, 60), "no /clock")
        start = rospy.get_time()
        # Once the camera has put the cup on the grid, the next plan drives onto it: asked
        # earlier, the validator could not know the cup, and the robot would push it.
        self.assertTrue(self.wait(self.cup_in_grid, 120),
                        "the cup never reached perception/low_obstacles")
        control = urllib.request.Request(
            FAKE_SERVER + "/control", method="POST",
            data=json.dumps({"script": ["onto_obstacle"], "default": "valid"}).encode())
        with urllib.request.urlopen(control, timeout=5) as response:
            self.assertTrue(json.load(response)["ok"])
        done = self.wait(lambda: self.status is not None and self.status.state == "done", 700)
        with self.lock:
            truth = self.truths[-1] if self.truths else {}
            first = self.truths[0] if self.truths else {}
        self.assertTrue(done, f"no mission end: {self.status}; truth {truth}")
        self.assertEqual(truth.get("correct"), 2, truth)
        # Avoided: the physics never moved it, and the base kept clear of it all the way.
        moved = math.dist(first["cans"]["cup"][:2], truth["cans"]["cup"][:2])
        self.assertLess(moved, 0.01, f"the robot pushed the cup {moved:.3f} m")
        closest = self.closest_approach(start + 1.0, rospy.get_time())
        self.assertGreater(closest, CLEARANCE, f"the base came {closest:.3f} m from the cup")
        # Refused: the onto_obstacle plan's navigate to the cup, with the validator's reason.
        with urllib.request.urlopen(FAKE_SERVER + "/requests", timeout=5) as response:
            requests = json.load(response)["requests"]
        feedback = " ".join(r["body"]["input"][-1]["content"] for r in requests)
        self.assertIn("on an obstacle below the LiDAR", feedback)
        print(f"twin low obstacle: cup moved {100 * moved:.1f} cm, base at least {closest:.3f} m "
              f"from it, {self.status.delivered}/{self.status.total} delivered", file=sys.stderr)


if __name__ == "__main__":
    rostest.rosrun("adm", "twin_low_obstacle", TwinLowObstacle, sys.argv)
