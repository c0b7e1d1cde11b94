#!/usr/bin/python3
"""The full simulated mission completes: with the policy (a), with memory_server killed and
respawned in the middle (b), and through the LLM backend and the loopback server (c)."""
from __future__ import annotations

import argparse
import os
import signal
import sys
import unittest

import rospy
import rostest
from adm.msg import EntityRecord, PlannerStatus
from adm.srv import GetSnapshot

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import node_pid, wait_for  # noqa: E402

SCENARIO = "policy"


class SimMission(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_sim_mission")
        cls.status = None
        rospy.Subscriber("planner/status", PlannerStatus, cls.on_status)
        rospy.wait_for_service("memory_server/snapshot", timeout=30.0)

    @classmethod
    def on_status(cls, msg: PlannerStatus) -> None:
        cls.status = msg

    def delivered_in_memory(self) -> set:
        snapshot = rospy.ServiceProxy("memory_server/snapshot", GetSnapshot)().snapshot
        return {r.id for r in snapshot.records if r.status == EntityRecord.DELIVERED}

    @staticmethod
    def memory_pid() -> int:
        return node_pid("/memory_server")

    def test_mission_completes(self) -> None:
        if SCENARIO == "restart":
            self.assertTrue(wait_for(lambda: self.status is not None and self.status.delivered >= 2,
                                     timeout=120), f"no progress: {self.status}")
            before = self.delivered_in_memory()
            old = self.memory_pid()
            os.kill(old, signal.SIGKILL)

            def respawned() -> bool:
                pid = self.memory_pid()
                if pid in (0, old):
                    return False
                try:
                    return before <= self.delivered_in_memory()
                except (rospy.ServiceException, OSError):
                    return False

            self.assertTrue(wait_for(respawned, timeout=30, period=0.2),
                            "memory_server did not come back with its deliveries")
        done = wait_for(lambda: self.status is not None and self.status.state == "done",
                        timeout=200)
        self.assertTrue(done, f"mission did not complete: {self.status}")
        self.assertEqual(self.status.delivered, 5)
        self.assertEqual(len(self.delivered_in_memory()), 5)
        self.assertGreater(self.status.skills_executed, 0)
        if SCENARIO == "llm":
            self.assertGreater(self.status.total_tokens, 0)
            self.assertGreaterEqual(self.status.rejected_plans, 1)
            self.assertEqual(self.status.fallbacks, 0)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenario", default="policy", choices=["policy", "restart", "llm"])
    args, rest = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    SCENARIO = args.scenario
    rostest.rosrun("adm", "sim_mission_" + SCENARIO, SimMission, [sys.argv[0]] + rest)
