"""Update semantics, queries and listings of ROSPlan's knowledge base."""

import random

from kb_fixtures import NOW, described

from plp_rosplan.kb.items import (
    ADD_GOAL,
    ADD_KNOWLEDGE,
    ADD_METRIC,
    AP_ASSIGN_CTS,
    AP_DECREASE,
    AP_INCREASE,
    AP_SCALE_DOWN,
    AP_SCALE_UP,
    EXPRESSION,
    INEQUALITY,
    REMOVE_GOAL,
    REMOVE_KNOWLEDGE,
    REMOVE_METRIC,
    KnowledgeItem,
    fact,
    function,
    instance,
)
from plp_rosplan.kb.matching import matches
from plp_rosplan.kb.state import KnowledgeState
from plp_rosplan.pddl.rosplan_formulas import (
    CONSTANT,
    DIV,
    EQUALS,
    GREATER,
    LESS,
    OPERATOR,
    SUB,
    ExprToken,
    FormulaRef,
    Inequality,
)
from plp_rosplan.pddl.rosplan_formulas import FUNCTION as F_TOKEN


def add(kb, item, now=NOW):
    assert kb.update(ADD_KNOWLEDGE, item, now) is None


def remove(kb, item, now=NOW):
    assert kb.update(REMOVE_KNOWLEDGE, item, now) is None


def test_adding_an_existing_fact_changes_nothing(amazon):
    before = described(amazon.state.propositions(""))
    add(amazon, fact("AT", "DRIVER", "Home"))
    add(amazon, fact("at", "", "amazon"))  # a wildcard add matches existing facts: no-op
    assert described(amazon.state.propositions("")) == before


def test_adding_the_opposite_polarity_flips_the_stored_fact_in_place(amazon):
    add(amazon, fact("at", "truck", "amazon", negative=True))
    facts = amazon.state.propositions("at")
    assert described(facts) == ["(at driver home)", "(not (at truck amazon))", "(at mydvd amazon)"]
    assert amazon.query([fact("at", "truck", "amazon")]) == [False]
    assert amazon.query([fact("at", "truck", "amazon", negative=True)]) == [True]
    add(amazon, fact("at", "truck", "amazon"))
    assert described(amazon.state.propositions("at"))[1] == "(at truck amazon)"


def test_new_facts_are_appended_with_their_case_and_stamp(amazon):
    add(amazon, fact("At", "Driver", "london", initial_time=0), now=NOW + 5)
    stored = amazon.state.propositions("")[-1]
    assert stored.attribute_name == "At" and stored.initial_time == NOW + 5
    assert amazon.state.propositions("at")[-1].describe() == "(at mydvd amazon)"  # exact filter
    assert described(amazon.state.propositions("At")) == ["(At Driver london)"]


def test_remove_fact_uses_wildcards_and_polarity(amazon):
    add(amazon, fact("path", "home", "london", negative=True))
    remove(amazon, fact("path", "home", ""))
    assert described(amazon.state.propositions("path")) == ["(path amazon home)", "(not (path home london))"]
    remove(amazon, fact(""))  # removes every fact
    assert amazon.state.propositions("") == []


def test_functions(rich):
    st = rich.state
    add(rich, function("ENERGY", "r1", value=5, assign_op=AP_INCREASE))
    add(rich, function("energy", "r2", value=1, assign_op=AP_DECREASE))
    add(rich, function("energy", "r1", value=2, assign_op=AP_SCALE_UP))  # ROSPlan: += (bug kept)
    add(rich, function("energy", "r2", value=3, assign_op=AP_SCALE_DOWN))  # ROSPlan: -=
    add(rich, function("energy", "r1", value=100, assign_op=AP_ASSIGN_CTS))  # no change
    assert [(f.values[0][1], f.function_value) for f in st.function_items("energy")] == [
        ("r1", 57.0),
        ("r2", 77.0),
    ]
    add(rich, function("distance", "hall", "kitchen", value=4, assign_op=AP_INCREASE))  # not stored
    add(rich, function("distance", "kitchen", "hall", value=4))
    assert [f.describe() for f in st.function_items("distance")] == [
        "(= (distance base hall) 3)",
        "(= (distance kitchen hall) 4)",
    ]
    assert rich.query([function("distance", "kitchen", "hall", value=99)]) == [True]  # value ignored
    remove(rich, function("distance", "", ""))
    assert st.function_items("distance") == []


def test_instances(amazon):
    add(amazon, instance("place", "home"))  # exact duplicate
    add(amazon, instance("place", "Home"))  # case differs: a new instance
    assert amazon.state.instance_names("place", False, False) == [
        "home",
        "amazon",
        "london",
        "myhouse",
        "Home",
    ]
    assert amazon.query(
        [instance("place", "home"), instance("place", "HOME"), instance("locatable", "driver")]
    ) == [True, False, False]
    remove(amazon, instance("place", "london"))
    assert "london" not in amazon.state.instance_names("place", False, False)
    assert described(amazon.state.propositions("link")) == []  # every link touched london
    assert len(amazon.state.propositions("")) == 5
    remove(amazon, instance("place", ""))  # every place, and so every fact (all name a place)
    assert amazon.state.instance_names("place", False, False) == []
    assert amazon.state.propositions("") == []
    assert amazon.state.instance_names("driver", False, False) == ["driver"]


def test_constants_are_instances_but_not_duplicated(rich):
    st = rich.state
    add(rich, instance("place", "base"))
    assert st.instance_names("place", False, False) == ["kitchen", "hall"]
    assert st.instance_names("place", True, False) == ["kitchen", "hall", "base"]
    assert rich.query([instance("place", "base")]) == [True]
    assert st.instance_names("item", True, True) == ["r1", "r2", "left", "right"]  # robot, gripper, item
    assert st.instance_names("", False, False) == ["box", "kitchen", "hall", "r1", "r2"]  # sorted types
    assert st.instance_names("", True, False)[-3:] == ["left", "right", "base"]
    assert st.instance_names("nothing", True, True) == []


def test_goals_and_metric(amazon):
    goal = fact("at", "driver", "myhouse")
    assert amazon.update(ADD_GOAL, goal, NOW) is None
    assert amazon.update(ADD_GOAL, fact("AT", "driver", "MYHOUSE"), NOW) is None  # matches: skipped
    assert described(amazon.state.goal_items()) == ["(at mydvd myhouse)", "(at driver myhouse)"]
    assert amazon.update(REMOVE_GOAL, fact("at", "", "myhouse"), NOW) is None
    assert amazon.state.goal_items() == []
    metric = KnowledgeItem(EXPRESSION, optimization="minimize", expr=(ExprToken(CONSTANT, constant=1.0),))
    assert amazon.update(ADD_METRIC, metric, NOW) is None
    assert amazon.state.metric is metric
    assert amazon.update(REMOVE_METRIC, KnowledgeItem(), NOW) is None
    assert amazon.state.metric == KnowledgeItem()


def energy(obj):
    return ExprToken(F_TOKEN, function=FormulaRef("energy", (("r", obj),)))


def ineq(kind, lhs, rhs, negative=False):
    return KnowledgeItem(INEQUALITY, is_negative=negative, ineq=Inequality(kind, lhs, rhs))


def test_inequality_queries_evaluate_prefix_correctly(rich):
    c = lambda v: ExprToken(CONSTANT, constant=v)  # noqa: E731
    sub = ExprToken(OPERATOR, op=SUB)
    div = ExprToken(OPERATOR, op=DIV)
    assert rich.query(
        [
            ineq(GREATER, (energy("r1"),), (c(49.0),)),  # energy r1 = 50
            ineq(EQUALS, (sub, energy("r2"), energy("r1")), (c(31.0),)),  # 81 - 50 (ROSPlan: -31)
            ineq(LESS, (div, energy("R1"), c(2.0)), (c(25.5),)),  # value lookup ignores value case
            ineq(EQUALS, (energy(""),), (c(50.0),)),  # wildcard: first stored energy
            ineq(EQUALS, (energy("nobody"),), (c(0.0),)),  # unknown function value is 0
            ineq(GREATER, (energy("r1"),), (c(49.0),), negative=True),  # is_negative ignored (ROSPlan)
            ineq(GREATER, (div, c(1.0), c(0.0)), (c(0.0),)),  # undefined: false
            KnowledgeItem(EXPRESSION),
        ]
    ) == [True, True, True, True, True, True, False, False]


def test_negative_fact_queries_need_stored_negative_facts(rich):
    assert rich.query(
        [fact("charging", "r2", negative=True), fact("charging", "r1", negative=True), fact("charging", "r1")]
    ) == [True, False, False]


def test_timed_knowledge(rich):
    st = rich.state
    assert [(i.describe(), i.initial_time - NOW) for i in st.timed_knowledge("")] == [
        ("(charging r1)", 10_000_000_000),
        ("(not (free left))", 12_500_000_000),
        ("(= (energy r2) 7)", 20_000_000_000),
    ]
    assert described(st.timed_knowledge("free")) == ["(not (free left))"]
    # Removing needs the exact time; otherwise the stored fact is removed instead.
    remove(rich, fact("charging", "r1", initial_time=NOW + 9_000_000_000))
    assert len(st.timed_knowledge("")) == 3
    remove(rich, fact("charging", "r1", initial_time=NOW + 10_000_000_000))
    assert described(st.timed_knowledge("")) == ["(not (free left))", "(= (energy r2) 7)"]
    add(rich, fact("charging", "r1", initial_time=NOW + 10_000_000_000))
    assert rich.fire_due(NOW + 11_000_000_000) == (1, None)
    assert rich.query([fact("charging", "r1"), fact("free", "left")]) == [True, True]
    assert rich.fire_due(NOW + 30_000_000_000) == (2, None)
    assert rich.query([fact("free", "left"), fact("free", "left", negative=True)]) == [False, False]
    assert [f.function_value for f in st.function_items("energy")] == [50.0, 7.0]
    assert st.timed_knowledge("") == [] and st.next_due is None


def test_clear_keeps_constants_oneof_and_sensed(rich):
    rich.update_oneof([fact("free", "left"), fact("free", "right")])
    rich.set_sensed("free", True)
    assert rich.clear() is None
    st = rich.state
    assert (st.propositions(""), st.function_items(""), st.goal_items(), st.timed_knowledge("")) == (
        [],
        [],
        [],
        [],
    )
    assert st.instance_names("", True, False) == ["left", "right", "base"]
    assert st.metric == KnowledgeItem() and len(st.oneof) == 1
    assert rich.predicate_details("free")[1] is True


def test_oneof_reports_how_many_hold(rich):
    assert rich.update_oneof([fact("free", "left"), fact("at", "r1", "base")]) == (None, 2)
    assert rich.update_oneof([fact("free", "right")]) == (None, 0)


def test_predicate_details_register_sensed_flags(rich):
    assert rich.predicate_details("Free") is None  # exact lookup
    ref, sensed = rich.predicate_details("free")
    assert ref == FormulaRef("free", (("g", "gripper"),)) and sensed is False
    assert rich.state.sensed["free"][1] is False
    rich.set_sensed("free", True)
    assert rich.predicate_details("free")[1] is True


def test_domain_queries(amazon, rich):
    assert amazon.domain_types() == (
        ["place", "locatable", "driver", "truck", "item"],
        ["object", "object", "locatable", "locatable", "locatable"],
    )
    assert rich.domain_types()[1][-1] == ""  # "room" declared without a super type
    assert [p.name for p in amazon.predicates()] == ["at", "in", "link", "path"]
    assert amazon.functions() == []
    assert [f.typed_parameters for f in rich.functions()][1] == (("a", "place"), ("b", "place"))
    assert amazon.operator_details("walk").formula.name == "walk"
    assert amazon.operator_details("Walk") is None


class ListModel:
    """Reference 6.3 applied literally to plain lists (no index), to check the indexed state."""

    def __init__(self):
        self.facts = []

    def add(self, item):
        if any(matches(item, f) for f in self.facts):
            return
        flipped = KnowledgeItem(
            item.knowledge_type,
            item.initial_time,
            not item.is_negative,
            attribute_name=item.attribute_name,
            values=item.values,
        )
        for f in self.facts:
            if matches(flipped, f):
                f.is_negative = not f.is_negative
                return
        self.facts.append(item)

    def remove(self, item):
        self.facts = [f for f in self.facts if not matches(item, f)]


def test_indexed_state_agrees_with_the_literal_rules():
    rng = random.Random(7)
    state, model = KnowledgeState(), ListModel()
    names, objects = ["p", "P", "q", ""], ["a", "A", "b", ""]

    def random_fact():
        name = rng.choice(names)
        values = [rng.choice(objects) for _ in range(rng.choice([1, 2]))]
        return fact(name, *values, negative=rng.random() < 0.3)

    for _ in range(3000):
        item = random_fact()
        if rng.random() < 0.7:
            state.add_knowledge(item, NOW)
            model.add(fact(item.attribute_name, *[v for _, v in item.values], negative=item.is_negative))
        else:
            state.remove_knowledge(item, NOW)
            model.remove(item)
        probe = random_fact()
        assert state.holds(probe) == any(matches(probe, f) for f in model.facts)
    assert described(state.propositions("")) == described(model.facts)
