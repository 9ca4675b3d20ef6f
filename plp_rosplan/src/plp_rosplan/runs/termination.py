"""When a running module is done, and how: the PLP's own termination semantics, per kind.

Every check is three-valued (:mod:`plp_rosplan.runs.truth`): a condition that reads a value not
received yet, a non-observable parameter, or a fact the knowledge base cannot witness is undecided
and ends nothing.  Failures are checked before successes, so a run that satisfies a failure mode and
its goal in the same instant is reported failed, naming the mode.

- achieve: a failure mode, then the failure termination conditions (all of them), then the
  achievement goal or the success termination conditions (all of them);
- maintain: failure modes, any failure termination condition or time exception, the maintained
  condition turning false once it held (or, initially false, not becoming true within the quantile
  of ``time_until_true``), then the success termination condition or time exception;
- observe: the failure termination conditions, then the observed parameter (or the result parameter
  of a condition observation) received since the module started;
- detect: the failure termination conditions, then the result parameter received and true, or the
  detection goal holding.

A module that itself says it is finished (an action result, a service response) ends the run with
failure if it says so, and with success when the PLP's success condition is not contradicted; when
it is (an achieve PLP's success termination conditions, an observe or detect PLP's observation
decidably false), the module answered before its work showed, and the run goes on until the
condition holds, a failure condition does or the timeout passes.
A module that answers nothing and whose glue says ``<done_when_sent>`` succeeds once its command
has been published and the settle time has passed with no failure condition holding, unless the
PLP's own success condition is decidably false by then (its values, not the settle time, decide);
such a success is marked unconfirmed, since nothing the module sent says it acted.
Timeouts come from a high quantile of the runtime distributions, progress measures from their own
conditions checked ``frequency`` times per second against the values one period earlier.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from plp_rosplan.plp.conditions import Condition, FormulaCondition, RangeCondition, World, format_condition
from plp_rosplan.plp.evaluation import Environment, EvaluationError, evaluate
from plp_rosplan.plp.kinds import profile
from plp_rosplan.plp.plp_model import (
    PLP,
    AchievePLP,
    ConditionObservation,
    DetectPLP,
    MaintainPLP,
    ObservePLP,
    ParameterObservation,
    PLPKind,
    ProgressMeasure,
    TimeException,
)
from plp_rosplan.runs.run_estimate import failure_mode_name, runtime
from plp_rosplan.runs.timeouts import TimeoutPolicy
from plp_rosplan.runs.truth import Truth, decide, decide_all
from plp_rosplan.runs.values import ParameterValues


@dataclass(frozen=True)
class Verdict:
    """How a run ended; ``mode`` names the failure mode (or the kind of failure) for the feedback."""

    succeeded: bool
    reason: str
    mode: str = ""
    unconfirmed: str = ""  # a success nothing from the module confirmed: why it was assumed


@dataclass(frozen=True)
class ModuleEnd:
    """The module's own report that it finished (an action result or a service response)."""

    succeeded: bool
    description: str


def _named(condition: Condition) -> str:
    if isinstance(condition, (FormulaCondition, RangeCondition)):
        return f"{condition.key_description} ({format_condition(condition)})"
    return format_condition(condition)


def _all_named(conditions: Iterable[Condition]) -> str:
    return " and ".join(_named(c) for c in conditions)


def timeout(plp: PLP, env: Environment, world: World, policy: TimeoutPolicy) -> tuple[float, str]:
    """Seconds a run may take, and how that was decided (for the failure message): the quantile
    of the longer of the runtimes given success and given failure, so that a timeout means that
    neither a success nor a failure of the module would take so long."""
    found: list[tuple[float, str]] = []
    notes = []
    kind = profile(plp)
    tables = {
        "runtime_given_success": kind.runtime_given_success(plp),
        "runtime_given_failure": kind.runtime_given_failure(plp),
    }
    for name, table in tables.items():
        estimate = runtime(table, env, world)
        if estimate is None:
            continue
        if estimate.distribution is None:
            notes.append(f"{name} cannot be computed ({'; '.join(estimate.notes)})")
            continue
        value = estimate.distribution.quantile(policy.quantile)
        if math.isfinite(value):
            found.append(
                (
                    value,
                    f"the {policy.quantile:g} quantile of {name} ({estimate.describe()}) is {value:.3g} s",
                )
            )
    if not found:
        why = "; ".join(notes) if notes else "the PLP gives no runtime distribution"
        return policy.default, f"{why}, so the default timeout of {policy.default:g} s applies"
    value, why = max(found)
    if policy.margin:
        value, why = value + policy.margin, f"{why}, plus the {policy.margin:g} s margin"
    if value < policy.floor:
        return policy.floor, f"{why}, raised to the {policy.floor:g} s floor"
    return value, why


@dataclass
class _Progress:
    measure: ProgressMeasure
    due: float
    previous: Environment


@dataclass
class RunMonitor:
    """The termination state of one run of the module, from its start at ``started`` (seconds)."""

    plp: PLP
    values: ParameterValues
    start_env: Environment
    started: float
    deadline: float
    budget: str  # the time allowed and why, e.g. "13.2 s (the 0.99 quantile of ...)"
    progress: list[_Progress] = field(default_factory=list)
    established: bool = False  # maintain: the maintained condition has held at least once
    establish_by: float | None = None  # maintain, initially false: when it must have held
    establish_budget: str = ""
    answered: str = ""  # observe/detect: the module answered before its observation arrived
    settle: float | None = None  # done_when_sent: seconds after sending that the command is done

    @classmethod
    def start(
        cls,
        plp: PLP,
        values: ParameterValues,
        world: World,
        now: float,
        policy: TimeoutPolicy,
        settle: float | None = None,
    ) -> RunMonitor:
        """``settle``: the glue's done_when_sent settle time (None: the module must show success)."""
        start_env = values.environment()
        seconds, why = timeout(plp, start_env, world, policy)
        kind = profile(plp)
        times = [_seconds(t, start_env) for t in kind.time_exceptions(plp)]
        longest = max((t for t in times if t is not None), default=None)
        if longest is not None and longest + policy.floor > seconds:
            seconds, why = longest + policy.floor, f"a time exception ends the run at {longest:g} s"
        if settle is not None and settle + policy.floor > seconds:
            seconds, why = settle + policy.floor, f"done_when_sent settles after {settle:g} s"
        progress = [
            _Progress(m, now + 1.0 / m.frequency, start_env) for m in plp.progress_measures if m.frequency > 0
        ]
        monitor = cls(
            plp, values, start_env, now, now + seconds, f"{seconds:.3g} s ({why})", progress, settle=settle
        )
        holds = kind.holds_while_running
        monitor.established = holds and kind.initially_true(plp) is not False
        if holds and not monitor.established:
            estimate = runtime(kind.time_until_true(plp), start_env, world)
            if estimate is not None and estimate.distribution is not None:
                value = estimate.distribution.quantile(policy.quantile)
                if math.isfinite(value):
                    monitor.establish_by = now + max(policy.floor, value)
                    monitor.establish_budget = (
                        f"{max(policy.floor, value):.3g} s (the "
                        f"{policy.quantile:g} quantile of time_until_true "
                        f"({estimate.describe()}))"
                    )
        return monitor

    def begin(self, now: float) -> None:
        """Counts the run, its deadline, progress periods and time until true from ``now``, when
        the module is triggered: working the budgets out may take long (the first quantile a
        process computes loads scipy), and that time is not the module's."""
        shift = now - self.started
        self.started, self.deadline = now, self.deadline + shift
        for state in self.progress:
            state.due += shift
        if self.establish_by is not None:
            self.establish_by += shift

    # ------------------------------------------------------------ checks

    def check(self, world: World, now: float, module_end: ModuleEnd | None = None) -> Verdict | None:
        """The verdict now, or None while the run goes on."""
        env = self.values.environment(self.start_env)
        if module_end is not None and not module_end.succeeded:
            return Verdict(False, module_end.description, "module")
        failure = self._failure(env, world, now)
        if failure is not None:
            return failure
        success = self._success(env, world, now)
        if success.value is True:
            return Verdict(True, success.reason)
        if self.settle is not None and success.value is None and now >= self.started + self.settle:
            return Verdict(
                True,
                f"done when sent: the command was published {self.settle:g} s ago and no failure "
                "condition held",
                unconfirmed="the module answers nothing (done_when_sent), so it did not confirm the command",
            )
        if module_end is not None:
            if profile(self.plp).answer_awaits_evidence and (
                success.value is False or self._contradicted(env, world)
            ):
                # A module may answer before what it did shows in the values the PLP reads (a
                # sensor's observation, the door a pushed button opens): those values, not the
                # answer, end the run (or the timeout does).
                self.answered = module_end.description
                return None
            if success.value is False:
                return Verdict(False, f"{module_end.description}, but {success.reason}", "module")
            return Verdict(True, f"{module_end.description} ({success.reason})")
        if now >= self.deadline:
            waited = f" ({self.answered}, but {success.reason})" if self.answered else ""
            return Verdict(False, f"timeout: no termination within {self.budget}{waited}", "timeout")
        return self._progress(world, now)

    def _failure(self, env: Environment, world: World, now: float) -> Verdict | None:
        plp, kind = self.plp, profile(self.plp)
        for index, mode in enumerate(kind.failure_modes(plp)):
            if mode.condition is not None and decide(mode.condition, env, world).value is True:
                name = failure_mode_name(mode, index)
                return Verdict(False, f"failure mode '{name}': {format_condition(mode.condition)}", name)
        conditions = kind.failure_terminations(plp)
        if not kind.all_failure_terminations:
            for termination in conditions:
                if self._terminates(termination, env, world, now):
                    return Verdict(
                        False,
                        f"failure termination condition {_describe_termination(termination)}",
                        "failure_termination_condition",
                    )
            return self._held(kind.held_condition(plp), env, world, now)
        together = [c for c in conditions if not isinstance(c, TimeException)]
        if together and decide_all(together, env, world).value is True:
            return Verdict(
                False,
                f"failure termination condition {_all_named(together)} holds",
                "failure_termination_condition",
            )
        return None

    def _held(
        self, condition: Condition | None, env: Environment, world: World, now: float
    ) -> Verdict | None:
        """The held condition turning false once it held, or not holding in time."""
        if condition is not None:
            held = decide(condition, env, world).value
            if held is True:
                self.established = True
            elif held is False and self.established:
                return Verdict(
                    False,
                    f"the maintained condition no longer holds: {_named(condition)}",
                    "maintained_condition",
                )
        if not self.established and self.establish_by is not None and now >= self.establish_by:
            return Verdict(
                False,
                "the maintained condition "
                f"{_named(condition) if condition is not None else ''} did not become true "
                f"within {self.establish_budget}",
                "maintained_condition",
            )
        return None

    def _success(self, env: Environment, world: World, now: float) -> Truth:
        return _SUCCESS_RULES[self.plp.kind](self, self.plp, env, world, now)

    def _contradicted(self, env: Environment, world: World) -> bool:
        """Whether an achieve PLP's success termination conditions are decidably false (its goal
        may still be undecided: an own effect of the action says nothing of what the module did)."""
        conditions = profile(self.plp).success_terminations(self.plp)
        return bool(conditions) and decide_all(conditions, env, world).value is False

    def _terminates(self, termination: Any, env: Environment, world: World, now: float) -> bool:
        if isinstance(termination, TimeException):
            limit = _seconds(termination, self.start_env)
            return limit is not None and now - self.started >= limit
        return decide(termination, env, world).value is True

    def _progress(self, world: World, now: float) -> Verdict | None:
        for state in self.progress:
            if now < state.due:
                continue
            current = self.values.environment(self.start_env)
            truth = decide(state.measure.condition, self.values.environment(state.previous), world)
            period = 1.0 / state.measure.frequency
            state.due, state.previous = now + period, current
            if truth.value is False:
                return Verdict(
                    False,
                    f"progress measure at line {state.measure.line} did not hold "
                    f"over {period:g} s: {_named(state.measure.condition)}",
                    "progress_measure",
                )
        return None


def _achieved(run: RunMonitor, plp: AchievePLP, env: Environment, world: World, now: float) -> Truth:
    return _first_true(
        [
            (plp.achievement_goal, "the achievement goal"),
            (plp.success_termination_conditions, "the success termination condition"),
        ],
        env,
        world,
    )


def _maintained(run: RunMonitor, plp: MaintainPLP, env: Environment, world: World, now: float) -> Truth:
    goal = plp.success_termination_condition
    if isinstance(goal, TimeException):
        limit = _seconds(goal, run.start_env)
        done = limit is not None and now - run.started >= limit
        return Truth(
            done,
            f"the time exception of {limit:g} s passed" if done else "the time exception has not passed",
        )
    if goal is None:
        return Truth(None, "the PLP gives no success termination condition")
    return _first_true([(goal, "the success termination condition")], env, world)


def _observed(run: RunMonitor, plp: ObservePLP, env: Environment, world: World, now: float) -> Truth:
    goal = plp.observation_goal
    if isinstance(goal, ParameterObservation):
        parameter = plp.parameter(goal.parameter.name)
        if parameter is not None and run.values.has_fresh(parameter):
            return Truth(True, f"{goal.parameter} was observed")
        return Truth(False, f"{goal.parameter} was not observed")
    if isinstance(goal, ConditionObservation):
        parameter = plp.parameter(goal.result_parameter_name)
        if parameter is not None and run.values.has_fresh(parameter):
            return Truth(
                True,
                f"{format_condition(goal.condition)} was observed ({goal.result_parameter_name} received)",
            )
        return Truth(False, f"{goal.result_parameter_name} was not received")
    return Truth(None, "the PLP gives no observation goal")


def _detected(run: RunMonitor, plp: DetectPLP, env: Environment, world: World, now: float) -> Truth:
    if plp.result_parameter_name:
        parameter = plp.parameter(plp.result_parameter_name)
        if parameter is not None and run.values.has_fresh(parameter):
            if truthy(run.values.value(parameter)):
                return Truth(True, f"{plp.result_parameter_name} reports the detection")
            return Truth(False, f"{plp.result_parameter_name} reports no detection")
    if plp.detection_goal is None:
        return Truth(None, "the PLP gives no detection goal")
    truth = decide(plp.detection_goal, env, world)
    if truth.value is True:
        return Truth(True, f"the detection goal holds: {_named(plp.detection_goal)}")
    return Truth(
        truth.value, truth.reason or f"the detection goal {_named(plp.detection_goal)} does not hold"
    )


_SUCCESS_RULES: dict[PLPKind, Callable[[RunMonitor, Any, Environment, World, float], Truth]] = {
    PLPKind.ACHIEVE: _achieved,
    PLPKind.MAINTAIN: _maintained,
    PLPKind.OBSERVE: _observed,
    PLPKind.DETECT: _detected,
}
"""When a run of each kind has succeeded (the kind's termination semantics, in the module docstring)."""


def _first_true(candidates: list[tuple[Any, str]], env: Environment, world: World) -> Truth:
    """True if one candidate holds; False if all that exist are decidably false; else undecided."""
    reasons, undecided = [], False
    for condition, what in candidates:
        if not condition:
            continue
        truth = (
            decide_all(condition, env, world)
            if isinstance(condition, tuple)
            else decide(condition, env, world)
        )
        text = _all_named(condition) if isinstance(condition, tuple) else _named(condition)
        if truth.value is True:
            return Truth(True, f"{what} holds: {text}")
        undecided = undecided or truth.value is None
        reasons.append(
            f"{what} {text} is undecided ({truth.reason})"
            if truth.value is None
            else f"{what} {text} does not hold"
        )
    if not reasons:
        return Truth(None, "the PLP gives no success condition")
    return Truth(None if undecided else False, "; ".join(reasons))


def _seconds(termination: TimeException, env: Environment) -> float | None:
    try:
        value = evaluate(termination.value, env)
    except EvaluationError:
        return None
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def _describe_termination(termination: Any) -> str:
    if isinstance(termination, TimeException):
        return f"time exception at line {termination.line}"
    return f"{_named(termination)} holds"


def truthy(value: Any) -> bool:
    """A result parameter's truth: a bool, or a message with one ``data`` field (std_msgs/Bool)."""
    if hasattr(value, "data") and not isinstance(value, (str, bytes)):
        value = value.data
    if isinstance(value, str):
        return value.strip().lower() in ("true", "1", "yes", "detected", "success")
    return bool(value)
