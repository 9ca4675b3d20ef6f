#!/usr/bin/env python3
"""Checks one run of the coffee-delivery demo (demo.launch with exit_when_done:=false, a fixed seed):
the result the plp_demo node publishes, and the files it writes: the execution log tells the story
(every action dispatched, enabled and ended; with ~failed_action, that action failed and a later
attempt replanned naming the failure), the summary says the coffee was delivered, the timeline is a
PNG picture.

Private parameters: ~failed_action (the action that must fail and cause a replan, e.g. grasp_cup;
empty: the run must have no failure and a single attempt), ~result_timeout (s to wait for the result).
"""

import json
import sys
import time
import unittest
from pathlib import Path

import rospy
from std_msgs.msg import String

import rostest

ENABLED, SUCCEEDED, FAILED = 1, 2, 10
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def wait_for_result(timeout: float) -> dict | None:
    received = []
    subscriber = rospy.Subscriber("/plp_demo/result", String, lambda m: received.append(m.data), queue_size=1)
    deadline = time.time() + timeout
    while not received and time.time() < deadline and not rospy.is_shutdown():
        time.sleep(0.2)
    subscriber.unregister()
    return json.loads(received[0]) if received else None


def attempts(events: list[dict]) -> list[list[dict]]:
    """The log cut at each "attempt" event: the dispatches and feedback of one attempt each (action
    ids start again with every plan)."""
    cut: list[list[dict]] = []
    for event in events:
        if event["event"] == "attempt":
            cut.append([])
        elif cut:
            cut[-1].append(event)
    return cut


def failure_reason(feedback: dict) -> str:
    """The reason of a failure feedback, as the journal writes it ("reason: ...; failure_mode: ...")."""
    return feedback["reason"].split("; failure_mode: ")[0].removeprefix("reason: ")


class CoffeeDelivery(unittest.TestCase):
    result: dict | None = None
    events: list[dict] = []
    out_dir = Path()

    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("demo_client")
        cls.failed_action = rospy.get_param("~failed_action", "")
        cls.result = wait_for_result(float(rospy.get_param("~result_timeout", 130.0)))
        cls.out_dir = Path(rospy.get_param("/plp_demo/out_dir"))
        journal = cls.out_dir / "execution_log.jsonl"
        if journal.exists():
            cls.events = [json.loads(line) for line in journal.read_text().splitlines() if line.strip()]

    def setUp(self) -> None:
        self.assertIsNotNone(self.result, "/plp_demo/result was not published in time")

    def test_the_coffee_is_delivered(self) -> None:
        self.assertTrue(self.result["delivered"], self.result.get("description"))
        self.assertIn("coffee delivered", (self.out_dir / "summary.txt").read_text())
        [goal] = [e for e in self.events if e["event"] == "goal"]
        self.assertTrue(goal["goal_achieved"])

    def test_every_action_is_dispatched_enabled_and_ended(self) -> None:
        cut = attempts(self.events)
        self.assertTrue(cut, "the log has no attempt")
        dispatched = 0
        for number, attempt in enumerate(cut, 1):
            feedback = {}
            for event in attempt:
                if event["event"] == "feedback":
                    feedback.setdefault(event["action_id"], []).append(event["status"])
            cancelled = {
                e["action_id"] for e in attempt if e["event"] == "dispatch" and e["name"] == "cancel_action"
            }
            for event in attempt:
                if event["event"] != "dispatch" or event["name"] == "cancel_action":
                    continue
                dispatched += 1
                action = f"attempt {number}: action {event['action_id']} ({event['name']})"
                statuses = feedback.get(event["action_id"], [])
                self.assertIn(ENABLED, statuses, f"{action} was never enabled")
                ended = SUCCEEDED in statuses or FAILED in statuses
                self.assertTrue(ended or event["action_id"] in cancelled, f"{action} never ended")
        last = cut[-1]
        self.assertTrue(
            last
            and all(
                e["status"] == SUCCEEDED for e in last if e["event"] == "feedback" and e["status"] != ENABLED
            ),
            "the last attempt has an action that did not succeed",
        )
        self.assertGreaterEqual(dispatched, 10)  # the shortest delivery: ten actions
        self.assertTrue(any(e["event"] == "kb_change" for e in self.events))

    def test_failures_and_replans_are_told(self) -> None:
        failed = [e for e in self.events if e["event"] == "feedback" and e["status"] == FAILED]
        replans = [e for e in self.events if e["event"] == "attempt" and e["attempt"] >= 2]
        if not self.failed_action:
            self.assertEqual([e["reason"] for e in failed], [], "a run of this seed has no failure")
            self.assertEqual(replans, [])
            return
        reasons = []  # why each failure of the action happened, as its dispatcher said
        for attempt in attempts(self.events):
            names = {e["action_id"]: e["name"] for e in attempt if e["event"] == "dispatch"}
            reasons += [
                failure_reason(e)
                for e in attempt
                if e["event"] == "feedback"
                and e["status"] == FAILED
                and names.get(e["action_id"]) == self.failed_action
            ]
        self.assertTrue(reasons, f"no {self.failed_action} failed")
        self.assertTrue(replans, "no attempt replanned")
        told = [
            r["reason"]
            for r in replans
            if f"({self.failed_action} " in r["reason"] and any(why in r["reason"] for why in reasons)
        ]
        self.assertTrue(
            told,
            f"no replan names the failure of {self.failed_action} ({reasons}): "
            f"{[r['reason'] for r in replans]}",
        )

    def test_the_timeline_is_a_png_picture(self) -> None:
        picture = self.out_dir / "timeline.png"
        self.assertTrue(picture.exists(), f"{picture} is missing")
        self.assertEqual(picture.read_bytes()[:8], PNG_SIGNATURE)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "demo_client", CoffeeDelivery, sys.argv)
