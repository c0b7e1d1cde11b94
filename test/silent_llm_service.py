#!/usr/bin/python3
"""A RequestPlan service that never answers: the planner's deadline must end the wait."""
import rospy
from adm.srv import RequestPlan


def never_answer(_request):
    while not rospy.is_shutdown():
        rospy.sleep(0.5)
    return None


if __name__ == "__main__":
    rospy.init_node("silent_llm")
    rospy.Service("~request_plan", RequestPlan, never_answer)
    rospy.spin()
