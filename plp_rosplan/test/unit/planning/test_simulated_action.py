import random

import pytest

from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE
from plp_rosplan.pddl.details import operator_details
from plp_rosplan.pddl.reader import read_domain_file
from plp_rosplan.planning.simulated_action import MalformedDispatch, SimulatedBehaviour
from plp_rosplan.plans.plan_model import PlanAction


def behaviour(pddl_dir, name, **kwargs):
    domain = read_domain_file(str(pddl_dir / "turtlebot" / "domain.pddl"))
    labels = {p.name: [q.name.lstrip("?") for q in p.params] for p in domain.predicates}
    return SimulatedBehaviour(operator_details(domain, name), labels.__getitem__, **kwargs)


GOTO = PlanAction(3, "goto_waypoint", (("v", "kenny"), ("from", "wp0"), ("to", "wp1")), 1.0, 2.0)


def readable(updates):
    return [(kind, item.attribute_name, item.values) for kind, item in updates]


def test_start_and_end_effects_of_a_dispatched_action(pddl_dir):
    goto = behaviour(pddl_dir, "goto_waypoint")
    bindings = goto.bindings(GOTO)
    assert readable(goto.start_effects(bindings)) == [
        (REMOVE_KNOWLEDGE, "robot_at", (("v", "kenny"), ("wp", "wp0")))
    ]
    assert readable(goto.end_effects(bindings)) == [
        (ADD_KNOWLEDGE, "visited", (("wp", "wp1"),)),
        (ADD_KNOWLEDGE, "robot_at", (("v", "kenny"), ("wp", "wp1"))),
    ]


def test_missing_parameter_is_reported(pddl_dir):
    goto = behaviour(pddl_dir, "goto_waypoint")
    with pytest.raises(MalformedDispatch, match=r"no value for parameter.*to"):
        goto.bindings(PlanAction(3, "goto_waypoint", (("v", "kenny"), ("from", "wp0"))))


def test_seeded_outcomes_repeat_and_follow_the_probability(pddl_dir):
    draws = [behaviour(pddl_dir, "dock", probability=0.7, seed=4) for _ in range(2)]
    first, second = ([b.succeeds() for _ in range(200)] for b in draws)
    assert first == second
    assert 110 < sum(first) < 170
    assert behaviour(pddl_dir, "dock").duration(3.0) == 3.0
    assert behaviour(pddl_dir, "dock", duration=0.5).duration(3.0) == 0.5


def test_a_negative_duration_sample_is_clamped_to_zero(pddl_dir):
    seed = 5
    assert random.Random(seed).gauss(0.0, 1.0) < 0.0  # the first sample of this seed is negative
    assert behaviour(pddl_dir, "dock", duration=0.0, duration_stddev=1.0, seed=seed).duration(3.0) == 0.0


def test_sensed_predicates_are_not_written(pddl_dir):
    goto = behaviour(pddl_dir, "goto_waypoint", sensed={"visited"})
    assert [item.attribute_name for _, item in goto.end_effects(goto.bindings(GOTO))] == ["robot_at"]
