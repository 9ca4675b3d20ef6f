"""Plain mirror of ``rosplan_knowledge_msgs/KnowledgeItem`` and the update/query constants.

Fields and constant values are ROSPlan's.  ``initial_time`` is integer nanoseconds (ROS ``time`` is
``secs``/``nsecs``; a float would not give back the exact stamp a REMOVE of timed knowledge must
match).  ``values`` are ``(key, value)`` pairs; keys are labels, ignored by matching.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from plp_rosplan.pddl.rosplan_formulas import ExprToken, FormulaRef, Inequality, Tokens

__all__ = [
    "ADD_GOAL",
    "ADD_KNOWLEDGE",
    "ADD_METRIC",
    "AP_ASSIGN",
    "AP_ASSIGN_CTS",
    "AP_DECREASE",
    "AP_INCREASE",
    "AP_SCALE_DOWN",
    "AP_SCALE_UP",
    "EXPRESSION",
    "FACT",
    "FUNCTION",
    "INEQUALITY",
    "INSTANCE",
    "KNOWLEDGE_TYPES",
    "REMOVE_GOAL",
    "REMOVE_KNOWLEDGE",
    "REMOVE_METRIC",
    "UPDATE_TYPES",
    "ExprToken",
    "FormulaRef",
    "Inequality",
    "KnowledgeItem",
    "Tokens",
    "fact",
    "function",
    "instance",
]

# KnowledgeItem.knowledge_type
INSTANCE, FACT, FUNCTION, EXPRESSION, INEQUALITY = 0, 1, 2, 3, 4
KNOWLEDGE_TYPES = {
    INSTANCE: "INSTANCE",
    FACT: "FACT",
    FUNCTION: "FUNCTION",
    EXPRESSION: "EXPRESSION",
    INEQUALITY: "INEQUALITY",
}
# KnowledgeItem.assign_op
AP_ASSIGN, AP_INCREASE, AP_DECREASE, AP_SCALE_UP, AP_SCALE_DOWN, AP_ASSIGN_CTS = 0, 1, 2, 3, 4, 5
# KnowledgeUpdateService.update_type
ADD_KNOWLEDGE, ADD_GOAL, REMOVE_KNOWLEDGE, REMOVE_GOAL, ADD_METRIC, REMOVE_METRIC = 0, 1, 2, 3, 4, 5
UPDATE_TYPES = {
    ADD_KNOWLEDGE: "ADD_KNOWLEDGE",
    ADD_GOAL: "ADD_GOAL",
    REMOVE_KNOWLEDGE: "REMOVE_KNOWLEDGE",
    REMOVE_GOAL: "REMOVE_GOAL",
    ADD_METRIC: "ADD_METRIC",
    REMOVE_METRIC: "REMOVE_METRIC",
}


@dataclass(slots=True)
class KnowledgeItem:
    knowledge_type: int = INSTANCE
    initial_time: int = 0  # nanoseconds
    is_negative: bool = False
    instance_type: str = ""
    instance_name: str = ""
    attribute_name: str = ""
    values: tuple[tuple[str, str], ...] = ()
    function_value: float = 0.0
    assign_op: int = AP_ASSIGN
    optimization: str = ""
    expr: Tokens = ()
    ineq: Inequality = Inequality()

    def describe(self) -> str:
        """Short human-readable form for log lines, e.g. ``(not (robot_at kenny wp0))``."""
        kind = self.knowledge_type
        if kind == INSTANCE:
            return f"instance {self.instance_name or '*'} - {self.instance_type or '?'}"
        if kind in (FACT, FUNCTION):
            body = " ".join([self.attribute_name or "*", *(v or "*" for _, v in self.values)])
            text = f"({body})"
            if kind == FUNCTION:
                text = f"(= {text} {self.function_value:g})"
            return f"(not {text})" if self.is_negative else text
        if kind == EXPRESSION:
            return f"metric {self.optimization} ({len(self.expr)} tokens)"
        if kind == INEQUALITY:
            return (
                f"inequality type {self.ineq.comparison_type} ({len(self.ineq.lhs)} / "
                f"{len(self.ineq.rhs)} tokens)"
            )
        return f"knowledge_type {kind}"


def fact(
    name: str, *values: str | tuple[str, str], negative: bool = False, initial_time: int = 0
) -> KnowledgeItem:
    """A FACT item; each value is an object name (key left empty) or a ``(key, value)`` pair."""
    return KnowledgeItem(FACT, initial_time, negative, attribute_name=name, values=_pairs(values))


def function(
    name: str,
    *values: str | tuple[str, str],
    value: float = 0.0,
    assign_op: int = AP_ASSIGN,
    initial_time: int = 0,
) -> KnowledgeItem:
    return KnowledgeItem(
        FUNCTION,
        initial_time,
        attribute_name=name,
        values=_pairs(values),
        function_value=value,
        assign_op=assign_op,
    )


def instance(type_name: str, name: str) -> KnowledgeItem:
    return KnowledgeItem(INSTANCE, instance_type=type_name, instance_name=name)


def _pairs(values: Iterable[str | tuple[str, str]]) -> tuple[tuple[str, str], ...]:
    return tuple(v if isinstance(v, tuple) else ("", v) for v in values)
