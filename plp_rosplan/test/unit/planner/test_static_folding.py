"""Static functions folded into the model before the engines are chosen: ROSPlan users' roadmaps
(a function given for connected waypoints only, read in durations and costs) and static comparisons
inside an ``or`` are planned, and each plan is valid on the problem as the user wrote it."""

from pathlib import Path

import pytest

from plp_rosplan.pddl.model import (
    And,
    Atom,
    Comparison,
    Exists,
    Forall,
    FunctionTerm,
    Imply,
    Not,
    Number,
    Or,
    Timed,
    UnaryMinus,
    Variable,
)
from plp_rosplan.pddl.reader import read_domain, read_domain_file, read_problem, read_problem_file
from plp_rosplan.planner import static_folding
from plp_rosplan.planner.fleet_split import FLEET_ROUTE
from plp_rosplan.planner.portfolio import SCHEDULED_ROUTE, solve
from plp_rosplan.planner.static_folding import fold_statics
from plp_rosplan.plans.plan_lines import read_plan_lines

CORPUS = Path(__file__).resolve().parents[2] / "fixtures" / "planning_corpus"


# ---------------------------------------------------------------- an independent replay of a plan


class InvalidPlan(AssertionError):
    pass


def _args(terms, bindings):
    return tuple(bindings[t.name] if isinstance(t, Variable) else t.name for t in terms)


def _number(expression, bindings, values):
    if isinstance(expression, Number):
        return expression.value
    if isinstance(expression, FunctionTerm):
        key = (expression.name, _args(expression.args, bindings))
        if key not in values:
            raise InvalidPlan(f"reads the undefined value ({' '.join((key[0], *key[1]))})")
        return values[key]
    if isinstance(expression, UnaryMinus):
        return -_number(expression.operand, bindings, values)
    lhs, rhs = _number(expression.lhs, bindings, values), _number(expression.rhs, bindings, values)
    return {"+": lhs + rhs, "-": lhs - rhs, "*": lhs * rhs, "/": lhs / rhs}[expression.op]


def _holds(formula, bindings, facts, values):
    if isinstance(formula, Atom):
        return (formula.predicate, _args(formula.args, bindings)) in facts
    if isinstance(formula, Not):
        return not _holds(formula.operand, bindings, facts, values)
    if isinstance(formula, And):
        return all(_holds(f, bindings, facts, values) for f in formula.operands)
    if isinstance(formula, Or):
        return any(_holds(f, bindings, facts, values) for f in formula.operands)
    if isinstance(formula, Imply):
        return not _holds(formula.antecedent, bindings, facts, values) or _holds(
            formula.consequent, bindings, facts, values
        )
    if isinstance(formula, Comparison):
        lhs, rhs = _number(formula.lhs, bindings, values), _number(formula.rhs, bindings, values)
        return {">": lhs > rhs, ">=": lhs >= rhs, "<": lhs < rhs, "<=": lhs <= rhs, "=": lhs == rhs}[
            formula.op
        ]
    raise NotImplementedError(type(formula).__name__)


def _conjuncts(item):
    if item is None:
        return []
    return (
        [part for operand in item.operands for part in _conjuncts(operand)]
        if isinstance(item, And)
        else [item]
    )


def _timed(item, when):
    return [part.formula for part in _conjuncts(item) if isinstance(part, Timed) and part.when == when]


def replay(domain_path: Path, problem_path: Path, plan_text: str) -> None:
    """Raises ``InvalidPlan`` unless the POPF plan is valid on the problem as written: every value an
    action reads is defined, durations are the domain's, conditions hold at start, throughout and at
    end, and the goal holds after the last action."""
    domain = read_domain_file(str(domain_path))
    problem = read_problem_file(str(problem_path), domain)
    facts = {(f.atom.predicate, _args(f.atom.args, {})) for f in problem.facts if not f.negative}
    values = {(f.term.name, _args(f.term.args, {})): f.value for f in problem.functions}
    events = []
    for index, line in enumerate(read_plan_lines(plan_text)):
        action = domain.action(line.name)
        if action is None:
            raise InvalidPlan(f"unknown action {line.name}")
        bindings = dict(zip((p.name for p in action.params), line.arguments))
        duration = _number(action.duration.rhs, bindings, values)
        if abs(duration - line.duration) > 1e-3:
            raise InvalidPlan(f"{line.name} {line.arguments} lasts {duration}, not {line.duration}")
        events.append((line.dispatch_time, 1, index, "start", action, bindings))
        events.append((line.dispatch_time + line.duration, 0, index, "end", action, bindings))
    running = {}
    for _, _, index, when, action, bindings in sorted(events, key=lambda e: e[:3]):
        for condition in _timed(action.condition, when):
            if not _holds(condition, bindings, facts, values):
                raise InvalidPlan(f"at {when} of {action.name} {bindings}: {condition} does not hold")
        effects = _timed(action.effect, when)
        changes = {}
        for effect in effects:
            if hasattr(effect, "op"):
                key = (effect.target.name, _args(effect.target.args, bindings))
                amount = _number(effect.value, bindings, values)
                old = (
                    values.get(key, 0.0)
                    if effect.op == "assign"
                    else _number(effect.target, bindings, values)
                )
                changes[key] = {"assign": amount, "increase": old + amount, "decrease": old - amount}[
                    effect.op
                ]
        facts -= {
            (e.operand.predicate, _args(e.operand.args, bindings)) for e in effects if isinstance(e, Not)
        }
        facts |= {(e.predicate, _args(e.args, bindings)) for e in effects if isinstance(e, Atom)}
        values.update(changes)
        if when == "start":
            running[index] = (action, bindings)
        else:
            del running[index]
        for other, other_bindings in running.values():
            for condition in _timed(other.condition, "all"):
                if not _holds(condition, other_bindings, facts, values):
                    raise InvalidPlan(f"over all of {other.name} {other_bindings}: {condition} does not hold")
    if not _holds(problem.goal, {}, facts, values):
        raise InvalidPlan("the goal does not hold at the end")


def pair(name):
    return CORPUS / name / "domain.pddl", CORPUS / name / "problem.pddl"


def test_the_replay_rejects_a_move_between_waypoints_without_a_distance():
    domain, problem = pair("travel_time")
    with pytest.raises(InvalidPlan, match=r"undefined value \(travel_time dock lab\)"):
        replay(domain, problem, "0.000: (move r1 dock lab)  [4.000]\n")


# ---------------------------------------------------------------- users' constructs, planned


@pytest.mark.parametrize(
    ("name", "engine", "route", "rewrites"),
    [
        (
            "travel_time",  # two robots, three rooms to patrol: shared among them
            "fast-downward-scheduled",
            FLEET_ROUTE,
            ["travel_time is given for some argument tuples only: move cannot apply where it is undefined"],
        ),
        (
            "static_or",
            "fast-downward-scheduled",
            SCHEDULED_ROUTE,
            [
                "static comparisons folded into static predicates: pass_door_static "
                "(>= (door_width ?from ?to) (robot_width ?r))",
                "dropped functions no action, goal or metric uses: door_width, robot_width",
            ],
        ),
        (
            "roadmap_distance",
            "fast-downward-scheduled",
            SCHEDULED_ROUTE,
            [
                "distance is given for some argument tuples only: goto_waypoint cannot apply where it is "
                "undefined (defined_distance)",
                "dropped functions no action, goal or metric uses: charge",
            ],
        ),
    ],
)
def test_users_static_functions_are_planned_and_the_plan_is_valid_as_written(name, engine, route, rewrites):
    domain, problem = pair(name)
    result = solve(str(domain), str(problem), 30.0, 0.3)
    assert result.found, result.describe()
    assert (result.planner, result.route) == (engine, route), result.describe()
    preprocessed = next(note for note in result.notes if note.startswith("preprocessed: "))
    assert all(rewrite in preprocessed for rewrite in rewrites), preprocessed
    replay(domain, problem, result.plan)


def test_a_static_comparison_in_an_or_with_every_value_given_goes_to_the_classical_route(tmp_path):
    # Fast Downward's translator refuses the numeric comparison inside the or until it is folded
    domain, problem = pair("static_or")
    rooms = ("lobby", "corridor", "kitchen", "office")
    text = problem.read_text()
    missing = [
        f"(= (door_width {a} {b}) 0)" for a in rooms for b in rooms if f"(door_width {a} {b})" not in text
    ]
    full = tmp_path / "problem.pddl"
    full.write_text(
        text.replace("(= (robot_width tiago) 0.6)", "(= (robot_width tiago) 0.6) " + " ".join(missing))
    )
    result = solve(str(domain), str(full), 30.0, 0.3)
    assert (result.planner, result.route) == ("fast-downward-scheduled", SCHEDULED_ROUTE), result.describe()
    assert not any("given for some argument tuples only" in note for note in result.notes)
    replay(domain, full, result.plan)


def test_the_cheapest_roadmap_tour_is_found_and_its_cost_given_in_the_users_units():
    # Fast Downward's costs are made integers (2.5 -> 25); the cost reported is the problem's own
    domain, problem = pair("roadmap_distance")
    result = solve(str(domain), str(problem), 30.0, 0.3)
    assert result.quality.startswith("cost 25;"), result.quality  # wp1-wp3 and back, then wp4-wp5


# ---------------------------------------------------------------- the rewrites


DOMAIN = """(define (domain roads) (:requirements :typing :fluents)
  (:types place)
  (:predicates (at ?p - place) (open))
  (:functions (length ?a ?b - place) (unused ?a - place) (written) (limit))
  (:action drive :parameters (?a ?b - place)
    :precondition (and (at ?a) (or (open) (<= (length ?a ?b) (limit))))
    :effect (and (not (at ?a)) (at ?b) (increase (written) (length ?a ?b)))))
"""
PROBLEM = """(define (problem p) (:domain roads) (:objects x y z - place)
  (:init (at x) (= (length x y) 3) (= (length y z) 9) (= (unused x) 1) (= (written) 0) (= (limit) 5))
  (:goal (at z)))
"""


def folded(domain_text=DOMAIN, problem_text=PROBLEM):
    domain = read_domain(domain_text, "d.pddl")
    return fold_statics(domain, read_problem(problem_text, "p.pddl", domain))


def true_facts(result, predicate):
    return {tuple(a.name for a in f.atom.args) for f in result.problem.facts if f.atom.predicate == predicate}


def test_a_function_nothing_uses_is_dropped_with_its_values_and_a_written_one_kept():
    result = folded()
    assert [f.name for f in result.domain.functions] == ["length", "written"]
    assert {f.term.name for f in result.problem.functions} == {"length", "written"}
    assert "dropped functions no action, goal or metric uses: unused, limit" in result.notes


def test_an_action_cannot_apply_where_a_static_value_is_undefined():
    result = folded()
    drive = result.domain.action("drive")
    assert Atom("defined_length", (Variable("?a"), Variable("?b"))) in drive.condition.operands
    assert true_facts(result, "defined_length") == {("x", "y"), ("y", "z")}


def test_missing_values_still_read_are_filled_with_one_the_function_has():
    result = folded()
    lengths = {
        tuple(a.name for a in f.term.args): f.value
        for f in result.problem.functions
        if f.term.name == "length"
    }
    assert len(lengths) == 9
    assert lengths[("x", "y")] == 3 and lengths[("y", "z")] == 9
    assert {v for k, v in lengths.items() if k not in {("x", "y"), ("y", "z")}} == {3}


def test_a_static_comparison_in_an_or_becomes_a_static_predicate_false_where_undefined():
    result = folded()
    drive = result.domain.action("drive")
    disjunction = next(c for c in drive.condition.operands if isinstance(c, Or))
    assert disjunction.operands[1] == Atom("drive_static", (Variable("?a"), Variable("?b")))
    assert true_facts(result, "drive_static") == {("x", "y")}  # 9 > 5; the others undefined
    assert result.domain.predicate("drive_static").params[0].type == "place"


def test_a_model_without_static_functions_is_left_as_it_is():
    domain_text = DOMAIN.replace("(unused ?a - place) (written) (limit)", "(written)").replace(
        "(or (open) (<= (length ?a ?b) (limit)))", "(open)"
    )
    lengths = " ".join(f"(= (length {a} {b}) 1)" for a in "xy" for b in "xy")
    problem_text = (
        f"(define (problem p) (:domain roads) (:objects x y - place) (:init (at x) {lengths} (= (written) 0))"
        " (:goal (at y)))"
    )
    domain = read_domain(domain_text, "d.pddl")
    problem = read_problem(problem_text, "p.pddl", domain)
    result = fold_statics(domain, problem)
    assert result.notes == () and result.domain is domain and result.problem is problem


def test_a_partial_function_read_under_a_quantifier_is_left_as_written():
    domain_text = DOMAIN.replace(
        "(or (open) (<= (length ?a ?b) (limit)))", "(forall (?c - place) (<= (length ?a ?c) (limit)))"
    )
    result = folded(domain_text)
    assert (
        "length is given for some argument tuples only and read under a quantifier in drive; left as written"
        in result.notes
    )
    assert result.domain.predicate("defined_length") is None
    forall = next(c for c in result.domain.action("drive").condition.operands if isinstance(c, Forall))
    assert isinstance(forall.body, Comparison)


def test_a_total_static_comparison_under_a_quantifier_is_folded_over_its_variables():
    domain_text = DOMAIN.replace(
        "(or (open) (<= (length ?a ?b) (limit)))", "(exists (?c - place) (<= (unused ?c) (limit)))"
    )
    problem_text = PROBLEM.replace("(= (unused x) 1)", "(= (unused x) 1) (= (unused y) 7) (= (unused z) 2)")
    result = folded(domain_text, problem_text)
    exists = next(c for c in result.domain.action("drive").condition.operands if isinstance(c, Exists))
    assert exists.body == Atom("drive_static", (Variable("?c"),))
    assert true_facts(result, "drive_static") == {("x",), ("z",)}


def test_beyond_the_tuple_bound_the_function_is_left_as_written(monkeypatch):
    monkeypatch.setattr(static_folding, "MAX_TUPLES", 4)
    result = folded()
    assert "length: more than 4 argument tuples; left as written" in result.notes
    assert result.domain.predicate("defined_length") is None
    assert any(
        isinstance(c, Or) and isinstance(c.operands[1], Comparison)
        for c in result.domain.action("drive").condition.operands
    )


def test_a_durative_action_is_guarded_at_its_start():
    domain, problem = pair("travel_time")
    parsed = read_domain_file(str(domain))
    result = fold_statics(parsed, read_problem_file(str(problem), parsed))
    move = result.domain.action("move")
    guard = Timed("start", Atom("defined_travel_time", (Variable("?from"), Variable("?to"))))
    assert guard in move.condition.operands
    assert ("dock", "hall") in true_facts(result, "defined_travel_time")
    assert ("dock", "lab") not in true_facts(result, "defined_travel_time")
