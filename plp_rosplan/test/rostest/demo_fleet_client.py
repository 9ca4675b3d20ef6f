#!/usr/bin/env python3
"""Checks one run of the two-robot coffee demo (demo.launch robots:=2 stall_robot1:=1): both cups
are delivered, the two robots' actions overlap in time, robot1's cup detector times out, the
supervisor replans, and robot2 does the observation robot1 could not; the monitor follows each
robot's modules apart (``observe_cup@robot1``).

Private parameter: ~result_timeout (s to wait for the demo's result).
"""

import json
import sys
import unittest
from pathlib import Path

import rospy
from demo_client import FAILED, SUCCEEDED, attempts, wait_for_result

import rostest


def runs(events: list[dict]) -> list[dict]:
    """Every dispatched action with its robot, start, end and outcome, over all attempts."""
    found = []
    for number, attempt in enumerate(attempts(events), 1):
        started = {
            e["action_id"]: e for e in attempt if e["event"] == "dispatch" and e["name"] != "cancel_action"
        }
        for event in attempt:
            dispatch = started.get(event.get("action_id"))
            if event["event"] != "feedback" or dispatch is None or event["status"] not in (SUCCEEDED, FAILED):
                continue
            found.append(
                {
                    "attempt": number,
                    "name": dispatch["name"],
                    "arguments": dispatch["arguments"],
                    "robot": dispatch["arguments"][0],
                    "start": dispatch["t"],
                    "end": event["t"],
                    "succeeded": event["status"] == SUCCEEDED,
                    "reason": event["reason"],
                }
            )
    return found


def finished_demo(node: str, result_timeout: float) -> tuple[dict | None, list[dict]]:
    """Waits for the demo's result (``~result_timeout`` s, default ``result_timeout``); the result
    and the events of its execution log."""
    rospy.init_node(node)
    result = wait_for_result(float(rospy.get_param("~result_timeout", result_timeout)))
    journal = Path(rospy.get_param("/plp_demo/out_dir")) / "execution_log.jsonl"
    if not journal.exists():
        return result, []
    return result, [json.loads(line) for line in journal.read_text().splitlines() if line.strip()]


class FleetDelivery(unittest.TestCase):
    result: dict | None = None
    runs: list[dict] = []
    events: list[dict] = []

    @classmethod
    def setUpClass(cls) -> None:
        cls.result, cls.events = finished_demo("demo_fleet_client", 360.0)
        cls.runs = runs(cls.events)

    def setUp(self) -> None:
        self.assertIsNotNone(self.result, "/plp_demo/result was not published in time")

    def test_both_cups_are_delivered(self) -> None:
        self.assertTrue(self.result["delivered"], self.result.get("description"))
        placed = {
            tuple(r["arguments"][1:3]) for r in self.runs if r["name"] == "place_cup" and r["succeeded"]
        }
        self.assertEqual(placed, {("cup_1", "corridor_shelf"), ("cup_2", "hall_table")})

    def test_the_two_robots_work_at_the_same_time(self) -> None:
        first = [r for r in self.runs if r["robot"] == "robot1"]
        second = [r for r in self.runs if r["robot"] == "robot2"]
        overlapping = [
            (a["name"], b["name"])
            for a in first
            for b in second
            if a["attempt"] == b["attempt"]
            and a["start"] < b["end"]
            and b["start"] < a["end"]
            and b["succeeded"]
        ]
        self.assertTrue(
            overlapping,
            f"no action of robot1 overlaps one that robot2 finished in the same plan: {self.runs}",
        )

    def test_robot1_times_out_and_robot2_recovers_after_a_replan(self) -> None:
        [timeout] = [
            r
            for r in self.runs
            if r["robot"] == "robot1" and not r["succeeded"] and "failure_mode: timeout" in r["reason"]
        ]
        self.assertEqual(timeout["name"], "observe_cup")
        cup = timeout["arguments"][1]
        later = [r for r in self.runs if r["attempt"] > timeout["attempt"]]
        self.assertTrue(later, "no attempt came after the timeout")
        self.assertTrue(
            any(
                r["robot"] == "robot2" and r["name"] == "observe_cup" and r["arguments"][1] == cup
                for r in later
            ),
            f"robot2 did not observe {cup} after robot1's detector timed out: {later}",
        )
        self.assertFalse(any(r["robot"] == "robot1" and r["name"] == "observe_cup" for r in later))

    def test_the_monitor_follows_each_robot_s_modules_apart(self) -> None:
        log = Path(rospy.get_param("/plp_demo/out_dir")) / "monitor_log.jsonl"
        records = [json.loads(line) for line in log.read_text().splitlines() if line.strip()]
        followed = {(r["execution"].split("#")[0], r["outcome"]) for r in records}
        # the monitor's own timeout or the dispatcher's failure, whichever it sees first
        self.assertTrue(
            {("observe_cup@robot1", "failure"), ("observe_cup@robot1", "timeout")} & followed, followed
        )
        self.assertIn(("observe_cup@robot2", "success"), followed)
        self.assertIn(("grasp_cup@robot2", "success"), followed)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "demo_fleet", FleetDelivery, sys.argv)
