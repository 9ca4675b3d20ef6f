"""PO mode: the knowledge translation, typed grounding and the assumptions file."""

import json

import pytest
from compiler_support import compile_plps, execution, parts

from plp_rosplan.compiler.assumption_file import (
    AssumptionFileError,
    Strength,
    parse_assumptions,
    read_assumptions,
    write_assumptions,
)
from plp_rosplan.compiler.compilation import write_outputs
from plp_rosplan.compiler.options import Mode
from plp_rosplan.compiler.po_problem import ProblemError, po_problem
from plp_rosplan.pddl.model import And, Atom, Constant, InitFact, Problem, TypedName
from plp_rosplan.pddl.reader import read_domain_file, read_problem_file
from plp_rosplan.pddl.writer import formula, write_domain
from plp_rosplan.plp.conditions import (
    ConditionalEffect,
    ForallEffect,
    NotCondition,
    NotEffect,
    OrCondition,
    PredicateCondition,
    PredicateEffect,
    QuantifiedVariable,
)
from plp_rosplan.plp.plp_model import AchievePLP, ConditionObservation, ObservePLP

PO = {"mode": Mode.PO}


def walk(**fields) -> AchievePLP:
    return AchievePLP(
        name="walk",
        execution_parameters=execution("from", "to", type_name="room"),
        preconditions=(
            PredicateCondition("at", ("from",)),
            NotCondition(PredicateCondition("blocked", ("to",))),
        ),
        achievement_goal=PredicateCondition("at", ("to",)),
        **fields,
    )


def look() -> ObservePLP:
    return ObservePLP(
        name="look",
        execution_parameters=execution("room", type_name="room"),
        observation_goal=ConditionObservation(PredicateCondition("blocked", ("room",)), "blocked_state"),
    )


def test_every_world_predicate_has_declared_knowledge_predicates():
    compiled = compile_plps(walk(), look(), **PO)
    names = [p.name for p in compiled.domain.predicates]
    for predicate in ("at", "blocked"):
        assert {predicate, f"know_{predicate}", f"know_not_{predicate}"} <= set(names)
    assert "know_kv_blocked_state" not in names and "know_idle_walk" not in names
    for declared in compiled.domain.predicates:
        if declared.name.startswith("know_not_"):
            world = compiled.domain.predicate(declared.name[len("know_not_") :])
            assert world.params == declared.params


def test_preconditions_must_be_known():
    conditions = parts(compile_plps(walk(), **PO), "walk")[0]
    assert conditions[:4] == [
        "(at start (at ?from))",
        "(at start (know_at ?from))",
        "(at start (not (blocked ?to)))",
        "(at start (know_not_blocked ?to))",
    ]


def test_knowledge_of_a_disjunction_under_not_swaps_by_de_morgan():
    pre = (NotCondition(OrCondition((PredicateCondition("a", ()), PredicateCondition("b", ())))),)
    compiled = compile_plps(AchievePLP(name="x", preconditions=pre), **PO)
    assert "(at start (and (know_not_a) (know_not_b)))" in parts(compiled, "x")[0]


def test_effects_make_themselves_known_and_cancel_the_opposite_knowledge():
    plp = walk(side_effects=(NotEffect(PredicateEffect("at", ("from",))),))
    effects = parts(compile_plps(plp, **PO), "walk")[1]
    assert effects[2:8] == [
        "(at end (at ?to))",
        "(at end (know_at ?to))",
        "(at end (not (know_not_at ?to)))",
        "(at end (not (at ?from)))",
        "(at end (know_not_at ?from))",
        "(at end (not (know_at ?from)))",
    ]


def test_forall_effects_put_knowledge_inside_the_forall_and_never_exists_in_effects():
    y = QuantifiedVariable("y", "room")
    plp = walk(side_effects=(ForallEffect((y,), PredicateEffect("seen", ("y",))),))
    compiled = compile_plps(plp, **PO)
    effects = parts(compiled, "walk")[1]
    assert (
        "(forall (?y - room) (at end (and (seen ?y) (know_seen ?y) (not (know_not_seen ?y)))))"
    ) in effects
    assert not any("exists" in e for e in effects)


def test_conditional_effects_keep_the_world_effect_and_add_support_and_cancellation():
    plp = walk(
        side_effects=(
            ConditionalEffect(PredicateCondition("lit", ("to",)), PredicateEffect("seen", ("to",))),
        )
    )
    effects = parts(compile_plps(plp, **PO), "walk")[1]
    assert "(when (at end (lit ?to)) (at end (seen ?to)))" in effects
    assert (
        "(when (at end (know_lit ?to)) (at end (and (know_seen ?to) (not (know_not_seen ?to)))))"
    ) in effects
    assert "(when (at end (not (know_not_lit ?to))) (at end (not (know_not_seen ?to))))" in effects


def test_sensing_reveals_the_assumed_value_of_the_sensed_literal():
    effects = parts(compile_plps(look(), **PO), "look")[1]
    assert (
        "(when (at end (blocked ?room)) (at end (and (know_blocked ?room) (not (know_not_blocked ?room)))))"
    ) in effects
    assert (
        "(when (at end (not (blocked ?room))) (at end (and (know_not_blocked ?room) "
        "(not (know_blocked ?room)))))"
    ) in effects
    assert "(at end (kv_blocked_state ?room))" in effects


def test_the_knowledge_domain_declares_everything_it_uses(tmp_path):
    y = QuantifiedVariable("y", "room")
    plp = walk(
        side_effects=(
            ConditionalEffect(
                PredicateCondition("lit", ("to",)), ForallEffect((y,), PredicateEffect("seen", ("y",)))
            ),
        )
    )
    compiled = compile_plps(plp, look(), **PO)
    path = tmp_path / "domain.pddl"
    path.write_text(write_domain(compiled.domain))
    read_domain_file(str(path))  # raises on any undeclared predicate


def problem(objects, facts, goal=None) -> Problem:
    return Problem(
        "task",
        "plp_domain",
        [TypedName(n, t) for n, t in objects],
        [InitFact(Atom(p, tuple(Constant(a) for a in args)), negative) for p, args, negative in facts],
        goal=goal,
    )


def test_grounding_covers_every_typed_tuple_once():
    connected = AchievePLP(
        name="go",
        execution_parameters=execution("a", "b", "d"),
        preconditions=(PredicateCondition("connected", ("a", "b", "d")),),
    )
    compiled = compile_plps(connected, **PO)
    objects = [("rooma", "object"), ("roomb", "object"), ("door1", "object")]
    _, assumptions = po_problem(compiled.domain, list(compiled.schemas), problem(objects, []))
    atoms = [a.args for a in assumptions.assumptions if a.predicate == "connected"]
    assert len(atoms) == 27 == len(set(atoms))
    assert ("rooma", "door1", "door1") in atoms


def test_grounding_respects_types():
    compiled = compile_plps(walk(), **PO)
    objects = [("r1", "room"), ("r2", "room"), ("cup", "thing")]
    _, assumptions = po_problem(compiled.domain, list(compiled.schemas), problem(objects, []))
    assert sorted(a.args for a in assumptions.assumptions if a.predicate == "at") == [("r1",), ("r2",)]


def test_assumption_policy_closed_world_unless_sensed_and_stated_facts_are_known():
    compiled = compile_plps(walk(), look(), **PO)
    objects = [("r1", "room"), ("r2", "room")]
    stated = [("at", ("r1",), False), ("blocked", ("r1",), True)]
    goal = And((Atom("at", (Constant("r2"),)),))
    knowledge, assumptions = po_problem(
        compiled.domain, list(compiled.schemas), problem(objects, stated, goal)
    )
    by_atom = {(a.predicate, a.args): (a.value, a.strength) for a in assumptions.assumptions}
    assert by_atom[("at", ("r2",))] == (False, Strength.STRONG)
    # sensed, never changed, needed false by walk's precondition: optimistic, not known
    assert by_atom[("blocked", ("r2",))] == (False, Strength.WEAKNC)
    init = [formula(f.atom) if not f.negative else f"(not {formula(f.atom)})" for f in knowledge.facts]
    assert init[:3] == ["(at r1)", "(know_at r1)", "(know_not_blocked r1)"]
    assert "(know_not_at r2)" in init and "(blocked r2)" not in init
    assert not any(f.negative for f in knowledge.facts)
    assert formula(knowledge.goal) == "(and (at r2) (know_at r2))"


def test_sensed_facts_the_actions_need_true_are_assumed_true_and_must_be_sensed():
    need_lit = AchievePLP(
        name="read",
        execution_parameters=execution("room", type_name="room"),
        preconditions=(PredicateCondition("lit", ("room",)),),
    )
    sense = ObservePLP(
        name="look",
        execution_parameters=execution("room", type_name="room"),
        observation_goal=ConditionObservation(PredicateCondition("lit", ("room",)), "light"),
    )
    compiled = compile_plps(need_lit, sense, **PO)
    knowledge, assumptions = po_problem(
        compiled.domain, list(compiled.schemas), problem([("r1", "room")], [])
    )
    assert [(a.args, a.value, a.strength) for a in assumptions.assumptions if a.predicate == "lit"] == [
        (("r1",), True, Strength.WEAKNC)
    ]
    init = {formula(f.atom) for f in knowledge.facts}
    assert "(lit r1)" in init and "(know_lit r1)" not in init


def test_assume_overrides_the_policy_and_unknown_predicates_are_refused():
    compiled = compile_plps(walk(), **PO)
    _, assumptions = po_problem(
        compiled.domain, list(compiled.schemas), problem([("r1", "room")], []), {"at": True}
    )
    assert assumptions.assumption("at", ("r1",)).value is True
    assert assumptions.policy("at").reason == "set by --assume"
    with pytest.raises(ProblemError, match="--assume names no world predicate of the domain: nope"):
        po_problem(compiled.domain, list(compiled.schemas), problem([], []), {"nope": True})


def test_the_users_problem_is_translated_beside_it_and_never_overwritten(tmp_path, coffee):
    compiled = compile_plps(walk(), look(), **PO)
    user = tmp_path / "mine.pddl"
    user.write_text(
        "(define (problem mine) (:domain plp_domain) (:objects r1 r2 - room)\n"
        " (:init (at r1) (not (blocked r2))) (:goal (and (at r2))))\n"
    )
    before = user.read_text()
    out = tmp_path / "out"
    written = write_outputs(compiled, out, read_problem_file(str(user), compiled.domain))
    assert user.read_text() == before
    assert sorted(p.name for p in written) == [
        "assumptions.json",
        "domain.pddl",
        "problem.pddl",
        "problem_template.pddl",
    ]
    text = (out / "problem.pddl").read_text()
    assert "(know_not_blocked r2)" in text and "(not " not in text
    assert read_assumptions(out / "assumptions.json").problem == "mine"


def test_assumptions_file_round_trips_and_is_sorted_json():
    compiled = compile_plps(walk(), look(), **PO)
    _, assumptions = po_problem(
        compiled.domain, list(compiled.schemas), problem([("r1", "room"), ("r2", "room")], [])
    )
    text = write_assumptions(assumptions)
    assert parse_assumptions(text) == assumptions
    document = json.loads(text)
    assert document["format"] == "plp_rosplan-assumptions/1"
    assert list(document) == sorted(document)
    assert str(assumptions.assumptions[0]) == "(at r1) F STRONG"


@pytest.mark.parametrize(
    "text, message",
    [
        ("{", "<assumptions>:1: not JSON"),
        ('{"format": "other"}', "not an assumptions file"),
        (
            '{"format": "plp_rosplan-assumptions/1", "domain": "d", "problem": "p", "predicates": [],'
            ' "assumptions": [{"predicate": "at", "args": ["r1"], "value": "yes", "strength": "WEAK"}]}',
            "assumptions[0]: 'value' must be a bool",
        ),
        (
            '{"format": "plp_rosplan-assumptions/1", "domain": "d", "problem": "p", "predicates": [],'
            ' "assumptions": [{"predicate": "at", "args": ["r1"], "value": true, "strength": "SURE"}]}',
            "strength 'SURE' is not one of STRONG, WEAK, WEAKNC",
        ),
    ],
)
def test_bad_assumptions_files_say_what_is_wrong(text, message):
    with pytest.raises(AssumptionFileError, match=message.replace("[", r"\[").replace("]", r"\]")):
        parse_assumptions(text)
