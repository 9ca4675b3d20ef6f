from pathlib import Path

from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE
from plp_rosplan.pddl.details import operator_details
from plp_rosplan.pddl.reader import read_domain_file
from plp_rosplan.yaml_interfaces.action_tracking import ActionTracker

DOMAIN = Path(__file__).resolve().parents[2] / "packages" / "compat_user" / "pddl" / "domain.pddl"
GOTO = {"v": "kenny", "from": "wp0", "to": "wp2"}


def tracker_and_goto(sensed=()):
    domain = read_domain_file(str(DOMAIN))
    labels = {p.name: [q.name.lstrip("?") for q in p.params] for p in domain.predicates}
    return ActionTracker(labels.__getitem__, sensed), operator_details(domain, "goto_waypoint")


def readable(updates):
    return [(kind, item.attribute_name, tuple(v for _, v in item.values)) for kind, item in updates]


def test_success_writes_the_end_effects_once():
    tracker, goto = tracker_and_goto()
    assert readable(tracker.start((1, 4), goto, GOTO)) == [(REMOVE_KNOWLEDGE, "robot_at", ("kenny", "wp0"))]
    assert tracker.running(4) == [(1, 4)]
    assert readable(tracker.succeeded((1, 4))) == [
        (ADD_KNOWLEDGE, "robot_at", ("kenny", "wp2")),
        (ADD_KNOWLEDGE, "visited", ("wp2",)),
    ]
    assert tracker.succeeded((1, 4)) is None and tracker.running(4) == []


def test_failure_and_cancel_take_the_start_effects_back():
    tracker, goto = tracker_and_goto()
    tracker.start((1, 4), goto, GOTO)
    assert readable(tracker.failed((1, 4))) == [(ADD_KNOWLEDGE, "robot_at", ("kenny", "wp0"))]
    assert tracker.failed((1, 4)) is None  # a late reply after a cancel changes nothing


def test_sensed_predicates_are_left_to_sensing():
    tracker, goto = tracker_and_goto(sensed={"visited"})
    tracker.start((0, 0), goto, GOTO)
    assert readable(tracker.succeeded((0, 0))) == [(ADD_KNOWLEDGE, "robot_at", ("kenny", "wp2"))]
