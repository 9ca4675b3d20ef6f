#!/usr/bin/env python3
"""``rosrun plp_rosplan plp run`` as a user types it on test/fixtures/newcomer: the goal, to know
where cup_1 is and to have the robot in the kitchen, is reached by asking the cup locator's service
and by commanding the room walker on its topic, whose arrival it then reports."""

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
    def setUp(self):
        rospy.init_node("plp_run_client")
        rospy.wait_for_service("/where_is", 60)
        self.out = Path(tempfile.mkdtemp(prefix="plp_rosplan_newcomer_"))
        self.addCleanup(shutil.rmtree, self.out, ignore_errors=True)

    def test_both_modules_reach_the_goal(self):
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


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "plp_run_newcomer", NewcomerRun, sys.argv)
