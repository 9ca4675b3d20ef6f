#!/usr/bin/env python3
"""A module nobody here wrote, integrated without code: the go_to_point_server package's action
server, described by test/fixtures/go_to_point (scaffold's PLP and glue, edited inside the marked
choices, and a YAML waypoint table), reaches two waypoints through the planning system.

The client does what the user does: `plp scaffold` against the running server, `plp compile`,
`plp generate --problem`, roslaunch of the planning system with the generated dispatchers.launch as
written (it loads the waypoint table into the message store), and a goal for the supervisor; then a
second goal added by hand to the KB, as a user would with rosservice.
"""

import math
import os

import rospy
import yaml
from diagnostic_msgs.msg import KeyValue
from generated_system import GeneratedSystemTestCase, plp
from nav_msgs.msg import Odometry
from rosplan_dispatch_msgs.srv import DispatchService
from rosplan_knowledge_msgs.msg import KnowledgeItem
from rosplan_knowledge_msgs.srv import (
    GetDomainPredicateDetailsService,
    KnowledgeQueryService,
    KnowledgeUpdateService,
    KnowledgeUpdateServiceRequest,
)
from std_msgs.msg import String

import rostest
from plp_rosplan.generator.scaffold import without_choices

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURE = os.path.join(HERE, "..", "fixtures", "go_to_point")
PLPS = os.path.join(FIXTURE, "plps")
REACHED = 0.1  # metres: the server stops within 0.05 of the goal


def waypoint(name):
    with open(os.path.join(PLPS, "waypoints.yaml"), encoding="utf-8") as table:
        entry = yaml.safe_load(table)["messages"][name]
    return entry["x"], entry["y"]


def robot_at(name, key):
    return KnowledgeItem(
        knowledge_type=KnowledgeItem.FACT, attribute_name="robot_at", values=[KeyValue(key, name)]
    )


class GoToPointTests(GeneratedSystemTestCase):
    work_prefix = "plp_rosplan_go_to_point_"

    @classmethod
    def start(cls):
        rospy.init_node("go_to_point_client")
        rospy.wait_for_message("/go_to_point/status", rospy.AnyMsg, 60)
        cls.scaffolded = os.path.join(cls.work, "scaffolded")
        plp("scaffold", "--action", "/go_to_point", "--out", cls.scaffolded)
        compiled, generated = os.path.join(cls.work, "compiled"), os.path.join(cls.work, "generated")
        plp("compile", PLPS, "-o", compiled)
        plp("generate", PLPS, "-o", generated, "--problem", os.path.join(FIXTURE, "problem.pddl"))
        cls.launch_system(
            os.path.join(compiled, "domain.pddl"),
            os.path.join(FIXTURE, "problem.pddl"),
            os.path.join(generated, "dispatchers.launch"),
        )
        cls.wait_for_dispatchers(None, 1, "/go_to_point_client")
        rospy.wait_for_service("/rosplan_plan_supervisor/supervise", 60)

    def supervise(self):
        reply = rospy.ServiceProxy("/rosplan_plan_supervisor/supervise", DispatchService)()
        result = rospy.wait_for_message("/rosplan_plan_supervisor/result", String, 10).data
        self.assertTrue(reply.success and reply.goal_achieved, result)

    def assert_robot_at(self, name, key):
        pose = rospy.wait_for_message("/odom", Odometry, 10).pose.pose.position
        x, y = waypoint(name)
        self.assertLess(math.hypot(pose.x - x, pose.y - y), REACHED, (name, pose))
        query = rospy.ServiceProxy("/rosplan_knowledge_base/query_state", KnowledgeQueryService)
        self.assertTrue(query([robot_at(name, key)]).all_true, name)

    def test_the_fixture_is_scaffold_output_edited_inside_the_choices_only(self):
        for name in ("go_to_point.xml", "go_to_point_glue.xml"):
            with (
                open(os.path.join(PLPS, name), encoding="utf-8") as edited,
                open(os.path.join(self.scaffolded, name), encoding="utf-8") as written,
            ):
                self.assertEqual(without_choices(edited.read()), without_choices(written.read()), name)

    def test_two_waypoints_are_reached_through_the_planning_system(self):
        details = rospy.ServiceProxy(
            "/rosplan_knowledge_base/domain/predicate_details", GetDomainPredicateDetailsService
        )("robot_at")
        key = details.predicate.typed_parameters[0].key
        self.assertEqual(key, "waypoint")  # the argument's type, whichever PLP parameter it is

        self.supervise()  # the problem's goal: (robot_at wp3)
        self.assert_robot_at("wp3", key)

        update = rospy.ServiceProxy("/rosplan_knowledge_base/update", KnowledgeUpdateService)
        self.assertTrue(update(KnowledgeUpdateServiceRequest.REMOVE_GOAL, robot_at("wp3", key)).success)
        self.assertTrue(update(KnowledgeUpdateServiceRequest.ADD_GOAL, robot_at("wp2", key)).success)
        self.supervise()
        self.assert_robot_at("wp2", key)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "go_to_point_integration", GoToPointTests)
