#!/usr/bin/env python3
"""A supervised run goes on when a node dies (SIGKILL) in its middle and roslaunch starts it again:
an action interface that died with its action (the plan dispatcher's deadline reports the action
ACTION_FAILED and the supervisor plans again), the plan dispatcher during a dispatch (a failed
attempt, then a new plan), and the supervisor itself (the one started again goes on with the run,
and a client calling again gets its outcome)."""

import json
import os
import signal
import threading
import unittest
import xmlrpc.client

import rosgraph
import rospy
from initial_state import InitialState
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from rosplan_dispatch_msgs.srv import DispatchService
from std_msgs.msg import String

import rostest

ENABLED, FAILED = 1, 10
SUPERVISOR = "/rosplan_plan_supervisor"
DISPATCHER = "/rosplan_plan_dispatcher"
WAIT = 120.0


def kill(node):
    """SIGKILL of the node's process (the forked node itself, when the fork server started it)."""
    api = rosgraph.Master(rospy.get_name()).lookupNode(node)
    _, _, pid = xmlrpc.client.ServerProxy(api).getPid(rospy.get_name())
    os.kill(pid, signal.SIGKILL)


class Collector:
    def __init__(self, topic, message_type):
        self.messages = []
        self.since = 0
        self.condition = threading.Condition()
        rospy.Subscriber(topic, message_type, self._callback, queue_size=100)

    def _callback(self, message):
        with self.condition:
            self.messages.append(message)
            self.condition.notify_all()

    def mark(self):
        """Later waits look at the messages from now on only."""
        with self.condition:
            self.since = len(self.messages)

    def wait_for(self, predicate, timeout=WAIT):
        """The first message since the mark for which predicate holds."""
        with self.condition:
            found = []

            def seen():
                found[:] = [m for m in self.messages[self.since :] if predicate(m)]
                return bool(found)

            self.condition.wait_for(seen, timeout)
            return found[0] if found else None


class Supervise(threading.Thread):
    """~supervise, called in a thread: it answers only when the run ends."""

    def __init__(self):
        super().__init__(daemon=True)
        self.answer = None
        self.error = None
        self.start()

    def run(self):
        try:
            self.answer = rospy.ServiceProxy(f"{SUPERVISOR}/supervise", DispatchService)()
        except (rospy.ServiceException, rospy.ROSException) as error:
            self.error = error


class PlanRecoveryTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("plan_recovery_client")
        rospy.wait_for_service(f"{SUPERVISOR}/supervise", 60)
        cls.dispatches = Collector(f"{DISPATCHER}/action_dispatch", ActionDispatch)
        cls.feedback = Collector(f"{DISPATCHER}/action_feedback", ActionFeedback)
        cls.attempts = Collector(f"{SUPERVISOR}/attempts", String)
        cls.results = Collector(f"{SUPERVISOR}/result", String)
        cls.initial = InitialState()
        rospy.sleep(1.0)

    def setUp(self):
        self.initial.restore()
        for collector in (self.dispatches, self.feedback, self.attempts, self.results):
            collector.mark()

    def result(self):
        message = self.results.wait_for(lambda m: True)
        self.assertIsNotNone(message, "the supervisor published no result")
        return json.loads(message.data)

    def test_an_action_whose_interface_died_fails_at_its_deadline_and_the_supervisor_replans(self):
        call = Supervise()
        localise = self.dispatches.wait_for(lambda m: m.name == "localise")
        self.assertIsNotNone(localise, "localise was not dispatched")
        started = self.feedback.wait_for(lambda m: m.action_id == localise.action_id and m.status == ENABLED)
        self.assertIsNotNone(started)
        kill("/rosplan_interface_localise")
        failure = self.feedback.wait_for(
            lambda m: (
                m.action_id == localise.action_id and m.plan_id == localise.plan_id and m.status == FAILED
            )
        )
        self.assertIsNotNone(failure, "the plan dispatcher did not report the silent action")
        self.assertEqual(failure._connection_header["callerid"], DISPATCHER)
        information = {pair.key: pair.value for pair in failure.information}
        # planned for 1 s: max(1 x 3, 1 + 2) = 3 s
        reason = "no feedback from the action interface within 3 s"
        self.assertEqual(information, {"reason": reason, "failure_mode": "no_feedback"})
        replan = self.attempts.wait_for(lambda m: m.data.startswith("attempt 2/"))
        self.assertIsNotNone(replan)
        self.assertIn(f"(localise kenny) failed: {reason}", replan.data)
        result = self.result()
        call.join(WAIT)
        self.assertTrue(result["goal_achieved"], result)
        self.assertTrue(call.answer.goal_achieved)

    def test_a_dispatch_lost_with_the_plan_dispatcher_is_a_failed_attempt_and_the_run_goes_on(self):
        call = Supervise()
        goto = self.dispatches.wait_for(lambda m: m.name == "goto_waypoint")
        self.assertIsNotNone(goto, "goto_waypoint was not dispatched")
        kill(DISPATCHER)
        replan = self.attempts.wait_for(lambda m: m.data.startswith("attempt 2/"))
        self.assertIsNotNone(replan)
        self.assertIn(f"{DISPATCHER}/dispatch_plan failed: its node went away during the call", replan.data)
        result = self.result()
        call.join(WAIT)
        self.assertTrue(result["goal_achieved"], result)
        self.assertTrue(call.answer.goal_achieved)

    def test_a_supervisor_started_again_goes_on_with_the_run_and_a_new_call_gets_its_outcome(self):
        call = Supervise()
        self.assertIsNotNone(self.dispatches.wait_for(lambda m: m.name == "goto_waypoint"))
        kill(SUPERVISOR)
        call.join(30)
        self.assertIsNotNone(call.error, "the call of the killed supervisor did not fail")
        # the first lines of the new supervisor may go out before this client is connected to it; the
        # latched one is at least the attempt it goes on with
        going_on = self.attempts.wait_for(lambda m: "going on" in m.data)
        self.assertIsNotNone(going_on, "the supervisor started again did not go on with the run")
        self.assertRegex(
            going_on.data,
            r"^(going on with the run after a restart: 1 of 10 attempt\(s\) spent"
            r"|attempt 2/10: going on because the supervisor was started again during attempt 1)$",
        )
        again = Supervise()  # the client calls again: it joins the run going on
        result = self.result()
        again.join(WAIT)
        self.assertTrue(result["goal_achieved"], result)
        self.assertGreaterEqual(result["attempts"], 2)
        self.assertTrue(again.answer.goal_achieved)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "plan_recovery", PlanRecoveryTests)
