"""The one KB matcher: ROSPlan's ``KnowledgeComparitor::containsKnowledge``.

A query item ``a`` matches a stored item ``b`` when the types agree and

* INSTANCE: same ``instance_type`` (case-sensitive) and ``a.instance_name`` empty or equal ignoring case;
* FACT / FUNCTION: ``a.attribute_name`` empty (matches anything, whatever the polarity), or equal names
  ignoring case, equal ``is_negative``, equal arity and every value of ``a`` empty or equal ignoring
  case.  Keys and ``function_value`` are ignored;
* EXPRESSION / INEQUALITY (undefined in ROSPlan's C++): structurally equal.

For speed the state indexes facts and functions by ``ground_key``: for a query with a name and no
empty value, ``matches`` is true exactly when the keys are equal (and, for functions, the polarity), so
a dictionary lookup replaces the scan.
"""

from __future__ import annotations

from plp_rosplan.kb.items import EXPRESSION, FACT, FUNCTION, INEQUALITY, INSTANCE, KnowledgeItem

Key = tuple[str, tuple[str, ...]]


def matches(query: KnowledgeItem, stored: KnowledgeItem) -> bool:
    kind = query.knowledge_type
    if kind != stored.knowledge_type:
        return False
    if kind in (FACT, FUNCTION):
        if not query.attribute_name:
            return True
        if (
            query.is_negative != stored.is_negative
            or len(query.values) != len(stored.values)
            or query.attribute_name.lower() != stored.attribute_name.lower()
        ):
            return False
        return all(not (a and a.lower() != b.lower()) for (_, a), (_, b) in zip(query.values, stored.values))
    if kind == INSTANCE:
        return query.instance_type == stored.instance_type and (
            not query.instance_name or query.instance_name.lower() == stored.instance_name.lower()
        )
    if kind == EXPRESSION:
        return query.optimization == stored.optimization and query.expr == stored.expr
    if kind == INEQUALITY:
        return query.is_negative == stored.is_negative and query.ineq == stored.ineq
    return False


def contains_instance(stored: KnowledgeItem, name: str) -> bool:
    """ROSPlan's "contains instance": used to drop facts and functions of a removed instance."""
    if stored.instance_name == name:
        return True
    lowered = name.lower()
    return any(value.lower() == lowered for _, value in stored.values)


def item_key(item: KnowledgeItem) -> Key:
    return item.attribute_name.lower(), tuple(value.lower() for _, value in item.values)


def ground_key(item: KnowledgeItem) -> Key | None:
    """The index key of a query without wildcards, or None when it has an empty name or value."""
    if not item.attribute_name:
        return None
    values = []
    for _, value in item.values:
        if not value:
            return None
        values.append(value.lower())
    return item.attribute_name.lower(), tuple(values)
