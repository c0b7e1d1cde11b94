#!/usr/bin/python3
"""memory_server against hostile input and faults (ROS has no authentication: anything on
the network can publish). Each case sends its input and asserts a clear rejection with its
reason, counted, and nothing lost.

rospy cannot send bytes that are not UTF-8 (it encodes every str), but roscpp can: the raw
messages here are serialized by genpy from a placeholder and then patched byte for byte, so
what reaches memory_server is exactly what a roscpp node would send. The fault cases start
memory_server processes of their own, in namespaces of their own."""
from __future__ import annotations

import io
import json
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
import tf2_ros
from catkin.find_in_workspaces import find_in_workspaces
from adm.msg import EntityRecord, ObservationArray, SkillOutcome
from geometry_msgs.msg import TransformStamped
from adm.srv import ApplyOutcome, ApplyOutcomeRequest, GetSnapshot, LoadStaticMemory
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import MemoryClient, observation, wait_for  # noqa: E402

PKG_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STATIC = os.path.join(PKG_DIR, "config", "static_memory.yaml")
MEMORY_YAML = os.path.join(PKG_DIR, "config", "memory.yaml")
BAD = b"\xff\xfe-bad"  # not UTF-8, as long as the placeholder
PLACEHOLDER = b"QQQQQQ"  # same length


def patched(msg, placeholder: bytes = PLACEHOLDER, replacement: bytes = BAD) -> bytes:
    buffer = io.BytesIO()
    msg.serialize(buffer)
    raw = buffer.getvalue()
    assert raw.count(placeholder) == 1 and len(placeholder) == len(replacement)
    return raw.replace(placeholder, replacement)


def chain_link(previous: str, line: str) -> str:
    """The journal's hash chain: FNV-1a-64 of the previous link and the line, 16 hex digits."""
    h = 14695981039346656037
    for byte in (previous + line).encode():
        h = ((h ^ byte) * 1099511628211) % (1 << 64)
    return f"{h:016x}"


def chained_journal(mission: str, entries) -> str:
    """A journal file as memory_server writes it, with a valid chain, for hand-made entries."""
    header = json.dumps({"base_seq": 0, "format": "adm-journal/2", "mission": mission},
                        separators=(",", ":"), sort_keys=True)
    lines, link = [header], chain_link("", header)
    for entry in entries:
        text = json.dumps(entry, separators=(",", ":"), sort_keys=True)
        link = chain_link(link, text)
        lines.append(text[:-1] + f',"chain":"{link}"}}')
    return "\n".join(lines) + "\n"


class RawBytes:
    """Mixed into a message class: it publishes (or sends as a request) pre-serialized bytes
    under that class's type and md5sum."""

    def __init__(self, raw: bytes) -> None:
        super().__init__()
        self.raw = raw

    def serialize(self, buff) -> None:
        buff.write(self.raw)


class RawObservationArray(RawBytes, ObservationArray):
    pass


class RawApplyOutcomeRequest(RawBytes, ApplyOutcomeRequest):
    pass


def memory_server(namespace: str, **params) -> subprocess.Popen:
    """A memory_server of its own, with the shipped parameters and `params`."""
    subprocess.run(["rosparam", "load", MEMORY_YAML, f"/{namespace}/memory_server"], check=True)
    rospy.set_param(f"/{namespace}/memory_server/static_memory", STATIC)
    for key, value in params.items():  # after the YAML, so the test's values win
        rospy.set_param(f"/{namespace}/memory_server/{key}", value)
    # The devel-space binary itself: rosrun searches the package folder too and finds a
    # second memory_server in any workspace built inside the checkout.
    binary = find_in_workspaces(search_dirs=["libexec"], project="adm", path="memory_server",
                                first_match_only=True)[0]
    return subprocess.Popen([binary, f"__ns:=/{namespace}"],
                            stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, errors="replace")


class MemoryServerHostile(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_memory_server_hostile")
        cls.client = MemoryClient()
        cls.apply = rospy.ServiceProxy("memory_server/apply_outcome", ApplyOutcome)
        cls.load = rospy.ServiceProxy("memory_server/load_static_memory", LoadStaticMemory)
        cls.raw_pub = rospy.Publisher("observations/aerial", RawObservationArray, queue_size=10)
        wait_for(lambda: cls.raw_pub.get_num_connections() > 0, timeout=10.0)
        wait_for(lambda: bool(cls.client.counters), timeout=5.0)
        cls.broadcaster = tf2_ros.TransformBroadcaster()

    def setUp(self) -> None:
        self.assertTrue(rospy.ServiceProxy("memory_server/reset", Trigger)().success)

    def rejected_after(self, reason: str, before: int, expected: int = 1) -> None:
        ok = wait_for(lambda: self.client.rejected(reason) >= before + expected, timeout=5.0)
        self.assertTrue(ok, f"{reason}: {self.client.counters}")

    def test_observation_strings_that_are_not_utf8_are_refused_one_by_one(self) -> None:
        for field in ("class_name", "source", "sensor_id", "frame"):
            good = observation("red_can", 1.0, 0.0)
            bad = observation("red_can", 2.0, 0.0)
            if field == "frame":
                bad.pose.header.frame_id = PLACEHOLDER.decode()
            else:
                setattr(bad, field, PLACEHOLDER.decode())
            msg = ObservationArray(observations=[bad, good])
            msg.header.stamp = rospy.Time.now()
            before = self.client.rejected("invalid_utf8")
            self.raw_pub.publish(RawObservationArray(patched(msg)))
            self.rejected_after("invalid_utf8", before)
        # The node is alive and the valid observation of each array was taken.
        self.assertEqual(len(self.client.snapshot().records), 1)

    def test_an_outcome_that_is_not_utf8_is_refused_and_changes_nothing(self) -> None:
        self.client.publish([observation("red_can", 1.0, 0.0)])
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 1))
        target = self.client.snapshot().records[0]
        outcome = SkillOutcome(skill="grasp", entity_id=target.id, success=True, verified=True,
                               reason=PLACEHOLDER.decode(), stamp=rospy.Time.now())
        response = self.apply(RawApplyOutcomeRequest(patched(ApplyOutcomeRequest(outcome=outcome))))
        self.assertFalse(response.accepted)
        self.assertEqual(response.reason, "invalid_utf8")
        self.assertEqual(self.client.snapshot().records[0].status, target.status)

    def test_outcomes_must_be_plausible(self) -> None:
        self.client.publish([observation("red_can", 1.0, 0.0), observation("red_can", 2.0, 1.0),
                             observation("blue_can", 0.0, -1.0)])
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 3))
        red, red2, blue = sorted(self.client.snapshot().records, key=lambda r: r.id)
        now = rospy.Time.now()

        def apply(skill, entity, station="", stamp=None):
            return self.apply(outcome=SkillOutcome(skill=skill, entity_id=entity.id,
                                                   station_id=station, success=True,
                                                   verified=True, reason="test",
                                                   stamp=stamp or rospy.Time.now())).reason

        self.assertEqual(apply("deliver", red, "bin_red"), "not_grasped")
        self.assertEqual(apply("grasp", red, stamp=now + rospy.Duration(1e6)), "stamp_in_future")
        self.assertEqual(apply("grasp", red), "")
        self.assertEqual(apply("grasp", red2), "already_holding")
        self.assertEqual(apply("deliver", red, "nowhere"), "unknown_station")
        self.assertEqual(apply("deliver", red, "bin_blue"), "wrong_station")
        self.assertEqual(apply("deliver", red, "bin_red"), "")
        statuses = {r.id: r.status for r in self.client.snapshot().records}
        self.assertEqual(statuses[blue.id], blue.status)
        self.assertEqual(statuses[red2.id], red2.status)

    def test_a_stale_frame_is_refused_at_once_and_looked_up_once(self) -> None:
        # The only transform of old_cam is 5 s old: 256 observations must not each wait.
        stale = TransformStamped()
        stale.header.frame_id = "map"
        stale.header.stamp = rospy.Time.now() - rospy.Duration(5.0)
        stale.child_frame_id = "old_cam"
        stale.transform.rotation.w = 1.0
        self.broadcaster.sendTransform(stale)
        rospy.sleep(0.5)
        before = self.client.rejected("transform_unavailable")
        self.client.publish([observation("red_can", 0.1 * (i % 10), 0.0, frame="old_cam")
                             for i in range(256)])
        self.rejected_after("transform_unavailable", before, 256)
        with open(rospy.get_param("~journal"), encoding="utf-8") as journal:
            details = [line for line in journal if '"old_cam' in line or "old_cam'" in line]
        self.assertGreaterEqual(len(details), 256)
        self.assertIn("stale: the newest transform map -> old_cam", details[-1])

    def test_poses_outside_the_arena_are_refused(self) -> None:
        before = self.client.rejected("outside_arena")
        self.client.publish([observation("red_can", 1e308, -1e308),
                             observation("red_can", 1e19, 0.0)])
        self.rejected_after("outside_arena", before, 2)
        self.assertEqual(len(self.client.snapshot().records), 0)

    def test_static_memory_from_a_fifo_a_device_or_with_nan_is_refused_at_once(self) -> None:
        folder = tempfile.mkdtemp()
        fifo = os.path.join(folder, "fifo.yaml")
        os.mkfifo(fifo)
        nan = os.path.join(folder, "nan.yaml")
        with open(nan, "w", encoding="utf-8") as f:
            f.write("classes: [red_can]\nstations:\n"
                    "  - {id: bin_red, position: [1, 1], yaw: .nan, accepts: [red_can]}\n")
        for path, fragment in ((fifo, "not a regular file"), ("/dev/zero", "not a regular file"),
                               (folder, "not a regular file"), (nan, "finite number")):
            start = time.monotonic()
            response = self.load(path=path)
            self.assertFalse(response.success, path)
            self.assertIn(fragment, response.message)
            self.assertLess(time.monotonic() - start, 5.0, f"{path} blocked the service")
        # The node still answers, with its static memory unchanged.
        self.client.publish([observation("red_can", 1.0, 0.0)])
        self.assertTrue(wait_for(lambda: len(self.client.snapshot().records) == 1))

    def test_a_bad_journal_or_parameter_refuses_to_start_and_says_why(self) -> None:
        folder = tempfile.mkdtemp()
        fifo = os.path.join(folder, "journal.fifo")
        os.mkfifo(fifo)
        corrupt = os.path.join(folder, "corrupt.jsonl")
        with open(corrupt, "w", encoding="utf-8") as f:
            f.write('{"mission": "m", "format": "adm-journal/2", "base_seq": 0}\nnot json\n{}\n')
        diverging = os.path.join(folder, "diverging.jsonl")
        with open(diverging, "w", encoding="utf-8") as f:
            f.write(chained_journal("m", [{
                "seq": 1, "now": 1.0, "kind": "observation", "accepted": True, "reason": "",
                "entity": 1, "input": {"class": "red_can", "position": [1.0, 0.0, 0.0],
                                       "confidence": 0.9, "source": "aerial", "sensor": "t",
                                       "absent": False, "stamp": 1.0}}]))
        cases = [(fifo, "not a regular file", {}), ("/dev/zero", "not a regular file", {}),
                 (folder, "not a regular file", {}), (corrupt, "corrupt.jsonl:2", {}),
                 ("/proc/version/x.jsonl", "journal", {}),
                 (diverging, "journal replay diverged at seq 1", {}),
                 ("", "invalid parameters", {"journal_durability": "sometimes"})]
        for n, (path, fragment, extra) in enumerate(cases):
            process = memory_server(f"refusal{n}", journal_path=path, mission_id="m", **extra)
            try:
                _, stderr = process.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
                self.fail(f"journal_path {path}: memory_server did not exit")
            self.assertEqual(process.returncode, 1, path)
            self.assertIn("refusing to start", stderr, path)
            self.assertIn(fragment, stderr, path)

    def test_a_full_disk_refuses_outcomes_and_recovers_when_space_returns(self) -> None:
        folder = tempfile.mkdtemp()
        journal = os.path.join(folder, "journal.jsonl")
        ns = "fulldisk"
        process = memory_server(ns, journal_path=journal, mission_id="full")
        try:
            rospy.wait_for_service(f"/{ns}/memory_server/apply_outcome", timeout=30)
            apply = rospy.ServiceProxy(f"/{ns}/memory_server/apply_outcome", ApplyOutcome)
            snapshot = rospy.ServiceProxy(f"/{ns}/memory_server/snapshot", GetSnapshot)
            publisher = rospy.Publisher(f"/{ns}/observations/onboard", ObservationArray,
                                        queue_size=10)
            self.assertTrue(wait_for(lambda: publisher.get_num_connections() > 0))
            msg = ObservationArray(observations=[observation("red_can", 1.0, 0.0, source="onboard"),
                                                 observation("blue_can", 2.0, 0.0, source="onboard")])
            publisher.publish(msg)
            self.assertTrue(wait_for(lambda: len(snapshot().snapshot.records) == 2))
            red, blue = sorted(snapshot().snapshot.records, key=lambda r: r.id)
            grasp = SkillOutcome(skill="grasp", entity_id=red.id, success=True, verified=True,
                                 reason="test", stamp=rospy.Time.now())
            self.assertTrue(apply(outcome=grasp).accepted)
            # The disk is full: the journal cannot grow by a byte.
            size = os.path.getsize(journal)
            # (the soft limit only: raising a hard limit again needs CAP_SYS_RESOURCE)
            _, hard = resource.prlimit(process.pid, resource.RLIMIT_FSIZE)
            resource.prlimit(process.pid, resource.RLIMIT_FSIZE, (size, hard))
            deliver = SkillOutcome(skill="deliver", entity_id=red.id, station_id="bin_red",
                                   success=True, verified=True, reason="test",
                                   stamp=rospy.Time.now())
            response = apply(outcome=deliver)
            self.assertFalse(response.accepted)
            self.assertEqual(response.reason, "journal_unavailable")
            status = {r.id: r.status for r in snapshot().snapshot.records}
            self.assertEqual(status[red.id], EntityRecord.GRASPED)  # not delivered
            self.assertEqual(os.path.getsize(journal), size)  # no half entry
            # Space returns: the same delivery is taken and acknowledged.
            resource.prlimit(process.pid, resource.RLIMIT_FSIZE, (hard, hard))
            deliver.stamp = rospy.Time.now()
            self.assertTrue(apply(outcome=deliver).accepted)
            # Acknowledged means durable: kill -9 and restart bring it back.
            process.send_signal(signal.SIGKILL)
            process.wait(timeout=10)
            process = memory_server(ns, journal_path=journal, mission_id="full")
            rospy.wait_for_service(f"/{ns}/memory_server/snapshot", timeout=30)
            restored = {r.id: r for r in snapshot().snapshot.records}
            self.assertEqual(restored[red.id].station_id, "bin_red")
            self.assertEqual(restored[blue.id].status, blue.status)
        finally:
            process.kill()
            process.wait(timeout=10)


if __name__ == "__main__":
    rostest.rosrun("adm", "memory_server_hostile", MemoryServerHostile, sys.argv)
