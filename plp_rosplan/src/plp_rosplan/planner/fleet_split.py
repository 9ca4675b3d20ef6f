"""A fleet's temporal problem planned per robot: goals assigned, each robot's part planned alone, merged.

Planning the whole fleet at once minimises the summed cost, and the schedule of that plan lasts as
long as its busiest robot's queue.  Here ``fleet_assignment`` gives each goal to an agent.  An agent
with one goal keeps the plan its single-goal search found; one with several gets its own problem
(the same state without the other agents and what names them, and its goals), planned at the same
time as the others' (each search is its own process).  Goals that no agent reaches alone (one
robot's camera and another's arm) are planned for the whole fleet afterwards, from the state the
agents' parts leave and keeping their goals.  The plans are put one after the other and run
through the full problem as one sequential plan: every condition must hold in the state the steps
before leave, and the whole goal at the end, or the split is given up and the caller plans the
problem as a whole.  Shared facts (a cup, a door) are what the merged plan is checked against;
``schedule`` then orders only the steps that touch the same facts, so the robots' plans run side
by side."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace

from plp_rosplan.pddl.model import And, Atom, Constant, InitFact, Problem
from plp_rosplan.planner.fast_downward import SearchResult
from plp_rosplan.planner.fleet_assignment import (
    Assignment,
    Estimate,
    Fact,
    FleetSplitUnavailable,
    GroundAction,
    agents_of,
    assign,
    goal_atoms,
    ground_actions,
    single_goal_estimate,
)
from plp_rosplan.planner.schedule import Schedule, ScheduleError, schedule
from plp_rosplan.planner.sequential_form import RouteUnavailable, SequentialDomain, plan_steps

FLEET_ROUTE = "fleet split: goals assigned per robot, planned per robot, merged and scheduled"

PlanStep = tuple[str, tuple[str, ...]]
# Plans one agent's problem in the sequential form, within the given seconds.
AgentPlanner = Callable[[Problem, float], SearchResult]


@dataclass
class FleetPlan:
    sequence: list[PlanStep]
    timing: Schedule
    cost: float
    assignment: Assignment

    def summary(self) -> str:
        shares = ", ".join(
            f"{agent}: {len(goals)}" for agent, goals in sorted(self.assignment.goals_of.items())
        )
        exact = "" if self.assignment.exact else ", best of a bounded search"
        joint = "".join(f"; {note}" for note in self.assignment.notes)
        return f"goals per robot {shares} (estimated makespan {self.assignment.makespan:.1f} s{exact}){joint}"


def agent_problem(problem: Problem, agent: str, agents: Sequence[str], goals: Sequence[Fact]) -> Problem:
    """``problem`` for ``agent`` alone: the other agents and every fact naming them left out."""
    others = set(agents) - {agent}

    def free_of_others(arguments) -> bool:
        return not any(argument.name in others for argument in arguments)

    return replace(
        problem,
        objects=[o for o in problem.objects if o.name not in others],
        facts=[f for f in problem.facts if free_of_others(f.atom.args)],
        functions=[f for f in problem.functions if free_of_others(f.term.args)],
        goal=And(tuple(Atom(name, tuple(Constant(a) for a in arguments)) for name, arguments in goals)),
    )


def estimates_per_agent(
    form: SequentialDomain,
    problem: Problem,
    actions: Sequence[GroundAction],
    agents: Sequence[str],
    goals: Sequence[Fact],
    deadline: float,
) -> list[list[Estimate | None]]:
    """Per agent (rows) and goal (columns), the relaxed estimate of that agent reaching it alone."""
    durations = _durations(form, problem, actions)
    initial = [
        (f.atom.predicate, tuple(a.name for a in f.atom.args)) for f in problem.facts if not f.negative
    ]
    rows = []
    for agent in agents:
        if time.monotonic() > deadline:
            raise FleetSplitUnavailable("estimating took longer than its share of the time")
        others = set(agents) - {agent}
        own = [a for a in actions if not others.intersection(a.arguments)]
        facts = [fact for fact in initial if not others.intersection(fact[1])]
        rows.append([single_goal_estimate(own, facts, goal, durations) for goal in goals])
    return rows


def _durations(
    form: SequentialDomain, problem: Problem, actions: Sequence[GroundAction]
) -> dict[PlanStep, float]:
    steps = plan_steps(form, problem, [(a.name, a.arguments) for a in actions])
    return {(a.name, a.arguments): step.duration for a, step in zip(actions, steps)}


def fleet_plan(
    form: SequentialDomain, problem: Problem, seconds: float, plan_agent: AgentPlanner
) -> tuple[FleetPlan | None, str]:
    """The merged plan, or None and why the problem is planned as a whole ("" when it is no fleet's)."""
    started = time.monotonic()
    agents = agents_of(form.original, problem)
    if len(agents) < 2:
        return None, ""
    try:
        goals = goal_atoms(problem)
        if len(goals) < 2:
            raise FleetSplitUnavailable("fewer than two goals")
        actions = ground_actions(form.domain, problem)
        estimates = estimates_per_agent(form, problem, actions, agents, goals, started + seconds / 2)
        holding = {
            (f.atom.predicate, tuple(a.name for a in f.atom.args)) for f in problem.facts if not f.negative
        }
        open_goals = [g for g in range(len(goals)) if goals[g] not in holding]
        alone = [g for g in open_goals if any(row[g] is not None for row in estimates)]
        if not alone:
            raise FleetSplitUnavailable("no goal left is reached by one robot alone")
        assignment = assign(agents, [[row[g] for g in alone] for row in estimates])
    except (FleetSplitUnavailable, RouteUnavailable) as why:
        return None, str(why)
    assignment.goals_of = {agent: [alone[g] for g in own] for agent, own in assignment.goals_of.items()}
    working = [agent for agent in agents if assignment.goals_of.get(agent)]
    plans: dict[str, list[PlanStep]] = {}
    for agent in working:
        only = assignment.goals_of[agent]
        searched = estimates[agents.index(agent)][only[0]] if len(only) == 1 else None
        if searched is not None and searched.plan is not None:
            plans[agent] = list(searched.plan)
    others = [agent for agent in working if agent not in plans]
    problems = [
        agent_problem(problem, agent, agents, [goals[g] for g in assignment.goals_of[agent]])
        for agent in others
    ]
    if problems:
        with ThreadPoolExecutor(max_workers=len(problems)) as pool:
            left = seconds - (time.monotonic() - started)
            found = list(pool.map(lambda p: plan_agent(p, left), problems))
        for agent, result in zip(others, found):
            if result.status != "solved":
                return None, f"{agent}'s part: {result.status} {result.message}".strip()
            plans[agent] = result.plan
    sequence = [step for agent in working for step in plans[agent]]
    if len(alone) < len(open_goals):
        # goals that need several robots (one observes, another grasps): planned for the whole
        # fleet from the state the robots' own parts leave, keeping their goals
        joined = plan_agent(after(actions, problem, sequence), seconds - (time.monotonic() - started))
        if joined.status != "solved":
            return None, f"the goals no robot reaches alone: {joined.status} {joined.message}".strip()
        sequence += joined.plan
        assignment.notes.append(f"{len(open_goals) - len(alone)} goal(s) planned for the whole fleet")
    broken = first_broken_step(actions, problem, sequence)
    if broken:
        return None, f"the robots' plans do not fit together: {broken}"
    try:
        timing = schedule(plan_steps(form, problem, sequence))
    except (ScheduleError, RouteUnavailable) as why:
        return None, f"the merged plan has no schedule: {why}"
    return FleetPlan(sequence, timing, sum(a.cost for a in actions_of(actions, sequence)), assignment), ""


def after(actions: Sequence[GroundAction], problem: Problem, sequence: Sequence[PlanStep]) -> Problem:
    """``problem`` starting where ``sequence`` ends."""
    by_step = {(a.name, a.arguments): a for a in actions}
    state = {(f.atom.predicate, tuple(a.name for a in f.atom.args)) for f in problem.facts if not f.negative}
    for step in sequence:
        action = by_step.get(step)  # an unknown step is reported by the check of the whole plan
        if action is not None:
            state = (state - action.deletes) | action.adds
    facts = [InitFact(Atom(name, tuple(Constant(a) for a in arguments))) for name, arguments in sorted(state)]
    return replace(problem, facts=facts)


def actions_of(actions: Sequence[GroundAction], sequence: Sequence[PlanStep]) -> list[GroundAction]:
    by_step = {(a.name, a.arguments): a for a in actions}
    return [by_step[step] for step in sequence]


def first_broken_step(actions: Sequence[GroundAction], problem: Problem, sequence: Sequence[PlanStep]) -> str:
    """Why ``sequence`` is not a plan of ``problem`` with these ground ``actions`` ("" when it is one)."""
    by_step = {(a.name, a.arguments): a for a in actions}
    state = {(f.atom.predicate, tuple(a.name for a in f.atom.args)) for f in problem.facts if not f.negative}
    for number, step in enumerate(sequence, 1):
        action = by_step.get(step)
        shown = f"step {number} ({' '.join((step[0], *step[1]))})"
        if action is None:
            return f"{shown} is not an action of the problem"
        if action.needs - state:
            return f"{shown} needs {_shown(min(action.needs - state))}"
        if action.forbids & state:
            return f"{shown} needs {_shown(min(action.forbids & state))} to be false"
        state = (state - action.deletes) | action.adds
    unmet = sorted(set(goal_atoms(problem)) - state)
    return f"the goal {_shown(unmet[0])} does not hold at the end" if unmet else ""


def _shown(fact: Fact) -> str:
    return f"({' '.join((fact[0], *fact[1]))})"
