#!/usr/bin/python3
"""A stand-in ExecuteSkill action server that finishes goals at the moment the planner
cancels them, for the preemption race test (test/planner_preempt_race.test).

It holds every navigate and approach goal and says so on the latched topic
`racing_executor/held` (a count and the goal's entity). A held goal ends in one of two ways,
both of which race a preempt: a message on `racing_executor/finish` succeeds it (the test
sends it in the same instant as the memory change that preempts it), or the planner's cancel
request arrives first, and then the goal is succeeded instead of preempted, as a skill that
completed while the cancel was in transit. The server is actionlib's SimpleActionServer, so
the planner sees what it sees from the real executor. A grasp fails ("nothing within
reach") so that the can stays on the floor and the loop goes on."""
from __future__ import annotations

import json
import threading

import actionlib
import rospy
from adm.msg import ExecuteSkillAction, ExecuteSkillResult, SkillOutcome
from std_msgs.msg import Empty, String

HELD_SKILLS = ("navigate", "approach")


class RacingExecutor:
    def __init__(self) -> None:
        self.finish = threading.Event()
        self.count = 0
        self.held_pub = rospy.Publisher("racing_executor/held", String, queue_size=1, latch=True)
        rospy.Subscriber("racing_executor/finish", Empty, lambda _msg: self.finish.set())
        self.server = actionlib.SimpleActionServer("execute_skill", ExecuteSkillAction,
                                                   self.execute, auto_start=False)
        self.server.start()

    def execute(self, goal) -> None:
        step = goal.step
        if step.skill not in HELD_SKILLS:
            success = step.skill != "grasp"
            self.server.set_succeeded(ExecuteSkillResult(outcome=SkillOutcome(
                skill=step.skill, entity_id=step.entity_id, station_id=step.station_id,
                success=success, verified=True, stamp=rospy.Time.now(),
                failure=SkillOutcome.NONE if success else SkillOutcome.GRASP_MISSED,
                reason="racing executor" if success else "nothing within reach")))
            return
        self.finish.clear()
        self.count += 1
        self.held_pub.publish(String(data=json.dumps({"count": self.count, "skill": step.skill,
                                                      "entity_id": step.entity_id})))
        while not (self.finish.is_set() or self.server.is_preempt_requested() or rospy.is_shutdown()):
            rospy.sleep(0.001)
        # Succeeded either way: the skill was done when the cancel came.
        self.server.set_succeeded(ExecuteSkillResult(outcome=SkillOutcome(
            skill=step.skill, entity_id=step.entity_id, station_id=step.station_id, success=True,
            verified=True, reason="finished as the cancel came", stamp=rospy.Time.now())))


if __name__ == "__main__":
    rospy.init_node("racing_executor")
    RacingExecutor()
    rospy.spin()
