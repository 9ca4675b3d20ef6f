import pytest

from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE
from plp_rosplan.pddl.details import operator_details
from plp_rosplan.pddl.reader import read_domain, read_domain_file
from plp_rosplan.plans.action_effects import FactUpdate, effect_updates, undo

GOTO = {"v": "kenny", "from": "wp0", "to": "wp1"}


@pytest.fixture
def turtlebot(pddl_dir):
    domain = read_domain_file(str(pddl_dir / "turtlebot" / "domain.pddl"))
    labels = {p.name: [q.name.lstrip("?") for q in p.params] for p in domain.predicates}
    return domain, labels


def readable(updates):
    return [(kind, item.attribute_name, item.values) for kind, item in updates]


def test_effects_use_the_predicates_own_labels(turtlebot):
    domain, labels = turtlebot
    goto = operator_details(domain, "goto_waypoint")
    assert readable(effect_updates(goto, GOTO, labels.__getitem__)) == [
        (REMOVE_KNOWLEDGE, "robot_at", (("v", "kenny"), ("wp", "wp0")))
    ]
    assert readable(effect_updates(goto, GOTO, labels.__getitem__, when="end")) == [
        (ADD_KNOWLEDGE, "visited", (("wp", "wp1"),)),
        (ADD_KNOWLEDGE, "robot_at", (("v", "kenny"), ("wp", "wp1"))),
    ]


def test_deletes_come_before_adds_and_undo_reverses_them():
    domain = read_domain("""(define (domain swap) (:requirements :strips)
      (:predicates (at ?thing ?place) (free ?place))
      (:action move :parameters (?x ?a ?b)
        :precondition (and (at ?x ?a) (free ?b))
        :effect (and (at ?x ?b) (not (at ?x ?a)) (free ?a) (not (free ?b)))))""")
    labels = {"at": ["thing", "place"], "free": ["place"]}
    updates = effect_updates(operator_details(domain, "move"), {"x": "box", "a": "p1", "b": "p2"}, labels.get)
    assert [update.kind for update in updates] == [
        REMOVE_KNOWLEDGE,
        REMOVE_KNOWLEDGE,
        ADD_KNOWLEDGE,
        ADD_KNOWLEDGE,
    ]
    assert readable(undo(updates)) == [
        (REMOVE_KNOWLEDGE, "free", (("place", "p1"),)),
        (REMOVE_KNOWLEDGE, "at", (("thing", "box"), ("place", "p2"))),
        (ADD_KNOWLEDGE, "free", (("place", "p2"),)),
        (ADD_KNOWLEDGE, "at", (("thing", "box"), ("place", "p1"))),
    ]
    assert all(isinstance(update, FactUpdate) for update in undo(updates))


def test_sensed_predicates_are_not_written(turtlebot):
    domain, labels = turtlebot
    updates = effect_updates(
        operator_details(domain, "goto_waypoint"), GOTO, labels.__getitem__, sensed={"visited"}, when="end"
    )
    assert [item.attribute_name for _, item in updates] == ["robot_at"]


def test_unknown_predicate_and_wrong_arity_name_the_action(turtlebot):
    domain, labels = turtlebot
    goto = operator_details(domain, "goto_waypoint")
    with pytest.raises(
        ValueError, match="action 'goto_waypoint': effect on 'robot_at', which is not a predicate"
    ):
        effect_updates(goto, GOTO, {}.__getitem__)
    with pytest.raises(
        ValueError, match=r"\(robot_at kenny wp0\) has 2 argument\(s\), the predicate declares 1 \(wp\)"
    ):
        effect_updates(goto, GOTO, {"robot_at": ["wp"]}.get)
    with pytest.raises(ValueError, match="'start' or 'end', not 'all'"):
        effect_updates(goto, GOTO, labels.__getitem__, when="all")
