"""ROSPlan's matching rule: case-insensitive names, "" values as wildcards."""

import pytest

from plp_rosplan.kb.items import (
    EXPRESSION,
    FACT,
    INEQUALITY,
    Inequality,
    KnowledgeItem,
    fact,
    function,
    instance,
)
from plp_rosplan.kb.matching import contains_instance, ground_key, matches


@pytest.mark.parametrize(
    "query, stored, expected",
    [
        (fact("at", "driver", "home"), fact("at", "driver", "home"), True),
        (fact("AT", "Driver", "HOME"), fact("at", "driver", "home"), True),  # case-insensitive
        (
            fact("at", ("who", "driver"), ("where", "home")),
            fact("at", "driver", "home"),
            True,
        ),  # keys ignored
        (fact("at", "", "home"), fact("at", "driver", "home"), True),  # empty value = wildcard
        (fact("at", "driver", "home"), fact("at", "", "home"), False),  # only on the query side
        (fact("", negative=True), fact("at", "driver", "home"), True),  # empty name matches all, any polarity
        (fact("at", "driver", "home", negative=True), fact("at", "driver", "home"), False),
        (fact("at", "driver"), fact("at", "driver", "home"), False),  # arity
        (fact("in", "driver", "home"), fact("at", "driver", "home"), False),
        (function("energy", "r1", value=5), function("energy", "r1", value=9), True),  # value ignored
        (function("energy", "r1"), fact("energy", "r1"), False),  # type
        (instance("place", "Home"), instance("place", "home"), True),
        (instance("place", ""), instance("place", "home"), True),
        (instance("Place", "home"), instance("place", "home"), False),  # type case-sensitive
    ],
)
def test_matches(query, stored, expected):
    assert matches(query, stored) is expected


def test_structural_matching_of_expressions_and_inequalities():
    a = KnowledgeItem(INEQUALITY, ineq=Inequality(1))
    assert matches(a, KnowledgeItem(INEQUALITY, ineq=Inequality(1)))
    assert not matches(a, KnowledgeItem(INEQUALITY, ineq=Inequality(2)))
    assert not matches(a, KnowledgeItem(INEQUALITY, is_negative=True, ineq=Inequality(1)))
    assert matches(
        KnowledgeItem(EXPRESSION, optimization="minimize"), KnowledgeItem(EXPRESSION, optimization="minimize")
    )
    assert not matches(
        KnowledgeItem(EXPRESSION, optimization="minimize"), KnowledgeItem(EXPRESSION, optimization="maximize")
    )


def test_contains_instance():
    assert contains_instance(fact("at", "Driver", "home"), "driver")
    assert not contains_instance(fact("at", "driver", "home"), "truck")
    assert contains_instance(KnowledgeItem(FACT, instance_name="x"), "x")


def test_ground_key_only_without_wildcards():
    assert ground_key(fact("At", "A", "b")) == ("at", ("a", "b"))
    assert ground_key(fact("at", "", "b")) is None
    assert ground_key(fact("")) is None
