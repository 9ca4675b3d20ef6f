from problem_checks import read_by_planners

from plp_rosplan.kb.items import EXPRESSION, INEQUALITY, KnowledgeItem, fact
from plp_rosplan.kb.items import function as function_item
from plp_rosplan.pddl.model import And, Atom
from plp_rosplan.pddl.reader import read_domain, read_domain_file, read_problem, read_problem_file
from plp_rosplan.pddl.rosplan_formulas import (
    CONSTANT,
    FUNCTION,
    GREATEREQ,
    LESS,
    OPERATOR,
    SPECIAL,
    SUB,
    TOTAL_TIME,
    UMINUS,
    ExprToken,
    FormulaRef,
    Inequality,
)
from plp_rosplan.planning.problem import (
    FunctionState,
    PredicateState,
    ProblemSnapshot,
    expression_text,
    problem_text,
)

SECOND = 1_000_000_000

AMAZON_EXPECTED = (
    "(define (problem task)\n(:domain driverlog-simple)\n(:objects\n    home amazon london myhouse - place\n"
    "    driver - driver\n    truck - truck\n    mydvd - item\n)\n(:init\n    (at driver home)\n"
    "    (at truck amazon)\n    (at mydvd amazon)\n\n\n    (link amazon london)\n    (link london amazon)\n"
    "    (link london myhouse)\n    (link myhouse london)\n\n    (path home amazon)\n    (path amazon home)\n"
    "\n)\n(:goal (and\n    (at mydvd myhouse)\n))\n)\n"
)


def snapshot_as_the_kb_holds_it(pddl_dir, name):
    """What ROSPlan's KB answers after loading the files: instances per declared type, facts per predicate."""
    domain = read_domain_file(str(pddl_dir / name / "domain.pddl"))
    problem = read_problem_file(str(pddl_dir / name / "problem.pddl"), domain)
    objects = [(t.name, [o.name for o in problem.objects if o.type == t.name]) for t in domain.types]
    predicates = [
        PredicateState(
            p.name,
            [
                fact(f.atom.predicate, *(a.name for a in f.atom.args), negative=f.negative)
                for f in problem.facts
                if f.atom.predicate == p.name
            ],
        )
        for p in domain.predicates
    ]
    goals = problem.goal.operands if isinstance(problem.goal, And) else (problem.goal,)
    return ProblemSnapshot(
        domain.name,
        objects,
        predicates,
        [],
        [fact(g.predicate, *(a.name for a in g.args)) for g in goals if isinstance(g, Atom)],
    )


def test_amazon_problem_text_is_rosplans_byte_for_byte(pddl_dir):
    text = problem_text(snapshot_as_the_kb_holds_it(pddl_dir, "amazon"))
    assert text == AMAZON_EXPECTED
    read_by_planners((pddl_dir / "amazon" / "domain.pddl").read_text(), text)


# The domain of the hand-made snapshots below.
D_DOMAIN = """(define (domain d)
  (:requirements :typing :fluents :timed-initial-literals :negative-preconditions)
  (:types robot place)
  (:predicates (p ?r - robot) (q) (near ?x))
  (:functions (energy ?r - robot) (f))
  (:action a :parameters (?r - robot) :precondition (p ?r) :effect (not (p ?r))))
"""


def function(name, *args):
    return ExprToken(FUNCTION, function=FormulaRef(name, tuple(("", a) for a in args)))


def inequality(comparison, lhs, rhs, negative=False):
    return KnowledgeItem(INEQUALITY, is_negative=negative, ineq=Inequality(comparison, lhs, rhs))


def test_timed_literals_functions_negative_goals_and_metric():
    snapshot = ProblemSnapshot(
        "d",
        [("robot", ["r1", "r2"]), ("place", []), ("object", ["thing"])],
        [
            PredicateState(
                "p",
                [fact("p", "r1"), fact("p", "r2", negative=True)],
                [fact("p", "r1", negative=True, initial_time=112 * SECOND + SECOND // 2)],
            ),
            PredicateState("q"),
        ],
        [
            FunctionState(
                "energy",
                [
                    function_item("energy", "r1", value=10.0),
                    function_item("energy", "r1", value=0.5, initial_time=131 * SECOND),
                ],
            )
        ],
        [
            fact("p", "r1", negative=True),
            inequality(GREATEREQ, (function("energy", "r1"),), (ExprToken(CONSTANT, 5),)),
        ],
        KnowledgeItem(
            EXPRESSION, optimization="minimize", expr=(ExprToken(SPECIAL, special_type=TOTAL_TIME),)
        ),
        now=100 * SECOND,
    )
    text = problem_text(snapshot)
    assert text == (
        "(define (problem task)\n(:domain d)\n(:objects\n    r1 r2 - robot\n    thing\n)\n(:init\n"
        "    (p r1)\n    (not (p r2))\n\n    (at 11.5 (not (p r1)))\n\n\n"
        "    (= (energy r1) 10)\n    (at 30 (= (energy r1) 0.5))\n\n)\n"
        "(:goal (and\n    (not(p r1))\n    (>=  (energy r1) 5)\n))\n(:metric minimize (total-time))\n)\n"
    )
    read_by_planners(D_DOMAIN, text, beyond_unified_planning="timed initial fluents")
    untimed = text.replace("    (at 30 (= (energy r1) 0.5))\n", "")
    read_by_planners(D_DOMAIN, untimed)


def test_objects_of_the_root_type_and_of_several_types_are_declared_once():
    snapshot = ProblemSnapshot(
        "d",
        [("robot", ["r1", "both"]), ("place", ["both", "home"]), ("object", ["r1", "thing", "home"])],
        [PredicateState("p", [fact("p", "r1"), fact("p", "both")])],
    )
    text = problem_text(snapshot)
    # ROSPlan writes "both" twice and leaves "thing" out: planners refuse either file.
    assert (
        "(:objects\n    r1 - robot\n    home - place\n    both - (either robot place)\n    thing\n)" in text
    )
    assert [(o.name, o.type) for o in read_problem(text, "", read_domain(D_DOMAIN)).objects] == [
        ("r1", "robot"),
        ("home", "place"),
        ("both", "(either robot place)"),
        ("thing", "object"),
    ]


def test_expression_operators_close_after_their_operands():
    tokens = (
        ExprToken(OPERATOR, op=SUB),
        function("f", "a"),
        ExprToken(OPERATOR, op=UMINUS),
        ExprToken(CONSTANT, 2),
    )
    assert expression_text(tokens) == " (- (f a) (- 2))"
    assert expression_text((ExprToken(OPERATOR, op=SUB), ExprToken(CONSTANT, 1))) == " (- 1)"


def test_negative_inequality_goal_and_less_spacing():
    goal = inequality(LESS, (function("f"),), (ExprToken(CONSTANT, 1e6 + 12345),), negative=True)
    text = problem_text(ProblemSnapshot("d", goals=[goal]))
    # %g would write 1.01234e+06, which is not a PDDL number.
    assert text.endswith("    (not(< (f) 1012345))\n))\n)\n")
    read_by_planners(D_DOMAIN, text)


def test_numbers_are_rosplans_g_without_exponents():
    values = [0.5, 3.0, -2.25, 123456.0, 1e-7, 2.5e20]
    snapshot = ProblemSnapshot(
        "d", functions=[FunctionState("f", [function_item("f", value=v)]) for v in values]
    )
    text = problem_text(snapshot)
    assert [line.strip() for line in text.splitlines() if line.startswith("    (=")] == [
        "(= (f) 0.5)",
        "(= (f) 3)",
        "(= (f) -2.25)",
        "(= (f) 123456)",
        "(= (f) 0.0000001)",
        "(= (f) 250000000000000000000)",
    ]


def test_only_facts_naming_an_object_of_another_type_are_left_out():
    domain_text = (
        "(define (domain fleet) (:requirements :typing) (:types truck - vehicle vehicle place)\n"
        "(:constants depot - place)\n"
        "(:predicates (at ?v - vehicle ?p - place) (home ?p - place)) (:functions (fuel ?v - vehicle))\n"
        "(:action stay :parameters (?v - vehicle ?p - place) :precondition (at ?v ?p) :effect (home ?p)))"
    )
    snapshot = ProblemSnapshot(
        "fleet",
        [("truck", ["t1"]), ("vehicle", []), ("place", ["shop"]), ("object", [])],
        [
            PredicateState(
                "at",
                [fact("at", "t1", "shop"), fact("at", "shop", "t1"), fact("at", "t1", "depot")],
                parameter_types=("vehicle", "place"),
            ),
            PredicateState("home", [fact("home", "t1")], parameter_types=("place",)),
        ],
        [
            FunctionState(
                "fuel",
                [function_item("fuel", "t1", value=3.0), function_item("fuel", "shop", value=1.0)],
                parameter_types=("vehicle",),
            )
        ],
        [fact("home", "shop")],
        supertypes={"truck": "vehicle", "vehicle": "", "place": ""},
    )
    text = problem_text(snapshot)
    # A truck is a vehicle (its super type), and a domain constant is the domain's to check.
    assert "(at t1 shop)" in text and "(at t1 depot)" in text and "(= (fuel t1) 3)" in text
    assert "(at shop t1)" not in text and "(home t1)" not in text and "(fuel shop)" not in text
    read_by_planners(domain_text, text)
    # Without the domain's types nothing is left out (nothing to check against).
    snapshot.supertypes = {}
    assert "(at shop t1)" in problem_text(snapshot)
