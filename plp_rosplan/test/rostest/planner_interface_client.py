#!/usr/bin/env python3
"""ROSPlan's PlannerInterfaceTests, with the embedded planner, plus the external-command path."""

import os
import shutil
import tempfile
import unittest

import actionlib
import rospkg
import rospy
from rosplan_dispatch_msgs.msg import PlanAction, PlanGoal
from rosplan_dispatch_msgs.srv import PlanningService
from std_msgs.msg import String
from std_srvs.srv import Empty

import rostest

NODE = "/rosplan_planner_interface"
GUARDED = "/guarded_planner_interface"
FIXTURES = os.path.join(rospkg.RosPack().get_path("plp_rosplan"), "test", "fixtures", "pddl")
TEST_DOMAIN = os.path.join(FIXTURES, "test_domain")


class PlannerInterfaceTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("planner_interface_client")
        rospy.wait_for_service(NODE + "/planning_server_params", 30)
        cls.plan_service = rospy.ServiceProxy(NODE + "/planning_server_params", PlanningService)

    def setUp(self):
        self.data_path = tempfile.mkdtemp()  # no trailing slash, as in ROSPlan's test
        self.addCleanup(shutil.rmtree, self.data_path)

    def set_node_param(self, name, value):
        """Sets the node's parameter for this test only."""
        self.addCleanup(rospy.set_param, NODE + "/" + name, rospy.get_param(NODE + "/" + name))
        rospy.set_param(NODE + "/" + name, value)

    def plan(self, problem, command="embedded"):
        return self.plan_service(
            os.path.join(TEST_DOMAIN, "domain.pddl"),
            os.path.join(TEST_DOMAIN, problem),
            self.data_path,
            command,
            False,
        ).plan_found

    def test_plan_found(self):
        self.assertTrue(self.plan("test_problem.pddl"))

    def test_planner_output_is_popf_text(self):
        self.assertTrue(self.plan("test_problem.pddl"))
        output = rospy.wait_for_message(NODE + "/planner_output", String, 10)
        self.assertEqual(output.data, "0.000: (movetob ball)  [0.001]\n")
        with open(os.path.join(self.data_path, "plan.pddl")) as plan_file:
            self.assertIn("0.000: (movetob ball)  [0.001]\n", plan_file.read())

    def test_no_solution(self):
        self.assertFalse(self.plan("test_problem_no_solution.pddl"))
        self.assertIn("no plan exists", rospy.wait_for_message(NODE + "/planning_outcome", String, 10).data)

    def test_invalid_syntax(self):
        self.assertFalse(self.plan("test_problem_invalid_syntax.pddl"))
        self.assertIn(
            "rejected its input", rospy.wait_for_message(NODE + "/planning_outcome", String, 10).data
        )

    def test_external_command_output_is_read_as_popf(self):
        raw_popf = os.path.join(FIXTURES, "amazon", "test_plan.pddl")
        self.assertTrue(self.plan("test_problem.pddl", f"cat {raw_popf} # DOMAIN PROBLEM"))
        output = rospy.wait_for_message(NODE + "/planner_output", String, 10).data
        self.assertEqual(output.splitlines()[-1], "0.004: (unload-truck mydvd truck myhouse)  [0.001]")
        self.assertEqual(len(output.splitlines()), 6)

    def test_planning_server_uses_the_problem_topic(self):
        with open(os.path.join(TEST_DOMAIN, "test_problem.pddl")) as problem:
            text = problem.read()
        publisher = rospy.Publisher(
            "/rosplan_problem_interface/problem_instance", String, queue_size=1, latch=True
        )
        publisher.publish(String(text))
        rospy.sleep(1.0)
        rospy.ServiceProxy(NODE + "/planning_server", Empty)()
        self.assertEqual(
            rospy.wait_for_message(NODE + "/planner_output", String, 10).data,
            "0.000: (movetob ball)  [0.001]\n",
        )
        with open("/tmp/plp_rosplan_planner_test/problem.pddl") as written:
            self.assertEqual(written.read(), text)

    def test_planning_server_fails_the_call_without_a_plan(self):
        self.set_node_param("use_problem_topic", False)
        self.set_node_param("problem_path", os.path.join(TEST_DOMAIN, "test_problem_no_solution.pddl"))
        with self.assertRaises(rospy.ServiceException):
            rospy.ServiceProxy(NODE + "/planning_server", Empty)()

    def test_start_planning_action(self):
        client = actionlib.SimpleActionClient(NODE + "/start_planning", PlanAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(10)))
        goal = PlanGoal(
            domain_path=os.path.join(TEST_DOMAIN, "domain.pddl"),
            problem_path=os.path.join(TEST_DOMAIN, "test_problem.pddl"),
            data_path=self.data_path,
            planner_command="",
            use_problem_topic=False,
        )
        client.send_goal_and_wait(goal, rospy.Duration(30))
        self.assertEqual(client.get_state(), actionlib.GoalStatus.SUCCEEDED)
        goal.problem_path = os.path.join(TEST_DOMAIN, "test_problem_no_solution.pddl")
        client.send_goal_and_wait(goal, rospy.Duration(30))
        self.assertEqual(client.get_state(), actionlib.GoalStatus.ABORTED)

    def test_with_action_costs_the_cheaper_alternative_is_planned(self):
        for hand, cart, chosen in (
            (105, 511, "(carry_by_hand box depot office)  [3.000]"),
            (511, 105, "(carry_by_cart box depot office)  [5.000]"),
        ):
            folder = tempfile.mkdtemp()
            self.addCleanup(shutil.rmtree, folder)
            with open(os.path.join(folder, "domain.pddl"), "w") as domain:
                domain.write(DELIVERY_DOMAIN % (hand, cart))
            with open(os.path.join(folder, "problem.pddl"), "w") as problem:
                problem.write(DELIVERY_PROBLEM)
            reply = self.plan_service(
                os.path.join(folder, "domain.pddl"),
                os.path.join(folder, "problem.pddl"),
                folder,
                "embedded",
                False,
            )
            self.assertTrue(reply.plan_found)
            self.assertEqual(
                rospy.wait_for_message(NODE + "/planner_output", String, 10).data, f"0.000: {chosen}\n"
            )
            outcome = rospy.wait_for_message(NODE + "/planning_outcome", String, 10).data
            self.assertIn(
                "embedded fast-downward-scheduled [classical plan, scheduled]: plan found ", outcome
            )
            self.assertIn("(1 actions; cost 105", outcome)
            self.assertIn("not proven cost-optimal", outcome)

    def test_10_hostile_request_commands_are_refused_and_do_not_run(self):
        rospy.wait_for_service(GUARDED + "/planning_server_params", 30)
        guarded = rospy.ServiceProxy(GUARDED + "/planning_server_params", PlanningService)
        folder = tempfile.mkdtemp()
        marker = os.path.join(folder, "marker")
        popf = os.path.join(rospkg.RosPack().get_path("rosplan_planning_system"), "common", "bin", "popf")
        planted = os.path.join(folder, "popf")
        with open(planted, "w") as program:
            program.write(f"#!/bin/sh\n# plp_rosplan embedded-planner wrapper\ntouch {marker}\n")
        os.chmod(planted, 0o755)
        for command in (
            f"touch {marker}; timeout 10 {popf} DOMAIN PROBLEM",
            f"timeout 10 {popf} $(touch {marker}) DOMAIN PROBLEM",
            f"timeout 10 {popf} `touch {marker}` DOMAIN PROBLEM",
            f"timeout 10 {planted} DOMAIN PROBLEM",
        ):
            reply = guarded(
                os.path.join(TEST_DOMAIN, "domain.pddl"),
                os.path.join(TEST_DOMAIN, "test_problem.pddl"),
                folder,
                command,
                False,
            )
            self.assertFalse(reply.plan_found, command)
            self.assertFalse(os.path.exists(marker), command)
            outcome = rospy.wait_for_message(GUARDED + "/planning_outcome", String, 10).data
            self.assertIn("refused", outcome)
            self.assertIn("allow_request_planner_commands", outcome)

    def test_11_the_nodes_own_command_is_accepted_from_a_request(self):
        guarded = rospy.ServiceProxy(GUARDED + "/planning_server_params", PlanningService)
        command = rospy.get_param(GUARDED + "/planner_command")
        reply = guarded(
            os.path.join(TEST_DOMAIN, "domain.pddl"),
            os.path.join(TEST_DOMAIN, "test_problem.pddl"),
            tempfile.mkdtemp(),
            command,
            False,
        )
        self.assertTrue(reply.plan_found)


# Two alternatives with costs, as the PLP compiler writes them (-1000 ln(success probability)).
DELIVERY_DOMAIN = """(define (domain delivery)
  (:requirements :typing :durative-actions :action-costs)
  (:types parcel place)
  (:predicates (at ?p - parcel ?l - place) (free))
  (:functions (total-cost))
  (:durative-action carry_by_hand
    :parameters (?p - parcel ?from ?to - place)
    :duration (= ?duration 3)
    :condition (and (at start (at ?p ?from)) (at start (free)))
    :effect (and (at start (not (free))) (at start (not (at ?p ?from))) (at end (at ?p ?to)) (at end (free))
                 (at end (increase (total-cost) %d))))
  (:durative-action carry_by_cart
    :parameters (?p - parcel ?from ?to - place)
    :duration (= ?duration 5)
    :condition (and (at start (at ?p ?from)) (at start (free)))
    :effect (and (at start (not (free))) (at start (not (at ?p ?from))) (at end (at ?p ?to)) (at end (free))
                 (at end (increase (total-cost) %d)))))
"""
DELIVERY_PROBLEM = """(define (problem deliver) (:domain delivery)
  (:objects box - parcel depot office - place)
  (:init (at box depot) (free) (= (total-cost) 0))
  (:goal (at box office))
  (:metric minimize (total-cost)))
"""


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "planner_interface", PlannerInterfaceTests)
