"""The cheapest plan aries finds: deepening search with a quiet window, for problems with a metric.

PLP-compiled domains turn success probabilities into action costs, so the cheapest plan is the most
likely to succeed; a planner that ignores the metric picks among alternatives at random.  What
up-aries 0.5 offers does not do it (measured on two-alternative problems):

- ``OneshotPlanner(name="aries")`` asks aries for any plan (``optimal=false``);
- ``aries-opt`` refuses action-based problems: no plan length bounds them, so it cannot prove a
  global optimum;
- ``AnytimePlanner(name="aries").get_solutions`` streams only its first plan (any plan, as for
  oneshot); a cheaper one found later arrives only in the final answer at its own timeout (without
  a timeout, never), so nothing tells when to stop earlier.

Aries searches plans of increasing depth (how many instances of each action its encoding holds), and
at one depth it can minimise the metric and say when it is done.  So this module asks for the
cheapest plan at depth 0, 1, 2, ... (each a plan at least as cheap as the last, since a depth holds
the shallower plans too) and stops when no cheaper plan came within the quiet window after the last
improvement, or at the deadline; aries is given the time left as its own timeout, so it returns its
best plan instead of being killed.

aries 0.5 panics now and then when minimising (``stn/theory.rs``, measured on a PO-mode coffee
domain at depth 1, three runs in five); the next depth then usually succeeds, so a failed depth is
skipped, and the search gives up after ``_MOST_FAILURES`` of them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from fractions import Fraction
from typing import IO

import grpc
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.plans import TimeTriggeredPlan
from up_aries import Aries

# Less time than this left: starting another aries server for one more depth is not worth it.
_SHORTEST_RUN = 0.05
_DEEPER = {Status.SOLVED_SATISFICING, Status.SOLVED_OPTIMALLY, Status.UNSOLVABLE_INCOMPLETELY}
_MOST_FAILURES = 3


class _CheapestAtDepthAries(Aries):
    """aries minimising the metric (``optimal=true``); up_aries sends that only for aries-opt.

    ``_prepare_solving`` is up-aries' own (0.5, pinned in requirements.txt): the one place where the
    request to the aries server can be changed."""

    def _prepare_solving(self, *args, **kwargs):
        server, request = super()._prepare_solving(*args, **kwargs)
        request.engine_options["optimal"] = "true"
        return server, request


@dataclass
class CostSearch:
    quiet_window: float
    plan: object = None  # the cheapest plan found, of the problem searched
    cost: Fraction | None = None  # None: no plan, or a metric a plan alone does not determine
    first_cost: Fraction | None = None
    first_plan_after: float = 0.0  # seconds from the start of the search
    improvements: int = 0  # plans cheaper than the best before them
    depth: int = -1  # the deepest depth searched to its end
    status: Status | None = None  # aries' last answer
    stopped_by_window: bool = False
    failures: list[str] = field(default_factory=list)  # depths at which the aries server died

    @property
    def gave_up(self) -> bool:
        return len(self.failures) >= _MOST_FAILURES

    def offer(self, plan, cost: Fraction | None, seconds: float) -> bool:
        """Keeps ``plan`` if it is the first or cheaper than the best; True if it was kept."""
        if self.plan is None:
            self.plan, self.cost, self.first_cost, self.first_plan_after = plan, cost, cost, seconds
            return True
        if cost is not None and self.cost is not None and cost < self.cost:
            self.plan, self.cost = plan, cost
            self.improvements += 1
            return True
        return False

    @property
    def proven_unsolvable(self) -> bool:
        return self.plan is None and self.status is Status.UNSOLVABLE_PROVEN

    @property
    def ran_out_of_time(self) -> bool:
        """No plan, and the deadline, not aries, ended the search."""
        return (
            self.plan is None
            and not self.gave_up
            and (self.status is None or self.status is Status.TIMEOUT or self.status in _DEEPER)
        )

    def describe(self) -> str:
        """``cost 20 after 1 improvement on the first plan (cost 100, after 0.12 s); no cheaper plan
        within 1.5 s; depths 0-9 searched``."""
        depths = f"depths 0-{self.depth} searched" if self.depth >= 0 else "no depth searched to its end"
        if self.plan is None:
            return depths
        if self.improvements:
            s = "s" if self.improvements > 1 else ""
            found = (
                f"cost {_number(self.cost)} after {self.improvements} improvement{s} on the first plan "
                f"(cost {_number(self.first_cost)}, after {self.first_plan_after:.2f} s)"
            )
        else:
            found = f"cost {_number(self.cost)} (the first plan, after {self.first_plan_after:.2f} s)"
        if self.gave_up:
            stop = f"stopped as aries failed at {len(self.failures)} depths"
        elif self.stopped_by_window:
            stop = f"no cheaper plan within {self.quiet_window:g} s"
        elif self.status is Status.TIMEOUT or self.status in _DEEPER:
            stop = "stopped by the request timeout"
        else:
            stop = f"stopped as aries reported {self.status.name if self.status else 'nothing'}"
        return f"{found}; {stop}; {depths}"


def cheapest_plan(problem, quiet_window: float, deadline: float, output: IO[str]) -> CostSearch:
    """The cheapest plan found before ``deadline`` (a ``time.monotonic()`` value); aries writes its
    log to ``output``."""
    search = CostSearch(max(quiet_window, 0.0))
    started = time.monotonic()
    last_improvement = started
    depth = 0
    while True:
        now = time.monotonic()
        stop_at = deadline if search.plan is None else min(deadline, last_improvement + search.quiet_window)
        if stop_at - now < _SHORTEST_RUN:
            search.stopped_by_window = search.plan is not None and stop_at < deadline
            return search
        try:
            result = _CheapestAtDepthAries(min_depth=depth, max_depth=depth).solve(
                problem, timeout=stop_at - now, output_stream=output
            )
        except grpc.RpcError as error:  # the aries server died (a panic) and took the call with it
            search.failures.append(f"depth {depth}: {error.details() or error.code().name}")
            if search.gave_up:
                return search
            depth += 1
            continue
        search.status = result.status
        improved = result.plan is not None and search.offer(
            result.plan, plan_cost(problem, result.plan), time.monotonic() - started
        )
        if improved:
            last_improvement = time.monotonic()
        if result.status in _DEEPER:
            search.depth = depth
            depth += 1
        elif not (result.status is Status.TIMEOUT and improved):
            # a depth cut short by the window or the deadline; one that still improved gets a new window
            search.stopped_by_window = (
                result.status is Status.TIMEOUT and search.plan is not None and stop_at < deadline
            )
            return search


def plan_cost(problem, plan) -> Fraction | None:
    """The value of the problem's metric for ``plan``: action costs, makespan or plan length; None for
    a metric on the final state, which would need a simulation of the plan."""
    if len(problem.quality_metrics) != 1:
        return None
    metric = problem.quality_metrics[0]
    timed = isinstance(plan, TimeTriggeredPlan)
    instances = [instance for _, instance, _ in plan.timed_actions] if timed else list(plan.actions)
    if metric.is_minimize_action_costs():
        return _action_costs(problem, metric, instances)
    if metric.is_minimize_sequential_plan_length():
        return Fraction(len(instances))
    if metric.is_minimize_makespan() and timed:
        return max(
            (Fraction(start) + Fraction(duration or 0) for start, _, duration in plan.timed_actions),
            default=Fraction(0),
        )
    return None


def _action_costs(problem, metric, instances) -> Fraction | None:
    total = Fraction(0)
    for instance in instances:
        cost = metric.get_action_cost(instance.action)
        if cost is None:
            return None
        # costs may name the action's parameters and static fluents
        ground = cost.substitute(dict(zip(instance.action.parameters, instance.actual_parameters)))
        value = ground.substitute(problem.initial_values).simplify()
        if not value.is_constant():
            return None
        total += Fraction(value.constant_value())
    return total


def _number(value: Fraction | None) -> str:
    return "unknown" if value is None else f"{float(value):g}"
