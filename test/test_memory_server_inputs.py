#!/usr/bin/python3
"""memory_server rejects every kind of bad input with its reason, counts it and keeps
running; transforms observations to map with tf2; and serves its services and markers."""
from __future__ import annotations

import math
import os
import sys
import unittest

import rospy
import rostest
import tf2_ros
from adm.msg import EntityRecord
from adm.msg import SkillOutcome
from adm.srv import ApplyOutcome, LoadStaticMemory, MarkAssigned
from geometry_msgs.msg import TransformStamped
from std_srvs.srv import Trigger
from visualization_msgs.msg import Marker, MarkerArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import MemoryClient, observation, wait_for  # noqa: E402

PKG_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class MemoryServerInputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_memory_server_inputs")
        cls.client = MemoryClient()
        cls.reset = rospy.ServiceProxy("memory_server/reset", Trigger)
        cls.mark = rospy.ServiceProxy("memory_server/mark_assigned", MarkAssigned)
        cls.load = rospy.ServiceProxy("memory_server/load_static_memory", LoadStaticMemory)
        cls.markers = []
        rospy.Subscriber("memory/markers", MarkerArray, cls.markers.append)
        # A camera frame whose only transform is 30 s old: lookups at now must fail.
        cls.broadcaster = tf2_ros.TransformBroadcaster()
        stale = TransformStamped()
        stale.header.frame_id = "map"
        stale.header.stamp = rospy.Time.now() - rospy.Duration(30.0)
        stale.child_frame_id = "stale_cam"
        stale.transform.rotation.w = 1.0
        rospy.sleep(0.5)
        cls.broadcaster.sendTransform(stale)
        wait_for(lambda: bool(cls.client.counters) or False, timeout=5.0)

    def setUp(self) -> None:
        self.assertTrue(self.reset().success)

    def count_after(self, reason: str, before: int, expected: int = 1) -> None:
        ok = wait_for(lambda: self.client.rejected(reason) >= before + expected, timeout=5.0)
        self.assertTrue(ok, f"{reason}: counter {self.client.rejected(reason)} did not reach "
                            f"{before + expected}; counters {self.client.counters}")

    def assert_rejected(self, reason: str, observations, onboard: bool = False,
                        expected: int = 1) -> None:
        before = self.client.rejected(reason)
        self.client.publish(observations, onboard)
        self.count_after(reason, before, expected)

    def test_camera_frame_observation_lands_in_map(self) -> None:
        self.client.changes.clear()
        self.client.publish([observation(x=0.5, y=-0.25, z=-0.5, frame="camera_link",
                                         source="onboard")], onboard=True)
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 1))
        record = self.client.snapshot().records[0]
        self.assertAlmostEqual(record.pose.position.x, 1.5, places=6)
        self.assertAlmostEqual(record.pose.position.y, 1.75, places=6)
        self.assertAlmostEqual(record.pose.position.z, 0.0, places=6)
        self.assertTrue(wait_for(lambda: len(self.client.changes) >= 1))
        fields = {c.field for c in self.client.changes[-1].changes}
        self.assertEqual(fields, {"class", "pose", "status", "confidence", "source"})

    def test_each_bad_input_is_rejected_with_its_reason(self) -> None:
        now = rospy.Time.now()
        cases = [
            ("non_finite_pose", [observation(x=math.nan)]),
            ("non_finite_pose", [observation(y=math.inf)]),
            ("unknown_class", [observation(cls="coffee_cup")]),
            ("empty_frame", [observation(frame="")]),
            ("unknown_frame", [observation(frame="no_such_frame")]),
            ("transform_unavailable", [observation(frame="stale_cam")]),
            ("stamp_in_future", [observation(stamp=now + rospy.Duration(100.0))]),
            ("stamp_too_old", [observation(stamp=now - rospy.Duration(1000.0))]),
            ("unknown_source", [observation(source="satellite")]),
            ("confidence_out_of_range", [observation(confidence=1.5)]),
            ("confidence_out_of_range", [observation(confidence=-0.2)]),
            ("below_acceptance_threshold", [observation(confidence=0.3)]),
            ("absence_from_remote_source", [observation(absent=True)]),
            ("oversized_array", [observation(x=0.01 * i) for i in range(300)]),
        ]
        for reason, observations in cases:
            with self.subTest(reason=reason):
                self.assert_rejected(reason, observations)
        # Nothing bad reached memory, and the node still takes good input.
        self.assertEqual(len(self.client.snapshot().records), 0)
        self.client.publish([observation(x=1.0, y=1.0)])
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 1))

    def test_one_bad_observation_does_not_spoil_its_array(self) -> None:
        before = self.client.rejected("unknown_class")
        self.client.publish([observation(x=0.0), observation(cls="cup"), observation(x=2.0)])
        self.count_after("unknown_class", before)
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 2))

    def test_mark_assigned_reports_each_rejected_id(self) -> None:
        self.client.publish([observation(x=0.0, y=0.0)])
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 1))
        entity = self.client.snapshot().records[0].id
        response = self.mark(entity_ids=[entity, 999999], assigned=True)
        self.assertFalse(response.success)
        self.assertEqual(list(response.rejected_ids), [999999])
        self.assertIn("unknown_entity", response.message)
        self.assertEqual(self.client.snapshot().records[0].status, EntityRecord.ASSIGNED)

    def test_load_static_memory_refuses_a_bad_file_and_keeps_the_old_one(self) -> None:
        response = self.load(path="/nonexistent/static.yaml")
        self.assertFalse(response.success)
        self.assertIn("cannot read", response.message)
        self.client.publish([observation(x=3.3, y=2.3)])
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 1))
        response = self.load(path=os.path.join(PKG_DIR, "config", "static_memory.yaml"))
        self.assertTrue(response.success, response.message)
        self.assertEqual(response.num_stations, 2)

    def test_published_support_decays_from_tau_to_the_cores_sigma_bar(self) -> None:
        """Eq. 5 through the node: a failed grasp moves tau without new evidence; the
        planner's decay of the published support from tau must still give the core's value."""
        t0 = rospy.Time.now() - rospy.Duration(31.0)
        self.client.publish([observation("red_can", 1.0, 0.0, confidence=0.9, stamp=t0)])
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 1))
        self.client.publish([observation("blue_can", 0.5, 0.0, confidence=0.9,
                                         stamp=t0 + rospy.Duration(1.0))])
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 2))
        red = min(self.client.snapshot().records, key=lambda r: r.id)
        failed = SkillOutcome(skill="grasp", entity_id=red.id, success=False, verified=True,
                              reason="closed on nothing", stamp=t0 + rospy.Duration(30.0))
        self.assertTrue(rospy.ServiceProxy("memory_server/apply_outcome", ApplyOutcome)(
            outcome=failed).accepted)
        records = {r.id: r for r in self.client.snapshot().records}
        query = (t0 + rospy.Duration(31.0)).to_sec()

        def sigma_bar(record) -> float:  # the planner's decayedConfidence
            return min(1.0, record.support * math.exp(-(query - record.stamp.to_sec()) / 18.0))

        # Core: 0.72 exp(-31/18) = 0.12864 for red, 0.72 exp(-30/18) = 0.13599 for blue.
        self.assertAlmostEqual(records[red.id].stamp.to_sec(), query - 1.0, places=3)
        self.assertAlmostEqual(sigma_bar(records[red.id]), 0.12864, places=4)
        self.assertAlmostEqual(sigma_bar(records[red.id + 1]), 0.13599, places=4)

    def test_markers_show_entities_labels_candidates_and_stations(self) -> None:
        self.client.publish([observation(x=0.5, y=0.5), observation(cls="blue_can", x=1.5)])
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 2))
        del self.markers[:]

        def latest_with_labels(count: int):
            for array in reversed(self.markers):
                labels = [m for m in array.markers if m.ns == "labels" and m.action == Marker.ADD]
                if len(labels) == count:
                    return array
            return None

        self.assertTrue(wait_for(lambda: latest_with_labels(2) is not None, timeout=5.0))
        array = latest_with_labels(2)
        by_ns = {}
        for m in array.markers:
            by_ns.setdefault(m.ns, []).append(m)
        entities = by_ns["entities"][0]
        self.assertEqual(entities.type, Marker.SPHERE_LIST)
        self.assertEqual(len(entities.points), 2)
        red, blue = entities.colors
        self.assertGreater(red.r, red.b)
        self.assertGreater(blue.b, blue.r)
        self.assertEqual(len(by_ns["stations"][0].points), 2)
        self.assertIn("observed", by_ns["labels"][0].text)
        # After a reset the labels are deleted explicitly.
        del self.markers[:]
        self.reset()
        self.assertTrue(wait_for(lambda: any(
            m.ns == "labels" and m.action == Marker.DELETE
            for a in self.markers for m in a.markers), timeout=5.0))


if __name__ == "__main__":
    rostest.rosrun("adm", "memory_server_inputs", MemoryServerInputs, sys.argv)
