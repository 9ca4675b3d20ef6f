"""Watching one execution of one PLP module, from its trigger to its end, without ROS.

When and how a run ends is decided by the dispatcher's own rules,
:class:`plp_rosplan.runs.termination.RunMonitor` (failure modes, termination conditions, goals,
module results, timeouts, progress measures, the maintained condition), so the monitor judges every
run the way a dispatcher would.  This class adds what only a monitor reports:

- the PLP's estimate for the run (:func:`plp_rosplan.runs.run_estimate.estimate_run`) at the trigger;
- a warning each time the elapsed time passes one of ``warn_quantiles`` of the runtime given success;
- a warning when a concurrency condition starts to be violated (again only after it held once more);
- for a failed progress measure or maintained condition, a warning of that kind before the end.

Values are kept by a :class:`plp_rosplan.runs.values.ParameterValues` shared by the runs of one
module (so the latest sensor inputs are known at the trigger); set them, then call
:meth:`ExecutionTracker.changed`.  A failure names a failure mode only if it is one of the PLP's (the
mode whose condition ended the run, or else the first whose condition holds at the end).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from plp_rosplan.plp.conditions import Condition, FormulaCondition, RangeCondition, World, format_condition
from plp_rosplan.plp.kinds import profile
from plp_rosplan.plp.plp_model import PLP
from plp_rosplan.runs.run_estimate import RunEstimate, estimate_run, failure_mode_name, failure_mode_names
from plp_rosplan.runs.termination import ModuleEnd, RunMonitor, TimeoutPolicy, Verdict
from plp_rosplan.runs.truth import decide
from plp_rosplan.runs.values import ParameterValues


class Outcome(str, Enum):
    SUCCESS = "success"
    FAILURE = "failure"
    TIMEOUT = "timeout"
    PREEMPTED = "preempted"
    """Ended without a result: triggered again, cancelled or stopped before it finished."""


class WarningKind(str, Enum):
    LATE = "late"
    PROGRESS = "progress"
    CONCURRENCY = "concurrency"
    MAINTAINED = "maintained"
    MUTEX = "mutex"
    RESOURCE = "resource"


# The dispatcher's verdict modes that are warnings the issue asks for, besides being failures.
_WARNED_MODES = {"progress_measure": WarningKind.PROGRESS, "maintained_condition": WarningKind.MAINTAINED}


@dataclass(frozen=True)
class Alert:
    """A warning about a running execution; ``elapsed`` is seconds since the trigger."""

    kind: WarningKind
    message: str
    elapsed: float


@dataclass(frozen=True)
class Ending:
    """How an execution ended; ``runtime`` is seconds from trigger to end."""

    outcome: Outcome
    runtime: float
    failure_mode: str | None = None
    reason: str = ""


@dataclass(frozen=True)
class TrackerSettings:
    warn_quantiles: tuple[float, ...] = (0.9, 0.99)
    timeouts: TimeoutPolicy = TimeoutPolicy()


def condition_label(condition: Condition) -> str:
    if isinstance(condition, (FormulaCondition, RangeCondition)):
        return condition.key_description
    return format_condition(condition)


@dataclass
class _Watch:
    condition: Condition
    failing: bool = False


class ExecutionTracker:
    """One execution of ``plp``, triggered at ``started_at`` (seconds) with ``values`` already
    holding this run's execution parameters (:meth:`ParameterValues.start_run`)."""

    def __init__(
        self,
        plp: PLP,
        values: ParameterValues,
        world: World,
        started_at: float,
        settings: TrackerSettings = TrackerSettings(),
        settle: float | None = None,
    ):
        """``settle``: the glue's done_when_sent settle time, which ends the run as the
        dispatcher's does."""
        self.plp, self.values, self.world, self.started_at = plp, values, world, started_at
        self.run = RunMonitor.start(plp, values, world, started_at, settings.timeouts, settle)
        self.estimate: RunEstimate = estimate_run(plp, self.run.start_env, world)
        self.ended: Ending | None = None
        runtime = self.estimate.runtime_given_success
        levels = sorted(settings.warn_quantiles)
        self._late = (
            list(zip(levels, runtime.quantiles(levels)))
            if runtime is not None and runtime.distribution is not None
            else []
        )
        self._concurrency = [_Watch(c) for c in plp.concurrency_conditions]

    def elapsed(self, now: float) -> float:
        return max(0.0, now - self.started_at)

    @property
    def budget(self) -> str:
        """The time the run is given before it counts as timed out, and why."""
        return self.run.budget

    # ------------------------------------------------------------ inputs

    def changed(self, now: float) -> list[Alert | Ending]:
        """Parameter values changed: concurrency conditions, then termination."""
        if self.ended is not None:
            return []
        env, events = self.values.environment(self.run.start_env), []
        for watch in self._concurrency:
            value = decide(watch.condition, env, self.world).value
            if value is False and not watch.failing:
                events.append(
                    Alert(
                        WarningKind.CONCURRENCY,
                        f"concurrency condition {condition_label(watch.condition)} of "
                        f"{self.plp.name} is violated",
                        self.elapsed(now),
                    )
                )
            if value is not None:
                watch.failing = value is False
        return events + self._conclude(self.run.check(self.world, now), now)

    def tick(self, now: float) -> list[Alert | Ending]:
        """Time-driven checks: late warnings, progress measures, time exceptions, timeout."""
        if self.ended is not None:
            return []
        elapsed, events = self.elapsed(now), []
        runtime = self.estimate.runtime_given_success
        while self._late and runtime is not None and elapsed >= self._late[0][1]:
            level, at = self._late.pop(0)
            events.append(
                Alert(
                    WarningKind.LATE,
                    f"{self.plp.name} has run {elapsed:.2f} s, past the {level:.0%} "
                    f"quantile ({at:.2f} s) of its runtime given success "
                    f"({runtime.describe()})",
                    elapsed,
                )
            )
        return events + self._conclude(self.run.check(self.world, now), now)

    def module_end(self, succeeded: bool, description: str, now: float) -> list[Alert | Ending]:
        """The module itself said it finished (an action result)."""
        if self.ended is not None:
            return []
        return self._conclude(self.run.check(self.world, now, ModuleEnd(succeeded, description)), now)

    def finish(self, outcome: Outcome, now: float, reason: str, failure_mode: str | None = None) -> Ending:
        """Ends the execution as seen elsewhere (a dispatcher's feedback, a new trigger, a stop)."""
        if self.ended is None:
            if outcome in (Outcome.FAILURE, Outcome.TIMEOUT) and failure_mode not in failure_mode_names(
                self.plp
            ):
                failure_mode = self.recognise_failure_mode()
            self.ended = Ending(outcome, self.elapsed(now), failure_mode, reason)
        return self.ended

    def recognise_failure_mode(self) -> str | None:
        """The first failure mode whose condition holds now."""
        env = self.values.environment(self.run.start_env)
        for index, mode in enumerate(profile(self.plp).failure_modes(self.plp)):
            if mode.condition is not None and decide(mode.condition, env, self.world).value is True:
                return failure_mode_name(mode, index)
        return None

    def _conclude(self, verdict: Verdict | None, now: float) -> list[Alert | Ending]:
        if verdict is None:
            return []
        if verdict.succeeded:
            unconfirmed = f" (unconfirmed: {verdict.unconfirmed})" if verdict.unconfirmed else ""
            return [self.finish(Outcome.SUCCESS, now, verdict.reason + unconfirmed)]
        if verdict.mode == "timeout":
            return [self.finish(Outcome.TIMEOUT, now, verdict.reason)]
        events: list[Alert | Ending] = []
        if verdict.mode in _WARNED_MODES:
            events.append(
                Alert(_WARNED_MODES[verdict.mode], f"{self.plp.name}: {verdict.reason}", self.elapsed(now))
            )
        return [*events, self.finish(Outcome.FAILURE, now, verdict.reason, verdict.mode)]
