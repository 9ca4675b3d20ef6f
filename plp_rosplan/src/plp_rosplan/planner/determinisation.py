"""PPDDL's probabilistic effects made deterministic, so that the classical engines plan them.

ROSPlan's knowledge base loads PPDDL domains, and their users plan on a determinisation (FF-Replan's
idea): plan as if the robot could pick each action's outcome, execute, and plan again when the world
picked another.  ``all_outcomes`` rewrites the model that way:

- an action with probabilistic effects becomes one action per combination of outcomes, named
  ``<action>_outcome<k>``, with the same parameters and condition, and the chosen outcome's effects
  in place of each ``probabilistic`` (the "nothing happens" remainder is an outcome too, as it can
  be what the plan needs);
- where the problem has no metric, each action costs 1, and an outcome action ``round(-1000 ln p)``
  more (``p`` its outcomes' joint probability); the plan minimises the summed cost, so that the plan
  found is the one most likely to work as planned, and the shortest of those; with a metric of the
  user's, costs are left as written;
- the :rewards fluent ``(reward)`` is a utility, not a state: its effects and a metric on it go.

``original_names`` maps each outcome action back to the action the knowledge base and the action
interfaces know, for the plan's lines.  An action with more than ``MAX_OUTCOMES`` combinations is
refused with its name and count, rather than made into thousands of actions.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field, replace
from typing import cast

from plp_rosplan.pddl.model import (
    Action,
    And,
    Assign,
    Domain,
    Effect,
    FunctionTerm,
    InitFunction,
    Metric,
    Number,
    PDDLError,
    Probabilistic,
    Problem,
    Signature,
    fresh_name,
)
from plp_rosplan.pddl.walk import Node, children, nodes, with_children
from plp_rosplan.plans.plan_lines import format_plan_line, read_plan_lines

MAX_OUTCOMES = 64  # outcome combinations per action
COST_SCALE = 1000.0  # as the PLP compiler's costs: -1000 ln p
_COST = "total-cost"
_REWARD = "reward"
_PPDDL_REQUIREMENTS = frozenset({":probabilistic-effects", ":rewards"})  # no deterministic engine reads them


@dataclass
class Determinised:
    domain: Domain
    problem: Problem
    original_names: dict[str, str] = field(default_factory=dict)  # outcome action -> action
    notes: list[str] = field(default_factory=list)


def all_outcomes(domain: Domain, problem: Problem) -> Determinised | None:
    """The all-outcomes determinisation, or None when no action has a probabilistic effect."""
    if not any(_probabilistic(action.effect) for action in domain.actions):
        return None
    rewarded = ":rewards" in domain.requirements and domain.function(_REWARD) is not None
    metric = problem.metric
    notes: list[str] = []
    if rewarded and metric is not None and _reads_reward(metric):
        metric = None
        notes.append("the metric on (reward) is dropped: plans reach the goal")
    costed = metric is None and domain.function(_COST) is None
    taken = {action.name for action in domain.actions}
    actions: list[Action] = []
    names: dict[str, str] = {}
    split = 0
    for action in domain.actions:
        effect = action.effect
        if rewarded and effect is not None:
            effect = cast(Effect, _without_reward(effect))
        if effect is None or not _probabilistic(effect):
            actions.append(replace(action, effect=_with_cost(effect, 1.0) if costed else effect))
            continue
        split += 1
        for index, (probability, way) in enumerate(_ways(action, effect), start=1):
            chosen = cast(Effect, way)
            name = fresh_name(f"{action.name}_outcome{index}", taken)
            actions.append(
                replace(action, name=name, effect=_with_cost(chosen, probability) if costed else chosen)
            )
            names[name] = action.name
    deterministic = tuple(r for r in domain.requirements if r not in _PPDDL_REQUIREMENTS)
    new_domain = replace(
        domain, requirements=deterministic, actions=actions, functions=list(domain.functions)
    )
    new_problem = replace(problem, functions=list(problem.functions), metric=metric)
    if rewarded:
        new_domain.functions = [f for f in domain.functions if f.name != _REWARD]
        new_problem.functions = [f for f in problem.functions if f.term.name != _REWARD]
    if costed:
        new_domain.functions.append(Signature(_COST))
        new_domain.requirements = tuple(dict.fromkeys((*deterministic, ":action-costs")))
        new_problem.functions.append(InitFunction(FunctionTerm(_COST, ()), 0.0))
        new_problem.metric = Metric("minimize", FunctionTerm(_COST, ()))
        notes.append("each action costs 1, an outcome -1000 ln p more, so that the most likely plan is found")
    notes.insert(
        0,
        f"PPDDL: {split} action(s) with probabilistic effects planned on their all-outcomes "
        f"determinisation ({len(names)} outcome actions)",
    )
    return Determinised(new_domain, new_problem, names, notes)


def _probabilistic(effect: Effect | None) -> bool:
    return effect is not None and any(isinstance(node, Probabilistic) for node in nodes(effect))


def _reads_reward(metric: Metric) -> bool:
    return any(isinstance(node, FunctionTerm) and node.name == _REWARD for node in nodes(metric.expr))


def _without_reward(effect: Node) -> Node:
    if isinstance(effect, Assign):
        return And(()) if effect.target.name == _REWARD else effect
    return with_children(effect, tuple(_without_reward(child) for child in children(effect)))


def _ways(action: Action, effect: Node) -> list[tuple[float, Node]]:
    """Every way the effect can turn out, each with its probability: an outcome inside a universal
    effect is chosen once for all its objects, one inside another outcome with that outcome."""
    if isinstance(effect, Probabilistic):
        branches = [*zip(effect.probabilities, effect.outcomes), (effect.remainder, And(()))]
        ways = [(p * q, way) for p, outcome in branches if p > 1e-9 for q, way in _ways(action, outcome)]
    else:
        parts = [_ways(action, child) for child in children(effect)]
        _bounded(action, math.prod(len(p) for p in parts))
        ways = [
            (math.prod(p for p, _ in picked), with_children(effect, tuple(way for _, way in picked)))
            for picked in itertools.product(*parts)
        ]
    _bounded(action, len(ways))
    return ways


def _bounded(action: Action, count: int) -> None:
    if count > MAX_OUTCOMES:
        raise PDDLError(
            "",
            action.line,
            f"action '{action.name}' has {count} or more combinations of probabilistic outcomes, more "
            f"than {MAX_OUTCOMES}: split it into actions with fewer 'probabilistic' effects",
        )


def _with_cost(effect: Effect | None, probability: float) -> Effect:
    """The effect, plus its action's cost: one per action, so that of equally likely plans the
    shortest is found, and ``-1000 ln p`` for an outcome of probability ``p``."""
    cost = 1 + max(0, round(-COST_SCALE * math.log(probability)))
    increase = Assign("increase", FunctionTerm(_COST, ()), Number(float(cost)))
    parts = () if effect is None else effect.operands if isinstance(effect, And) else (effect,)
    return And((*parts, increase))


def original_plan(plan: str, names: dict[str, str]) -> str:
    """The plan's lines with each outcome action named as the action it came from."""
    return "".join(
        format_plan_line(line.dispatch_time, names.get(line.name, line.name), line.arguments, line.duration)
        for line in read_plan_lines(plan)
    )
