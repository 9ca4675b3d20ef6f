"""Refused updates say why and change nothing (a deliberate deviation from ROSPlan)."""

import pytest
from kb_fixtures import NOW, described

from plp_rosplan.kb.items import (
    ADD_GOAL,
    ADD_KNOWLEDGE,
    ADD_METRIC,
    EXPRESSION,
    FUNCTION,
    INEQUALITY,
    REMOVE_KNOWLEDGE,
    KnowledgeItem,
    fact,
    function,
    instance,
)
from plp_rosplan.pddl.rosplan_formulas import (
    ADD,
    CONSTANT,
    OPERATOR,
    ExprToken,
    FormulaRef,
    Inequality,
)
from plp_rosplan.pddl.rosplan_formulas import FUNCTION as F_TOKEN


def snapshot(kb):
    st = kb.state
    return (
        described(st.propositions("")),
        described(st.function_items("")),
        described(st.goal_items()),
        st.instance_names("", True, False),
        described(st.timed_knowledge("")),
        st.metric,
    )


c1 = ExprToken(CONSTANT, constant=1.0)


@pytest.mark.parametrize(
    "update_type, item, words",
    [
        (
            ADD_KNOWLEDGE,
            fact("atx", "r1", "base"),
            "attribute_name 'atx' is not a predicate of domain 'rich-robot'",
        ),
        (ADD_KNOWLEDGE, fact("at", "r1"), "predicate 'at' takes 2 value(s), 1 given"),
        (REMOVE_KNOWLEDGE, fact("free", "a", "b"), "predicate 'free' takes 1 value(s), 2 given"),
        (ADD_KNOWLEDGE, function("power", "r1", value=3), "'power' is not a function"),
        (ADD_KNOWLEDGE, function("energy", "r1", value=3, assign_op=9), "unknown assign_op 9"),
        (ADD_KNOWLEDGE, instance("Place", "x"), "instance_type 'Place' is not a type"),
        (ADD_KNOWLEDGE, instance("place", ""), "instance_name is empty"),
        (7, fact("free", "left"), "unknown update_type 7"),
        (ADD_KNOWLEDGE, KnowledgeItem(9), "unknown knowledge_type 9"),
        (ADD_KNOWLEDGE, KnowledgeItem(EXPRESSION), "has no effect; use ADD_METRIC"),
        (ADD_GOAL, instance("place", "x"), "goals are FACT or INEQUALITY"),
        (
            ADD_GOAL,
            KnowledgeItem(INEQUALITY, ineq=Inequality(0, (ExprToken(OPERATOR, op=ADD), c1), (c1,))),
            "ineq.LHS: malformed expression",
        ),
        (
            ADD_GOAL,
            KnowledgeItem(
                INEQUALITY, ineq=Inequality(0, (c1,), (ExprToken(F_TOKEN, function=FormulaRef("x")),))
            ),
            "ineq.RHS token 0: 'x' is not a function",
        ),
        (
            ADD_GOAL,
            KnowledgeItem(
                INEQUALITY, ineq=Inequality(0, (c1,), (ExprToken(F_TOKEN, function=FormulaRef("energy")),))
            ),
            "function 'energy' takes 1 value(s), 0 given",
        ),
        (
            ADD_GOAL,
            KnowledgeItem(INEQUALITY, ineq=Inequality(8, (c1,), (c1,))),
            "unknown ineq.comparison_type 8",
        ),
        (ADD_METRIC, fact("free", "left"), "ADD_METRIC needs an EXPRESSION item"),
        (ADD_METRIC, KnowledgeItem(EXPRESSION, optimization="min", expr=(c1,)), "'minimize' or 'maximize'"),
        (ADD_METRIC, KnowledgeItem(EXPRESSION, optimization="minimize"), "expr: malformed expression: empty"),
    ],
)
def test_refused_updates(rich, update_type, item, words):
    before = snapshot(rich)
    reason = rich.update(update_type, item, NOW)
    assert reason is not None and words in reason
    assert snapshot(rich) == before


def test_wildcards_stay_valid(rich):
    assert rich.update(REMOVE_KNOWLEDGE, fact("at", "", "base"), NOW) is None
    assert rich.update(REMOVE_KNOWLEDGE, instance("place", ""), NOW) is None
    assert rich.update(REMOVE_KNOWLEDGE, KnowledgeItem(FUNCTION), NOW) is None
    assert rich.update(ADD_KNOWLEDGE, fact("FREE", "right"), NOW) is None  # names are case-insensitive


def test_update_array_is_all_or_nothing(rich):
    before = snapshot(rich)
    reason = rich.update_array(
        [ADD_KNOWLEDGE, REMOVE_KNOWLEDGE, ADD_KNOWLEDGE],
        [fact("free", "right"), fact("at", "", ""), fact("fre", "right")],
        NOW,
    )
    assert reason.startswith("knowledge[2] (fre right): attribute_name 'fre' is not a predicate")
    assert snapshot(rich) == before
    assert (
        rich.update_array([ADD_KNOWLEDGE, REMOVE_KNOWLEDGE], [fact("free", "right"), fact("at", "", "")], NOW)
        is None
    )
    assert described(rich.state.propositions("free")) == ["(free left)", "(free right)"]
    assert rich.state.propositions("at") == []


def test_refused_oneof(rich):
    reason, _ = rich.update_oneof([fact("free", "left"), fact("nope")])
    assert reason.startswith("knowledge[1]") and rich.state.oneof == {}
