"""Hostile KB requests, driven through the core the service handlers call (``KnowledgeBase``): what
would break every later generated problem is refused with a reason, nothing changes in memory or on
disk, no request raises, and the problem written afterwards is still one the reader accepts."""

import math
import sqlite3
from pathlib import Path

import pytest

from plp_rosplan.kb.base import KnowledgeBase
from plp_rosplan.kb.items import (
    ADD_GOAL,
    ADD_KNOWLEDGE,
    ADD_METRIC,
    AP_INCREASE,
    EXPRESSION,
    FACT,
    FUNCTION,
    INEQUALITY,
    INSTANCE,
    REMOVE_GOAL,
    REMOVE_KNOWLEDGE,
    KnowledgeItem,
    fact,
    function,
    instance,
)
from plp_rosplan.pddl.reader import read_domain_file, read_problem, read_problem_file
from plp_rosplan.pddl.rosplan_formulas import (
    ADD,
    CONSTANT,
    DIV,
    GREATER,
    OPERATOR,
    SPECIAL,
    UMINUS,
    ExprToken,
    FormulaRef,
    Inequality,
)
from plp_rosplan.pddl.rosplan_formulas import FUNCTION as F_TOKEN
from plp_rosplan.planning.problem import FunctionState, PredicateState, ProblemSnapshot, problem_text

RICH = Path(__file__).resolve().parents[1] / "fixtures" / "kb" / "rich"
NOW = 1_000 * 1_000_000_000
LATER = NOW + 60 * 1_000_000_000


@pytest.fixture
def kb(tmp_path):
    domain = read_domain_file(str(RICH / "domain.pddl"))
    base = KnowledgeBase(domain, str(tmp_path / "kb.db"))
    base.load_problem(read_problem_file(str(RICH / "problem.pddl"), domain), NOW)
    return base


def snapshot(kb):
    st = kb.state
    return (
        [i.describe() for i in st.propositions("")],
        [(i.describe(), i.function_value) for i in st.function_items("")],
        [i.describe() for i in st.goal_items()],
        st.instance_names("", True, False),
        [i.describe() for i in st.timed_knowledge("")],
        st.metric.describe(),
        dict(st.oneof),
    )


def persisted(kb):
    return sqlite3.connect(kb.persist_path).execute("SELECT * FROM state ORDER BY 1, 2").fetchall()


def generated_problem(kb):
    """The problem the problem interface writes from this KB, read back by the reader."""
    st = kb.state
    problem = ProblemSnapshot(kb.domain_name(), now=NOW)
    types, _ = kb.domain_types()
    for type_name in dict.fromkeys([*types, "object"]):
        problem.objects.append((type_name, st.instance_names(type_name, False, False)))
    for ref in kb.predicates():
        problem.predicates.append(
            PredicateState(ref.name, st.propositions(ref.name), st.timed_knowledge(ref.name))
        )
    for ref in kb.functions():
        problem.functions.append(FunctionState(ref.name, st.function_items(ref.name)))
    problem.goals = st.goal_items()
    problem.metric = st.metric
    return read_problem(problem_text(problem), "generated.pddl", kb.domain)


def token(kind, **fields):
    return ExprToken(kind, **fields)


C1 = token(CONSTANT, constant=1.0)
ENERGY_R1 = token(F_TOKEN, function=FormulaRef("energy", (("r", "r1"),)))


def goal(lhs, rhs=(C1,), comparison=GREATER):
    return KnowledgeItem(INEQUALITY, ineq=Inequality(comparison, tuple(lhs), tuple(rhs)))


def metric(expr):
    return KnowledgeItem(EXPRESSION, optimization="minimize", expr=tuple(expr))


BAD_NAMES = ["evil\n(:goal", "a (b) c", "x;y", "a b", "tab\tname", "(", ")", "1st", "-x", "_x", "wp.1", "é"]

# (update_type, item, words of the reason)
REFUSED = [
    *[(ADD_KNOWLEDGE, instance("place", name), "is not a PDDL name") for name in BAD_NAMES],
    (ADD_KNOWLEDGE, instance("place", ""), "instance_name is empty"),
    (ADD_KNOWLEDGE, fact("at", "r9", "base"), "value 0 'r9' is not an instance or a domain constant"),
    (ADD_KNOWLEDGE, fact("at", "r1", "evil)\n(:goal"), "value 1 'evil)\n(:goal' is not an instance"),
    (ADD_KNOWLEDGE, fact("at", "r9", "base", initial_time=LATER), "'r9' is not an instance"),
    (ADD_KNOWLEDGE, fact("holding", "r1", "left", ""), "value 2 is empty"),
    (ADD_KNOWLEDGE, fact("connected", "", "nowhere", initial_time=LATER), "value 0 is empty"),
    (ADD_KNOWLEDGE, KnowledgeItem(FACT, initial_time=LATER), "attribute_name is empty"),
    (ADD_KNOWLEDGE, function("energy", "r9", value=3), "'r9' is not an instance"),
    (ADD_KNOWLEDGE, function("distance", "", "kitchen", value=3), "value 0 is empty"),
    (ADD_KNOWLEDGE, function("energy", "r1", value=math.nan), "function_value nan is not a finite number"),
    (ADD_KNOWLEDGE, function("energy", "r1", value=math.inf), "function_value inf is not a finite number"),
    (ADD_KNOWLEDGE, KnowledgeItem(FUNCTION, function_value=math.nan), "function_value nan is not a finite"),
    (ADD_KNOWLEDGE, function("energy", "r2", value=-math.inf, initial_time=LATER), "-inf is not a finite"),
    (ADD_GOAL, fact("at", "r9", "kitchen"), "'r9' is not an instance"),
    (ADD_GOAL, fact("at", "", "hall"), "value 0 is empty"),
    (ADD_GOAL, goal([token(F_TOKEN, function=FormulaRef("energy", (("r", "r9"),)))]), "'r9' is not an inst"),
    (ADD_GOAL, goal([token(F_TOKEN, function=FormulaRef("energy", (("r", ""),)))]), "value 0 is empty"),
    (ADD_GOAL, goal([ENERGY_R1], [token(CONSTANT, constant=math.nan)]), "constant nan is not a finite"),
    (ADD_METRIC, metric([token(CONSTANT, constant=math.inf)]), "constant inf is not a finite number"),
    (ADD_METRIC, metric([token(OPERATOR, op=ADD)] * 100_000 + [C1] * 100_001), "nested more than"),
    (ADD_GOAL, goal([token(OPERATOR, op=UMINUS)] * 100_000 + [C1]), "nested more than"),
    (ADD_GOAL, goal([token(OPERATOR, op=77), C1, C1]), "unknown operator code 77"),
    (ADD_GOAL, goal([token(99)]), "unknown expr_type 99"),
    (ADD_GOAL, goal([token(SPECIAL, special_type=9)]), "unknown special_type 9"),
    (ADD_GOAL, goal([token(F_TOKEN)]), "FUNCTION token without a function name"),
    (ADD_GOAL, goal([C1], [C1], comparison=200), "unknown ineq.comparison_type 200"),
    (ADD_GOAL, goal([C1, C1]), "left over"),
    (ADD_METRIC, metric([]), "empty"),
    (ADD_KNOWLEDGE, KnowledgeItem(255), "unknown knowledge_type 255"),
    (255, fact("free", "left"), "unknown update_type 255"),
    (ADD_KNOWLEDGE, fact("free", *["left"] * 10_000), "takes 1 value(s), 10000 given"),
    (ADD_KNOWLEDGE, fact("free\n(:goal", "left"), "is not a predicate"),
    (ADD_KNOWLEDGE, instance("(either", "x"), "is not a type"),
    (ADD_KNOWLEDGE, instance("(either place", "x"), "is not a type"),
    (ADD_KNOWLEDGE, KnowledgeItem(INSTANCE, instance_type=")", instance_name="x"), "is not a type"),
]


@pytest.mark.parametrize(
    "update_type, item, words", REFUSED, ids=[repr(r[1].describe())[:60] for r in REFUSED]
)
def test_hostile_update_is_refused_and_changes_nothing(kb, update_type, item, words):
    before, on_disk = snapshot(kb), persisted(kb)
    reason = kb.update(update_type, item, NOW)
    assert reason is not None and words in reason
    assert snapshot(kb) == before and persisted(kb) == on_disk
    generated_problem(kb)


@pytest.mark.parametrize(
    "update_type, item, words", REFUSED, ids=[repr(r[1].describe())[:60] for r in REFUSED]
)
def test_hostile_item_refuses_the_whole_array(kb, update_type, item, words):
    before, on_disk = snapshot(kb), persisted(kb)
    reason = kb.update_array([ADD_KNOWLEDGE, update_type], [fact("free", "right"), item], NOW)
    assert reason is not None and reason.startswith("knowledge[1]") and words in reason
    assert snapshot(kb) == before and persisted(kb) == on_disk


@pytest.mark.parametrize("update_types", [[ADD_KNOWLEDGE], [ADD_KNOWLEDGE] * 5, []])
def test_update_array_with_unpaired_lists_is_refused(kb, update_types):
    items = [fact("free", "right"), instance("place", "attic"), fact("at", "r2", "base")]
    before, on_disk = snapshot(kb), persisted(kb)
    reason = kb.update_array(update_types, items, NOW)
    assert reason == (
        f"update_type has {len(update_types)} entries and knowledge 3; "
        "each knowledge item needs its own update type"
    )
    assert snapshot(kb) == before and persisted(kb) == on_disk


def test_an_increase_beyond_a_float_is_refused(kb):
    assert kb.update(ADD_KNOWLEDGE, function("energy", "r1", value=1.7e308), NOW) is None
    before, on_disk = snapshot(kb), persisted(kb)
    reason = kb.update(ADD_KNOWLEDGE, function("energy", "r1", value=1.7e308, assign_op=AP_INCREASE), NOW)
    assert reason == "(= (energy r1) 1.7e+308) changed by 1.7e+308 would be inf, not a finite number"
    assert snapshot(kb) == before and persisted(kb) == on_disk
    generated_problem(kb)


def test_hostile_one_of_constraints_are_refused(kb):
    for items in (
        [fact("free", "left"), instance("place", "a (b)")],
        [function("energy", "r1", value=math.nan)],
    ):
        reason, _ = kb.update_oneof(items)
        assert reason is not None and reason.startswith("knowledge[")
    assert kb.state.oneof == {}


HOSTILE_QUERIES = [
    goal([token(OPERATOR, op=ADD)] * 100_000 + [C1] * 100_001),
    goal([token(OPERATOR, op=UMINUS)] * 100_000 + [C1]),
    goal([token(OPERATOR, op=DIV), C1, token(CONSTANT, constant=0.0)]),
    goal([token(OPERATOR, op=77), C1, C1]),
    goal([token(99)]),
    goal([token(CONSTANT, constant=math.nan)]),
    goal([C1], [C1], comparison=200),
    goal([]),
    goal([ENERGY_R1, C1]),
    KnowledgeItem(255),
    KnowledgeItem(EXPRESSION, expr=(token(OPERATOR, op=ADD),) * 10),
    fact("at", *["x"] * 10_000),
    instance("(either", "r1"),
]


def test_hostile_queries_answer_false_and_change_nothing(kb):
    before, on_disk = snapshot(kb), persisted(kb)
    assert kb.query(HOSTILE_QUERIES) == [False] * len(HOSTILE_QUERIES)
    assert snapshot(kb) == before and persisted(kb) == on_disk


def test_hostile_removes_and_lookups_do_not_raise(kb):
    for update_type, item in [
        (REMOVE_KNOWLEDGE, instance("place", "evil\n(:goal")),
        (REMOVE_KNOWLEDGE, fact("at", "r9", "")),
        (REMOVE_KNOWLEDGE, function("energy", "r9", value=math.nan)),
        (REMOVE_GOAL, fact("at", "r9", "kitchen")),
        (REMOVE_GOAL, goal([token(OPERATOR, op=ADD)] * 100_000 + [C1] * 100_001)),
    ]:
        kb.update(update_type, item, NOW)
    assert kb.operator_details("no\n(such") is None
    assert kb.predicate_details("no\n(such") is None
    assert kb.state.instance_names("(either", True, True) == []
    generated_problem(kb)


LEGITIMATE_NAMES = ["wp0", "robot_1", "kenny-1", "Robot_1", "a", "x-y_z-9"]


def test_legitimate_updates_are_accepted(kb):
    for name in LEGITIMATE_NAMES:
        assert kb.update(ADD_KNOWLEDGE, instance("place", name), NOW) is None
    assert kb.update(ADD_KNOWLEDGE, fact("connected", "WP0", "kenny-1"), NOW) is None  # names ignore case
    assert kb.update(ADD_KNOWLEDGE, fact("at", "r2", "robot_1", initial_time=LATER), NOW) is None
    assert kb.update(ADD_KNOWLEDGE, function("distance", "wp0", "base", value=2.5), NOW) is None
    assert kb.update(ADD_KNOWLEDGE, function("energy", "r1", value=5, assign_op=AP_INCREASE), NOW) is None
    assert kb.update(ADD_GOAL, fact("at", "r1", "x-y_z-9"), NOW) is None
    assert kb.update(ADD_GOAL, goal([ENERGY_R1]), NOW) is None
    # a wildcard that matches a stored item changes or keeps that item: it is never stored itself
    assert kb.update(ADD_KNOWLEDGE, fact("at", "", "base"), NOW) is None
    assert (
        kb.update(ADD_KNOWLEDGE, KnowledgeItem(FUNCTION, attribute_name="energy", values=(("", ""),)), NOW)
        is None
    )
    # an instance added earlier in the same array is declared for the items after it
    items = [instance("robot", "kenny"), fact("at", "kenny", "wp0"), function("energy", "kenny", value=1)]
    assert kb.update_array([ADD_KNOWLEDGE] * 3, items, NOW) is None
    problem = generated_problem(kb)
    assert {o.name for o in problem.objects} >= {n.lower() for n in LEGITIMATE_NAMES} | {"kenny"}
    assert any(
        f.atom.predicate == "at" and [a.name for a in f.atom.args] == ["kenny", "wp0"] for f in problem.facts
    )
