#!/usr/bin/env python3
"""Checks what the PLP monitor says and logs about runs it can see.

* A script triggers the toy module: the toy PLP (test/fixtures/monitor/plps/toy_fetch.xml) promises
  success with probability 0.9 for a light load and a runtime normal(1, 0.25); the toy module takes
  2 s, past the 90% quantile (1.64 s) but within the timeout (the 99.9% quantile, 2.55 s).
* A dispatcher drives toy_press, which is started through a service (invisible in ROS 1): the
  monitor follows it through the dispatcher's action_dispatch and action_feedback messages.
"""

import json
import sys
import time
import unittest
from pathlib import Path

import rospy
from diagnostic_msgs.msg import KeyValue
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from std_msgs.msg import Float64, String

import rostest
from plp_rosplan.msg import PLPExecutionReport


def wait_for(condition, timeout=20.0):
    deadline = time.time() + timeout
    while time.time() < deadline and not rospy.is_shutdown():
        if condition():
            return True
        time.sleep(0.05)
    return condition()


def records(log, plp):
    return (
        [
            r
            for r in (json.loads(line) for line in log.read_text().splitlines() if line.strip())
            if r["plp"] == plp
        ]
        if log.is_file()
        else []
    )


class MonitorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.received = []
        cls.subscription = rospy.Subscriber(
            "/plp_monitor/reports", PLPExecutionReport, cls.received.append, queue_size=100
        )
        assert wait_for(lambda: cls.subscription.get_num_connections() >= 1), (
            "the monitor publishes no reports"
        )

    def reports(self, plp):
        return [r for r in self.received if r.plp_name == plp]

    def test_a_script_driven_run(self):
        load = rospy.Publisher("/toy_fetch/load", Float64, queue_size=1, latch=True)
        command = rospy.Publisher("/toy_fetch/cmd", String, queue_size=1)
        self.assertTrue(
            wait_for(lambda: command.get_num_connections() >= 2 and load.get_num_connections() >= 1),
            "the monitor and the toy module did not subscribe to the command",
        )
        self.assertTrue(wait_for(lambda: rospy.has_param("/plp_monitor/log")))
        log = Path(rospy.get_param("/plp_monitor/log"))
        load.publish(Float64(0.3))
        time.sleep(0.5)  # the latched load reaches the monitor before the command
        command.publish(String("cup"))

        self.assertTrue(
            wait_for(lambda: any(r.event == r.ENDED for r in self.reports("toy_fetch"))),
            f"no end report; got {[r.message for r in self.reports('toy_fetch')]}",
        )
        mine = self.reports("toy_fetch")
        events = [r.event for r in mine]
        self.assertEqual(events[0], PLPExecutionReport.TRIGGERED)
        self.assertEqual(events[-1], PLPExecutionReport.ENDED)

        triggered = mine[0]
        self.assertEqual([(p.key, p.value) for p in triggered.parameters], [("target", "cup")])
        self.assertAlmostEqual(triggered.success_probability, 0.9)
        self.assertTrue(triggered.success_probability_exact)
        self.assertEqual(triggered.runtime_distribution, "normal(1, 0.25)")
        self.assertAlmostEqual(triggered.expected_runtime, 1.0)
        quantiles = dict(zip(triggered.runtime_quantile_levels, triggered.runtime_quantiles))
        self.assertAlmostEqual(quantiles[0.9], 1.0 + 0.5 * 1.2815516, places=4)
        self.assertEqual(list(triggered.failure_modes), ["dropped", "slipped"])
        self.assertEqual([round(p, 3) for p in triggered.failure_mode_probabilities], [0.05, 0.05])

        warnings = [r for r in mine if r.event == PLPExecutionReport.WARNING]
        self.assertEqual([w.warning_kind for w in warnings], ["late"], [w.message for w in warnings])
        self.assertIn("90% quantile", warnings[0].message)

        ended = mine[-1]
        self.assertEqual(ended.outcome, "success", ended.message)
        self.assertEqual(ended.failure_mode, "")
        self.assertEqual(len({r.execution_id for r in mine}), 1)

        self.assertTrue(wait_for(lambda: records(log, "toy_fetch")))
        [record] = records(log, "toy_fetch")
        self.assertEqual(
            (record["plp"], record["execution"], record["outcome"]),
            ("toy_fetch", ended.execution_id, "success"),
        )
        self.assertEqual(record["parameters"], {"target": "cup"})
        self.assertEqual([w["kind"] for w in record["warnings"]], ["late"])
        self.assertEqual(record["estimate"]["success"]["point"], 0.9)
        self.assertEqual(record["source"], "topic /toy_fetch/cmd")

    def test_a_run_seen_through_the_dispatcher(self):
        dispatch = rospy.Publisher("/rosplan_plan_dispatcher/action_dispatch", ActionDispatch, queue_size=10)
        feedback = rospy.Publisher("/rosplan_plan_dispatcher/action_feedback", ActionFeedback, queue_size=10)
        self.assertTrue(
            wait_for(lambda: dispatch.get_num_connections() >= 1 and feedback.get_num_connections() >= 1)
        )
        log = Path(rospy.get_param("/plp_monitor/log"))
        dispatch.publish(
            ActionDispatch(action_id=7, plan_id=1, name="toy_press", parameters=[KeyValue("button", "b1")])
        )
        time.sleep(0.3)
        feedback.publish(ActionFeedback(action_id=7, plan_id=1, status=ActionFeedback.ACTION_ENABLED))
        self.assertTrue(wait_for(lambda: self.reports("toy_press")))
        feedback.publish(
            ActionFeedback(
                action_id=7,
                plan_id=1,
                status=ActionFeedback.ACTION_FAILED,
                information=[
                    KeyValue("reason", "the button did not move"),
                    KeyValue("failure_mode", "missed"),
                ],
            )
        )
        self.assertTrue(wait_for(lambda: any(r.event == r.ENDED for r in self.reports("toy_press"))))
        triggered, ended = self.reports("toy_press")
        self.assertEqual((triggered.event, triggered.source), ("triggered", "dispatcher action 7"))
        self.assertEqual([(p.key, p.value) for p in triggered.parameters], [("button", "b1")])
        self.assertAlmostEqual(triggered.success_probability, 0.9)
        self.assertEqual((ended.outcome, ended.failure_mode), ("failure", "missed"))
        self.assertIn("the button did not move", ended.message)
        self.assertTrue(wait_for(lambda: records(log, "toy_press")))
        [record] = records(log, "toy_press")
        self.assertEqual(
            (record["outcome"], record["failure_mode"], record["source"]),
            ("failure", "missed", "dispatcher action 7"),
        )


if __name__ == "__main__":
    rospy.init_node("monitor_client")
    rostest.rosrun("plp_rosplan", "monitor", MonitorTest, sys.argv)
