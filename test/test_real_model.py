#!/usr/bin/python3
"""A real model plans the simulated mission (sim_mission_smollm2.test): SmolLM2-135M-Instruct
through llama-cpp-python's server, under the per-query plan schema. What a real model allows,
never its choices, over its first planning calls:
- plans are accepted: at least one LLM planning call ends in a plan the validator takes;
- no step reaches the executor with an entity id memory does not hold (checked on the
  executor's goal topic, an event log, against memory's records);
- every fallback to the policy is named (the planner's last fallback reason).
Waits are on monotone counts (planner calls) and on event logs only. Prints the figures."""
from __future__ import annotations

import argparse
import os
import sys
import threading
import unittest
from typing import Dict, List

import rospy
import rostest
from adm.msg import ExecuteSkillActionGoal, PlannerStatus
from adm.srv import GetSnapshot
from diagnostic_msgs.msg import DiagnosticArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import wait_for  # noqa: E402

PLANNING_CALLS = 6


class RealModel(unittest.TestCase):
    def test_a_real_model_plans_with_memory_ids_only(self) -> None:
        rospy.init_node("test_real_model")
        lock = threading.Lock()
        goals: List[tuple] = []
        status: List[PlannerStatus] = []
        planner: Dict[str, str] = {}

        def on_goal(msg: ExecuteSkillActionGoal) -> None:
            with lock:
                goals.append((msg.goal.step.skill, msg.goal.step.entity_id))

        def on_status(msg: PlannerStatus) -> None:
            with lock:
                status[:] = [msg]

        def on_diagnostics(msg: DiagnosticArray) -> None:
            with lock:
                for s in msg.status:
                    if s.name == "planner: llm":
                        planner.update({v.key: v.value for v in s.values})

        rospy.Subscriber("execute_skill/goal", ExecuteSkillActionGoal, on_goal, queue_size=100)
        rospy.Subscriber("planner/status", PlannerStatus, on_status)
        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diagnostics)
        latest = lambda: status[0] if status else None  # noqa: E731
        self.assertTrue(wait_for(lambda: latest() is not None and
                                 latest().planner_calls >= PLANNING_CALLS, timeout=540),
                        f"fewer than {PLANNING_CALLS} planning calls: {latest()}")
        s = latest()
        print(f"SmolLM2-135M: planner calls {s.planner_calls}, asks {s.backend_calls}, re-asks "
              f"{s.reasks}, fallbacks {s.fallbacks}, rejected plans {s.rejected_plans}, tokens "
              f"{s.input_tokens}/{s.output_tokens}, skills executed {s.skills_executed}, "
              f"delivered {s.delivered}", file=sys.stderr)
        self.assertGreater(s.input_tokens, 0, s)
        self.assertGreater(s.planner_calls - s.fallbacks, 0, f"no LLM plan was accepted: {s}")
        snapshot = rospy.ServiceProxy("memory_server/snapshot", GetSnapshot)()
        known = {r.id for r in snapshot.snapshot.records}
        with lock:
            dispatched = list(goals)
        self.assertTrue(dispatched, "nothing reached the executor")
        unknown = [g for g in dispatched if g[1] != 0 and g[1] not in known]
        self.assertFalse(unknown, f"steps with ids memory does not hold: {unknown}")
        if s.fallbacks:
            self.assertTrue(wait_for(lambda: planner.get("last fallback reason", ""), timeout=5),
                            f"a fallback without a reason: {planner}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--planning-calls", type=int, default=PLANNING_CALLS)
    args, rest = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    PLANNING_CALLS = args.planning_calls
    rostest.rosrun("adm", "sim_mission_smollm2", RealModel, [sys.argv[0]] + rest)
