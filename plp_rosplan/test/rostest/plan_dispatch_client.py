#!/usr/bin/env python3
"""ROSPlan's PlanDispatchTests: problem, plan, parse and dispatch turtlebot with simulated actions.

ROSPlan's suite runs its tests in order, each on the KB the ones before left; here each test starts
from the problem's initial state, loaded again into the KB, and makes the case it checks itself.
"""

import unittest

import actionlib
import rospy
from initial_state import InitialState
from rosplan_dispatch_msgs.msg import (
    ActionDispatch,
    ActionFeedback,
    CompletePlan,
    EsterelPlan,
    NonBlockingDispatchAction,
    NonBlockingDispatchGoal,
)
from rosplan_dispatch_msgs.srv import DispatchService
from std_msgs.msg import String
from std_srvs.srv import Empty

import rostest

EMPTY_PLAN_DOT = 'digraph plan {\n0[ label="plan_start",style=filled,fillcolor=black,fontcolor=white];\n}\n'
SERVICES = [
    "/rosplan_problem_interface/problem_generation_server",
    "/rosplan_planner_interface/planning_server",
    "/rosplan_parsing_interface/parse_plan",
]


class PlanDispatchTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("plan_dispatch_client")
        cls.esterel = rospy.get_param("~dispatcher", "esterel") == "esterel"
        for name in [*SERVICES, "/rosplan_plan_dispatcher/dispatch_plan"]:
            rospy.wait_for_service(name, 60)
        cls.initial = InitialState()

    def setUp(self):
        self.initial.restore()

    def prepare(self):
        for name in SERVICES:
            rospy.ServiceProxy(name, Empty)()

    def dispatch(self):
        return rospy.ServiceProxy("/rosplan_plan_dispatcher/dispatch_plan", DispatchService)()

    def test_execute_the_plan(self):
        self.prepare()
        plan_type = EsterelPlan if self.esterel else CompletePlan
        plan = rospy.wait_for_message("/rosplan_parsing_interface/complete_plan", plan_type, 10)
        actions = [n.action for n in plan.nodes if n.node_type == 0] if self.esterel else plan.plan
        self.assertGreaterEqual(len(actions), 8)  # undock, localise, 5+ gotos, dock
        reply = self.dispatch()
        self.assertTrue(reply.success)
        self.assertTrue(reply.goal_achieved)
        last = rospy.wait_for_message("/rosplan_plan_dispatcher/action_dispatch", ActionDispatch, 10)
        self.assertEqual((last.action_id, last.name), (len(actions) - 1, "dock"))
        self.assertEqual(len(last.parameters), 2)
        self.assertEqual(last.duration, 3.0)

    def test_replan_when_the_goals_hold(self):
        self.initial.make_the_goals_hold()
        self.prepare()
        reply = self.dispatch()
        self.assertTrue(reply.success and reply.goal_achieved)

    def test_one_latched_feedback_per_action_interface(self):
        self.prepare()
        self.assertTrue(self.dispatch().goal_achieved)  # every action interface has run
        received = []
        subscriber = rospy.Subscriber(
            "/rosplan_plan_dispatcher/action_feedback", ActionFeedback, received.append
        )
        rospy.sleep(2.0)
        subscriber.unregister()
        expected = 4 if self.esterel else 5  # the simple dispatcher latches its own "dispatched" feedback too
        self.assertEqual(len(received), expected)
        self.assertEqual(sorted(m.status for m in received)[-4:], [2, 2, 2, 2])

    def test_plan_graph_of_the_empty_plan(self):
        if not self.esterel:
            self.skipTest("only the Esterel dispatcher publishes a plan graph")
        self.initial.make_the_goals_hold()
        self.prepare()
        self.assertTrue(self.dispatch().success)
        rospy.sleep(1.0)  # the graph is published off the dispatch path
        self.assertEqual(
            rospy.wait_for_message("/rosplan_plan_dispatcher/plan_graph", String, 10).data, EMPTY_PLAN_DOT
        )

    def test_dispatch_action_server(self):
        self.prepare()
        client = actionlib.SimpleActionClient(
            "/rosplan_plan_dispatcher/dispatch_plan_action", NonBlockingDispatchAction
        )
        self.assertTrue(client.wait_for_server(rospy.Duration(10)))
        client.send_goal_and_wait(NonBlockingDispatchGoal(), rospy.Duration(30))
        result = client.get_result()
        self.assertTrue(result.success and result.goal_achieved)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "plan_dispatch", PlanDispatchTests)
