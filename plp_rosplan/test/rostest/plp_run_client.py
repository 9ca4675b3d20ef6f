#!/usr/bin/env python3
"""``rosrun plp_rosplan plp run`` as a user types it, on the go-to-point library of
test/fixtures/go_to_point, whose module (the go_to_point_server package's action server, nobody's
planning code) runs under the test's master: the goal is reached and the story told and written; a
rerun resumes the saved state and says so, ``--fresh`` starts from the problem; an unreachable goal
and a timeout end with their own exit status and reason; and every run stops what it started,
leaving the master it found running.
"""

import json
import math
import shutil
import sys
import tempfile
import unittest
from pathlib import Path

import rospy
from nav_msgs.msg import Odometry
from plp_run_support import dispatched, events, plp_run

import rostest

HERE = Path(__file__).resolve().parent
FIXTURE = HERE.parent / "fixtures" / "go_to_point"
PLPS = FIXTURE / "plps"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
REACHED = 0.1  # metres: the server stops within 0.05 of the goal
GOAL_ACHIEVED, GOAL_NOT_ACHIEVED, TIMEOUT = 0, 1, 4


def problem_with_goal(folder: Path, name: str, goal: str, classical: bool = False) -> Path:
    """The fixture's problem (robot at wp1) with another goal; ``classical``: without the busy
    module's lock, which only a durative domain declares."""
    text = (
        (FIXTURE / "problem.pddl")
        .read_text()
        .replace("(:goal (and (robot_at wp3)))", f"(:goal (and {goal}))")
    )
    path = folder / f"{name}.pddl"
    path.write_text(text.replace("    (idle_go_to_point)\n", "") if classical else text)
    return path


class PlpRun(unittest.TestCase):
    """The tests run in the order of their names: each run starts where the last one left the robot."""

    work = Path()

    @classmethod
    def setUpClass(cls):
        rospy.init_node("plp_run_client")
        rospy.wait_for_message("/go_to_point/status", rospy.AnyMsg, 60)
        cls.work = Path(tempfile.mkdtemp(prefix="plp_rosplan_run_"))
        cls.out = cls.work / "out"

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    def plp_run(self, problem: Path, *options: str):
        return plp_run(self, PLPS, problem, self.out, *options)

    def events(self) -> list[dict]:
        return events(self.out)

    def dispatched(self) -> list[list[str]]:
        return dispatched(self.out)

    def assert_robot_at(self, x: float, y: float):
        pose = rospy.wait_for_message("/odom", Odometry, 10).pose.pose.position
        self.assertLess(math.hypot(pose.x - x, pose.y - y), REACHED, pose)

    def test_1_the_goal_is_reached_and_the_story_told_and_written(self):
        run = self.plp_run(FIXTURE / "problem.pddl", "--fresh", "--timeout", "120")
        self.assertEqual(run.returncode, GOAL_ACHIEVED, run.stdout)
        self.assertIn("plp compile: 1 durative action(s)", run.stdout)
        self.assertIn("plp run: system starting on the running master", run.stdout)
        self.assertIn("attempt 1/10: planning from the current knowledge base", run.stdout)
        self.assertRegex(run.stdout, r"\] \(go_to_point wp1 wp3\) +succeeded")
        self.assertTrue(run.stdout.rstrip().endswith(f"summary:       {self.out / 'summary.txt'}"))
        self.assertIn("\nplp run: goal achieved\n", run.stdout)
        self.assert_robot_at(2.0, 0.0)

        self.assertEqual(self.dispatched(), [["go_to_point", "wp1", "wp3"]])
        [goal] = [e for e in self.events() if e["event"] == "goal"]
        self.assertTrue(goal["goal_achieved"])
        summary = (self.out / "summary.txt").read_text()
        self.assertIn("goal achieved: yes", summary)
        self.assertTrue(summary.endswith("plp run: goal achieved\n"))
        self.assertEqual((self.out / "timeline.png").read_bytes()[:8], PNG_SIGNATURE)
        [report] = [json.loads(line) for line in (self.out / "monitor_log.jsonl").read_text().splitlines()]
        self.assertEqual(report["plp"], "go_to_point")

    def test_2_a_rerun_resumes_the_saved_state_and_says_so(self):
        problem = problem_with_goal(self.work, "to_wp2", "(robot_at wp2)")
        run = self.plp_run(problem, "--timeout", "120")
        self.assertEqual(run.returncode, GOAL_ACHIEVED, run.stdout)
        self.assertIn(
            f"knowledge base: resuming the state saved in {self.out / 'knowledge.sqlite'}: 2 facts, "
            f"1 function value, 1 goal ({problem} is not loaded; --fresh starts from it)",
            run.stdout,
        )
        self.assertEqual(self.dispatched(), [], "the resumed goal (robot_at wp3) holds already")
        self.assert_robot_at(2.0, 0.0)

    def test_3_fresh_starts_from_the_problem(self):
        problem = problem_with_goal(self.work, "to_wp2", "(robot_at wp2)")
        run = self.plp_run(problem, "--fresh", "--timeout", "120")
        self.assertEqual(run.returncode, GOAL_ACHIEVED, run.stdout)
        self.assertIn(
            f"knowledge base: --fresh: removed the saved state {self.out / 'knowledge.sqlite'}; "
            f"starting from {problem}",
            run.stdout,
        )
        self.assertEqual(self.dispatched(), [["go_to_point", "wp1", "wp2"]])
        self.assert_robot_at(1.0, 1.5)

    def test_4_an_unreachable_goal_ends_with_the_supervisors_reason(self):
        # go_to_point leaves its origin: the robot is never at two waypoints at once
        problem = problem_with_goal(self.work, "two_places", "(robot_at wp2) (robot_at wp3)", classical=True)
        # classical: Fast Downward proves it unsolvable at once, where the temporal search takes 40 s
        run = self.plp_run(problem, "--fresh", "--classical", "--max-attempts", "1", "--timeout", "120")
        self.assertEqual(run.returncode, GOAL_NOT_ACHIEVED, run.stdout)
        [verdict] = [
            line for line in run.stdout.splitlines() if line.startswith("plp run: goal NOT achieved")
        ]
        self.assertRegex(verdict, r"^plp run: goal NOT achieved: .*(plan|solvable)")
        self.assertEqual(self.dispatched(), [])
        self.assertTrue((self.out / "summary.txt").read_text().endswith(verdict + "\n"))

    def test_5_a_timeout_ends_with_its_own_status_and_reason(self):
        # planning takes most of the second, and from wp2 to wp3 is 1.8 m at 1 m/s
        run = self.plp_run(FIXTURE / "problem.pddl", "--fresh", "--timeout", "1")
        self.assertEqual(run.returncode, TIMEOUT, run.stdout)
        self.assertIn(
            "plp run: goal NOT achieved (timeout): the supervisor published no result within 1 s", run.stdout
        )
        self.assertIn("goal achieved: no", (self.out / "summary.txt").read_text())


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "plp_run_integration", PlpRun, sys.argv)
