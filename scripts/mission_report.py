#!/usr/bin/python3
"""Follow a mission on planner/status, log its progress, and print a summary when it is
complete or the time limit passes. Exit status 0 only for a completed mission."""
from __future__ import annotations

import argparse
import sys
import time
from typing import List, Optional

import rospy
from adm.msg import PlannerStatus
from std_msgs.msg import String


class MissionReport:
    def __init__(self, truth_topic: str) -> None:
        self.status: Optional[PlannerStatus] = None
        self.truth: Optional[str] = None
        self.delivered = -1
        rospy.Subscriber("planner/status", PlannerStatus, self.on_status)
        if truth_topic:
            rospy.Subscriber(truth_topic, String, self.on_truth)

    def on_truth(self, msg: String) -> None:
        self.truth = msg.data

    def on_status(self, msg: PlannerStatus) -> None:
        self.status = msg
        if msg.delivered != self.delivered:
            self.delivered = msg.delivered
            rospy.loginfo("mission progress: delivered %d/%d", msg.delivered, msg.total)

    def summary(self, elapsed: float, wall: float) -> str:
        s = self.status
        if s is None:
            return "mission: no planner status received"
        replans = ", ".join(f"{r} {c}" for r, c in zip(s.replan_reasons, s.replan_counts)) or "none"
        return "\n".join([
            f"mission {'complete' if s.state == 'done' else 'NOT complete'}: delivered {s.delivered}/{s.total}",
            f"  skills executed {s.skills_executed}, time {elapsed:.1f} s"
            + (f" simulated in {wall:.1f} s wall ({elapsed / wall:.1f}x real time)"
               if rospy.get_param("/use_sim_time", False) and wall > 0 else ""),
            f"  planner calls {s.planner_calls}: backend asks {s.backend_calls} (re-asks {s.reasks}), "
            f"HTTP posts {s.http_posts} (retries {s.http_retries}), fallbacks {s.fallbacks}, "
            f"rejected plans {s.rejected_plans}",
            f"  context: last query {s.last_query_bytes} bytes, n_t {s.last_exposed}, "
            f"proxy {s.last_context_proxy}; total proxy {s.context_proxy_total}",
            f"  tokens: input {s.input_tokens}, output {s.output_tokens}",
            f"  replans by reason: {replans}",
        ] + ([f"  world truth: {self.truth}"] if self.truth else []))


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--timeout", type=float, default=300.0,
                        help="seconds of ROS time (simulated time under use_sim_time)")
    parser.add_argument("--truth", default="", help="a topic with the world's ground truth "
                        "(std_msgs/String) to print with the summary")
    args = parser.parse_args(rospy.myargv(argv)[1:])
    rospy.init_node("mission_report")
    report = MissionReport(args.truth)
    wall_start = time.monotonic()
    while not rospy.is_shutdown() and rospy.get_time() == 0.0:  # no /clock yet
        time.sleep(0.05)
    start = rospy.get_time()
    while not rospy.is_shutdown() and rospy.get_time() - start < args.timeout:
        if report.status is not None and report.status.state == "done":
            break
        time.sleep(0.2)
    time.sleep(0.3)  # the last truth message, after the last delivery
    rospy.loginfo("\n%s", report.summary(rospy.get_time() - start, time.monotonic() - wall_start))
    return 0 if report.status is not None and report.status.state == "done" else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
