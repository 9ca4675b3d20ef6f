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
    "contingent": "contingent PDDL (:observe, unknown, oneof)",
    "either": "(either ...) types",
    "requirements": "requirements it does not know",
    "shared_names": "an object named like a predicate",
}


def loaded(name: str, problem_path: Path | None = None, domain_name: str = "") -> KnowledgeBase:
    """The KB as the node starts it: the problem file read tolerantly, as ROSPlan's KB reads it."""
    domain = read_domain_file(str(DIALECT / f"{domain_name or name}_domain.pddl"))
    kb = KnowledgeBase(domain)
    path = problem_path or DIALECT / f"{name}_problem.pddl"
    kb.load_problem(read_problem_file(str(path), domain, tolerant=True), NOW)
    return kb


def generated(kb: KnowledgeBase) -> str:
    """The problem interface's text: the KB asked as the node asks it (types, then the root type)."""
    types, supertypes = kb.domain_types()
    state = kb.state

    def parameter_types(formula):
        return tuple(type_name for _, type_name in formula.typed_parameters)

    snapshot = ProblemSnapshot(
        kb.domain_name(),
        [(t, state.instance_names(t, False, False)) for t in dict.fromkeys([*types, "object"])],
        [
            PredicateState(
                p.name, state.propositions(p.name), state.timed_knowledge(p.name), parameter_types(p)
            )
            for p in kb.predicates()
        ],
        [FunctionState(f.name, state.function_items(f.name), parameter_types(f)) for f in kb.functions()],
        state.goal_items(),
        state.metric,
        now=NOW,
        supertypes=dict(zip(types, supertypes)),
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
    # ROSPlan labels a parameter, argument or constant of an (either ...) type "object".
    assert kb.predicates()[0] == f("at", ("x", "object"), ("c", "city"))
    assert kb.predicate_details("stowed")[0] == f("stowed", ("t", "object"), ("a", "plane"))
    stow = kb.operator_details("stow")
    assert stow.formula == f("stow", ("t", "object"), ("a", "plane"))
    assert stow.at_start_add_effects == (f("stowed", ("t", "object"), ("a", "plane")),)
    assert kb.operator_details("take_towbar").at_start_add_effects == (
        f("stowed", ("towbar", "object"), ("a", "plane")),
    )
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
        "requirements", "numbers", "untyped", "mixed", "contingent",
    }  # fmt: skip
    assert names == tested


DOORS = "shared_names"
REFUSED = [
    ("wrong_domain", 2, "the problem is for domain 'door' but the domain read is 'doors'"),
    (
        "unknown_predicate",
        5,
        "undeclared predicate 'located': the domain declares door, in, joins, open, robot",
    ),
    ("wrong_arity", 5, "predicate 'joins' takes 3 argument(s), 2 given"),
    ("undeclared_type", 4, "undeclared type 'location'"),
    ("declared_twice", 4, "object 'kitchen' is declared of type room and here of type door"),
]
# The slips ROSPlan's KB loads from its problem file (a planner's strict reading refuses them).
SLIPS = [
    ("undeclared_object", 6, "'hallway' is not a declared object or constant"),
    ("unknown_goal_object", 6, "'garden' is not a declared object or constant"),
    ("wrong_type", 5, "'kitchen' is of type room, but argument 1 of predicate 'in' (?r) takes type robot"),
    ("empty_condition", 7, "empty '()' inside a condition"),
]


def mismatch(name):
    return DIALECT / "mismatch" / f"{name}.pddl"


@pytest.mark.parametrize(("name", "line", "reason"), REFUSED + SLIPS)
def test_a_strict_reading_refuses_a_problem_that_does_not_fit_its_domain(name, line, reason):
    domain = read_domain_file(str(DIALECT / "shared_names_domain.pddl"))
    with pytest.raises(PDDLError) as refused:
        read_problem_file(str(mismatch(name)), domain)
    assert str(refused.value) == f"{mismatch(name)}:{line}: {reason}"


@pytest.mark.parametrize(("name", "line", "reason"), REFUSED)
def test_the_knowledge_base_refuses_what_rosplan_cannot_load_either(name, line, reason):
    domain = read_domain_file(str(DIALECT / "shared_names_domain.pddl"))
    with pytest.raises(PDDLError) as refused:
        read_problem_file(str(mismatch(name)), domain, tolerant=True)
    assert str(refused.value) == f"{mismatch(name)}:{line}: {reason}"


@pytest.mark.parametrize(("name", "line", "reason"), SLIPS)
def test_the_knowledge_base_loads_each_slip_with_a_warning(name, line, reason):
    domain = read_domain_file(str(DIALECT / "shared_names_domain.pddl"))
    problem = read_problem_file(str(mismatch(name)), domain, tolerant=True)
    assert problem.warnings[0].startswith(f"{mismatch(name)}:{line}: warning: {reason}; ")
    # (in kitchen robot) has both arguments wrong: a warning for each, nothing else anywhere
    assert len(problem.warnings) == (2 if name == "wrong_type" else 1)


def facts(kb, predicate):
    return [tuple(v for _, v in item.values) for item in kb.state.propositions(predicate)]


def test_a_fact_on_an_undeclared_object_is_kept_and_the_object_declared():
    kb = loaded(DOORS, mismatch("undeclared_object"))
    # ROSPlan's answer: the fact, keyed by the predicate's labels.
    assert facts(kb, "in") == [("robot", "kitchen"), ("robot", "hallway")]
    assert kb.state.propositions("in")[1].values == (("r", "robot"), ("x", "hallway"))
    # Beyond ROSPlan, which lists no such instance and writes a problem no planner reads: hallway is
    # an instance of the type the argument takes, so the generated problem declares it.
    assert kb.state.instance_names("room", False, False) == ["kitchen", "hallway"]
    problem = checked(DOORS, kb)
    assert ("hallway", "room") in objects(problem)
    assert len(problem.facts) == 3


def test_a_goal_on_an_undeclared_object_is_kept():
    kb = loaded(DOORS, mismatch("unknown_goal_object"))
    assert [tuple(v for _, v in g.values) for g in kb.state.goal_items()] == [
        ("robot", "kitchen"),
        ("robot", "garden"),
    ]
    problem = checked(DOORS, kb)
    assert ("garden", "room") in objects(problem)


def test_a_fact_of_the_wrong_type_is_kept_but_not_given_to_planners():
    kb = loaded(DOORS, mismatch("wrong_type"))
    assert facts(kb, "in") == [("kitchen", "robot")]  # ROSPlan's state/propositions
    text = generated(kb)
    assert "(in kitchen robot)" not in text and "(robot robot)" in text
    assert [fact.atom.predicate for fact in checked(DOORS, kb).facts] == ["robot"]


def test_an_empty_condition_in_the_goal_is_an_empty_conjunction():
    kb = loaded(DOORS, mismatch("empty_condition"))
    assert [(g.attribute_name, tuple(v for _, v in g.values)) for g in kb.state.goal_items()] == [
        ("in", ("robot", "hallway"))
    ]
    assert "(:goal (and\n    (in robot hallway)\n))" in generated(kb)
    checked(DOORS, kb)


def test_contingent_pddl_loads_without_what_the_knowledge_base_does_not_use():
    domain_path = DIALECT / "contingent_domain.pddl"
    domain = read_domain_file(str(domain_path))
    assert domain.warnings == [
        f"{domain_path}:15: warning: ':observe' of action 'look' (contingent PDDL) is not used: operator "
        "details carry no observations, and planners get the action without it"
    ]
    problem_path = DIALECT / "contingent_problem.pddl"
    with pytest.raises(
        PDDLError, match=r"contingent_problem.pddl:7: '\(unknown \.\.\.\)' in :init is contingent"
    ):
        read_problem_file(str(problem_path), domain)
    problem = read_problem_file(str(problem_path), domain, tolerant=True)
    assert [w.split(": warning: ")[0] for w in problem.warnings] == [f"{problem_path}:{n}" for n in (7, 8, 9)]
    assert "(ball_in red kitchen) is false until it is added" in problem.warnings[0]
    assert "one-of constraint" in problem.warnings[2]
    kb = loaded("contingent")
    assert facts(kb, "robot_in") == [("kitchen",)]
    assert facts(kb, "ball_in") == []  # unknown is not true in a closed-world KB
    (constraint,) = kb.state.oneof.values()
    assert [(i.attribute_name, i.values) for i in constraint] == [
        ("ball_in", (("b", "red"), ("r", "kitchen"))),
        ("ball_in", (("b", "red"), ("r", "lounge"))),
    ]
    look = kb.operator_details("look")
    assert look.formula == f("look", ("b", "ball"), ("r", "room"))
    assert look.at_start_simple_condition == (f("robot_in", ("r", "room")),)
    assert look.at_start_add_effects == () and look.at_end_add_effects == ()
    assert objects(checked("contingent", kb)) == [("kitchen", "room"), ("lounge", "room"), ("red", "ball")]


def test_every_mismatch_fixture_is_tested_here():
    assert {p.stem for p in (DIALECT / "mismatch").glob("*.pddl")} == {name for name, _, _ in REFUSED + SLIPS}
