#!/usr/bin/python3
"""Follow a mission on planner/status, log its progress, and print a summary when it is
complete or the time limit passes; --json also writes it as a document (the Table III
runner and scripts/adm read it). Exit status 0 only for a completed mission.

With --end-launch it then ends the roslaunch that started it as Ctrl-C would (SIGINT to its
parent), so that a finished mission shuts the graph down cleanly instead of through a
required node's death; the outcome is in the summary and the --json document."""
from __future__ import annotations

import argparse
import collections
import json
import os
import signal
import sys
import time
from typing import Dict, List, Optional, Tuple

import rospy
import yaml
from adm.msg import ExecuteSkillActionResult, PlannerStatus, SkillOutcome
from std_msgs.msg import String


APPROACH_SKILLS = ("approach", "align_base")
FAILURE_NAMES = {getattr(SkillOutcome, name): name for name in dir(SkillOutcome)
                 if name.isupper() and isinstance(getattr(SkillOutcome, name), int)}


def is_stale_target_visit(skill: str, failure: int) -> bool:
    """The robot stood off from its target and no container of its class was in view: the
    target memory gave it was stale."""
    return skill in APPROACH_SKILLS and failure == SkillOutcome.TARGET_NOT_IN_VIEW


def failure_name(failure: int) -> str:
    """SkillOutcome's name of a failure kind; a number no kind has is shown as it is."""
    return FAILURE_NAMES.get(failure, f"failure {failure}")


def judge_against_truth(planner_done: bool, truth: Optional[dict]) -> Tuple[bool, str]:
    """The mission's verdict: the planner's own (completion from memory) where no truth is
    known, as on the robot; where the world's truth is published (the twin, sim_world), the
    planner must be done and the world must agree: every can to deliver in a bin that
    accepts it, and nothing held. Returns (complete, why it is not)."""
    if not planner_done:
        return False, ""
    if truth is None:
        return True, ""
    correct, to_deliver = int(truth.get("correct", 0)), int(truth.get("to_deliver", 0))
    if correct < to_deliver or truth.get("held"):
        held = f", holding {truth['held']}" if truth.get("held") else ""
        return False, (f"false completion: the planner declared the mission complete, the world "
                       f"shows {correct} of {to_deliver} cans in their bins{held}")
    return True, ""


class MissionReport:
    def __init__(self, truth_topic: str) -> None:
        self.status: Optional[PlannerStatus] = None
        self.truth: Optional[str] = None
        self.delivered = -1
        self.start: Optional[float] = None          # ROS time of the first /clock
        self.last_delivery: Optional[float] = None  # ROS time the delivered count last rose
        self.failed_skills: Dict[str, int] = collections.Counter()
        self.stale_target_visits = 0
        self.stalled = False
        self.ended_by = ""
        rospy.Subscriber("planner/status", PlannerStatus, self.on_status)
        rospy.Subscriber("execute_skill/result", ExecuteSkillActionResult, self.on_result)
        if truth_topic:
            rospy.Subscriber(truth_topic, String, self.on_truth)

    def on_truth(self, msg: String) -> None:
        self.truth = msg.data

    def planner_done(self) -> bool:
        return self.status is not None and self.status.state == "done"

    def verdict(self) -> Tuple[bool, str]:
        return judge_against_truth(self.planner_done(),
                                   yaml.safe_load(self.truth) if self.truth else None)

    def on_result(self, msg: ExecuteSkillActionResult) -> None:
        outcome = msg.result.outcome
        if outcome.success:
            return
        self.failed_skills[f"{outcome.skill}: {failure_name(outcome.failure)}"] += 1
        if is_stale_target_visit(outcome.skill, outcome.failure):
            self.stale_target_visits += 1

    def document(self, elapsed: float, wall: float) -> dict:
        """The summary as data: the planner's counters, the executor's failures and the
        world's truth (parsed), for the Table III runner."""
        s = self.status
        complete, false_completion = self.verdict()
        doc = {"complete": complete, "false_completion": bool(false_completion),
               "planner_done": self.planner_done(), "time": round(elapsed, 2),
               "delivery_time": (round(self.last_delivery - self.start, 2)
                                 if self.last_delivery is not None and self.start is not None
                                 else None),
               "wall": round(wall, 2), "stale_target_visits": self.stale_target_visits,
               "stalled": self.stalled, "ended_by": self.ended_by,
               "failed_skills": dict(self.failed_skills)}
        if s is not None:
            doc.update(delivered=s.delivered, total=s.total, skills_executed=s.skills_executed,
                       stale_target_disproved=s.disproved_on_the_way,
                       planner_calls=s.planner_calls, snapshot_calls=s.snapshot_calls,
                       llm_sessions=s.llm_sessions,
                       asks=s.backend_calls, reasks=s.reasks, fallbacks=s.fallbacks,
                       first_asks_accepted=s.first_asks_accepted,
                       ask_latency_p50=round(s.ask_latency_p50, 3),
                       ask_latency_p95=round(s.ask_latency_p95, 3), input_tokens=s.input_tokens,
                       output_tokens=s.output_tokens, context_proxy_total=s.context_proxy_total,
                       replans=dict(zip(s.replan_reasons, s.replan_counts)))
        if self.truth:
            doc["truth"] = yaml.safe_load(self.truth)
        return doc

    def on_status(self, msg: PlannerStatus) -> None:
        self.status = msg
        if msg.delivered != self.delivered:
            if msg.delivered > max(self.delivered, 0):
                self.last_delivery = rospy.get_time()
            self.delivered = msg.delivered
            rospy.loginfo("mission progress: delivered %d/%d", msg.delivered, msg.total)

    def summary(self, elapsed: float, wall: float) -> str:
        s = self.status
        if s is None:
            return "mission: no planner status received"
        replans = ", ".join(f"{r} {c}" for r, c in zip(s.replan_reasons, s.replan_counts)) or "none"
        complete, false_completion = self.verdict()
        why = false_completion or f"{self.ended_by}; planner: {s.completion}"
        return "\n".join([
            f"mission {'complete' if complete else 'NOT complete'}: delivered {s.delivered}/{s.total}"
            + ("" if complete else f" ({why})"),
            f"  skills executed {s.skills_executed}, time {elapsed:.1f} s"
            + (f" simulated in {wall:.1f} s wall ({elapsed / wall:.1f}x real time)"
               if rospy.get_param("/use_sim_time", False) and wall > 0 else ""),
            f"  planner calls {s.planner_calls}: backend asks {s.backend_calls} (re-asks {s.reasks}), "
            f"HTTP posts {s.http_posts} (retries {s.http_retries}), fallbacks {s.fallbacks}, "
            f"rejected plans {s.rejected_plans}",
            f"  memory snapshots {s.snapshot_calls}"
            + (f" ({s.snapshot_calls / s.skills_executed:.2f} an executed skill)"
               if s.skills_executed else ""),
        ] + ([f"  LLM sessions {s.llm_sessions}: first asks accepted {s.first_asks_accepted}, "
              f"ask latency p50 {s.ask_latency_p50:.2f} s, p95 {s.ask_latency_p95:.2f} s"]
             if s.llm_sessions else []) + [
            f"  context: last query {s.last_query_bytes} bytes, n_t {s.last_exposed}, "
            f"proxy {s.last_context_proxy}; total proxy {s.context_proxy_total}",
            f"  tokens: input {s.input_tokens}, output {s.output_tokens}",
            f"  replans by reason: {replans}",
            f"  stale-target visits: {self.stale_target_visits} arrivals with the target gone, "
            f"{s.disproved_on_the_way} navigations cut short by its disproof",
        ] + ([f"  world truth: {self.truth}"] if self.truth else []))


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--timeout", type=float, default=300.0,
                        help="seconds of ROS time (simulated time under use_sim_time)")
    parser.add_argument("--truth", default="", help="a topic with the world's ground truth "
                        "(std_msgs/String) to print with the summary")
    parser.add_argument("--json", default="", help="also write the summary to this file")
    parser.add_argument("--end-launch", action="store_true",
                        help="when done, end the roslaunch that started this node (SIGINT)")
    parser.add_argument("--stall", type=float, default=0.0,
                        help="end early when no skill has finished and the completion rule has "
                        "not moved for this many seconds of ROS time (0: never)")
    args = parser.parse_args(rospy.myargv(argv)[1:])
    rospy.init_node("mission_report")
    report = MissionReport(args.truth)
    while not rospy.is_shutdown() and rospy.get_time() == 0.0:  # no /clock yet
        time.sleep(0.05)
    # The real-time factor is the mission's: both clocks start at the first /clock, after the
    # simulator has loaded its world.
    wall_start = time.monotonic()
    start = report.start = rospy.get_time()
    last_skills, last_progress = (-1, ""), start
    while not rospy.is_shutdown() and rospy.get_time() - start < args.timeout:
        status = report.status
        if status is not None and status.state == "done":
            break
        if status is not None and status.state == "ended":  # not complete, and it says why
            report.ended_by = "the planner ended the mission"
            break
        # Progress: a skill finished, or the completion rule moved (a sweep counted).
        if status is not None and (status.skills_executed, status.completion) != last_skills:
            last_skills, last_progress = (status.skills_executed, status.completion), rospy.get_time()
        if args.stall > 0 and rospy.get_time() - last_progress > args.stall:
            report.stalled = True
            report.ended_by = f"stalled: no skill finished for {args.stall:.0f} s"
            rospy.logwarn("mission stalled: no skill finished for %.0f s", args.stall)
            break
        time.sleep(0.2)
    if not report.ended_by and (report.status is None or report.status.state != "done"):
        report.ended_by = ("shut down before the end" if rospy.is_shutdown() else
                           f"time limit of {args.timeout:.0f} s passed")
    time.sleep(0.3)  # the last truth message, after the last delivery
    elapsed, wall = rospy.get_time() - start, time.monotonic() - wall_start
    rospy.loginfo("\n%s", report.summary(elapsed, wall))
    if args.json:
        # Written aside and renamed: a reader never sees half a document.
        with open(args.json + ".part", "w", encoding="utf-8") as out:
            json.dump(report.document(elapsed, wall), out, indent=1, sort_keys=True)
        os.replace(args.json + ".part", args.json)
    complete, _ = report.verdict()
    if args.end_launch and not rospy.is_shutdown():
        end_parent_launch()
        return 0
    return 0 if complete else 1


def end_parent_launch() -> None:
    """Ask the roslaunch that started this node to shut down, as Ctrl-C would, and wait for
    it to stop this node with the rest of the graph."""
    os.kill(os.getppid(), signal.SIGINT)
    rospy.spin()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
