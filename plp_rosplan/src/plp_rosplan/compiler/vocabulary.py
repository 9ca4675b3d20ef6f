"""What the whole library says about names, before any action is compiled.

* **Observed values**: a parameter an observe PLP observes (``observation_goal_parameter``), and the
  result parameter of an observe-condition or detect PLP.  Their ``kv_`` facts say "the value is
  known"; every PLP with an input or execution parameter of that name (a *consumer*) requires it.
* **Numeric fluents**: names some effect assigns a number (``energy := energy - 2``, or an achieve
  goal ``energy = 10``).  Comparisons over them are planned; over anything else they are monitored
  by the dispatcher at run time and reported.
* **Planned booleans**: names some effect sets ``TRUE``/``FALSE``.  ``X = TRUE`` conditions on them
  are predicates even where ``X`` is a PLP variable.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from plp_rosplan.plp.conditions import (
    AndCondition,
    AssignmentEffect,
    Condition,
    ConditionalEffect,
    Effect,
    ForallCondition,
    ForallEffect,
    FormulaCondition,
    ParameterRef,
    condition_names,
)
from plp_rosplan.plp.expression_tree import Boolean, Comparison, Expr, Indexed, Name, Null, String
from plp_rosplan.plp.kinds import profile
from plp_rosplan.plp.plp_model import (
    PLP,
)
from plp_rosplan.plp.robot_scope import robot_parameter


@dataclass(frozen=True)
class ObservedValue:
    """A value some module observes: its ``kv_`` predicate and who produces it."""

    name: str
    arity: int
    producers: tuple[str, ...]


@dataclass(frozen=True)
class Vocabulary:
    observed: Mapping[str, ObservedValue] = field(default_factory=dict)
    fluents: frozenset[str] = frozenset()
    booleans: frozenset[str] = frozenset()
    plp_names: tuple[str, ...] = ()
    robot_scoped: frozenset[str] = frozenset()  # PLPs whose module is per robot (plp.robot_scope)


def sensed_condition(plp: PLP) -> Condition | None:
    """The condition an observe-condition or detect PLP senses."""
    return profile(plp).sensed_condition(plp)


def sensed_value_name(plp: PLP) -> str | None:
    """The value a sensing PLP makes known: its result parameter (a detect PLP without one: its
    own name)."""
    return profile(plp).sensed_value_name(plp)


def produced_value(plp: PLP) -> ParameterRef | None:
    """The value ``plp`` makes known, with the index fields the ``kv_`` fact takes, if any.

    A sensing PLP's result indexes by the fields it is declared with, or else by the execution
    parameters its condition reads (in their declaration order).
    """
    observed = profile(plp).observed_parameter(plp)
    if observed is not None:
        return observed
    name = sensed_value_name(plp)
    if name is None:
        return None
    declared = plp.parameter(name)
    if declared is not None:
        return ParameterRef(name, declared.fields, declared.line)
    condition = sensed_condition(plp)
    read = {use.name for use in condition_names(condition)} if condition is not None else set()
    return ParameterRef(name, tuple(p.name for p in plp.execution_parameters if p.name in read), plp.line)


def conditions_made_true(plp: PLP) -> tuple[Condition, ...]:
    """Conditions the module makes hold, read as effects: an achieve goal, a maintained condition."""
    made_true = profile(plp).made_true(plp)
    return () if made_true is None else (made_true,)


def _assignments(effect: Effect) -> Iterator[tuple[str, Expr]]:
    match effect:
        case AssignmentEffect(target=target, value=value):
            yield target.name, value
        case ForallEffect(body=body) | ConditionalEffect(effect=body):
            yield from _assignments(body)


def _goal_assignments(condition: Condition) -> Iterator[tuple[str, Expr]]:
    match condition:
        case FormulaCondition(left=Name(name=name) | Indexed(name=name), operator=Comparison.EQ, right=value):
            yield name, value
        case AndCondition(operands=operands):
            for operand in operands:
                yield from _goal_assignments(operand)
        case ForallCondition(body=body):
            yield from _goal_assignments(body)


def build_vocabulary(plps: Mapping[str, PLP]) -> Vocabulary:
    """The library-wide facts, gathered in PLP name order so the output does not depend on files."""
    producers: dict[str, list[str]] = {}
    arity: dict[str, int] = {}
    fluents: set[str] = set()
    booleans: set[str] = set()
    for name in sorted(plps):
        plp = plps[name]
        produced = produced_value(plp)
        if produced is not None:
            producers.setdefault(produced.name, []).append(plp.name)
            arity.setdefault(produced.name, len(produced.fields))
        assigned = [a for e in plp.side_effects for a in _assignments(e)]
        assigned += [a for c in conditions_made_true(plp) for a in _goal_assignments(c)]
        for target, value in assigned:
            if isinstance(value, Boolean):
                booleans.add(target)
            elif not isinstance(value, (Null, String)):
                fluents.add(target)
    observed = {n: ObservedValue(n, arity[n], tuple(p)) for n, p in producers.items()}
    robot_scoped = frozenset(name for name, plp in plps.items() if robot_parameter(plp) is not None)
    return Vocabulary(observed, frozenset(fluents), frozenset(booleans), tuple(sorted(plps)), robot_scoped)
