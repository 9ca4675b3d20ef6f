"""Action costs made integers for Fast Downward, which refuses a fractional one.

ROSPlan's roadmap tools write distances with decimals, and domains add them to ``total-cost``.
Multiplying every cost (the numbers added to ``total-cost``, the values of the functions added to it,
its initial value) by the same power of ten orders plans by cost exactly as before, so the cheapest
plan stays the cheapest; the cost Fast Downward reports is divided back by ``Scaled.factor``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from plp_rosplan.pddl.model import (
    Assign,
    Domain,
    Effect,
    FunctionTerm,
    InitFunction,
    Number,
    Problem,
    When,
)
from plp_rosplan.pddl.walk import children, nodes, with_children

COST = "total-cost"
MAX_DECIMALS = 3  # beyond this, scaling would make costs too large for the search's integers


@dataclass(frozen=True)
class Scaled:
    domain: Domain
    problem: Problem
    factor: int


def integer_costs(domain: Domain, problem: Problem) -> Scaled | None:
    """``domain`` and ``problem`` with every cost an integer; None when they are already, or when no
    power of ten up to ``10**MAX_DECIMALS`` makes them so, or when a function added to the cost is
    also read elsewhere (its other uses would change)."""
    numbers, functions = _cost_parts(domain)
    if functions is None:
        return None
    values = [f.value for f in problem.functions if f.term.name in functions or f.term.name == COST]
    amounts = [*numbers, *values]
    if all(float(a).is_integer() for a in amounts):
        return None
    factor = next(
        (10**d for d in range(1, MAX_DECIMALS + 1) if all(_integral(a * 10**d) for a in amounts)), None
    )
    if factor is None:
        return None
    scaled_functions = [
        InitFunction(f.term, round(f.value * factor))
        if f.term.name in functions or f.term.name == COST
        else f
        for f in problem.functions
    ]
    actions = [replace(a, effect=_scaled_effect(a.effect, factor)) for a in domain.actions]
    return Scaled(replace(domain, actions=actions), replace(problem, functions=scaled_functions), factor)


def _integral(value: float) -> bool:
    return abs(value - round(value)) < 1e-9


def _cost_parts(domain: Domain) -> tuple[list[float], set[str] | None]:
    """The numbers and the functions added to the cost; None for the functions when one of them is
    read anywhere else, or a cost is an expression Fast Downward does not read anyway."""
    numbers: list[float] = []
    functions: set[str] = set()
    other_reads: set[str] = set()
    for action in domain.actions:
        for part in (action.condition, action.duration):
            other_reads |= {n.name for n in nodes(part) if isinstance(n, FunctionTerm)}
        for node in nodes(action.effect):
            if isinstance(node, Assign) and node.target.name == COST:
                if isinstance(node.value, Number):
                    numbers.append(node.value.value)
                elif isinstance(node.value, FunctionTerm):
                    functions.add(node.value.name)
                else:
                    return numbers, None
            elif isinstance(node, Assign):
                other_reads |= {n.name for n in nodes(node.value) if isinstance(n, FunctionTerm)}
            elif isinstance(node, When):
                other_reads |= {n.name for n in nodes(node.condition) if isinstance(n, FunctionTerm)}
    return numbers, None if functions & other_reads else functions


def _scaled_effect(effect: Effect | None, factor: int) -> Effect | None:
    if effect is None:
        return None
    return _scaled(effect, factor)


def _scaled(node, factor: int):
    if isinstance(node, Assign):
        if node.target.name == COST and isinstance(node.value, Number):
            return replace(node, value=Number(round(node.value.value * factor)))
        return node
    if isinstance(node, Number | FunctionTerm):
        return node
    return with_children(node, tuple(_scaled(child, factor) for child in children(node)))
