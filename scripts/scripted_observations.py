#!/usr/bin/python3
"""Feed memory_server a scripted observation stream and print the memory it ends with.

The script plays a small recycling scene: five containers (two known at the start, three
revealed by the drone later), a relocation, a false aerial report that an onboard check
disproves, reports that memory must refuse, and grasp/deliver outcomes.
"""
from __future__ import annotations

import argparse
import math
import random
import sys
from typing import Dict, List, Optional, Tuple

import rospy
from adm.msg import EntityRecord, Observation, ObservationArray, SkillOutcome
import adm_messages
from adm.srv import GetSnapshot
from diagnostic_msgs.msg import DiagnosticArray

STATUS_NAMES = {
    EntityRecord.OBSERVED: "observed",
    EntityRecord.ASSIGNED: "assigned",
    EntityRecord.GRASPED: "grasped",
    EntityRecord.DELIVERED: "delivered",
    EntityRecord.FAILED: "failed",
}

# name: (class, x, y, step at which the drone first reports it)
CONTAINERS: Dict[str, Tuple[str, float, float, int]] = {
    "c1": ("red_can", 0.5, 0.8, 0),
    "c2": ("blue_can", 1.5, -0.6, 0),
    "c3": ("red_can", 2.2, 1.6, 15),
    "c4": ("blue_can", 0.2, -1.8, 25),
    "c5": ("red_can", 1.0, 2.0, 35),
}
RELOCATION_STEP = 45  # c2 is pushed 0.3 m
FALSE_REPORT = ("blue_can", 2.5, 0.0, 20)
BIN_RED = (3.0, 1.0)  # config/static_memory.yaml
CAMERA_OFFSET = (1.0, 0.0, 0.5)  # map -> camera_link, published by memory_demo.launch


def observation(cls: str, x: float, y: float, confidence: float, source: str,
                frame: str = "map", z: float = 0.0, absent: bool = False) -> Observation:
    return adm_messages.observation(cls, x, y, z, confidence=confidence, source=source,
                                    sensor_id="tello0" if source == "aerial" else "d435i",
                                    frame=frame, stamp=rospy.Time.now(), absent=absent)


class ScriptedStream:
    def __init__(self, rate: float, steps: int) -> None:
        self.rate = rate
        self.steps = steps
        self.rng = random.Random(7)
        self.truth = {name: [x, y] for name, (_, x, y, _) in CONTAINERS.items()}
        self.held: Optional[str] = None
        self.aerial = rospy.Publisher("observations/aerial", ObservationArray, queue_size=10)
        self.onboard = rospy.Publisher("observations/onboard", ObservationArray, queue_size=10)
        self.outcomes = rospy.Publisher("skill_outcomes", SkillOutcome, queue_size=10)
        self.diagnostics: Optional[DiagnosticArray] = None
        rospy.Subscriber("/diagnostics", DiagnosticArray, self._on_diagnostics)
        rospy.wait_for_service("memory_server/snapshot", timeout=30.0)
        self.snapshot = rospy.ServiceProxy("memory_server/snapshot", GetSnapshot)

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        if any(s.name.endswith("memory") for s in msg.status):
            self.diagnostics = msg

    def publish(self, pub: rospy.Publisher, observations: List[Observation]) -> None:
        msg = ObservationArray()
        msg.header.stamp = rospy.Time.now()
        msg.observations = observations
        pub.publish(msg)

    def nearest_id(self, name: str) -> int:
        cls = CONTAINERS[name][0]
        x, y = self.truth[name]
        best, best_d = 0, float("inf")
        for r in self.snapshot().snapshot.records:
            d = math.hypot(r.pose.position.x - x, r.pose.position.y - y)
            if r.class_name == cls and d < best_d:
                best, best_d = r.id, d
        return best

    def outcome(self, skill: str, name: str, success: bool, station: str = "") -> None:
        msg = SkillOutcome(skill=skill, entity_id=self.nearest_id(name), station_id=station,
                           success=success, verified=True,
                           reason="gripper servo" if success else "lost grip",
                           stamp=rospy.Time.now())
        self.outcomes.publish(msg)
        rospy.loginfo("step outcome: %s %s (entity %d) %s", skill, name, msg.entity_id,
                      "succeeded" if success else "failed")

    def aerial_reports(self, step: int) -> List[Observation]:
        reports = []
        for name, (cls, _, _, first_step) in CONTAINERS.items():
            if step < first_step or name == self.held or self.rng.random() > 0.6:
                continue  # not yet revealed, in the gripper, or missed (detection rate 0.6)
            x, y = self.truth[name]
            reports.append(observation(cls, x + self.rng.gauss(0, 0.03), y + self.rng.gauss(0, 0.03),
                                       self.rng.uniform(0.6, 0.95), "aerial"))
        if step == FALSE_REPORT[3]:
            reports.append(observation(FALSE_REPORT[0], FALSE_REPORT[1], FALSE_REPORT[2], 0.7, "aerial"))
        if step % 10 == 3:
            reports.append(observation("red_can", 1.9, 0.2, 0.4, "aerial"))  # below acceptance
        return reports

    def run(self) -> None:
        rate = rospy.Rate(self.rate)
        for step in range(self.steps):
            if rospy.is_shutdown():
                return
            if step == RELOCATION_STEP:
                self.truth["c2"][0] += 0.3
                rospy.loginfo("step %d: c2 was pushed 0.3 m", step)
            self.publish(self.aerial, self.aerial_reports(step))
            if step == 30:  # onboard camera checks c1 (in the camera frame) and the false report
                cx, cy, cz = CAMERA_OFFSET
                x, y = self.truth["c1"]
                self.publish(self.onboard, [
                    observation("red_can", x - cx, y - cy, 0.95, "onboard", "camera_link", -cz),
                    observation(FALSE_REPORT[0], FALSE_REPORT[1], FALSE_REPORT[2], 0.9, "onboard",
                                absent=True),
                ])
            if step == 32:  # inputs memory must refuse, each with its reason
                bad = observation("red_can", float("nan"), 0.0, 0.9, "aerial")
                self.publish(self.aerial, [bad, observation("cup", 1.0, 1.0, 0.9, "aerial"),
                                           observation("red_can", 1.0, 1.0, 0.9, "aerial", "no_such_frame"),
                                           observation("red_can", 1.0, 1.0, 1.5, "aerial"),
                                           observation("red_can", 1.0, 1.0, 0.9, "satellite")])
            if step == 50:
                self.outcome("grasp", "c1", True)
                self.held = "c1"
            if step == 60:
                self.outcome("deliver", "c1", True, "bin_red")
                self.held = None
                self.truth["c1"] = list(BIN_RED)  # the drone now sees it in the bin
            if step == 70:
                self.outcome("grasp", "c4", False)
            rate.sleep()
        rospy.sleep(1.5)  # let the last change set and a diagnostics cycle arrive

    def report(self) -> str:
        snapshot = self.snapshot().snapshot
        lines = [f"memory after {snapshot.seq} journal entries: {len(snapshot.records)} records",
                 f"{'id':>3} {'class':<9} {'status':<9} {'conf':>5} {'x':>6} {'y':>6} "
                 f"{'cand':>4} {'source':<8} station"]
        for r in snapshot.records:
            lines.append(f"{r.id:>3} {r.class_name:<9} {STATUS_NAMES[r.status]:<9} "
                         f"{r.confidence:5.2f} {r.pose.position.x:6.2f} {r.pose.position.y:6.2f} "
                         f"{r.num_candidates:>4} {r.source:<8} {r.station_id}")
        if self.diagnostics is not None:
            for status in self.diagnostics.status:
                if status.name.endswith("memory"):
                    counts = ", ".join(f"{kv.key}={kv.value}" for kv in status.values
                                       if kv.key.startswith(("accepted", "rejected")))
                    lines.append("counters: " + counts)
        return "\n".join(lines)


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--rate", type=float, default=20.0, help="steps per second")
    parser.add_argument("--steps", type=int, default=90, help="number of steps to play")
    args = parser.parse_args(rospy.myargv(argv)[1:])
    rospy.init_node("scripted_observations")
    stream = ScriptedStream(args.rate, args.steps)
    rospy.sleep(0.5)  # let publishers connect
    stream.run()
    rospy.loginfo("\n%s", stream.report())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
