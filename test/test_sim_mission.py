#!/usr/bin/python3
"""The full simulated mission completes: with the policy (policy), with memory_server killed
and respawned in the middle (restart), through the LLM backend and the loopback server (llm),
and under injected faults:
  memory_down       memory_server killed, back after 5 s (respawn_delay 5)
  executor_restart  skill_executor killed mid-mission and respawned
  tf_gap            no TF map -> base_link for 3 s
  llm_down          the LLM server killed, back after 10 s (backend openai_chat)
  local_llm         backend openai_chat against llama-cpp-python's server on a tiny random
                    model: llm_client finds the dialect; under the query's schema some random
                    plans pass the validator, the rest are re-asked (at most 1 + 2 asks a
                    call) or fall back, and the mission completes.
  pilot             skill_profile live_pilot: the loopback server answers with the paper's
                    ten-action plans; the executor runs exactly the pilot's seven skills.
  added_skill       test/fixtures/skills_added.yaml adds drop_in_bin (runs: deliver): the
                    loopback server plans with it, and the executor delivers every can by it.
  reset             memory_server ~reset during an approach: the approach's outcome is
                    refused by memory (unknown entity), the next step fails its recheck, and
                    the planner plans again on the next evidence instead of waiting forever.
Every wait is on a monotone count (delivered, skills executed) or on an event log, never on
a state that can come and go between two status messages. Each fault prints the time from
the fault to the next executed skill."""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from adm.msg import EntityRecord, ExecuteSkillActionGoal, ObservationArray, PlannerStatus
from adm.srv import GetSnapshot
from diagnostic_msgs.msg import DiagnosticArray
from std_msgs.msg import Duration
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import node_pid, observation, wait_for  # noqa: E402

SCENARIO = "policy"
FAULTS = ("memory_down", "executor_restart", "tf_gap", "llm_down")


def server_pid() -> int:
    """The loopback LLM server's process id, 0 while it is down."""
    found = subprocess.run(["pgrep", "-f", "fake_llm_server --port 18184"], capture_output=True,
                           text=True, check=False).stdout.split()
    return int(found[0]) if found else 0


class SimMission(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_sim_mission")
        cls.status = None
        cls.memory_counters = {}
        cls.llm_client_values = {}
        rospy.Subscriber("planner/status", PlannerStatus, cls.on_status)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        cls.dispatched = []  # the executor's goals: an event log nothing can miss
        rospy.Subscriber("execute_skill/goal", ExecuteSkillActionGoal,
                         lambda msg: cls.dispatched.append(msg.goal.step.skill))
        rospy.wait_for_service("memory_server/snapshot", timeout=30.0)

    @classmethod
    def on_status(cls, msg: PlannerStatus) -> None:
        cls.status = msg

    @classmethod
    def on_diagnostics(cls, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name.endswith("memory"):
                cls.memory_counters = {kv.key: kv.value for kv in status.values}
            if status.name == "llm_client: usage":
                cls.llm_client_values = {kv.key: kv.value for kv in status.values}

    def snapshot(self):
        return rospy.ServiceProxy("memory_server/snapshot", GetSnapshot)().snapshot

    def delivered_in_memory(self) -> set:
        return {r.id for r in self.snapshot().records if r.status == EntityRecord.DELIVERED}

    def skills(self) -> int:
        return self.status.skills_executed if self.status else 0

    def wait_for_progress(self, after: int, fault: str, since: float, timeout: float = 90) -> None:
        """A skill executed after the fault: the mission goes on."""
        self.assertTrue(wait_for(lambda: self.skills() > after, timeout=timeout),
                        f"no skill executed within {timeout} s of {fault}: {self.status}")
        print(f"fault {fault}: next skill executed {time.monotonic() - since:.1f} s after it",
              file=sys.stderr)

    def kill(self, node: str) -> int:
        pid = node_pid(node)
        self.assertNotEqual(pid, 0, f"{node} is not running")
        os.kill(pid, signal.SIGKILL)
        return pid

    def wait_for_respawn(self, node: str, old: int, timeout: float = 30) -> None:
        self.assertTrue(wait_for(lambda: node_pid(node) not in (0, old), timeout=timeout,
                                 period=0.1), f"{node} did not come back")

    def inject(self) -> None:
        """Wait for the mission to be under way, then inject the scenario's fault."""
        self.assertTrue(wait_for(lambda: self.status is not None and self.status.delivered >= 1,
                                 timeout=120), f"no progress: {self.status}")
        before, since = self.skills(), time.monotonic()
        if SCENARIO == "memory_down":
            old = self.kill("/memory_server")
            self.wait_for_respawn("/memory_server", old)
            print(f"fault memory_down: memory_server back after {time.monotonic() - since:.1f} s",
                  file=sys.stderr)
        elif SCENARIO == "executor_restart":
            old = self.kill("/skill_executor")
            self.wait_for_respawn("/skill_executor", old)
        elif SCENARIO == "tf_gap":
            blackout = rospy.Publisher("sim_world/tf_blackout", Duration, queue_size=1, latch=True)
            blackout.publish(Duration(data=rospy.Duration(3.0)))
        elif SCENARIO == "llm_down":
            # The loopback server is a plain HTTP process (no ROS node); roslaunch respawns it
            # after respawn_delay 10 s.
            old = server_pid()
            self.assertNotEqual(old, 0, "fake_llm_server is not running")
            os.kill(old, signal.SIGKILL)
            self.assertTrue(wait_for(lambda: server_pid() not in (0, old), timeout=30, period=0.1),
                            "fake_llm_server did not come back")
            print(f"fault llm_down: server back after {time.monotonic() - since:.1f} s",
                  file=sys.stderr)
        self.wait_for_progress(before, SCENARIO, since)

    def test_mission_completes(self) -> None:
        if SCENARIO == "reset":
            self.check_reset()
            return
        if SCENARIO == "restart":
            self.assertTrue(wait_for(lambda: self.status is not None and self.status.delivered >= 2,
                                     timeout=120), f"no progress: {self.status}")
            before = self.delivered_in_memory()
            old = self.kill("/memory_server")

            def respawned() -> bool:
                pid = node_pid("/memory_server")
                if pid in (0, old):
                    return False
                try:
                    return before <= self.delivered_in_memory()
                except (rospy.ServiceException, OSError):
                    return False

            self.assertTrue(wait_for(respawned, timeout=30, period=0.2),
                            "memory_server did not come back with its deliveries")
        if SCENARIO in FAULTS:
            self.inject()
        done = wait_for(lambda: self.status is not None and self.status.state == "done",
                        timeout=800 if SCENARIO == "local_llm" else 200)
        self.assertTrue(done, f"mission did not complete: {self.status}")
        self.assertEqual(self.status.delivered, 5)
        self.assertEqual(len(self.delivered_in_memory()), 5)
        self.assertGreater(self.status.skills_executed, 0)
        if SCENARIO == "llm":
            # The hallucinated plan is refused by the query's schema and re-asked.
            self.assertGreater(self.status.total_tokens, 0)
            self.assertGreaterEqual(self.status.reasks, 1)
            self.assertEqual(self.status.fallbacks, 0)
        if SCENARIO == "local_llm":
            self.check_local_llm()
        if SCENARIO == "pilot":
            self.assertEqual(self.status.fallbacks, 0, self.status)
            self.assertEqual(self.status.rejected_plans, 0, self.status)
            self.assertEqual(set(self.dispatched), {
                "navigate_to_container", "align_base", "extend_arm", "grasp", "retract_arm",
                "navigate_to_bin", "place_inside_bin"})
        if SCENARIO == "added_skill":
            self.assertEqual(self.status.fallbacks, 0, self.status)
            self.assertEqual(self.status.rejected_plans, 0, self.status)
            self.assertNotIn("deliver", self.dispatched)
            self.assertGreaterEqual(self.dispatched.count("drop_in_bin"), 5, self.dispatched)

    def check_local_llm(self) -> None:
        s = self.status
        print(f"local_llm mission: planner calls {s.planner_calls}, asks {s.backend_calls}, "
              f"re-asks {s.reasks}, HTTP posts {s.http_posts}, retries {s.http_retries}, "
              f"fallbacks {s.fallbacks}, rejected plans {s.rejected_plans}, "
              f"tokens {s.input_tokens}/{s.output_tokens}", file=sys.stderr)
        # One budget: a planning call asks at most 1 + 2 times and falls back only after all
        # three; one post an ask, plus the one dialect probe of the first ask. The only
        # retries are for a server still loading its model when the mission starts
        # (connection refused), at most max_retries (4) of them.
        first_asks = s.backend_calls - s.reasks
        self.assertLessEqual(first_asks, s.planner_calls, s)
        self.assertLessEqual(s.reasks, 2 * first_asks, s)
        self.assertGreaterEqual(s.reasks, 2 * s.fallbacks, s)
        self.assertEqual(s.http_posts, s.backend_calls + 1 + s.http_retries, s)
        self.assertLessEqual(s.http_retries, 4, s)
        self.assertGreater(s.input_tokens, 0, s)
        self.assertTrue(wait_for(lambda: self.llm_client_values.get("dialect/chat")
                                 == "chat json_object_schema", timeout=10),
                        f"llm_client diagnostics: {self.llm_client_values}")

    def check_reset(self) -> None:
        # The executor's goals are an event log nothing can miss. On the first approach,
        # memory is reset: the approach lasts long enough (it drives the last 0.1 m slowly)
        # that its outcome, naming an entity memory no longer has, is refused.
        known = []

        def on_goal(msg: ExecuteSkillActionGoal) -> None:
            if known or msg.goal.step.skill != "approach":
                return
            known.append(self.snapshot().records)
            rospy.ServiceProxy("memory_server/reset", Trigger)()

        rospy.Subscriber("execute_skill/goal", ExecuteSkillActionGoal, on_goal)
        self.assertTrue(wait_for(lambda: bool(known), timeout=120), f"no approach: {self.status}")
        before, since = self.skills(), time.monotonic()
        calls_before = self.status.planner_calls
        refused = lambda: int(self.memory_counters.get("rejected/unknown_entity", "0"))  # noqa: E731
        self.assertTrue(wait_for(lambda: refused() >= 1, timeout=30),
                        f"the approach's outcome was not refused: {self.memory_counters}")
        # The next step (grasp) fails its recheck instead of leaving the planner waiting for
        # ever; new evidence arrives: the drone reports again what memory had not delivered.
        report = rospy.Publisher("observations/aerial", ObservationArray, queue_size=1, latch=True)
        msg = ObservationArray()
        msg.header.stamp = rospy.Time.now()
        msg.observations = [observation(r.class_name, r.pose.position.x, r.pose.position.y,
                                        confidence=0.9, source="aerial")
                            for r in known[0] if r.status != EntityRecord.DELIVERED]
        self.assertTrue(msg.observations, "nothing left to report")
        report.publish(msg)
        self.assertTrue(wait_for(lambda: self.status.planner_calls > calls_before, timeout=60),
                        f"no planning after the reset: {self.status}")
        self.wait_for_progress(before, "reset", since)
        self.assertTrue(wait_for(lambda: self.skills() > before + 2, timeout=90),
                        f"the planner stopped after the reset: {self.status}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenario", default="policy",
                        choices=["policy", "restart", "llm", "local_llm", "pilot", "reset",
                                 "added_skill"]
                        + list(FAULTS))
    args, rest = parser.parse_known_args(rospy.myargv(sys.argv)[1:])
    SCENARIO = args.scenario
    rostest.rosrun("adm", "sim_mission_" + SCENARIO, SimMission, [sys.argv[0]] + rest)
