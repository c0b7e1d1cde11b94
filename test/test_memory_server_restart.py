#!/usr/bin/python3
"""Kill memory_server mid-stream; the respawned node restores the exact memory."""
from __future__ import annotations

import os
import signal
import sys
import threading
import unittest

import rospy
import rostest
from adm.msg import EntityRecord, SkillOutcome

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import MemoryClient, node_pid, observation, wait_for  # noqa: E402

# (class, x, y) of the containers in the stream
CONTAINERS = [("red_can", 0.0, 0.0), ("blue_can", 1.0, 0.0), ("red_can", 2.0, 0.0),
              ("blue_can", 0.0, 1.5), ("red_can", 1.5, 1.5)]
# After the first is delivered to bin_red (3, 1) and the second is in the gripper.
CONTAINERS_LATER = [("red_can", 3.0, 1.0)] + CONTAINERS[2:]


def record_key(r: EntityRecord):
    return (r.id, r.class_name, round(r.pose.position.x, 9), round(r.pose.position.y, 9),
            r.status, round(r.support, 6), r.stamp.to_nsec(), r.source, r.station_id,
            r.num_candidates)


class MemoryServerRestart(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_memory_server_restart")
        cls.client = MemoryClient()
        cls.outcomes = rospy.Publisher("skill_outcomes", SkillOutcome, queue_size=10)
        wait_for(lambda: cls.outcomes.get_num_connections() > 0)

    @staticmethod
    def server_pid() -> int:
        return node_pid("/memory_server")

    def kill_and_wait_for_respawn(self) -> None:
        old = self.server_pid()
        self.assertGreater(old, 0)
        os.kill(old, signal.SIGKILL)

        def respawned() -> bool:
            pid = self.server_pid()
            if pid in (0, old):
                return False
            try:
                self.client.snapshot()
                return True
            except (rospy.ServiceException, OSError):
                return False

        self.assertTrue(wait_for(respawned, timeout=30.0, period=0.1), "no respawn")

    def stream(self, cycles: int, containers=CONTAINERS) -> None:
        rate = rospy.Rate(50)
        for i in range(cycles):
            jitter = 0.01 * ((i % 5) - 2)
            self.client.publish([observation(c, x + jitter, y, confidence=0.8)
                                 for c, x, y in containers])
            rate.sleep()

    def outcome(self, skill: str, entity: int, station: str = "") -> None:
        self.outcomes.publish(SkillOutcome(skill=skill, entity_id=entity, station_id=station,
                                           success=True, verified=True, stamp=rospy.Time.now()))

    def status_of(self, entity: int) -> int:
        return {r.id: r.status for r in self.client.snapshot().records}.get(entity, -1)

    def test_kill_mid_stream_loses_no_record_or_status(self) -> None:
        self.stream(20)
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 5))
        ids = [r.id for r in self.client.snapshot().records]
        self.outcome("grasp", ids[0])
        self.assertTrue(wait_for(lambda: self.status_of(ids[0]) == EntityRecord.GRASPED))
        self.outcome("deliver", ids[0], "bin_red")
        self.outcome("grasp", ids[1])
        self.assertTrue(wait_for(lambda: self.status_of(ids[0]) == EntityRecord.DELIVERED and
                                 self.status_of(ids[1]) == EntityRecord.GRASPED))

        # 1. A quiet kill: the respawned memory is exactly the one that died.
        before = sorted(record_key(r) for r in self.client.snapshot().records)
        seq_before = self.client.snapshot().seq
        self.kill_and_wait_for_respawn()
        after = self.client.snapshot()
        self.assertEqual(sorted(record_key(r) for r in after.records), before)
        self.assertGreaterEqual(after.seq, seq_before)

        # 2. A kill in the middle of a stream.
        streamer = threading.Thread(target=self.stream, args=(150, CONTAINERS_LATER))
        streamer.start()
        rospy.sleep(1.0)
        self.kill_and_wait_for_respawn()
        streamer.join()
        self.stream(10, CONTAINERS_LATER)
        records = {r.id: r for r in self.client.snapshot().records}
        self.assertEqual(sorted(records), sorted(ids), "records were lost or duplicated")
        self.assertEqual(records[ids[0]].status, EntityRecord.DELIVERED)
        self.assertEqual(records[ids[0]].station_id, "bin_red")
        self.assertEqual(records[ids[1]].status, EntityRecord.GRASPED)

    @classmethod
    def tearDownClass(cls) -> None:
        path = rospy.get_param("/memory_server/journal_path", "")
        if path and os.path.exists(path):
            os.remove(path)


if __name__ == "__main__":
    rostest.rosrun("adm", "memory_server_restart", MemoryServerRestart, sys.argv)
