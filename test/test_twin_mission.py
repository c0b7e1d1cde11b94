#!/usr/bin/python3
"""The paper's physical mission in the twin (twin.launch): five cans delivered to their bins
through the real graph on PyBullet, checked against the physics' ground truth (twin/truth),
not only against what the planner believes.

  rendered  sensors:=rendered: onboard_detector and tello_bridge on rendered images. The
            Tello link goes silent for 5 s at 15 s of simulated time; the bridge must say so
            on /diagnostics and report again afterwards. Prints the localization errors of
            the onboard and the aerial path against the truth, and checks that no aerial
            report is of a can that is not there (the one in the gripper, projected to the
            floor).
  stock     the rendered scenario on the stock JetRover (twin.launch robot:=jetrover): its
            URDF, bullet_world in its drivers' place (the servo controller, the chassis,
            odom_raw and the EKF, the wrist Dabai), and jetrover_graph.launch's nodes with
            hiwonder_arm_bridge between the executor and the servos. Also checks that the
            bridge saw genuine servo readings (no fake_read) and reported no error once the
            driver was up.
  faults    sensors:=synthetic: right after the first verified grasp the can slips from the
            gripper (the delivery must fail, memory must hear of it, the planner replan);
            right after the third, joint2 is blocked until the failure it causes arrives;
            c3 is knocked over at the start and must be grasped lying, from above.

Faults are driven from the executor's outcome log (skill_outcomes/executed), which nothing
can miss; every other wait is on a monotone count or the final truth."""
from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import threading
import unittest
from typing import Dict, List, Optional, Tuple

import rospy
import rostest
import yaml
from adm.msg import ObservationArray, PlannerStatus, SkillOutcome
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from std_msgs.msg import String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import wait_for_sim  # noqa: E402

SCENARIO = "rendered"
SILENCE = 5.0  # s the Tello link is silent in the rendered scenario
CLASSES = {"c1": "red_can", "c2": "blue_can", "c3": "red_can", "c4": "blue_can", "c5": "red_can"}


class TwinMission(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("test_twin_mission")
        self.lock = threading.Lock()
        self.status = None
        self.truth: Dict = {}
        self.truths: List[Dict] = []
        self.outcomes: List[SkillOutcome] = []
        self.bridge_levels: List[Tuple[float, int, int]] = []  # time, level, published
        self.arm_bridge: List[Tuple[int, str, Dict[str, str]]] = []  # level, message, values
        self.observations: List[Tuple[float, str, str, float, float]] = []
        self.absences: List[Tuple[float, str, str, float, float]] = []  # the same, absent
        self.detector_counters: Dict[str, str] = {}  # onboard_detector's newest diagnostics
        self.bridge_counters: Dict[str, str] = {}  # tello_bridge's newest
        self.fault = rospy.Publisher("twin/fault", String, queue_size=10)
        self.slipped_at: Optional[float] = None  # when the slip was injected (sim time)
        rospy.Subscriber("planner/status", PlannerStatus, self.on_status)
        rospy.Subscriber("twin/truth", String, self.on_truth)
        rospy.Subscriber("skill_outcomes/executed", SkillOutcome, self.on_outcome, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=100)
        for topic in ("observations/onboard", "observations/aerial"):
            rospy.Subscriber(topic, ObservationArray, self.on_observations, queue_size=100)

    def on_status(self, msg: PlannerStatus) -> None:
        self.status = msg

    def on_truth(self, msg: String) -> None:
        truth = yaml.safe_load(msg.data)
        with self.lock:
            self.truth = truth
            self.truths.append(truth)

    def on_outcome(self, msg: SkillOutcome) -> None:
        with self.lock:
            self.outcomes.append(msg)
            grasps = sum(1 for o in self.outcomes if o.skill == "grasp" and o.success)
        if SCENARIO != "faults" or not (msg.skill == "grasp" and msg.success):
            if SCENARIO == "faults" and msg.failure == SkillOutcome.ARM_FAILED:
                self.fault.publish(String(data="unblock_arm"))
            return
        if grasps == 1:
            self.slipped_at = rospy.get_time()
            self.fault.publish(String(data="slip"))
        elif grasps == 3:
            self.fault.publish(String(data="block_arm joint2"))

    def on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name == "tello_bridge: link":
                values = {kv.key: kv.value for kv in status.values}
                with self.lock:
                    self.bridge_levels.append((msg.header.stamp.to_sec(), status.level,
                                               int(values.get("published", 0))))
                    self.bridge_counters = values
            elif status.name == "onboard_detector":
                with self.lock:
                    self.detector_counters = {kv.key: kv.value for kv in status.values}
            elif status.name.startswith("hiwonder_arm_bridge:"):
                with self.lock:
                    self.arm_bridge.append((status.level, status.message,
                                            {kv.key: kv.value for kv in status.values}))

    def on_observations(self, msg: ObservationArray) -> None:
        with self.lock:
            for o in msg.observations:
                if o.pose.header.frame_id == "map":
                    report = (o.pose.header.stamp.to_sec(), o.source, o.class_name,
                              o.pose.pose.position.x, o.pose.pose.position.y)
                    (self.absences if o.absent else self.observations).append(report)

    def truth_after(self, stamp: float) -> dict:
        """The first truth published at or after `stamp` (the last one when none is)."""
        with self.lock:
            later = [t for t in self.truths if t["time"] >= stamp]
            return later[0] if later else self.truths[-1]

    def wait(self, condition, timeout: float) -> bool:
        return wait_for_sim(condition, timeout)

    def localization_errors(self) -> Dict[str, List[float]]:
        """Each positive observation against the truth published just before it (1 Hz): the
        distance to the nearest can of its class that is not in the gripper."""
        errors: Dict[str, List[float]] = {"onboard": [], "aerial": []}
        # What each source's worst report was, for a failure's message and the printed figures.
        self.worst: Dict[str, str] = {"onboard": "", "aerial": ""}
        worst = {"onboard": -1.0, "aerial": -1.0}
        with self.lock:
            truths = list(self.truths)
            observations = list(self.observations)
        for stamp, source, cls, x, y in observations:
            before = [t for t in truths if t["time"] <= stamp]
            if not before:
                continue
            # The truths just before and just after: a can pushed in between is at either.
            bracket = before[-1:] + [t for t in truths if t["time"] > stamp][:1]
            # Cans in a bin count: seeing one there is a correct observation (memory
            # refuses it as inside_station). So does the wrist camera's view of the can in the
            # gripper, which it localizes where it is; the drone's view of it projects to the
            # floor, so an aerial report is judged against the cans not held.
            cans = [c for truth in bracket for name, c in truth["cans"].items()
                    if CLASSES.get(name) == cls and (source == "onboard" or name != truth["held"])]
            if cans:
                error = min(math.hypot(c[0] - x, c[1] - y) for c in cans)
                errors[source].append(error)
                if error > worst[source]:
                    worst[source] = error
                    self.worst[source] = (f"{cls} at ({x:.2f}, {y:.2f}) stamped {stamp:.2f} s, "
                                          f"holding {bracket[0]['held']}")
        return errors

    def absence_verdicts(self) -> Dict[str, list]:
        """Each verified absence against the truths just before and just after its stamp:
        false when a can of its class stood within the absence rule's match radius of the
        spot in both (config/perception_classes.yaml: 0.15 m), true when in neither, and
        moving when in one only (pushed or picked up in between). A can in the gripper is
        not on the floor there."""
        verdicts: Dict[str, list] = {"true": [], "false": [], "moving": []}
        with self.lock:
            truths = list(self.truths)
            absences = list(self.absences)
        for stamp, source, cls, x, y in absences:
            before = [t for t in truths if t["time"] <= stamp][-1:]
            bracket = before + [t for t in truths if t["time"] > stamp][:1]
            there = [any(CLASSES.get(name) == cls and name != truth["held"]
                         and math.hypot(c[0] - x, c[1] - y) <= 0.15
                         for name, c in truth["cans"].items()) for truth in bracket]
            verdict = "false" if all(there) else "true" if not any(there) else "moving"
            verdicts[verdict].append(f"{source} {cls} at ({x:.2f}, {y:.2f}) stamped {stamp:.2f} s")
        return verdicts

    def progress(self) -> str:
        """One line on where the mission stands, for a failure's message (CI prints the
        last lines of each)."""
        status = self.status
        planner = "no planner status" if status is None else (
            f"planner {status.state}, {status.delivered}/{status.total} delivered, "
            f"{status.skills_executed} skills, current {status.current_skill or '-'}, "
            f"last decision: {status.last_decision}")
        with self.lock:
            failed = [f"{o.skill}: {o.reason}" for o in self.outcomes if not o.success][-3:]
            truth = {key: self.truth.get(key) for key in ("time", "correct", "held")}
            truth["cans"] = {name: [round(v, 2) for v in c]
                             for name, c in self.truth.get("cans", {}).items()}
        return f"{planner}; failed skills (last 3): {failed}; truth: {truth}"

    def test_mission(self) -> None:
        self.assertTrue(self.wait(lambda: rospy.get_time() > 0, 60), "no /clock")
        if SCENARIO in ("rendered", "stock"):
            self.assertTrue(self.wait(lambda: rospy.get_time() > 15.0, 120))
            silenced_at = rospy.get_time()
            self.fault.publish(String(data=f"tello_silent {SILENCE}"))
        else:
            # c3 lies on its side from the start, its axis across the robot's way to it.
            self.assertTrue(self.wait(lambda: self.fault.get_num_connections() > 0, 60))
            self.fault.publish(String(data="knock_over c3 0.8"))
        done = self.wait(lambda: self.status is not None and self.status.state == "done", 600)
        self.assertTrue(self.wait(lambda: self.truth.get("correct", 0) == 5, 20), self.progress())
        self.assertTrue(done, self.progress())
        self.assertIsNone(self.truth["held"])
        with self.lock:
            outcomes = list(self.outcomes)
            levels = list(self.bridge_levels)
        if SCENARIO == "faults":
            lost = [o for o in outcomes if o.skill == "deliver"
                    and o.failure == SkillOutcome.LOST_IN_TRANSIT]
            # The slip is heard: the first delivery after it fails, lost in transit. A can may
            # also be knocked out of the fingers against a bin (in CI at dfab538 the third can
            # into bin_red was, and picked up again): each loss the executor reports must be
            # one the physics' truth shows, the gripper empty just after it.
            self.assertIsNotNone(self.slipped_at)
            after_slip = [o for o in outcomes if o.skill == "deliver"
                          and o.stamp.to_sec() >= self.slipped_at]
            self.assertTrue(after_slip and after_slip[0].failure == SkillOutcome.LOST_IN_TRANSIT,
                            [o.reason for o in after_slip[:1]])
            for o in lost:
                self.assertIsNone(self.truth_after(o.stamp.to_sec())["held"],
                                  f"lost in transit at {o.stamp.to_sec():.1f} s, but the truth "
                                  f"shows a can in the gripper: {o.reason}")
            # The kind says the arm failed; the reason, for a person, names the joint.
            blocked = [o for o in outcomes if o.failure == SkillOutcome.ARM_FAILED
                       and "joint2" in o.reason]
            self.assertGreaterEqual(len(blocked), 1)
            from_above = [o for o in outcomes if o.skill == "grasp" and o.success
                          and "from above" in o.reason]
            self.assertGreaterEqual(len(from_above), 1, [o.reason for o in outcomes
                                                         if o.skill == "grasp"])
            print(f"twin faults: slip -> {lost[0].reason}; blocked joint2 -> {blocked[0].reason}; "
                  f"knocked over -> {from_above[0].reason}; cans lost in transit: {len(lost)} "
                  f"at {[round(o.stamp.to_sec(), 1) for o in lost]} s")
        else:
            if SCENARIO == "stock":
                self.check_arm_bridge()
            # The link is silent from silenced_at for SILENCE s; the bridge says so within its
            # ~frame_timeout (1 s) and its 0.5 s watchdog.
            window = (silenced_at, silenced_at + SILENCE + 2.0)
            errors = [(round(t, 1), p) for t, level, p in levels if level == DiagnosticStatus.ERROR]
            silent = [t for t, _ in errors if window[0] <= t <= window[1]]
            self.assertTrue(silent, f"the bridge never reported the silent link {window}: {errors}")
            before = max(p for t, _, p in levels if t <= max(silent))
            after = [p for t, level, p in levels if t > max(silent) and level == DiagnosticStatus.OK]
            self.assertTrue(after and max(after) > before,
                            f"no aerial report after the link came back at {silenced_at + SILENCE:.1f} s "
                            f"({before} observations published before it; stale link at {errors}; "
                            f"tello_bridge's counters at the end: {self.bridge_counters})")
            print(f"tello_bridge: stale link at {[t for t, _ in errors]} s, the silence "
                  f"{silenced_at:.1f}-{silenced_at + SILENCE:.1f} s")
            localization = self.localization_errors()
            for source, errors in localization.items():
                self.assertTrue(errors, f"no {source} observation")
                errors.sort()
                print(f"twin localization, {source}: {len(errors)} observations, median "
                      f"{100 * statistics.median(errors):.1f} cm, 90th percentile "
                      f"{100 * errors[int(0.9 * (len(errors) - 1))]:.1f} cm, max "
                      f"{100 * errors[-1]:.1f} cm ({self.worst[source]})")
                self.assertLess(statistics.median(errors), 0.05)
            # The drone sees the can in the gripper; projected to the floor it would be a
            # can up to half a metre from any (the bridge drops it: rejected/in_gripper).
            self.assertLess(max(localization["aerial"]), 0.25,
                            f"an aerial report of a can that is not there: {self.worst['aerial']}")
        # A verified absence of a can that stands there would delete what the robot must fetch.
        verdicts = self.absence_verdicts()
        print(f"twin absences ({SCENARIO}): {len(verdicts['true'])} true, "
              f"{len(verdicts['false'])} false, {len(verdicts['moving'])} of a can moving")
        self.assertFalse(verdicts["false"],
                         f"absences of cans that were there: {verdicts['false']}")
        if SCENARIO != "faults":  # rendered sensors: onboard_detector and its SeenSpace
            with self.lock:
                counters = dict(self.detector_counters)
            print(f"onboard_detector: {counters.get('frames')} frames, "
                  f"{counters.get('seen_space_frames')} into the seen space "
                  f"({counters.get('seen_space_superseded', 0)} superseded), octree "
                  f"{int(counters.get('seen_space_bytes', 0)) / 2 ** 20:.1f} MiB")
        print(f"twin mission ({SCENARIO}): {self.status.delivered}/{self.status.total} delivered, "
              f"{self.truth['correct']} in the right bin by the physics' truth, "
              f"{self.status.skills_executed} skills, {rospy.get_time():.0f} s simulated")


    def check_arm_bridge(self) -> None:
        with self.lock:
            reports = list(self.arm_bridge)
        self.assertTrue(reports, "no diagnostics from hiwonder_arm_bridge")
        # Once the driver is up (init_finish), the bridge may never say error: no
        # servo_states, or readings that echo the goals (fake_read).
        up = [r for r in reports if r[1] != "waiting for /hiwonder_servo_manager/init_finish"]
        errors = sorted({message for level, message, _ in up if level == DiagnosticStatus.ERROR})
        self.assertFalse(errors, errors)
        last = reports[-1][2]
        self.assertGreater(int(last.get("readings on the way", 0)), 0, last)
        print(f"hiwonder_arm_bridge: {reports[-1][1]}; {last}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenario", default="rendered", choices=("rendered", "stock", "faults"))
    args, _ = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    SCENARIO = args.scenario
    rostest.rosrun("adm", f"twin_mission_{SCENARIO}", TwinMission, sys.argv)
