"""The PDDL problem text ROSPlan's problem interface writes from the knowledge base.

For the problems ROSPlan writes correctly the text matches ROSPlan's byte for byte (its tests compare
strings), so this writer follows the C++ generator's layout: one objects line per type, an empty line
after every predicate's facts, another after its timed literals if it has any, ``(not(`` without a
space in goals, ``%g`` numbers.  It takes a ``ProblemSnapshot`` (the KB services' answers as
``kb.items.KnowledgeItem``) so it is tested without a KB.

Where ROSPlan's text is not a problem a planner reads, this one differs, so that every problem it
writes is valid PDDL for its domain:

* objects of type ``object`` (all objects of an untyped domain) are written, bare, on the last
  objects line (ROSPlan leaves them out, and planners then refuse the undeclared names);
* an object the KB holds under several types is written once, as ``name - (either a b)``;
* a number ``%g`` would print with an exponent (``1.01234e+06``, which PDDL has not) is written in
  full positional form;
* a unary minus token prints as ``(- x)``, where ROSPlan prints nothing (its own KB never produces
  that token in problem expressions; it writes ``(- 0 x)``);
* a fact or function value naming an object of another type than its predicate's (function's)
  parameter is left out of ``:init``: ROSPlan's KB loads such a slip from a problem file, planners
  refuse it, and no action can use it.  Goals are written as they are.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from decimal import Decimal

from plp_rosplan.kb.items import EXPRESSION, FACT, KnowledgeItem
from plp_rosplan.pddl.model import type_members
from plp_rosplan.pddl.rosplan_formulas import (
    ADD,
    CONSTANT,
    DIV,
    DURATION,
    EQUALS,
    FUNCTION,
    GREATER,
    GREATEREQ,
    HASHT,
    LESS,
    LESSEQ,
    MUL,
    OPERATOR,
    SUB,
    TOTAL_TIME,
    UMINUS,
    ExprToken,
)

_OPERATOR_TEXT = {ADD: "(+", SUB: "(-", MUL: "(*", DIV: "(/", UMINUS: "(-"}
_SPECIAL_TEXT = {HASHT: "#t", TOTAL_TIME: "(total-time)", DURATION: "?duration"}
# ROSPlan's spacing, kept because generated problems are compared as strings.
_COMPARISON_TEXT = {GREATER: "> ", GREATEREQ: ">= ", LESS: "<", LESSEQ: "<= ", EQUALS: "="}
# Timed values are written relative to one second from now: the planner's time 0 is when the plan starts.
_PLAN_START_DELAY = 1.0
_NANOSECONDS = 1e9


@dataclass
class PredicateState:
    name: str
    facts: list[KnowledgeItem] = field(default_factory=list)  # state/propositions
    timed: list[KnowledgeItem] = field(default_factory=list)  # state/timed_knowledge
    parameter_types: tuple[str, ...] = ()  # domain/predicates; none known: facts are not type-checked


@dataclass
class FunctionState:
    name: str
    values: list[KnowledgeItem] = field(default_factory=list)  # state/functions
    parameter_types: tuple[str, ...] = ()  # domain/functions


@dataclass
class ProblemSnapshot:
    """What the KB says, in the order ROSPlan asks: types → instances, predicates, functions, goals."""

    domain_name: str
    # (type, instances) in domain/types order, then ("object", instances of the root type)
    objects: list[tuple[str, list[str]]] = field(default_factory=list)
    predicates: list[PredicateState] = field(default_factory=list)
    functions: list[FunctionState] = field(default_factory=list)
    goals: list[KnowledgeItem] = field(default_factory=list)
    metric: KnowledgeItem | None = None
    now: int = 0  # KB time in nanoseconds when the snapshot was taken
    supertypes: dict[str, str] = field(default_factory=dict)  # domain/types: type -> its super type


def _number(value: float) -> str:
    text = f"{value:g}"
    return text if "e" not in text else format(Decimal(repr(value)).normalize(), "f")


def expression_text(tokens: Sequence[ExprToken]) -> str:
    """Prefix tokens as PDDL, each token preceded by one space; operators close after their operands."""
    parts: list[str] = []
    operands_needed: list[int] = []
    for token in tokens:
        if token.expr_type == OPERATOR:
            parts.append(" " + _OPERATOR_TEXT.get(token.op, "(?"))
            operands_needed.append(1 if token.op == UMINUS else 2)
            continue
        if token.expr_type == CONSTANT:
            parts.append(" " + _number(token.constant))
        elif token.expr_type == FUNCTION:
            parts.append(
                " " + _atom_text(token.function.name, [value for _, value in token.function.typed_parameters])
            )
        else:
            parts.append(" " + _SPECIAL_TEXT.get(token.special_type, "#t"))
        while operands_needed:
            operands_needed[-1] -= 1
            if operands_needed[-1] > 0:
                break
            operands_needed.pop()
            parts.append(")")
    parts.append(")" * len(operands_needed))
    return "".join(parts)


def _atom_text(name: str, values: Sequence[str]) -> str:
    return "(" + name + "".join(" " + value for value in values) + ")"


def _item_atom(item: KnowledgeItem) -> str:
    return _atom_text(item.attribute_name, [value for _, value in item.values])


def _literal_text(item: KnowledgeItem) -> str:
    atom = _item_atom(item)
    return f"(not {atom})" if item.is_negative else atom


def _offset(time: int, now: int) -> str:
    return _number((time - now) / _NANOSECONDS - _PLAN_START_DELAY)


class _TypeCheck:
    """Whether an item's declared objects are of its predicate's or function's parameter types."""

    def __init__(self, snapshot: ProblemSnapshot):
        self.object_types: dict[str, set[str]] = {}
        for type_name, instances in snapshot.objects:
            for name in instances:
                self.object_types.setdefault(name, set()).add(type_name)
        self.supertypes = snapshot.supertypes

    def _ancestors(self, type_name: str) -> set[str]:
        chain = {type_name, "object"}
        parent = self.supertypes.get(type_name)
        while parent and parent not in chain:
            chain.add(parent)
            parent = self.supertypes.get(parent)
        return chain

    def fits(self, item: KnowledgeItem, parameter_types: Sequence[str]) -> bool:
        if not self.supertypes:
            return True  # the domain's types are not known: nothing to check against
        for (_, name), wanted in zip(item.values, parameter_types):
            held = self.object_types.get(name)
            if wanted in ("", "object") or held is None:
                continue  # any type; or a domain constant, which the domain itself type-checks
            wanted_members = set(type_members(wanted))
            if not any(self._ancestors(t) & wanted_members for t in held):
                return False
        return True


def problem_text(snapshot: ProblemSnapshot) -> str:
    out = ["(define (problem task)\n", f"(:domain {snapshot.domain_name})\n", "(:objects\n"]
    out.extend(_objects_lines(snapshot.objects))
    out.append(")\n(:init\n")
    check = _TypeCheck(snapshot)
    for predicate in snapshot.predicates:
        types = predicate.parameter_types
        out.extend(f"    {_literal_text(fact)}\n" for fact in predicate.facts if check.fits(fact, types))
        out.append("\n")
        timed = [fact for fact in predicate.timed if check.fits(fact, types)]
        out.extend(
            f"    (at {_offset(fact.initial_time, snapshot.now)} {_literal_text(fact)})\n" for fact in timed
        )
        if timed:
            out.append("\n")
    later = snapshot.now + int(_PLAN_START_DELAY * _NANOSECONDS)
    for function in snapshot.functions:
        for value in (v for v in function.values if check.fits(v, function.parameter_types)):
            assignment = f"(= {_item_atom(value)} {_number(value.function_value)})"
            if value.initial_time > later:
                assignment = f"(at {_offset(value.initial_time, snapshot.now)} {assignment})"
            out.append(f"    {assignment}\n")
        out.append("\n")
    out.append(")\n(:goal (and\n")
    out.extend(f"    {condition_text(goal)}\n" for goal in snapshot.goals)
    out.append("))\n")
    metric = snapshot.metric
    if metric is not None and metric.knowledge_type == EXPRESSION:
        out.append(f"(:metric {metric.optimization}{expression_text(metric.expr)})\n")
    out.append(")\n")
    return "".join(out)


def _objects_lines(objects: Sequence[tuple[str, Sequence[str]]]) -> list[str]:
    """ROSPlan's line per type, then the objects of several types, then the bare ``object`` ones.

    Bare names must come last: read back, a bare name takes the type of the next ``- type``.
    """
    types_of: dict[str, list[str]] = {}
    for type_name, instances in objects:
        for name in instances:
            held = types_of.setdefault(name, [])
            if type_name not in held:
                held.append(type_name)
    for held in types_of.values():
        if len(held) > 1 and "object" in held:
            held.remove("object")  # every object is an object: the other types say more
    lines = []
    for type_name, _ in objects:
        if type_name == "object":
            continue
        names = [n for n, held in types_of.items() if held == [type_name]]
        if names:
            lines.append("    " + "".join(name + " " for name in names) + "- " + type_name + "\n")
    lines += [f"    {n} - (either {' '.join(held)})\n" for n, held in types_of.items() if len(held) > 1]
    bare = [n for n, held in types_of.items() if held == ["object"]]
    if bare:
        lines.append("    " + " ".join(bare) + "\n")
    return lines


def condition_text(item: KnowledgeItem) -> str:
    """A FACT or INEQUALITY item as ROSPlan writes goals: ``(p a)``, ``(not(p a))``, ``(>=  (f a) 5)``."""
    if item.knowledge_type == FACT:
        text = _item_atom(item)
    else:
        text = (
            "("
            + _COMPARISON_TEXT.get(item.ineq.comparison_type, "=")
            + expression_text(item.ineq.lhs)
            + expression_text(item.ineq.rhs)
            + ")"
        )
    return f"(not{text})" if item.is_negative else text
