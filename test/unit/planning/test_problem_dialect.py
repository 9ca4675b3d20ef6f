"""The PDDL dialect ROSPlan reads (README, "PDDL the knowledge base reads"): for each construct, a
fixture of test/fixtures/pddl/dialect/, the KB's answers to it, and the problem generated from the
KB, which our reader and unified-planning's must both read."""

from pathlib import Path

import pytest
from problem_checks import read_by_planners, unified_planning_reads

from plp_rosplan.kb.base import KnowledgeBase
from plp_rosplan.kb.items import FACT, INSTANCE, KnowledgeItem
from plp_rosplan.pddl.model import PDDLError
from plp_rosplan.pddl.reader import read_domain, read_domain_file, read_problem, read_problem_file
from plp_rosplan.pddl.rosplan_formulas import FormulaRef
from plp_rosplan.planning.problem import FunctionState, PredicateState, ProblemSnapshot, problem_text

DIALECT = Path(__file__).resolve().parents[2] / "fixtures" / "pddl" / "dialect"
NOW = 1_000 * 1_000_000_000

# Constructs unified-planning's reader refuses in the fixture itself (so not in what we generate).
UNIFIED_PLANNING_REFUSES = {
    "either": "(either ...) types",
    "requirements": "requirements it does not know",
    "shared_names": "an object named like a predicate",
}


def loaded(name: str) -> KnowledgeBase:
    domain = read_domain_file(str(DIALECT / f"{name}_domain.pddl"))
    kb = KnowledgeBase(domain)
    kb.load_problem(read_problem_file(str(DIALECT / f"{name}_problem.pddl"), domain), NOW)
    return kb


def generated(kb: KnowledgeBase) -> str:
    """The problem interface's text: the KB asked as the node asks it (types, then the root type)."""
    types, _ = kb.domain_types()
    state = kb.state
    snapshot = ProblemSnapshot(
        kb.domain_name(),
        [(t, state.instance_names(t, False, False)) for t in dict.fromkeys([*types, "object"])],
        [
            PredicateState(p.name, state.propositions(p.name), state.timed_knowledge(p.name))
            for p in kb.predicates()
        ],
        [FunctionState(f.name, state.function_items(f.name)) for f in kb.functions()],
        state.goal_items(),
        state.metric,
        now=NOW,
    )
    return problem_text(snapshot)


def checked(name: str, kb: KnowledgeBase):
    """The generated problem as our reader reads it; unified-planning reads it too where it can."""
    domain_text = (DIALECT / f"{name}_domain.pddl").read_text()
    text = generated(kb)
    if name in UNIFIED_PLANNING_REFUSES:
        source = (DIALECT / f"{name}_problem.pddl").read_text()
        assert not unified_planning_reads(domain_text, source), UNIFIED_PLANNING_REFUSES[name]
        return read_problem(text, "generated.pddl", read_domain(domain_text))
    return read_by_planners(domain_text, text)


def f(name, *params):
    return FormulaRef(name, tuple(params))


def objects(problem):
    return [(o.name, o.type) for o in problem.objects]


def test_dash_glued_to_the_type():
    kb = loaded("glued_dash")
    assert kb.domain_types() == (["rover", "spot"], ["object", "object"])
    assert kb.predicates()[0] == f("rover_at", ("r", "rover"), ("s", "spot"))
    drive = kb.operator_details("drive")
    assert drive.formula == f("drive", ("r", "rover"), ("from", "spot"), ("to", "spot"))
    assert drive.at_start_del_effects == (f("rover_at", ("r", "rover"), ("from", "spot")),)
    assert kb.state.instance_names("spot", False, False) == ["pump", "valve"]
    assert objects(checked("glued_dash", kb)) == [("r2", "rover"), ("pump", "spot"), ("valve", "spot")]


def test_either_types_belong_to_each_member():
    kb = loaded("either")
    assert kb.domain_types()[0] == ["person", "plane", "city", "cargo", "tool"]
    assert kb.predicates()[0] == f("at", ("x", "(either person plane)"), ("c", "city"))
    # An object or constant of (either cargo tool) is found by each member type.
    assert kb.state.instance_names("cargo", False, False) == ["crate"]
    assert kb.state.instance_names("tool", True, False) == ["crate", "towbar"]
    assert kb.state.instance_names("(either person plane)", False, False) == ["ann", "jet"]
    assert kb.query([KnowledgeItem(INSTANCE, instance_type="tool", instance_name="crate")]) == [True]
    board = kb.operator_details("board")
    assert board.at_start_simple_condition[0] == f("at", ("p", "person"), ("c", "city"))
    problem = checked("either", kb)
    assert ("crate", "(either cargo tool)") in objects(problem)
    assert "towbar" not in [name for name, _ in objects(problem)]  # a constant, not an object


def test_equality_is_listed_as_rosplan_lists_it():
    kb = loaded("equality")
    turn = kb.operator_details("turn_to")
    assert turn.at_start_neg_condition == (f("=", ("d_new", "direction"), ("d_prev", "direction")),)
    calibrate = kb.operator_details("calibrate")
    assert calibrate.at_start_simple_condition[-1] == f("=", ("d", "direction"), ("t", "direction"))
    assert turn.unlisted_conditions == calibrate.unlisted_conditions == ()

    # The KB answers the ground condition, so a dispatcher checking it against the KB sees it hold.
    def equal(a, b, negative=False):
        item = KnowledgeItem(FACT, is_negative=negative, attribute_name="=", values=(("a", a), ("b", b)))
        return kb.query([item])[0]

    assert equal("star1", "star1") and equal("star1", "Star1") and not equal("star1", "star2")
    assert equal("star1", "star2", negative=True) and not equal("star2", "star2", negative=True)
    assert objects(checked("equality", kb)) == [
        ("star1", "direction"),
        ("star2", "direction"),
        ("cam", "instrument"),
    ]


def test_a_type_an_object_and_a_predicate_share_a_name():
    kb = loaded("shared_names")
    assert kb.domain_types()[0] == ["door", "robot", "room"]
    assert [p.name for p in kb.predicates()][:2] == ["door", "robot"]
    assert kb.state.instance_names("door", False, False) == ["door"]
    assert kb.state.propositions("door")[0].values == (("d", "door"),)
    go = kb.operator_details("go_through")
    assert go.at_start_simple_condition[:2] == (f("robot", ("r", "robot")), f("door", ("d", "door")))
    problem = checked("shared_names", kb)
    assert ("door", "door") in objects(problem) and len(problem.facts) == 5


def test_comments_and_case_anywhere():
    kb = loaded("comments_case")
    assert kb.domain_name() == "kitchen"
    assert kb.domain_types() == (["cup", "place"], ["", ""])
    move = kb.operator_details("move_cup")
    assert move.formula == f("move_cup", ("c", "cup"), ("from", "place"), ("to", "place"))
    assert kb.state.instance_names("place", False, False) == ["sink", "shelf"]
    problem = checked("comments_case", kb)
    assert [(a.predicate, [x.name for x in a.args]) for a in (fact.atom for fact in problem.facts)] == [
        ("on", ["mug", "sink"]),
        ("clean", ["mug"]),
    ]


def test_unknown_requirements_are_warned_about_not_refused():
    domain = read_domain_file(str(DIALECT / "requirements_domain.pddl"))
    assert domain.requirements[-2:] == (":negative-preconditoins", ":vendor-extension")
    assert domain.warnings == [
        f"{DIALECT / 'requirements_domain.pddl'}:3: warning: unknown requirement "
        "':negative-preconditoins', ignored",
        f"{DIALECT / 'requirements_domain.pddl'}:3: warning: unknown requirement "
        "':vendor-extension', ignored",
    ]
    problem = read_problem_file(str(DIALECT / "requirements_problem.pddl"), domain)
    assert [w.split(": ", 1)[1] for w in problem.warnings] == [
        "warning: unknown requirement ':made-up', ignored"
    ]
    kb = loaded("requirements")
    assert kb.operator_details("switch_on").at_start_neg_condition == (f("on", ("l", "lamp")),)
    assert objects(checked("requirements", kb)) == [("desk_lamp", "lamp")]


def test_numbers_in_every_pddl_form():
    kb = loaded("numbers")
    values = {(i.attribute_name, i.function_value) for i in kb.state.function_items("")}
    assert values == {("charge", 0.25), ("capacity", 1000.0), ("reserve", 4.0)}
    (til,) = kb.state.timed_knowledge("docked")
    assert til.initial_time == NOW + 7 * 1_000_000_000
    recharge = kb.operator_details("recharge")
    assert recharge.at_start_comparison[0].rhs[0].constant == 0.5
    assert recharge.at_end_assign_effects[0].rhs[0].constant == 3.0
    drain = kb.operator_details("drain")
    assert drain.at_start_comparison[0].rhs[0].constant == -2.0
    problem = checked("numbers", kb)
    assert sorted((v.term.name, v.value) for v in problem.functions) == [
        ("capacity", 1000.0),
        ("charge", 0.25),
        ("reserve", 4.0),
    ]


@pytest.mark.parametrize("bad", ["inf", "nan", "1_000", "0x10", "--2"])
def test_what_is_not_a_number_is_refused_with_its_line(bad):
    domain = read_domain_file(str(DIALECT / "numbers_domain.pddl"))
    text = f"(define (problem p) (:domain battery) (:objects bot - robot)\n(:init (= (charge bot) {bad})))"
    with pytest.raises(PDDLError, match=f"p.pddl:2: .*found '{bad}'"):
        read_problem(text, "p.pddl", domain)


def test_untyped_domain_objects_are_in_the_problem():
    kb = loaded("untyped")
    assert kb.domain_types() == ([], [])
    assert kb.operator_details("navigate").formula == f(
        "navigate", ("r", "object"), ("from", "object"), ("to", "object")
    )
    assert kb.state.instance_names("object", False, False) == ["bob", "lab", "store", "bottle"]
    text = generated(kb)
    assert "(:objects\n    bob lab store bottle\n)" in text
    assert objects(checked("untyped", kb)) == [(n, "object") for n in ("bob", "lab", "store", "bottle")]


def test_mixed_domain_untyped_objects_and_constants():
    kb = loaded("mixed")
    # vehicle appears only as a supertype: listed, with supertype "" (ROSPlan leaves it out).
    assert kb.domain_types() == (["truck", "place", "vehicle"], ["vehicle", "", ""])
    assert kb.state.instance_names("vehicle", False, True) == ["t1"]
    assert kb.state.instance_names("object", True, False) == ["parcel", "letter", "manifest"]
    load = kb.operator_details("load")
    assert load.formula == f("load", ("v", "vehicle"), ("p", "place"), ("thing", "object"))
    text = generated(kb)
    assert "(:objects\n    t1 - truck\n    shop - place\n    parcel letter\n)" in text
    assert "depot" not in text.split("(:init")[0] and "manifest" not in text.split("(:init")[0]
    assert objects(checked("mixed", kb)) == [
        ("t1", "truck"),
        ("shop", "place"),
        ("parcel", "object"),
        ("letter", "object"),
    ]


def test_every_dialect_fixture_is_tested_here():
    names = {p.name.removesuffix("_domain.pddl") for p in DIALECT.glob("*_domain.pddl")}
    tested = {
        "glued_dash", "either", "equality", "shared_names", "comments_case",
        "requirements", "numbers", "untyped", "mixed",
    }  # fmt: skip
    assert names == tested


@pytest.mark.parametrize(
    ("name", "line", "reason"),
    [
        ("wrong_domain", 2, "the problem is for domain 'door' but the domain read is 'doors'"),
        ("undeclared_object", 6, "'hallway' is not a declared object or constant"),
        ("unknown_goal_object", 6, "'garden' is not a declared object or constant"),
        ("unknown_predicate", 5, "undeclared predicate 'located'"),
        ("wrong_arity", 5, "predicate 'joins' takes 3 argument(s), 2 given"),
        (
            "wrong_type",
            5,
            "'kitchen' is of type room, but argument 1 of predicate 'in' (?r) takes type robot",
        ),
        ("undeclared_type", 4, "undeclared type 'location'"),
        ("declared_twice", 4, "object 'kitchen' is declared of type room and here of type door"),
    ],
)
def test_a_problem_that_does_not_fit_its_domain_is_refused_whole(name, line, reason):
    domain = read_domain_file(str(DIALECT / "shared_names_domain.pddl"))
    path = DIALECT / "mismatch" / f"{name}.pddl"
    with pytest.raises(PDDLError) as refused:
        read_problem_file(str(path), domain)
    assert str(refused.value) == f"{path}:{line}: {reason}"


def test_every_mismatch_fixture_is_tested_here():
    assert len(list((DIALECT / "mismatch").glob("*.pddl"))) == 8
