#!/usr/bin/python3
"""A two-container mission end to end through the planner, for one backend scenario:
policy (with a replan when the target moves), llm (429, a hallucinated entity and a grasp
while holding, each rejected and re-asked), fallback (the LLM refuses; the policy answers),
deadline (the LLM service never answers; the planner stops waiting after llm_deadline and
the policy answers)."""
from __future__ import annotations

import argparse
import json
import os
import sys
import unittest
import urllib.request

import rospy
import rostest
from adm.msg import AerialSweep, PlannerStatus
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import String
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import MemoryClient, observation, sweep_continuously, wait_for  # noqa: E402

SCENARIO = "policy"
FAKE_SERVER = "http://127.0.0.1:18181"


class PlannerMission(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_planner_mission")
        cls.client = MemoryClient()
        cls.status = None
        cls.llm_levels = []  # every level planner: llm reported: a log nothing can miss
        rospy.Subscriber("planner/status", PlannerStatus, cls.on_status)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        cls.sweeps = sweep_continuously()
        # What onboard_detector's seen space would give: 5 cm cells below the LiDAR's plane
        # occupied, about the pose the fake server's onto_obstacle plan drives to (1.0, 1.0).
        grid = OccupancyGrid()
        grid.header.frame_id = "map"
        grid.info.resolution, grid.info.width, grid.info.height = 0.05, 40, 40
        grid.info.origin.position.x = grid.info.origin.position.y = 0.0
        grid.info.origin.orientation.w = 1.0
        grid.data = [0] * 1600
        for row in (19, 20, 21):  # y 0.95-1.10 by x 0.95-1.10: (1.0, 1.0) is inside whichever
            for col in (19, 20, 21):  # way the float32 resolution rounds it
                grid.data[row * 40 + col] = 100
        cls.low_obstacles = rospy.Publisher("perception/low_obstacles", OccupancyGrid,
                                            queue_size=1, latch=True)
        cls.low_obstacles.publish(grid)

    @classmethod
    def on_status(cls, msg: PlannerStatus) -> None:
        cls.status = msg

    @classmethod
    def on_diagnostics(cls, msg: DiagnosticArray) -> None:
        cls.llm_levels += [ord(s.level) if isinstance(s.level, bytes) else s.level
                           for s in msg.status if s.name == "planner: llm"]

    def server_requests(self):
        with urllib.request.urlopen(FAKE_SERVER + "/requests", timeout=5) as response:
            return json.load(response)["requests"]

    def replans(self, reason: str) -> int:
        s = self.status
        return dict(zip(s.replan_reasons, s.replan_counts)).get(reason, 0) if s else 0

    def test_a_malformed_sweep_is_refused_and_counted(self) -> None:
        sweeps = rospy.Publisher("aerial/sweeps", AerialSweep, queue_size=10)
        counts = []

        def on_diagnostics(msg: DiagnosticArray) -> None:
            counts.extend(int(v.value) for s in msg.status if s.name == "planner: completion"
                          for v in s.values if v.key == "rejected sweeps/coverage_out_of_range")

        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diagnostics)
        bad = AerialSweep(started=rospy.Time.now() - rospy.Duration(1.0), coverage=1.5)
        bad.header.stamp = rospy.Time.now()
        # Sent until counted (a publisher's first messages may go before it is connected);
        # the count only grows, so waiting on it cannot miss it.
        self.assertTrue(wait_for(lambda: sweeps.publish(bad) or bool(counts), timeout=20),
                        "planner: completion never counted the refused sweep")

    def test_mission_completes(self) -> None:
        for _ in range(3):
            self.client.publish([observation("red_can", 1.0, 0.0, confidence=0.9),
                                 observation("blue_can", 0.0, 1.5, confidence=0.9)])
            rospy.sleep(0.1)
        if SCENARIO == "policy":
            # The fake executor holds the first navigate; while it is held, its target is
            # seen 0.3 m away. Then the hold is released (the planner has preempted it).
            held = rospy.wait_for_message("fake_executor/held", String, timeout=30.0)
            target_id = json.loads(held.data)["entity_id"]
            target = next(r for r in self.client.snapshot().records if r.id == target_id)
            self.client.publish([observation(target.class_name, target.pose.position.x + 0.3,
                                             target.pose.position.y, source="onboard")], onboard=True)
            self.assertTrue(wait_for(lambda: self.replans("memory_change") >= 1, timeout=20),
                            f"the moved target did not replan: {self.status}")
            rospy.ServiceProxy("fake_executor/release", Trigger)()
        done = wait_for(lambda: self.status is not None and self.status.delivered == 2 and
                        self.status.state == "done", timeout=90)
        self.assertTrue(done, f"mission did not complete: {self.status}")
        s = self.status
        self.assertEqual(s.total, 2)
        self.assertGreater(s.context_proxy_total, 0)
        self.assertGreater(s.last_query_bytes, 0)
        if SCENARIO == "policy":
            self.assertGreaterEqual(self.replans("memory_change"), 1, s)
            self.assertEqual(s.fallbacks, 0)
        if SCENARIO == "llm":
            self.assertEqual(s.fallbacks, 0, s)
            # The hallucinated id (999) is refused by the query's own schema in llm_client
            # (this server ignores the schema, as one without grammar decoding does), the
            # grasp while holding by the validator; both are re-asked with the reason.
            self.assertGreaterEqual(s.rejected_plans, 1, s)
            self.assertGreaterEqual(s.reasks, 2, s)
            self.assertGreater(s.total_tokens, 0)
            feedback = " ".join(r["body"]["input"][-1]["content"] for r in self.server_requests())
            self.assertIn("999 is not one of", feedback)
            self.assertIn("grasp_while_holding", feedback)
            self.assertIn("on an obstacle below the LiDAR", feedback)
        if SCENARIO == "deadline":
            self.assertGreaterEqual(s.fallbacks, 1, s)
            self.assertEqual(s.total_tokens, 0)
        if SCENARIO == "fallback":
            self.assertGreaterEqual(s.fallbacks, 1, s)
            requests = self.server_requests()
            self.assertEqual({r["path"] for r in requests}, {"/v1/chat/completions"})
            # One budget: every planning call asks 1 + max_reasks (2) times, one post each;
            # the refusals are neither retried nor re-asked inside llm_client.
            self.assertEqual(s.backend_calls, 3 * s.fallbacks, s)
            self.assertEqual(s.reasks, 2 * s.fallbacks, s)
            self.assertEqual(s.http_posts, s.backend_calls, s)
            self.assertEqual(s.http_retries, 0, s)
            self.assertEqual(len(requests), s.http_posts)
            self.assertTrue(wait_for(lambda: DiagnosticStatus.ERROR in self.llm_levels, timeout=10),
                            f"planner: llm never reported ERROR: {self.llm_levels}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenario", default="policy", choices=["policy", "llm", "fallback", "deadline"])
    args, rest = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    SCENARIO = args.scenario
    rostest.rosrun("adm", "planner_" + SCENARIO, PlannerMission, [sys.argv[0]] + rest)
