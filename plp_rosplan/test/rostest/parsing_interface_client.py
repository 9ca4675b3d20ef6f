#!/usr/bin/env python3
"""ROSPlan's ParsingInterfaceTests against plp_rosplan's simple and Esterel parsers."""

import itertools
import os
import struct
import tempfile
import unittest

import rospkg
import rospy
from rosplan_dispatch_msgs.msg import CompletePlan, EsterelPlan
from rosplan_dispatch_msgs.srv import ParsingService
from std_msgs.msg import String
from std_srvs.srv import Empty

import rostest

AMAZON = os.path.join(rospkg.RosPack().get_path("plp_rosplan"), "test", "fixtures", "pddl", "amazon")
SIMPLE, ESTEREL = "/rosplan_parsing_interface", "/rosplan_parsing_interface_esterel"
IDLE = "/rosplan_parsing_interface_idle"  # a simple parser whose planner topic nobody publishes on


def float32(value):
    return struct.unpack("f", struct.pack("f", value))[0]


class ParsingInterfaceTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("parsing_interface_client")
        for node in (SIMPLE, ESTEREL, IDLE):
            rospy.wait_for_service(node + "/parse_plan_from_file", 30)

    def parse_file(self, node, path):
        return rospy.ServiceProxy(node + "/parse_plan_from_file", ParsingService)(path).plan_parsed

    def test_parse_plan_without_input_succeeds_and_publishes_no_plan(self):
        rospy.ServiceProxy(IDLE + "/parse_plan", Empty)()
        with self.assertRaises(rospy.ROSException):  # the plan topic is latched: any plan would come
            rospy.wait_for_message(IDLE + "/complete_plan", CompletePlan, 2)

    def test_missing_file_gives_an_empty_plan(self):
        self.assertTrue(self.parse_file(SIMPLE, os.path.join(AMAZON, "..", "amaron", "test_plan.pddl")))
        self.assertEqual(rospy.wait_for_message(SIMPLE + "/complete_plan", CompletePlan, 10).plan, [])

    def test_simple_plan_of_a_file(self):
        self.assertTrue(self.parse_file(SIMPLE, os.path.join(AMAZON, "test_plan.pddl")))
        plan = rospy.wait_for_message(SIMPLE + "/complete_plan", CompletePlan, 10).plan
        self.assertEqual(
            [a.name for a in plan],
            ["load-truck", "walk", "board-truck", "drive-truck", "drive-truck", "unload-truck"],
        )
        ids = [a.action_id for a in plan]
        self.assertTrue(all(a != b for a, b in itertools.pairwise(ids)))
        self.assertEqual([len(a.parameters) for a in plan], [3, 3, 3, 4, 4, 3])
        self.assertEqual([a.duration for a in plan], [float32(0.001)] * 6)
        self.assertEqual(
            [a.dispatch_time for a in plan], [float32(t) for t in (0, 0, 0.001, 0.002, 0.003, 0.004)]
        )
        self.assertEqual(
            [(p.key, p.value) for p in plan[3].parameters],
            [("truck", "truck"), ("loc-from", "amazon"), ("loc-to", "london"), ("driver", "driver")],
        )

    def test_esterel_plan_of_a_file(self):
        self.assertTrue(self.parse_file(ESTEREL, os.path.join(AMAZON, "test_plan.pddl")))
        plan = rospy.wait_for_message(ESTEREL + "/complete_plan", EsterelPlan, 10)
        self.assertEqual((len(plan.nodes), len(plan.edges)), (13, 21))
        node_ids = [n.node_id for n in plan.nodes]
        edge_ids = [e.edge_id for e in plan.edges]
        self.assertTrue(all(a != b for a, b in itertools.pairwise(node_ids)))
        self.assertTrue(all(a != b for a, b in itertools.pairwise(edge_ids)))
        self.assertEqual(plan.nodes[12].name, "unload-truck_end")

    def test_planner_output_topic_is_parsed_once(self):
        publisher = rospy.Publisher(
            "/rosplan_planner_interface/planner_output", String, queue_size=1, latch=True
        )
        publisher.publish(String("0.000: (walk driver home amazon)  [0.001]\n"))
        rospy.sleep(1.0)
        rospy.ServiceProxy(SIMPLE + "/parse_plan", Empty)()
        plan = rospy.wait_for_message(SIMPLE + "/complete_plan", CompletePlan, 10).plan
        self.assertEqual([(a.name, a.parameters[2].value) for a in plan], [("walk", "amazon")])
        self.assertTrue(self.parse_file(SIMPLE, os.path.join(AMAZON, "test_plan.pddl")))
        rospy.ServiceProxy(SIMPLE + "/parse_plan", Empty)()  # the same output again: not parsed again
        plan = rospy.wait_for_message(SIMPLE + "/complete_plan", CompletePlan, 10).plan
        self.assertEqual(len(plan), 6)

    def test_unknown_operator_is_refused(self):
        handle, path = tempfile.mkstemp(suffix=".pddl")
        self.addCleanup(os.remove, path)
        with os.fdopen(handle, "w") as bad:
            bad.write("0.000: (fly driver home)  [0.001]\n")
        self.assertFalse(self.parse_file(SIMPLE, path))


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "parsing_interface", ParsingInterfaceTests)
