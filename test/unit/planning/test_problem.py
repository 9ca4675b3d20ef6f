from plp_rosplan.kb.items import EXPRESSION, INEQUALITY, KnowledgeItem, fact
from plp_rosplan.kb.items import function as function_item
from plp_rosplan.pddl.model import And, Atom
from plp_rosplan.pddl.reader import read_domain_file, read_problem_file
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
    assert problem_text(snapshot_as_the_kb_holds_it(pddl_dir, "amazon")) == AMAZON_EXPECTED


def function(name, *args):
    return ExprToken(FUNCTION, function=FormulaRef(name, tuple(("", a) for a in args)))


def inequality(comparison, lhs, rhs, negative=False):
    return KnowledgeItem(INEQUALITY, is_negative=negative, ineq=Inequality(comparison, lhs, rhs))


def test_timed_literals_functions_negative_goals_and_metric():
    snapshot = ProblemSnapshot(
        "d",
        [("robot", ["r1"]), ("object", ["ignored"]), ("place", [])],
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
    assert problem_text(snapshot) == (
        "(define (problem task)\n(:domain d)\n(:objects\n    r1 - robot\n)\n(:init\n"
        "    (p r1)\n    (not (p r2))\n\n    (at 11.5 (not (p r1)))\n\n\n"
        "    (= (energy r1) 10)\n    (at 30 (= (energy r1) 0.5))\n\n)\n"
        "(:goal (and\n    (not(p r1))\n    (>=  (energy r1) 5)\n))\n(:metric minimize (total-time))\n)\n"
    )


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
    assert problem_text(ProblemSnapshot("d", goals=[goal])).endswith("    (not(< (f) 1.01234e+06))\n))\n)\n")
