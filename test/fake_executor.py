#!/usr/bin/python3
"""A stand-in ExecuteSkill action server for planner tests: every skill succeeds after a short
delay, and grasp and deliver report verified outcomes to memory, as the real executor does."""
from __future__ import annotations

import actionlib
import rospy
from adm.msg import EntityRecord, ExecuteSkillAction, ExecuteSkillResult, SkillOutcome
from adm.srv import GetSnapshot

EXPECTED = {"grasp": EntityRecord.GRASPED, "deliver": EntityRecord.DELIVERED}


class FakeExecutor:
    def __init__(self) -> None:
        self.duration = rospy.get_param("~duration", 0.3)
        self.outcomes = rospy.Publisher("skill_outcomes", SkillOutcome, queue_size=10)
        rospy.wait_for_service("memory_server/snapshot", timeout=30.0)
        self.snapshot = rospy.ServiceProxy("memory_server/snapshot", GetSnapshot)
        self.held = 0
        self.server = actionlib.SimpleActionServer("execute_skill", ExecuteSkillAction,
                                                   self.execute, auto_start=False)
        self.server.start()

    def execute(self, goal) -> None:
        step = goal.step
        deadline = rospy.Time.now() + rospy.Duration(self.duration)
        while rospy.Time.now() < deadline:
            if self.server.is_preempt_requested():
                self.server.set_preempted(ExecuteSkillResult(outcome=self.outcome(step, False, "preempted")))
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
