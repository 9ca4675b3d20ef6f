#!/usr/bin/env python3
"""Amazon (hyphenated actions, classical domain) through the whole pipeline to its goal."""

import unittest

import rosnode
import rospy
from diagnostic_msgs.msg import KeyValue
from rosplan_dispatch_msgs.msg import CompletePlan
from rosplan_dispatch_msgs.srv import DispatchService
from rosplan_knowledge_msgs.msg import KnowledgeItem
from rosplan_knowledge_msgs.srv import KnowledgeQueryService
from std_srvs.srv import Empty

import rostest


class AmazonDispatchTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("amazon_dispatch_client")
        rospy.wait_for_service("/rosplan_plan_dispatcher/dispatch_plan", 60)

    def test_interfaces_have_valid_names(self):
        nodes = rosnode.get_node_names()
        for action in ("load_truck", "unload_truck", "board_truck", "get_out", "drive_truck", "walk"):
            self.assertIn(f"/rosplan_interface_{action}", nodes)

    def test_dvd_reaches_my_house(self):
        for name in (
            "/rosplan_problem_interface/problem_generation_server",
            "/rosplan_planner_interface/planning_server",
            "/rosplan_parsing_interface/parse_plan",
        ):
            rospy.wait_for_service(name, 30)
            rospy.ServiceProxy(name, Empty)()
        plan = rospy.wait_for_message("/rosplan_parsing_interface/complete_plan", CompletePlan, 10).plan
        self.assertIn("drive-truck", [a.name for a in plan])
        reply = rospy.ServiceProxy("/rosplan_plan_dispatcher/dispatch_plan", DispatchService)()
        self.assertTrue(reply.success and reply.goal_achieved)
        at = KnowledgeItem(
            knowledge_type=KnowledgeItem.FACT,
            attribute_name="at",
            values=[KeyValue("item", "mydvd"), KeyValue("loc", "myhouse")],
        )
        answer = rospy.ServiceProxy("/rosplan_knowledge_base/query_state", KnowledgeQueryService)([at])
        self.assertTrue(answer.all_true)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "amazon_dispatch", AmazonDispatchTests)
