#!/usr/bin/env python3
"""A ROSPlan project's control loop over the compat packages: problem, plan, parse, dispatch; the
action interfaces under test write the effects that make the goals hold."""

import unittest

import rospy
from rosplan_dispatch_msgs.srv import DispatchService
from rosplan_knowledge_msgs.srv import GetAttributeService
from std_msgs.msg import String
from std_srvs.srv import Empty

import rostest

SERVICES = [
    "/rosplan_problem_interface/problem_generation_server",
    "/rosplan_planner_interface/planning_server",
    "/rosplan_parsing_interface/parse_plan",
]
DISPATCH = "/rosplan_plan_dispatcher/dispatch_plan"


def facts(name):
    reply = rospy.ServiceProxy("/rosplan_knowledge_base/state/propositions", GetAttributeService)(name)
    return sorted(tuple(kv.value for kv in item.values) for item in reply.attributes if not item.is_negative)


class CompatPlanTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("compat_plan_client")
        for name in [*SERVICES, DISPATCH]:
            rospy.wait_for_service(name, 60)
        cls.arrivals = []
        topic = rospy.get_param("~arrivals_topic", "")
        if topic:
            rospy.Subscriber(topic, String, lambda m: cls.arrivals.append(m.data))
        cls.outcomes = []
        outcome_topic = "/rosplan_planner_interface/planning_outcome"
        rospy.Subscriber(outcome_topic, String, lambda m: cls.outcomes.append(m.data))
        for fact in rospy.get_param("~wait_for_facts", []):  # sensed facts the plan needs
            name, *arguments = fact.split()
            deadline = rospy.Time.now() + rospy.Duration(30)
            while tuple(arguments) not in facts(name) and rospy.Time.now() < deadline:
                rospy.sleep(0.2)

    def test_the_plan_runs_through_the_action_interfaces(self):
        plans = []
        rospy.Subscriber("/rosplan_planner_interface/planner_output", String, plans.append)
        problem, planning, parsing = (rospy.ServiceProxy(name, Empty) for name in SERVICES)
        problem()
        planning()
        # The parser takes the plan from a topic: give it the time this client needs to receive it.
        deadline = rospy.Time.now() + rospy.Duration(10)
        while not plans and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        rospy.sleep(0.5)
        parsing()
        reply = rospy.ServiceProxy(DISPATCH, DispatchService)()
        self.assertTrue(reply.success)
        for fact in rospy.get_param("~wait_for_facts", []):
            name, *arguments = fact.split()
            self.assertIn(tuple(arguments), facts(name))
        for fact in rospy.get_param("~absent_facts", []):  # sensed false: stored negative, not positive
            name, *arguments = fact.split()
            self.assertNotIn(tuple(arguments), facts(name))
        self.assertTrue(reply.goal_achieved)
        self.assertEqual(facts("carrying"), [("kenny", "letter")])
        self.assertEqual(facts("parcel_at"), [])
        self.assertIn(("wp1",), facts("visited"))
        self.assertEqual(len(facts("robot_at")), 1)
        # the popf command was planned in-process by the embedded planner, not started as a process
        self.assertTrue(any(line.startswith("embedded") for line in self.outcomes), self.outcomes)
        if rospy.get_param("~arrivals_topic", ""):
            self.assertIn("wp1", self.arrivals)
            self.assertIn("wp2", self.arrivals)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "compat_plan_client", CompatPlanTests)
