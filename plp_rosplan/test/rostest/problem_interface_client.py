#!/usr/bin/env python3
"""ROSPlan's ProblemInterfaceTests against plp_rosplan's problem interface."""

import os
import shutil
import tempfile
import unittest

import rospy
from rosplan_dispatch_msgs.srv import ProblemService
from std_msgs.msg import String
from std_srvs.srv import Empty

import rostest

AMAZON = (
    "(define (problem task)\n(:domain driverlog-simple)\n(:objects\n    home amazon london myhouse - place\n"
    "    driver - driver\n    truck - truck\n    mydvd - item\n)\n(:init\n    (at driver home)\n"
    "    (at truck amazon)\n    (at mydvd amazon)\n\n\n    (link amazon london)\n    (link london amazon)\n"
    "    (link london myhouse)\n    (link myhouse london)\n\n    (path home amazon)\n    (path amazon home)\n"
    "\n)\n(:goal (and\n    (at mydvd myhouse)\n))\n)\n"
)
SERVICE = "/rosplan_problem_interface/problem_generation_server_params"


class ProblemInterfaceTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("problem_interface_client")
        rospy.wait_for_service(SERVICE, 30)

    def setUp(self):
        folder = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, folder)
        self.path = os.path.join(folder, "generated_test_problem.pddl")

    def generate(self):
        return rospy.ServiceProxy(SERVICE, ProblemService)(self.path, True)

    def test_problem_is_generated(self):
        self.assertTrue(self.generate().problem_generated)
        self.assertTrue(os.path.isfile(self.path))

    def test_problem_string_is_rosplans(self):
        reply = self.generate()
        self.assertEqual(reply.problem_string, AMAZON)
        with open(self.path) as written:
            self.assertEqual(written.read(), AMAZON)

    def test_problem_is_published_latched(self):
        self.generate()
        self.assertEqual(
            rospy.wait_for_message("/rosplan_problem_interface/problem_instance", String, 10).data, AMAZON
        )

    def test_default_service_uses_the_problem_path_param(self):
        parameter = "/rosplan_problem_interface/problem_path"
        self.addCleanup(rospy.set_param, parameter, rospy.get_param(parameter))
        rospy.set_param(parameter, self.path + ".default.pddl")
        rospy.ServiceProxy("/rosplan_problem_interface/problem_generation_server", Empty)()
        with open(self.path + ".default.pddl") as written:
            self.assertEqual(written.read(), AMAZON)

    def test_non_pddl_path_fails_the_call(self):
        with self.assertRaises(rospy.ServiceException):
            rospy.ServiceProxy(SERVICE, ProblemService)(self.path + ".txt", True)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "problem_interface", ProblemInterfaceTests)
