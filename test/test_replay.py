#!/usr/bin/python3
"""A recorded mission played with --clock rebuilds its memory and drives the planner's
replan decisions."""
from __future__ import annotations

import os
import sys
import time
import unittest

import rospy
import rostest
from adm.msg import EntityRecord, MemoryChange, PlannerStatus
from adm.srv import GetSnapshot

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import wait_for  # noqa: E402


class Replay(unittest.TestCase):
    def test_memory_and_replans_follow_the_bag(self) -> None:
        rospy.init_node("test_replay")
        status = []
        changes = []
        rospy.Subscriber("planner/status", PlannerStatus, status.append)
        rospy.Subscriber("memory/changes", MemoryChange, changes.append)
        rospy.wait_for_service("memory_server/snapshot", timeout=30.0)
        snapshot = rospy.ServiceProxy("memory_server/snapshot", GetSnapshot)
        # Simulated time starts when the bag does.
        self.assertTrue(wait_for(lambda: rospy.get_time() != 0, timeout=30.0))
        start = rospy.get_time()

        # Early in the bag: the container known at the start is in memory, nothing delivered.
        self.assertTrue(wait_for(lambda: len(snapshot().snapshot.records) >= 1, timeout=20.0))
        early = snapshot().snapshot.records
        self.assertTrue(any(r.class_name == "red_can" for r in early))
        self.assertLess(rospy.get_time() - start, 10.0)

        # At the end: all five delivered, each at the station that accepts its class.
        def delivered():
            return [r for r in snapshot().snapshot.records if r.status == EntityRecord.DELIVERED]

        self.assertTrue(wait_for(lambda: len(delivered()) == 5, timeout=60.0),
                        f"delivered {len(delivered())}: {snapshot().snapshot.records}")
        for r in delivered():
            self.assertEqual(r.station_id, "bin_red" if r.class_name == "red_can" else "bin_blue")
        # Every change set came from the bag's evidence, stamped in its simulated time.
        self.assertTrue(changes)
        self.assertTrue(all(c.evidence_stamp.to_sec() >= start - 60 for c in changes))

        # The dry-run planner planned, and the recorded deliveries of its targets replanned it.
        time.sleep(1.5)
        last = status[-1]
        replans = dict(zip(last.replan_reasons, last.replan_counts))
        self.assertGreaterEqual(last.planner_calls, 2, last)
        self.assertGreaterEqual(replans.get("memory_change", 0), 1, last)
        self.assertEqual(last.skills_executed, 0)  # dry run: nothing dispatched
        self.assertEqual(last.delivered, 5)


if __name__ == "__main__":
    rostest.rosrun("adm", "replay", Replay, sys.argv)
