#!/usr/bin/env python3
"""The supervisor replans after simulated failures (probability 0.3 per action) until the goals hold,
reports every attempt and its result, and replans on request while a plan is being dispatched.

Each test starts from the problem's initial state, loaded again into the KB."""

import json
import threading
import unittest

import rospy
from initial_state import InitialState
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from rosplan_dispatch_msgs.srv import DispatchService
from std_msgs.msg import String

import rostest
from plp_rosplan.srv import RequestReplan

FAILED = 10
SUPERVISOR = "/rosplan_plan_supervisor"
REASON = "test: wp3 was found blocked"
WAIT = 120.0


class Collector:
    def __init__(self, topic, message_type, keep=lambda message: True):
        self.messages = []
        self.arrived = threading.Event()
        self._keep = keep
        rospy.Subscriber(topic, message_type, self._callback, queue_size=100)

    def _callback(self, message):
        if self._keep(message):
            self.messages.append(message)
            self.arrived.set()

    def clear(self):
        self.messages.clear()
        self.arrived.clear()


class PlanSupervisorTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("plan_supervisor_client")
        for name in ("supervise", "request_replan"):
            rospy.wait_for_service(f"{SUPERVISOR}/{name}", 60)
        cls.request_replan = rospy.ServiceProxy(f"{SUPERVISOR}/request_replan", RequestReplan)
        cls.failures = Collector(
            "/rosplan_plan_dispatcher/action_feedback", ActionFeedback, lambda m: m.status == FAILED
        )
        # goto_waypoint lasts 0.5 s (the other actions no time): a request then finds it running
        cls.dispatches = Collector(
            "/rosplan_plan_dispatcher/action_dispatch",
            ActionDispatch,
            lambda m: m.name in ("goto_waypoint", "cancel_action"),
        )
        cls.attempts = Collector(f"{SUPERVISOR}/attempts", String)
        cls.initial = InitialState()
        rospy.sleep(1.0)

    def setUp(self):
        self.initial.restore()

    def supervise(self):
        self.failures.clear()  # latched messages from before the run
        self.attempts.clear()
        reply = rospy.ServiceProxy(f"{SUPERVISOR}/supervise", DispatchService)()
        result = json.loads(rospy.wait_for_message(f"{SUPERVISOR}/result", String, 10).data)
        return reply, result

    def test_replan_request_without_a_run_is_refused(self):
        reply = self.request_replan(REASON)
        self.assertFalse(reply.accepted)
        self.assertIn("nothing to replan", reply.message)

    def test_goals_are_reached_despite_failures(self):
        # With every action failing with probability 0.3, nearly every run has a failure; which
        # ones do depends on the draws earlier tests took, so the first run that has one is checked.
        for _ in range(4):
            reply, result = self.supervise()
            if self.failures.messages:
                break
            self.initial.restore()
        self.assertTrue(reply.success)
        self.assertTrue(reply.goal_achieved)
        self.assertGreater(len(self.failures.messages), 0, "no action failed in 4 runs")
        self.assertTrue(result["goal_achieved"])
        self.assertGreater(result["attempts"], 1)
        self.assertEqual(result["attempts"], len(self.failures.messages) + 1)
        self.assertEqual(len(result["failures"]), result["attempts"] - 1)
        # the simulated action's reason (ActionFeedback.information) reaches the supervisor's result
        for failure in result["failures"]:
            self.assertRegex(
                failure,
                r"^dispatch failed: action \d+ \((undock|dock|localise|goto_waypoint) [^)]*\) "
                r"failed: simulated failure \(success probability 0\.7\)$",
            )
        self.assertEqual(result["description"], f"goals achieved after {result['attempts']} attempt(s)")
        lines = [m.data for m in self.attempts.messages]
        self.assertEqual(len(lines), result["attempts"])
        self.assertEqual(lines[0], "attempt 1/40: planning from the current knowledge base")
        self.assertTrue(
            lines[1].startswith(
                "attempt 2/40: replanning because the previous attempt failed: dispatch failed: action "
            ),
            lines[1],
        )

    def test_replan_request_during_dispatch(self):
        answers = []
        runner = threading.Thread(target=lambda: answers.append(self.supervise()))
        self.dispatches.clear()
        runner.start()
        self.assertTrue(self.dispatches.arrived.wait(WAIT), "no goto_waypoint was dispatched")
        request = self.request_replan(REASON)
        self.assertTrue(request.accepted, request.message)
        self.assertIn("dispatch is cancelled", request.message)
        runner.join(WAIT * 2)
        self.assertIn(
            "cancel_action",
            [m.name for m in self.dispatches.messages],
            "the running action was not cancelled",
        )
        reply, result = answers[0]
        self.assertTrue(reply.goal_achieved)
        self.assertIn(f"replan requested: {REASON}", result["failures"])
        self.assertIn(
            f"replanning because a replan was requested: {REASON}",
            " | ".join(m.data for m in self.attempts.messages),
        )


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "plan_supervisor", PlanSupervisorTests)
