"""ROSPlan's operator-details split (conditions and effects by time) and grounding."""

from plp_rosplan.pddl.details import FormulaRef, grounded, operator_details
from plp_rosplan.pddl.model import Atom, Constant, Imply, Or, Timed, Variable
from plp_rosplan.pddl.reader import read_domain_file
from plp_rosplan.pddl.rosplan_formulas import (
    ASSIGN,
    CONSTANT,
    DECREASE,
    DURATION,
    FUNCTION,
    GREATEREQ,
    INCREASE,
    LESS,
    MUL,
    OPERATOR,
    SCALE_UP,
    SPECIAL,
    UMINUS,
    ExprToken,
)

F = FormulaRef


def test_goto_waypoint_is_the_worked_example(fixture_path):
    details = operator_details(read_domain_file(fixture_path("turtlebot/domain.pddl")), "goto_waypoint")
    assert details.formula == F("goto_waypoint", (("v", "robot"), ("from", "waypoint"), ("to", "waypoint")))
    assert details.at_start_simple_condition == (
        F("robot_at", (("v", "robot"), ("from", "waypoint"))),
        F("localised", (("v", "robot"),)),
    )
    assert details.over_all_simple_condition == (F("undocked", (("v", "robot"),)),)
    assert details.at_start_del_effects == (F("robot_at", (("v", "robot"), ("from", "waypoint"))),)
    assert details.at_end_add_effects == (
        F("visited", (("to", "waypoint"),)),
        F("robot_at", (("v", "robot"), ("to", "waypoint"))),
    )
    empty = [
        "at_start_add_effects",
        "at_end_del_effects",
        "at_start_assign_effects",
        "at_end_assign_effects",
        "at_end_simple_condition",
        "at_start_neg_condition",
        "over_all_neg_condition",
        "at_end_neg_condition",
        "at_start_comparison",
        "at_end_comparison",
        "over_all_comparison",
        "unlisted_conditions",
        "unlisted_effects",
    ]
    assert {name: getattr(details, name) for name in empty} == {name: () for name in empty}
    assert details.durative


def test_classical_actions_are_all_at_start(fixture_path):
    domain = read_domain_file(fixture_path("amazon/domain.pddl"))
    details = operator_details(domain, "load-truck")
    assert details.formula == F("load-truck", (("item", "item"), ("truck", "truck"), ("loc", "place")))
    assert details.at_start_simple_condition == (
        F("at", (("truck", "truck"), ("loc", "place"))),
        F("at", (("item", "item"), ("loc", "place"))),
    )
    assert details.at_start_del_effects == (F("at", (("item", "item"), ("loc", "place"))),)
    assert details.at_start_add_effects == (F("in", (("item", "item"), ("truck", "truck"))),)
    assert details.at_end_add_effects == details.at_end_del_effects == details.over_all_simple_condition == ()
    assert not details.durative


def test_lookup_is_exact(fixture_path):
    domain = read_domain_file(fixture_path("amazon/domain.pddl"))
    assert operator_details(domain, "Load-Truck") is None
    assert operator_details(domain, "nothing") is None


def test_rich_lists_and_unlisted_parts(fixture_path):
    domain = read_domain_file(fixture_path("rich/domain.pddl"))
    move = operator_details(domain, "move")
    # (not (= ?from ?to)) is listed as ROSPlan lists it: a negative condition named "=".
    assert move.at_start_neg_condition == (
        F("charging", (("r", "robot"),)),
        F("=", (("from", "place"), ("to", "place"))),
    )
    (cmp,) = move.at_start_comparison
    energy = ExprToken(FUNCTION, function=F("energy", (("r", "robot"),)))
    distance = ExprToken(FUNCTION, function=F("distance", (("from", "place"), ("to", "place"))))
    assert cmp.comparison_type == GREATEREQ and cmp.lhs == (energy,)
    assert cmp.rhs == (ExprToken(OPERATOR, op=MUL), ExprToken(CONSTANT, constant=2.0), distance)
    assert not cmp.grounded
    assert [(a.assign_type, a.lhs.name, a.rhs) for a in move.at_start_assign_effects] == [
        (DECREASE, "energy", (distance,)),
        (INCREASE, "total-cost", (ExprToken(CONSTANT, constant=1.0),)),
    ]
    assert isinstance(move.unlisted_conditions[0], Or)
    assert isinstance(move.unlisted_conditions[1], Imply) and len(move.unlisted_conditions) == 2
    assert len(move.unlisted_effects) == 2  # when, forall
    check = operator_details(domain, "check")
    assert check.at_start_comparison[0].comparison_type == LESS
    assert check.at_start_comparison[0].lhs == (
        ExprToken(OPERATOR, op=UMINUS),
        ExprToken(FUNCTION, function=F("energy", (("r", "robot"),))),
    )
    assert [a.assign_type for a in check.at_start_assign_effects] == [SCALE_UP, 4, ASSIGN]
    charge = operator_details(domain, "charge")
    assert charge.at_start_simple_condition == (F("at", (("r", "robot"), ("base", "place"))),)
    assert charge.over_all_simple_condition == (F("charging", (("r", "robot"),)),)
    assert charge.at_end_neg_condition == (F("free", (("right", "gripper"),)),)
    assert [
        c.comparison_type
        for c in charge.at_start_comparison + charge.over_all_comparison + charge.at_end_comparison
    ] == [LESS, 3, 0]
    assert charge.at_start_del_effects == (F("free", (("right", "gripper"),)),)
    assert charge.at_end_assign_effects[0].rhs == (ExprToken(SPECIAL, special_type=DURATION),)
    assert [a.lhs.name for a in charge.at_start_assign_effects] == ["total-cost"]
    assert charge.unlisted_effects[0].op == "increase"  # the continuous effect


def test_grounded_binds_parameters_and_keeps_constants(fixture_path):
    domain = read_domain_file(fixture_path("rich/domain.pddl"))
    ground = grounded(operator_details(domain, "charge"), {"r": "r1"})
    assert ground.formula == F("charge", (("r", "r1"),))
    assert ground.at_start_simple_condition == (F("at", (("r", "r1"), ("base", "base"))),)
    assert ground.at_start_comparison[0].lhs[0].function == F("energy", (("r", "r1"),))
    assert ground.at_start_comparison[0].grounded
    assert ground.condition.operands[0] == Timed("start", Atom("at", (Constant("r1"), Constant("base"))))
    move = grounded(operator_details(domain, "move"), {"r": "r1", "from": "hall"})
    assert move.at_start_del_effects == (F("at", (("r", "r1"), ("from", "hall"))),)
    assert move.at_start_add_effects == (F("at", (("r", "r1"), ("to", ""))),)  # unbound
    forall = move.unlisted_effects[1]
    assert forall.effect.condition == Atom("free", (Variable("?g"),))  # quantified stays


def test_grounding_details_without_terms_treats_non_parameters_as_constants():
    from plp_rosplan.pddl.details import OperatorDetails

    details = OperatorDetails(
        formula=F("a", (("x", "t"),)), at_start_simple_condition=(F("p", (("x", "t"), ("home", "place"))),)
    )
    assert grounded(details, {"x": "o"}).at_start_simple_condition == (
        F("p", (("x", "o"), ("home", "home"))),
    )


def test_a_ppddl_action_lists_each_outcome_with_its_probability():
    from pathlib import Path

    doors = Path(__file__).resolve().parents[2] / "fixtures" / "planning_corpus" / "ppddl_doors"
    domain = read_domain_file(str(doors / "domain.ppddl"))
    details = operator_details(domain, "goto_waypoint")
    keys = (("r", "robot"), ("from", "waypoint"), ("to", "waypoint"), ("d", "door"))
    assert details.at_start_del_effects == (F("robot_at", (keys[0], keys[1])),)
    assert details.at_start_add_effects == ()  # no outcome is certain
    first, second = details.probabilistic_effects
    assert first.probability == (ExprToken(CONSTANT, 0.9),)
    assert first.add_effects == (F("robot_at", (keys[0], keys[2])), F("visited", (keys[2],)))
    assert [a.lhs.name for a in first.assign_effects] == ["reward"]
    assert second.probability == (ExprToken(CONSTANT, 0.1),)
    assert second.add_effects == (F("robot_at", (keys[0], keys[1])),)
    assert second.del_effects == (F("battery_ok", (keys[0],)),)
    assert details.unlisted_effects == ()
    ground = grounded(details, {"r": "kenny", "from": "wp0", "to": "wp1", "d": "d01"})
    assert ground.probabilistic_effects[0].add_effects[1] == F("visited", (("to", "wp1"),))
