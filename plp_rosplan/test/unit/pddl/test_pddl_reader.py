"""The PDDL reader on ROSPlan's test files, on every construct it supports, and on errors."""

import pytest

from plp_rosplan.pddl.lexer import tokenize
from plp_rosplan.pddl.model import (
    And,
    Assign,
    Atom,
    BinaryOp,
    Comparison,
    Constant,
    Exists,
    Forall,
    ForallEffect,
    FunctionTerm,
    Imply,
    InitFact,
    InitFunction,
    Not,
    Number,
    Or,
    PDDLError,
    Special,
    Timed,
    TimedLiteral,
    TypedName,
    UnaryMinus,
    Variable,
    When,
)
from plp_rosplan.pddl.reader import read_domain, read_domain_file, read_problem, read_problem_file


def test_amazon_domain(fixture_path):
    d = read_domain_file(fixture_path("amazon/domain.pddl"))
    assert d.name == "driverlog-simple"
    assert d.requirements == (":typing",)
    assert [(t.name, t.type) for t in d.types] == [
        ("place", "object"),
        ("locatable", "object"),
        ("driver", "locatable"),
        ("truck", "locatable"),
        ("item", "locatable"),
    ]
    assert d.untyped_types == ()
    assert [p.name for p in d.predicates] == ["at", "in", "link", "path"]
    assert d.predicate("link").params == (TypedName("?x", "place"), TypedName("?y", "place"))
    assert [a.name for a in d.actions] == [
        "load-truck",
        "unload-truck",
        "board-truck",
        "get-out",
        "drive-truck",
        "walk",
    ]
    drive = d.action("drive-truck")
    assert not drive.durative
    assert drive.params[1] == TypedName("?loc-from", "place")
    assert drive.condition == And(
        (
            Atom("at", (Variable("?truck"), Variable("?loc-from"))),
            Atom("in", (Variable("?driver"), Variable("?truck"))),
            Atom("link", (Variable("?loc-from"), Variable("?loc-to"))),
        )
    )
    assert drive.effect.operands[0] == Not(Atom("at", (Variable("?truck"), Variable("?loc-from"))))


def test_amazon_problem_has_a_type_and_an_object_named_driver(fixture_path):
    d = read_domain_file(fixture_path("amazon/domain.pddl"))
    p = read_problem_file(fixture_path("amazon/problem.pddl"), d)
    assert p.name == "amazon" and p.domain_name == "driverlog-simple"
    assert p.objects[0] == TypedName("driver", "driver")
    assert [o.name for o in p.objects if o.type == "place"] == ["home", "amazon", "london", "myhouse"]
    assert p.facts[0] == InitFact(Atom("at", (Constant("driver"), Constant("home"))))
    assert len(p.facts) == 9
    assert p.goal == And((Atom("at", (Constant("mydvd"), Constant("myhouse"))),))


def test_turtlebot_durative_actions(fixture_path):
    d = read_domain_file(fixture_path("turtlebot/domain.pddl"))
    assert d.untyped_types == ("waypoint", "robot")
    goto = d.action("goto_waypoint")
    assert goto.durative
    assert goto.duration == Comparison("=", Special("?duration"), Number(1))
    assert goto.condition.operands[2] == Timed("all", Atom("undocked", (Variable("?v"),)))
    assert goto.effect.operands[2] == Timed(
        "start", Not(Atom("robot_at", (Variable("?v"), Variable("?from"))))
    )
    localise = d.action("localise")
    assert localise.condition == Timed("all", Atom("undocked", (Variable("?v"),)))
    p = read_problem_file(fixture_path("turtlebot/initial_state_problem.pddl"), d)
    assert [f.atom.predicate for f in p.facts] == ["robot_at", "docked", "dock_at"]
    assert len(p.goal.operands) == 6


def test_untyped_domain(fixture_path):
    d = read_domain_file(fixture_path("test_domain/domain.pddl"))
    assert d.types == [] and d.predicate("inrooma").params == (TypedName("?x", "object"),)
    p = read_problem_file(fixture_path("test_domain/test_problem.pddl"), d)
    assert p.objects == [TypedName("ball", "object")]
    assert p.goal == Atom("inroomb", (Constant("ball"),))


def test_rich_domain_constructs(fixture_path):
    d = read_domain_file(fixture_path("rich/domain.pddl"))
    assert d.name == "rich-robot"  # lower-cased
    assert d.untyped_types == ("room",)
    assert d.constants == [
        TypedName("base", "place"),
        TypedName("left", "gripper"),
        TypedName("right", "gripper"),
    ]
    assert [f.name for f in d.functions] == ["energy", "distance", "total-cost"]
    move = d.action("move")
    parts = move.condition.operands
    assert isinstance(parts[1], Or)
    assert parts[3] == Not(Atom("=", (Variable("?from"), Variable("?to"))))
    assert parts[4] == Comparison(
        ">=",
        FunctionTerm("energy", (Variable("?r"),)),
        BinaryOp("*", Number(2), FunctionTerm("distance", (Variable("?from"), Variable("?to")))),
    )
    assert isinstance(parts[5], Imply) and parts[5].antecedent.args[1] == Constant("base")
    effects = move.effect.operands
    assert effects[2] == Assign(
        "decrease",
        FunctionTerm("energy", (Variable("?r"),)),
        FunctionTerm("distance", (Variable("?from"), Variable("?to"))),
    )
    assert effects[3] == Assign("increase", FunctionTerm("total-cost"), Number(1))
    assert effects[4] == When(
        Atom("=", (Variable("?to"), Constant("base"))), Atom("charging", (Variable("?r"),))
    )
    assert isinstance(effects[5], ForallEffect) and effects[5].variables == (TypedName("?g", "gripper"),)
    assert d.action("noop").condition is None and d.action("noop").params == ()
    check = d.action("check")
    assert isinstance(check.condition.operands[0], Forall)
    assert isinstance(check.condition.operands[0].body, Exists)
    assert check.condition.operands[1] == Comparison(
        "<", UnaryMinus(FunctionTerm("energy", (Variable("?r"),))), Number(-1.5)
    )
    assert [e.op for e in check.effect.operands] == ["scale-up", "scale-down", "assign"]
    charge = d.action("charge")
    assert charge.duration.operands[1].rhs.op == "/"
    assert charge.effect.operands[2] == Assign(
        "increase", FunctionTerm("energy", (Variable("?r"),)), BinaryOp("*", Special("#t"), Number(10))
    )
    assert charge.effect.operands[3] == Timed(
        "end", Assign("assign", FunctionTerm("energy", (Variable("?r"),)), Special("?duration"))
    )


def test_rich_problem(fixture_path):
    d = read_domain_file(fixture_path("rich/domain.pddl"))
    p = read_problem_file(fixture_path("rich/problem.pddl"), d)
    assert p.objects[-1] == TypedName("box", "object")
    assert p.facts[1] == InitFact(Atom("at", (Constant("r2"), Constant("hall"))))  # (AT r2 hall)
    assert p.facts[4] == InitFact(Atom("charging", (Constant("r2"),)), negative=True)
    assert p.functions[1] == InitFunction(FunctionTerm("energy", (Constant("r2"),)), 81.0)  # evaluated
    assert p.timed == [
        TimedLiteral(10, InitFact(Atom("charging", (Constant("r1"),)))),
        TimedLiteral(12.5, InitFact(Atom("free", (Constant("left"),)), negative=True)),
        TimedLiteral(20, InitFunction(FunctionTerm("energy", (Constant("r2"),)), 7)),
    ]
    goals = p.goal.operands
    assert goals[3] == Not(
        Comparison("<", FunctionTerm("energy", (Constant("r2"),)), BinaryOp("-", Number(5), Number(2)))
    )
    assert p.metric.optimization == "minimize"
    assert p.metric.expr == BinaryOp(
        "+", FunctionTerm("total-cost"), BinaryOp("*", Number(2), FunctionTerm("energy", (Constant("r1"),)))
    )


def test_atom_lines_and_comments():
    tokens, lines = tokenize("(a ; comment (b\n  (C d))\n")
    assert tokens == ["(", "a", "(", "c", "d", ")", ")"]
    assert lines == [1, 1, 2, 2, 2, 2, 2]


DOMAIN = """(define (domain d)
  (:requirements :typing)
  (:types t)
  (:predicates (p ?x - t) (q))
  (:functions (f ?x - t))
  (:action a :parameters (?x - t)
    :precondition (p ?x)
    :effect (q))
)
"""


def bad_domain(old: str, new: str) -> str:
    assert DOMAIN.count(old) == 1
    return DOMAIN.replace(old, new)


@pytest.mark.parametrize(
    "old, new, line, words",
    [
        ("(p ?x)", "(r ?x)", 7, "undeclared predicate 'r'"),
        ("(p ?x)", "(p ?x ?x)", 7, "takes 1 argument(s), 2 given"),
        ("(p ?x)", "(p ?y)", 7, "variable '?y'"),
        ("(p ?x)", "(p c)", 7, "'c' is not a declared constant"),
        ("(p ?x)", "(> (g ?x) 1)", 7, "undeclared function 'g'"),
        ("(p ?x)", "(at start (p ?x))", 7, "only allowed in durative actions"),
        ("(p ?x)", "(p ?x", 9, "expected ')'"),
        (":effect (q))", ":effect (q)", 9, "expected ')' to close the define, found end of file"),
        ("(:types t)", "(:types (t))", 3, "expected a type name or ')', found '('"),
        ("(f ?x - t))", "(f ?x - u))", 5, "undeclared type 'u'"),
        (":parameters (?x - t)", ":parameters (?x - robot)", 6, "undeclared type 'robot'"),
        (":effect", ":efect", 8, "unknown keyword ':efect'"),
        ("(:types t)", "(:types t - (either a b))", 3, "either"),
        ("(:functions (f ?x - t))", "(:functions (f ?x - t) - object)", 5, "only numeric functions"),
        (
            "(:requirements :typing)",
            "(:requirements :typing)\n  (:derived (q) (p x))",
            3,
            "derived predicates",
        ),
        (":effect (q))", ":effect (or (q)))", 8, "'or' is a condition, not an effect"),
        ("(define (domain d)", "(define (problem d)", 1, "expected '(domain NAME)'"),
    ],
)
def test_domain_errors_name_the_line(old, new, line, words):
    with pytest.raises(PDDLError) as err:
        read_domain(bad_domain(old, new), "d.pddl")
    assert err.value.line == line, str(err.value)
    assert words in err.value.message
    assert str(err.value).startswith(f"d.pddl:{line}: ")


def test_durative_literals_need_a_time_tag():
    text = """(define (domain d) (:predicates (p))
      (:durative-action a :parameters () :duration (= ?duration 1)
        :condition (p)
        :effect (at end (p))))"""
    with pytest.raises(PDDLError) as err:
        read_domain(text)
    assert err.value.line == 3 and "must be inside (at start" in err.value.message


def test_sections_in_any_order():
    text = """(define (domain d)
      (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x)))
      (:predicates (p ?x)))"""
    assert read_domain(text).actions[0].condition == Atom("p", (Variable("?x"),))


@pytest.mark.parametrize(
    "init, line, words",
    [
        ("(p b)", 4, "'b' is not a declared object"),
        ("(r a)", 4, "undeclared predicate 'r'"),
        ("(p a a)", 4, "takes 1 argument(s), 2 given"),
        ("(forall (?x - t) (p ?x))", 4, "'forall' is not allowed in :init"),
        ("(= (f a) x)", 4, "expected a number"),
        ("(at x (p a))", 4, "undeclared predicate 'at'"),
    ],
)
def test_problem_errors_name_the_line(init, line, words):
    domain = read_domain(DOMAIN)
    text = f"(define (problem p) (:domain d)\n(:objects a - t)\n(:init\n  {init})\n(:goal (q)))"
    with pytest.raises(PDDLError) as err:
        read_problem(text, "p.pddl", domain)
    assert (err.value.line, words in err.value.message) == (line, True), str(err.value)


@pytest.mark.parametrize(
    "where, atom, hint",
    [
        ("init", "(kv_located a)", "did you mean 'kv_location'?"),
        ("goal", "(location a)", "did you mean 'kv_location'?"),
        ("goal", "(zzz a)", "the domain declares kv_location, p, q"),
    ],
)
def test_an_undeclared_predicate_names_the_nearest_declared_one_or_lists_them(where, atom, hint):
    domain = read_domain(DOMAIN.replace("(:predicates", "(:predicates (kv_location ?x - t)"))
    init, goal = (atom, "(q)") if where == "init" else ("(p a)", atom)
    text = f"(define (problem p) (:domain d)\n(:objects a - t)\n(:init\n  {init})\n(:goal {goal}))"
    with pytest.raises(PDDLError) as err:
        read_problem(text, "p.pddl", domain)
    name = atom[1:].split()[0]
    assert err.value.message == f"undeclared predicate '{name}': {hint}"


def test_problem_checks_domain_and_types():
    domain = read_domain(DOMAIN)
    with pytest.raises(PDDLError, match="is for domain 'other'"):
        read_problem("(define (problem p) (:domain other) (:init))", "", domain)
    with pytest.raises(PDDLError, match="undeclared type 'u'") as err:
        read_problem("(define (problem p) (:domain d)\n(:objects a - t\n b - u) (:init))", "", domain)
    assert err.value.line == 3


def test_problem_without_domain_is_read_unchecked():
    p = read_problem("(define (problem p) (:domain x) (:init (anything a b) (= (g) 2)))")
    assert p.facts == [InitFact(Atom("anything", (Constant("a"), Constant("b"))))]
    assert p.functions == [InitFunction(FunctionTerm("g"), 2.0)]


def test_missing_file_is_a_pddl_error(tmp_path):
    with pytest.raises(PDDLError) as err:
        read_domain_file(str(tmp_path / "nope.pddl"))
    assert "cannot read the file" in str(err.value)


PPDDL = """(define (domain coin) (:requirements :probabilistic-effects)
  (:predicates (heads) (tails))
  (:action toss :parameters () :effect {effect}))"""


def test_a_probabilistic_effect_reads_and_writes_back():
    from plp_rosplan.pddl.model import Probabilistic
    from plp_rosplan.pddl.writer import write_domain

    domain = read_domain(PPDDL.format(effect="(probabilistic 0.5 (heads) .25 (and (tails)))"), "coin.ppddl")
    effect = domain.actions[0].effect
    assert isinstance(effect, Probabilistic)
    assert effect.probabilities == (0.5, 0.25) and effect.remainder == 0.25
    assert domain.warnings == []  # :probabilistic-effects is a requirement the reader knows
    assert read_domain(write_domain(domain)).actions[0].effect == effect


@pytest.mark.parametrize(
    ("effect", "message"),
    [
        ("(probabilistic 1.5 (heads))", "coin.ppddl:3: probability 1.5 is not between 0 and 1"),
        (
            "(probabilistic 0.7 (heads) 0.6 (tails))",
            "coin.ppddl:3: the probabilities of this 'probabilistic' add up to 1.3",
        ),
        (
            "(probabilistic (heads))",
            "coin.ppddl:3: expected a probability (a number such as 0.8) before each outcome",
        ),
        ("(probabilistic)", "coin.ppddl:3: 'probabilistic' needs at least one"),
    ],
)
def test_a_wrong_probability_is_refused_with_file_and_line(effect, message):
    with pytest.raises(PDDLError) as raised:
        read_domain(PPDDL.format(effect=effect), "coin.ppddl")
    assert str(raised.value).startswith(message)


def test_a_ppddl_problem_reads_its_goal_reward_with_a_warning_and_declares_reward():
    text = PPDDL.replace(":probabilistic-effects", ":probabilistic-effects :rewards").format(
        effect="(and (heads) (increase (reward) 1))"
    )
    domain = read_domain(text, "coin.ppddl")
    assert domain.function("reward") is not None
    problem = read_problem(
        "(define (problem p) (:domain coin) (:init (= (reward) 0))\n (:goal (heads))\n"
        " (:goal-reward 10) (:metric maximize (reward)))",
        "p.ppddl",
        domain,
    )
    assert problem.metric.optimization == "maximize"
    assert problem.warnings == [
        "p.ppddl:3: warning: the PPDDL goal reward is read and ignored: plans always reach the goal"
    ]
