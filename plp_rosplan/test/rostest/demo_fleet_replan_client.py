#!/usr/bin/env python3
"""Checks one run of the two-robot coffee demo with a failure and no stalled module (demo.launch
robots:=2 seed:=39): after the replan both robots are busy again, each with the cup it started
beside (robot1 with cup_2, robot2 with cup_1): the failure of one robot's action moves no work to
the other, and both cups are delivered.

Private parameter: ~result_timeout (s to wait for the demo's result).
"""

import sys
import unittest

from demo_fleet_client import finished_demo, runs

import rostest

# the cup each robot starts beside, and so the one it delivers in the shortest plan
OWN_CUP = {"robot1": "cup_2", "robot2": "cup_1"}


class FleetReplan(unittest.TestCase):
    result: dict | None = None
    runs: list[dict] = []

    @classmethod
    def setUpClass(cls) -> None:
        cls.result, events = finished_demo("demo_fleet_replan_client", 200.0)
        cls.runs = runs(events)

    def setUp(self) -> None:
        self.assertIsNotNone(self.result, "/plp_demo/result was not published in time")
        failures = [r for r in self.runs if not r["succeeded"]]
        self.assertTrue(failures, f"the seed made no action fail, so nothing was replanned: {self.runs}")
        self.failure = failures[0]
        self.after = [r for r in self.runs if r["attempt"] > self.failure["attempt"]]

    def test_both_cups_are_delivered_each_by_the_robot_beside_it(self) -> None:
        self.assertTrue(self.result["delivered"], self.result.get("description"))
        placed = {
            (r["robot"], r["arguments"][1]) for r in self.runs if r["name"] == "place_cup" and r["succeeded"]
        }
        self.assertEqual(placed, set(OWN_CUP.items()))

    def test_after_the_replan_both_robots_work_at_the_same_time(self) -> None:
        done = {robot: [r for r in self.after if r["robot"] == robot and r["succeeded"]] for robot in OWN_CUP}
        for robot, actions in done.items():
            self.assertTrue(actions, f"{robot} did nothing after the replan for {self.failure}: {self.after}")
        overlapping = [
            (a["name"], b["name"])
            for a in done["robot1"]
            for b in done["robot2"]
            if a["start"] < b["end"] and b["start"] < a["end"]
        ]
        self.assertTrue(overlapping, f"after the replan the robots took turns: {self.after}")

    def test_after_the_replan_no_robot_touches_the_other_s_cup(self) -> None:
        for run in self.after:
            cups = [a for a in run["arguments"] if a.startswith("cup_")]
            self.assertIn(cups, ([], [OWN_CUP[run["robot"]]]), f"{run} after the replan")


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "demo_fleet_replan", FleetReplan, sys.argv)
