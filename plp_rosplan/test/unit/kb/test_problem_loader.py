"""Problem loading on ROSPlan's amazon test problem and the rich fixture."""

from kb_fixtures import NOW, described, load

from plp_rosplan.kb.items import EXPRESSION, FACT, INEQUALITY, KnowledgeItem
from plp_rosplan.pddl.rosplan_formulas import (
    ADD,
    CONSTANT,
    FUNCTION,
    GREATEREQ,
    LESS,
    MUL,
    OPERATOR,
    SUB,
    ExprToken,
    FormulaRef,
)


def test_amazon_state_as_rosplan_reports_it(amazon):
    st = amazon.state
    assert amazon.domain_name() == "driverlog-simple"
    assert st.instance_names("place", False, False) == ["home", "amazon", "london", "myhouse"]
    assert st.instance_names("driver", False, False) == ["driver"]
    links = st.propositions("link")
    assert described(links) == [
        "(link amazon london)",
        "(link london amazon)",
        "(link london myhouse)",
        "(link myhouse london)",
    ]
    assert links[0].values == (("x", "amazon"), ("y", "london"))  # keys = declared labels
    assert all(f.initial_time == NOW and f.knowledge_type == FACT for f in st.propositions(""))
    assert described(st.propositions(""))[:3] == [
        "(at driver home)",
        "(at truck amazon)",
        "(at mydvd amazon)",
    ]
    assert described(st.goal_items()) == ["(at mydvd myhouse)"]
    assert st.goal_items()[0].values == (("item", "mydvd"), ("loc", "myhouse"))
    assert st.metric == KnowledgeItem()
    assert st.timed_knowledge("at") == [] and st.function_items("link") == []


def test_rich_goals_metric_and_negative_init(rich):
    st = rich.state
    goals = st.goal_items()
    assert [(g.knowledge_type, g.is_negative) for g in goals] == [
        (FACT, False),
        (FACT, True),
        (INEQUALITY, False),
        (INEQUALITY, True),
        (FACT, False),
        (FACT, False),
    ]
    energy_r1 = ExprToken(FUNCTION, function=FormulaRef("energy", (("r", "r1"),)))
    assert goals[2].ineq.comparison_type == GREATEREQ and goals[2].ineq.lhs == (energy_r1,)
    assert goals[3].ineq.comparison_type == LESS
    assert goals[3].ineq.rhs == (
        ExprToken(OPERATOR, op=SUB),
        ExprToken(CONSTANT, constant=5.0),
        ExprToken(CONSTANT, constant=2.0),
    )
    assert described(goals[4:]) == ["(free left)", "(free right)"]  # the "or", walked as ROSPlan does
    assert st.metric.knowledge_type == EXPRESSION and st.metric.optimization == "minimize"
    assert st.metric.initial_time == 0  # ROSPlan's state/metric: the item's default time, not the load time
    assert st.metric.expr == (
        ExprToken(OPERATOR, op=ADD),
        ExprToken(FUNCTION, function=FormulaRef("total-cost")),
        ExprToken(OPERATOR, op=MUL),
        ExprToken(CONSTANT, constant=2.0),
        energy_r1,
    )
    assert rich.query(
        [KnowledgeItem(FACT, attribute_name="charging", values=(("", "r2"),), is_negative=True)]
    ) == [True]


def test_or_goals_are_reported():
    from kb_fixtures import fixture

    from plp_rosplan.kb.problem_loader import problem_items
    from plp_rosplan.pddl.reader import read_domain_file, read_problem_file

    d = read_domain_file(fixture("rich/domain.pddl"))
    items = problem_items(d, read_problem_file(fixture("rich/problem.pddl"), d), NOW)
    assert items.warnings == [
        "goal contains 'or': its parts are stored as separate goals, as ROSPlan does, "
        "which asks for all of them"
    ]


def test_untyped_objects_are_of_type_object():
    kb = load("test_domain/domain.pddl", "test_domain/test_problem.pddl")
    assert kb.state.instance_names("object", False, False) == ["ball"]
    assert kb.domain_types() == ([], [])
