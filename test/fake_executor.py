#!/usr/bin/python3
"""A stand-in ExecuteSkill action server for planner tests: every skill succeeds after a short
delay, and grasp and deliver report verified outcomes to memory, as the real executor does.

With `~hold: SKILL` the first goal of that skill is held until the test calls
`fake_executor/release` (or the planner preempts it). While it is held, the latched topic
`fake_executor/held` says which goal it is, so a test can act mid-skill without having to
catch a state that lasts a fraction of a second."""
from __future__ import annotations

import json
import threading

import actionlib
import rospy
from adm.msg import EntityRecord, ExecuteSkillAction, ExecuteSkillResult, SkillOutcome
from adm.srv import GetSnapshot
from std_msgs.msg import String
from std_srvs.srv import Trigger, TriggerResponse

EXPECTED = {"grasp": EntityRecord.GRASPED, "deliver": EntityRecord.DELIVERED}


class FakeExecutor:
    def __init__(self) -> None:
        self.duration = rospy.get_param("~duration", 0.3)
        self.hold_skill = rospy.get_param("~hold", "")
        self.released = threading.Event()
        self.outcomes = rospy.Publisher("skill_outcomes", SkillOutcome, queue_size=10)
        self.held_pub = rospy.Publisher("fake_executor/held", String, queue_size=1, latch=True)
        rospy.Service("fake_executor/release", Trigger, self.release)
        rospy.wait_for_service("memory_server/snapshot", timeout=30.0)
        self.snapshot = rospy.ServiceProxy("memory_server/snapshot", GetSnapshot)
        self.held = 0
        self.server = actionlib.SimpleActionServer("execute_skill", ExecuteSkillAction,
                                                   self.execute, auto_start=False)
        self.server.start()

    def release(self, _request) -> TriggerResponse:
        self.released.set()
        return TriggerResponse(success=True, message="released")

    def should_hold(self, step) -> bool:
        if not self.hold_skill or step.skill != self.hold_skill or self.released.is_set():
            return False
        self.held_pub.publish(String(data=json.dumps({"skill": step.skill,
                                                      "entity_id": step.entity_id})))
        return True

    def execute(self, goal) -> None:
        step = goal.step
        holding = self.should_hold(step)
        deadline = rospy.Time.now() + rospy.Duration(self.duration)
        while (holding and not self.released.is_set()) or rospy.Time.now() < deadline:
            if self.server.is_preempt_requested() or rospy.is_shutdown():
                self.released.set()  # hold one goal only, however it ends
                outcome = self.outcome(step, False, "preempted")
                outcome.failure = SkillOutcome.PREEMPTED  # as skill_executor reports it
                self.server.set_preempted(ExecuteSkillResult(outcome=outcome))
                return
            rospy.sleep(0.02)
        entity = step.entity_id or (self.held if step.skill == "deliver" else 0)
        outcome = self.outcome(step, True, "fake executor", entity)
        self.outcomes.publish(outcome)
        if step.skill in EXPECTED:
            self.wait_for_status(entity, EXPECTED[step.skill])
        self.held = entity if step.skill == "grasp" else (0 if step.skill == "deliver" else self.held)
        self.server.set_succeeded(ExecuteSkillResult(outcome=outcome))

    @staticmethod
    def outcome(step, success: bool, reason: str, entity: int = 0) -> SkillOutcome:
        return SkillOutcome(skill=step.skill, entity_id=entity or step.entity_id,
                            station_id=step.station_id, success=success, verified=True,
                            reason=reason, stamp=rospy.Time.now())

    def wait_for_status(self, entity: int, status: int) -> None:
        deadline = rospy.Time.now() + rospy.Duration(3.0)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            records = {r.id: r for r in self.snapshot().snapshot.records}
            if entity in records and records[entity].status == status:
                return
            rospy.sleep(0.02)


if __name__ == "__main__":
    rospy.init_node("fake_executor")
    FakeExecutor()
    rospy.spin()
