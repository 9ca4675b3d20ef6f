#!/usr/bin/env python3
"""A module that always fails the same way: the supervisor takes it out of service and switches to
the other route, or stops early with the reason when there is none.  Each test starts from the
problem's initial state, loaded again into the KB."""

import json
import re
import unittest

import rospy
from initial_state import InitialState
from rosplan_dispatch_msgs.msg import ActionDispatch
from rosplan_dispatch_msgs.srv import DispatchService
from std_msgs.msg import String

import rostest
from plp_rosplan.kb.items import REMOVE_KNOWLEDGE, fact

SUPERVISOR = "/rosplan_plan_supervisor"
DRIVE_FAILED = (
    "(drive kenny dock shelf) failed 2 times in a row with 'simulated failure (success probability 0)'"
)


class LearningTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("plan_supervisor_learning_client")
        rospy.wait_for_service(f"{SUPERVISOR}/supervise", 60)
        cls.dispatched = []
        rospy.Subscriber(
            "/rosplan_plan_dispatcher/action_dispatch",
            ActionDispatch,
            lambda message: cls.dispatched.append(message.name),
            queue_size=100,
        )
        cls.attempts = []
        rospy.Subscriber(
            f"{SUPERVISOR}/attempts", String, lambda m: cls.attempts.append(m.data), queue_size=100
        )
        cls.initial = InitialState()
        rospy.sleep(1.0)

    def setUp(self):
        self.initial.restore()
        self.dispatched.clear()
        self.attempts.clear()

    def supervise(self):
        reply = rospy.ServiceProxy(f"{SUPERVISOR}/supervise", DispatchService)()
        result = json.loads(rospy.wait_for_message(f"{SUPERVISOR}/result", String, 10).data)
        return reply, result

    def test_a_module_failing_the_same_way_is_taken_out_of_service_and_the_other_route_taken(self):
        reply, result = self.supervise()
        self.assertTrue(reply.goal_achieved, result)
        self.assertEqual(result["attempts"], 3)
        self.assertEqual(self.dispatched, ["drive", "drive", "fly"])
        self.assertEqual(
            result["learned"],
            [f"attempt 2: {DRIVE_FAILED}: taken out of service for this run: removed (idle_drive kenny)"],
        )
        self.assertTrue(self.attempts[2].startswith("attempt 3/10: replanning because"), self.attempts)
        self.assertIn(f"learned: {DRIVE_FAILED}", self.attempts[2])
        self.assertTrue(self.initial.kb.holds(fact("idle_drive", ("r", "kenny"))), "not given back")

    def test_without_another_route_the_supervisor_stops_early_and_says_why(self):
        self.initial.kb.update(REMOVE_KNOWLEDGE, fact("idle_fly", ("r", "kenny")))
        reply, result = self.supervise()
        self.assertFalse(reply.goal_achieved)
        self.assertEqual(result["attempts"], 3)
        self.assertEqual(self.dispatched, ["drive", "drive"])
        self.assertRegex(
            result["stopped_early"],
            "^" + re.escape(DRIVE_FAILED) + ": no other plan reaches the goals "
            r"without it \(.+\); stopping after attempt 3 of 10$",
        )
        self.assertEqual(result["description"], f"goals not achieved: {result['stopped_early']}")
        self.assertEqual(self.attempts[-1], result["stopped_early"])
        self.assertTrue(self.initial.kb.holds(fact("idle_drive", ("r", "kenny"))), "not given back")


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "plan_supervisor_learning", LearningTests)
