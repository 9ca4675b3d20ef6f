#!/usr/bin/env python3
"""``rosrun plp_rosplan plp run`` as a user types it on test/fixtures/newcomer: the goal, to know
where cup_1 is and to have the robot in a room, is reached by asking the cup locator's service and by
commanding the room walker on its topic, done once sent; with status_topic/'s go_to_room, the walker's
report of the room it is in decides instead."""

import shutil
import sys
import tempfile
import unittest
from pathlib import Path

import rospy
from plp_run_support import dispatched, events, plp_run
from std_msgs.msg import String

import rostest

FIXTURE = Path(__file__).resolve().parent.parent / "fixtures" / "newcomer"
GOAL_ACHIEVED = 0


class NewcomerRun(unittest.TestCase):
    """The tests run in the order of their names: the second starts where the first left the robot."""

    @classmethod
    def setUpClass(cls):
        rospy.init_node("plp_run_client")
        rospy.wait_for_service("/where_is", 60)

    def setUp(self):
        self.work = Path(tempfile.mkdtemp(prefix="plp_rosplan_newcomer_"))
        self.addCleanup(shutil.rmtree, self.work, ignore_errors=True)
        self.out = self.work / "out"

    def test_1_both_modules_reach_the_goal_the_command_done_once_sent(self):
        run = plp_run(self, FIXTURE / "plps", FIXTURE / "problem.pddl", self.out, "--timeout", "120")
        self.assertEqual(run.returncode, GOAL_ACHIEVED, run.stdout)
        self.assertIn("\nplp run: goal achieved\n", run.stdout)
        self.assertRegex(run.stdout, r"\] \(where_is cup_1\) +succeeded")
        self.assertRegex(run.stdout, r"\] \(go_to_room hall kitchen\) +succeeded .*done when sent")
        self.assertCountEqual(
            dispatched(self.out), [["where_is", "cup_1"], ["go_to_room", "hall", "kitchen"]]
        )
        [goal] = [e for e in events(self.out) if e["event"] == "goal"]
        self.assertTrue(goal["goal_achieved"])
        self.assertEqual(rospy.wait_for_message("/current_room", String, 10).data, "kitchen")

    def test_2_the_walkers_report_of_its_room_decides_the_command(self):
        plps = self.work / "plps"
        shutil.copytree(FIXTURE / "plps", plps)
        for glue_or_plp in (FIXTURE / "status_topic").iterdir():
            shutil.copy(glue_or_plp, plps)
        problem = self.work / "to_the_lab.pddl"
        problem.write_text(
            (FIXTURE / "problem.pddl").read_text().replace("(robot_in kitchen)", "(robot_in lab)")
        )
        run = plp_run(self, plps, problem, self.out, "--timeout", "120")
        self.assertEqual(run.returncode, GOAL_ACHIEVED, run.stdout)
        self.assertRegex(
            run.stdout,
            r"\] \(go_to_room hall lab\) +succeeded .*the success termination condition holds: arrived",
        )
        self.assertEqual(rospy.wait_for_message("/current_room", String, 10).data, "lab")


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "plp_run_newcomer", NewcomerRun, sys.argv)
