"""Which robot works towards which goal, so that a fleet's plan ends early and stays likely.

A plan that minimises the summed cost (the compiled costs are -1000 ln p) piles the work on one
robot whenever that saves a few moves, and the scheduled plan then lasts as long as that robot's
queue.  Here each goal atom is given to one *agent* (an object of the type the compiler's per-robot
locks take, ``(idle_grasp_cup ?robot)``, ``(free_arm ?robot)``): among the assignments whose
estimated cost is within ``COST_TOLERANCE`` of the cheapest, the one whose busiest agent finishes
first, and of those the cheapest.

The estimates come from the sequential form grounded once: per agent, with the other agents left
out, the delete-relaxed cost of every fact from the current state (h_add), and per goal the cost
and the summed durations of its relaxed plan.  An agent's load is the sum of its goals' durations.
A goal that names agents can go only to them (their subproblem is the only one holding them).
The search over assignments is exact (branch and bound, goals with the longest durations first)
up to ``_MOST_NODES`` nodes, and keeps the best found beyond that.

``FleetSplitUnavailable`` says why a problem is not one for this: fewer than two agents or goals,
a goal that is not a conjunction of positive facts, a formula beyond conjunctions of literals, or
a goal no agent reaches alone.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from itertools import product

from plp_rosplan.compiler.naming import FREE_RESOURCE_PREFIX, IDLE_MODULE_PREFIX
from plp_rosplan.pddl.model import (
    And,
    Assign,
    Atom,
    Constant,
    Domain,
    Formula,
    Not,
    Number,
    Problem,
    Variable,
)
from plp_rosplan.planner.sequential_form import effect_conjuncts

# Plans whose success probabilities are within 10% of each other count as equally likely.
COST_TOLERANCE = 1000 * math.log(1 / 0.9)
ROBOT_TYPE_NAME = "robot"
_MOST_NODES = 200_000  # assignments the exact search visits before it keeps the best found
_MOST_GROUND_ACTIONS = 200_000
_MOST_STATES = 5_000  # states one robot's single-goal search visits before it estimates instead

Fact = tuple[str, tuple[str, ...]]


class FleetSplitUnavailable(Exception):
    """The problem is not split among agents; the message says why."""


def agent_type(domain: Domain) -> str | None:
    """The type the compiler's per-robot locks take, else a declared type named ``robot``."""
    locked = {
        p.params[0].type
        for p in domain.predicates
        if p.name.startswith((FREE_RESOURCE_PREFIX, IDLE_MODULE_PREFIX)) and len(p.params) == 1
    }
    declared = {t.name for t in domain.types}
    locked &= declared
    if len(locked) == 1:
        return next(iter(locked))
    if not locked and ROBOT_TYPE_NAME in declared:
        return ROBOT_TYPE_NAME
    return None


def objects_by_type(domain: Domain, problem: Problem) -> dict[str, list[str]]:
    """Every type's objects and constants, a subtype's counted in its parents."""
    parent = {t.name: t.type for t in domain.types}
    found: dict[str, list[str]] = {}
    for item in [*domain.constants, *problem.objects]:
        kind: str | None = item.type
        seen: set[str] = set()
        while kind is not None and kind not in seen:
            seen.add(kind)
            if item.name not in found.setdefault(kind, []):
                found[kind].append(item.name)
            kind = parent.get(kind) if kind != "object" else None
        if item.name not in found.setdefault("object", []):
            found["object"].append(item.name)
    return found


def agents_of(domain: Domain, problem: Problem) -> list[str]:
    kind = agent_type(domain)
    return objects_by_type(domain, problem).get(kind, []) if kind is not None else []


def goal_atoms(problem: Problem) -> list[Fact]:
    goal = problem.goal
    parts: Sequence[Formula] = goal.operands if isinstance(goal, And) else ([goal] if goal else [])
    atoms = []
    for part in parts:
        if not isinstance(part, Atom) or not all(isinstance(a, Constant) for a in part.args):
            raise FleetSplitUnavailable("the goal is not a conjunction of facts")
        atoms.append((part.predicate, tuple(a.name for a in part.args)))
    return atoms


@dataclass(frozen=True)
class GroundAction:
    name: str
    arguments: tuple[str, ...]
    needs: frozenset[Fact]
    forbids: frozenset[Fact]
    adds: frozenset[Fact]
    deletes: frozenset[Fact]
    cost: float


def _literals(formula: Formula | None, what: str) -> list[tuple[bool, Atom]]:
    if formula is None:
        return []
    if isinstance(formula, And):
        return [lit for operand in formula.operands for lit in _literals(operand, what)]
    if isinstance(formula, Atom):
        return [(True, formula)]
    if isinstance(formula, Not) and isinstance(formula.operand, Atom):
        return [(False, formula.operand)]
    raise FleetSplitUnavailable(f"{what} is not a conjunction of literals")


def _cost_of(effect: Assign, what: str) -> float:
    if effect.target.name == "total-cost" and effect.op == "increase" and isinstance(effect.value, Number):
        return effect.value.value
    raise FleetSplitUnavailable(f"{what} changes a number other than by a constant cost")


def _ground_fact(atom: Atom, bindings: dict[str, str]) -> Fact:
    return atom.predicate, tuple(bindings[a.name] if isinstance(a, Variable) else a.name for a in atom.args)


def ground_actions(sequential: Domain, problem: Problem) -> list[GroundAction]:
    """Every grounding of the sequential form's actions whose static conditions hold initially."""
    typed = objects_by_type(sequential, problem)
    changed: set[str] = set()
    schemas = []
    for action in sequential.actions:
        what = f"'{action.name}'"
        literals: list[tuple[bool, Atom]] = []
        cost = 0.0
        for effect in effect_conjuncts(action.effect):
            if isinstance(effect, Assign):
                cost += _cost_of(effect, f"the effect of {what}")
            elif isinstance(effect, Atom):
                literals.append((True, effect))
            elif isinstance(effect, Not) and isinstance(effect.operand, Atom):
                literals.append((False, effect.operand))
            else:
                raise FleetSplitUnavailable(
                    f"the effect of {what} is not a conjunction of literals and costs"
                )
        changed.update(atom.predicate for _, atom in literals)
        schemas.append((action, _literals(action.condition, f"the condition of {what}"), literals, cost))
    initial = {(f.atom.predicate, tuple(a.name for a in f.atom.args)) for f in problem.facts}
    ground: list[GroundAction] = []
    for action, conditions, effects, cost in schemas:
        if any(atom.predicate == "=" for _, atom in conditions):
            raise FleetSplitUnavailable(f"the condition of '{action.name}' compares objects")
        static = [atom for positive, atom in conditions if positive and atom.predicate not in changed]
        domains = [typed.get(p.type, []) for p in action.params]
        if math.prod(len(d) for d in domains) > _MOST_GROUND_ACTIONS * 10:
            raise FleetSplitUnavailable(f"'{action.name}' has too many groundings to estimate")
        names = [p.name for p in action.params]
        for values in product(*domains):
            bindings = dict(zip(names, values))
            if any(_ground_fact(atom, bindings) not in initial for atom in static):
                continue
            ground.append(
                GroundAction(
                    action.name,
                    tuple(values),
                    frozenset(_ground_fact(a, bindings) for p, a in conditions if p),
                    frozenset(_ground_fact(a, bindings) for p, a in conditions if not p),
                    frozenset(_ground_fact(a, bindings) for p, a in effects if p),
                    frozenset(_ground_fact(a, bindings) for p, a in effects if not p),
                    cost,
                )
            )
            if len(ground) > _MOST_GROUND_ACTIONS:
                raise FleetSplitUnavailable(f"more than {_MOST_GROUND_ACTIONS} ground actions")
    return ground


@dataclass(frozen=True)
class Estimate:
    cost: float  # summed action costs of the goal's plan (or relaxed plan)
    seconds: float  # summed durations of the same actions
    plan: tuple[tuple[str, tuple[str, ...]], ...] | None = None  # the plan, when a search found one


def relaxed_estimates(
    actions: Iterable[GroundAction],
    initial: Iterable[Fact],
    goals: Sequence[Fact],
    duration: dict[tuple[str, tuple[str, ...]], float],
) -> list[Estimate | None]:
    """Per goal, its relaxed plan's cost and durations from ``initial`` (None: out of reach).
    Each action costs its cost plus a thousandth of its duration, so that among equally costly
    supports the quicker is taken."""
    actions = list(actions)
    weight = [a.cost + 0.001 * duration[(a.name, a.arguments)] + 1e-6 for a in actions]
    consumers: dict[Fact, list[int]] = {}
    for index, action in enumerate(actions):
        for fact in action.needs:
            consumers.setdefault(fact, []).append(index)
    missing = [len(action.needs) for action in actions]
    summed = [0.0] * len(actions)
    best: dict[Fact, float] = {}
    support: dict[Fact, int | None] = {}
    queue: list[tuple[float, Fact, int | None]] = [(0.0, fact, None) for fact in set(initial)]
    heapq.heapify(queue)
    ready = [i for i, a in enumerate(actions) if not a.needs]
    for index in ready:
        for fact in actions[index].adds:
            heapq.heappush(queue, (weight[index], fact, index))
    while queue:
        value, fact, by = heapq.heappop(queue)
        if fact in best:
            continue
        best[fact], support[fact] = value, by
        for index in consumers.get(fact, ()):
            missing[index] -= 1
            summed[index] += value
            if missing[index] == 0:
                for added in actions[index].adds:
                    if added not in best:
                        heapq.heappush(queue, (summed[index] + weight[index], added, index))
    estimates: list[Estimate | None] = []
    for goal in goals:
        if goal not in best:
            estimates.append(None)
            continue
        used: set[int] = set()
        open_facts = [goal]
        while open_facts:
            by = support[open_facts.pop()]
            if by is not None and by not in used:
                used.add(by)
                open_facts.extend(actions[by].needs)
        estimates.append(
            Estimate(
                sum(actions[i].cost for i in used),
                sum(duration[(actions[i].name, actions[i].arguments)] for i in used),
            )
        )
    return estimates


def goal_relevant(
    actions: Sequence[GroundAction], goal: Fact, settled: frozenset[Fact] | None = None
) -> list[GroundAction]:
    """The actions that may help reach ``goal``: those making true a fact the goal or another such
    action needs, or false one it needs false.  An action that needs a fact and gives it back (a
    lock) does not make it true, so the locks do not make every action of the robot relevant.

    ``settled`` (the initial state) narrows them: a fact that already is as needed gets achievers
    only once a chosen action undoes it, and then only among the actions on the objects the others
    already name (the robot's way back to its room, not every other cup that would empty its hand
    again).  The actions found then still make only valid plans, not always the cheapest."""
    relevance = _Relevance(actions)
    if settled is None:
        relevance.close([(True, goal)], lambda fact, positive: False, None)
        return relevance.found()
    kept = settled

    def as_needed(fact: Fact, positive: bool) -> bool:
        return (fact in kept) == positive

    relevance.close([(True, goal)], as_needed, None)
    scope = set(goal[1]).union(*(actions[i].arguments for i in relevance.chosen))
    while True:
        undone = [(True, f) for i in relevance.chosen for f in actions[i].deletes if f in kept]
        undone += [(False, f) for i in relevance.chosen for f in actions[i].adds if f not in kept]
        reopened = {fact for _, fact in undone}
        if not reopened - relevance.reopened:
            return relevance.found()
        relevance.reopened |= reopened
        kept = kept - reopened
        relevance.close(undone, as_needed, scope)


class _Relevance:
    def __init__(self, actions: Sequence[GroundAction]) -> None:
        self.actions = actions
        self.adders: dict[Fact, list[int]] = {}
        self.deleters: dict[Fact, list[int]] = {}
        for index, action in enumerate(actions):
            for fact in action.adds - action.needs:
                self.adders.setdefault(fact, []).append(index)
            for fact in action.deletes - action.forbids:
                self.deleters.setdefault(fact, []).append(index)
        self.chosen: set[int] = set()
        self.reopened: set[Fact] = set()
        self._seen: set[tuple[bool, Fact]] = set()

    def close(self, wanted: list[tuple[bool, Fact]], as_needed, scope: set[str] | None) -> None:
        """Chooses the achievers of ``wanted`` and of what they need, transitively; with ``scope``,
        only actions on its objects."""
        wanted = list(wanted)
        self._seen.difference_update(wanted)
        while wanted:
            item = wanted.pop()
            if item in self._seen:
                continue
            self._seen.add(item)
            positive, fact = item
            if as_needed(fact, positive):
                continue
            for index in (self.adders if positive else self.deleters).get(fact, ()):
                action = self.actions[index]
                if index in self.chosen or (scope is not None and not scope.issuperset(action.arguments)):
                    continue
                self.chosen.add(index)
                wanted += [(True, f) for f in action.needs] + [(False, f) for f in action.forbids]

    def found(self) -> list[GroundAction]:
        return [self.actions[index] for index in sorted(self.chosen)]


def single_goal_estimate(
    actions: Sequence[GroundAction],
    initial: Iterable[Fact],
    goal: Fact,
    duration: dict[tuple[str, tuple[str, ...]], float],
) -> Estimate | None:
    """The cost and summed durations of a cheapest plan reaching ``goal`` with ``actions`` alone
    (ties to the quicker), None when there is none.  It searches first among the actions that
    reach the goal without making true again what holds already (a robot's empty hand after it
    delivered another cup), then among all relevant ones; a search stops after ``_MOST_STATES``
    states and gives the relaxed estimate instead."""
    initial = frozenset(initial)
    for relevant in (goal_relevant(actions, goal, initial), goal_relevant(actions, goal)):
        found = _cheapest(relevant, initial, goal, duration)
        if found is not None:
            return found if found.cost >= 0 else relaxed_estimates(actions, initial, [goal], duration)[0]
    return None


def _cheapest(
    relevant: Sequence[GroundAction],
    initial: frozenset[Fact],
    goal: Fact,
    duration: dict[tuple[str, tuple[str, ...]], float],
) -> Estimate | None:
    """Dijkstra's search over the states ``relevant`` reach; a negative cost when it gave up."""
    touched = {f for a in relevant for f in a.needs | a.forbids | a.adds | a.deletes} | {goal}
    start = frozenset(initial & touched)
    by_need: dict[Fact | None, list[tuple[GroundAction, float]]] = {}
    for action in relevant:
        weight = action.cost + 0.001 * duration[(action.name, action.arguments)] + 1e-6
        key = min(action.needs, default=None)
        by_need.setdefault(key, []).append((action, weight))
    queue: list[tuple[float, int, frozenset[Fact], float, float, tuple]] = [(0.0, 0, start, 0.0, 0.0, ())]
    settled: set[frozenset[Fact]] = set()
    pushed = 0
    while queue:
        value, _, state, cost, seconds, path = heapq.heappop(queue)
        if state in settled:
            continue
        if goal in state:
            return Estimate(cost, seconds, path)
        settled.add(state)
        if len(settled) > _MOST_STATES:
            return Estimate(-1.0, 0.0)
        for key in (None, *state):
            for action, weight in by_need.get(key, ()):
                if action.needs <= state and not action.forbids & state:
                    following = (state - action.deletes) | action.adds
                    if following not in settled:
                        pushed += 1
                        step = duration[(action.name, action.arguments)]
                        done = (*path, (action.name, action.arguments))
                        item = (value + weight, pushed, following, cost + action.cost, seconds + step, done)
                        heapq.heappush(queue, item)
    return None


@dataclass
class Assignment:
    goals_of: dict[str, list[int]]  # agent -> indices of its goals
    makespan: float  # estimated: the busiest agent's summed durations
    cost: float  # estimated
    exact: bool  # the search visited every assignment it had to
    notes: list[str] = field(default_factory=list)


def assign(agents: Sequence[str], estimates: Sequence[Sequence[Estimate | None]]) -> Assignment:
    """The assignment of goals (columns of ``estimates``, one row per agent) that finishes first
    among those within ``COST_TOLERANCE`` of the cheapest; ties go to the cheaper."""
    goals = range(len(estimates[0]) if estimates else 0)
    able = {g: [a for a in range(len(agents)) if estimates[a][g] is not None] for g in goals}
    unreachable = [g for g in goals if not able[g]]
    if unreachable:
        raise FleetSplitUnavailable(f"no agent reaches goal {unreachable[0] + 1} alone")

    def est(a: int, g: int) -> Estimate:
        found = estimates[a][g]
        assert found is not None
        return found

    cheapest = [min(est(a, g).cost for a in able[g]) for g in goals]
    budget = sum(cheapest) + COST_TOLERANCE
    order = sorted(goals, key=lambda g: -min(est(a, g).seconds for a in able[g]))
    rest_cheapest = [sum(cheapest[g] for g in order[i:]) for i in range(len(order) + 1)]
    loads = [0.0] * len(agents)
    chosen = [0] * len(estimates[0])
    best: list[tuple[float, float, list[int]] | None] = [None]
    visited = [0]

    def search(position: int, cost: float) -> None:
        visited[0] += 1
        incumbent = best[0]
        makespan = max(loads)
        if incumbent is not None and (makespan, cost) >= incumbent[:2]:
            return
        if cost + rest_cheapest[position] > budget + 1e-9:
            return
        if position == len(order):
            best[0] = (makespan, cost, list(chosen))
            return
        if visited[0] > _MOST_NODES and incumbent is not None:
            return
        goal = order[position]
        for agent in sorted(able[goal], key=lambda a: (loads[a] + est(a, goal).seconds, est(a, goal).cost)):
            estimate = est(agent, goal)
            loads[agent] += estimate.seconds
            chosen[goal] = agent
            search(position + 1, cost + estimate.cost)
            loads[agent] -= estimate.seconds

    search(0, 0.0)
    found = best[0]
    assert found is not None  # the cheapest assignment is always within the budget
    makespan, cost, chosen = found
    goals_of: dict[str, list[int]] = {}
    for goal, agent in enumerate(chosen):
        goals_of.setdefault(agents[agent], []).append(goal)
    return Assignment(goals_of, makespan, cost, visited[0] <= _MOST_NODES)
