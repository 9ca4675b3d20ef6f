"""Replanning: problem → plan → parse → dispatch from the current knowledge, until the goals hold.

ROSPlan leaves this loop to its users (every demo has its own).  Here it is one bounded loop whose
log says, for every attempt, why the previous one did not reach the goals.

Other parts of the system (a PLP dispatcher whose observation refuted an assumption of the plan) may
ask for a replan while the loop runs (``Supervision.request_replan``):

- during dispatch, the running dispatch is cancelled and the next attempt says the given reason;
- while the attempt is still generating, planning or parsing, its plan may already be stale, so it is
  not dispatched: the next attempt plans again, and says the reason;
- a request that reaches the dispatcher before its dispatch has begun is ignored by the dispatcher
  (ROSPlan's ``cancel_dispatch`` cancels only a running dispatch); that plan then runs to its end and
  the next attempt, if one is needed, still says the reason.

An action that fails the same way attempt after attempt is not simply retried: ``RepeatedFailures``
(:mod:`plp_rosplan.planning.repeated_failures`) takes its module out of service for the rest of the
run, or stops the run early when that cannot lead to another plan; the log says what was learned.

A supervisor that is started again in the middle of a run (its process died) goes on with it: the
run's progress (``RunProgress``: the attempts spent, their failures, what was learned, why the next
attempt is made) is handed to ``on_progress`` whenever it changes, the node keeps it in a state file
(:mod:`plp_rosplan.planning.supervisor_state`), and ``Supervision.run(resume=...)`` continues from
it: the attempt that was interrupted counts as spent, and when the goals already hold the run ends
at once with success.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from enum import Enum
from typing import Protocol

from plp_rosplan.planning.repeated_failures import ActionFailure, Lesson, RepeatedFailures


class StepFailed(Exception):
    """A pipeline step that did not succeed; the message says which and why."""


@dataclass(frozen=True)
class DispatchOutcome:
    success: bool
    goal_achieved: bool
    reason: str = ""
    failed_action: ActionFailure | None = None  # the action whose failure ended the dispatch, if known


class PlanningPipeline(Protocol):
    """The four ROSPlan steps and the cancel of a running dispatch; each raises ``StepFailed`` with
    the reason when it does not succeed."""

    def generate_problem(self) -> None: ...

    def plan(self) -> None: ...

    def parse(self) -> None: ...

    def dispatch(self) -> DispatchOutcome: ...

    def cancel_dispatch(self) -> None: ...


@dataclass
class SupervisionResult:
    goal_achieved: bool
    attempts: int
    failures: list[str] = field(default_factory=list)  # one reason per failed attempt, in order
    learned: list[str] = field(default_factory=list)  # "attempt N: what it taught", in order
    stopped_early: str = ""  # why the run stopped before using all its attempts

    def describe(self) -> str:
        if self.goal_achieved:
            return f"goals achieved after {self.attempts} attempt(s)"
        if self.stopped_early:
            return f"goals not achieved: {self.stopped_early}"
        last = self.failures[-1] if self.failures else "no attempt was made"
        return f"goals not achieved after {self.attempts} attempt(s); last failure: {last}"

    def to_json(self) -> str:
        """``{"goal_achieved", "attempts", "failures", "learned", "stopped_early", "description"}``,
        for tools that record runs."""
        return json.dumps({**asdict(self), "description": self.describe()})


@dataclass
class RunProgress:
    """How far a run has come: what a supervisor started again needs to go on with it."""

    attempts: int = 0
    failures: list[str] = field(default_factory=list)
    learned: list[str] = field(default_factory=list)
    why: str = "planning from the current knowledge base"  # the reason of the next attempt


class Phase(Enum):
    IDLE = "idle"
    PREPARING = "preparing"  # generating the problem, planning or parsing
    DISPATCHING = "dispatching"


@dataclass(frozen=True)
class _Failure:
    reason: str
    requested: bool = False  # a replan was asked for, rather than something going wrong
    planning: bool = False  # the planner found no plan
    action: ActionFailure | None = None  # the action whose failure ended the dispatch

    def next_attempt(self) -> str:
        if self.requested:
            return f"replanning because a replan was requested: {self.reason}"
        return f"replanning because the previous attempt failed: {self.reason}"

    def record(self) -> str:
        return f"replan requested: {self.reason}" if self.requested else self.reason


class Supervision:
    """One supervised run: at most ``max_attempts`` attempts until a dispatch reports the goals achieved."""

    def __init__(
        self,
        pipeline: PlanningPipeline,
        max_attempts: int,
        log: Callable[[str], None],
        should_stop: Callable[[], bool] = lambda: False,
        repeated_failures: RepeatedFailures | None = None,
        on_progress: Callable[[RunProgress], None] = lambda _progress: None,
        goals_hold: Callable[[], bool] = lambda: False,
    ):
        """``repeated_failures``: what to do about identical failures in a row (None: retry them all);
        ``on_progress``: called with the run's progress at the start of each attempt and after its
        failure (to keep it where a restarted supervisor finds it); ``goals_hold``: whether the goals
        hold already, asked when a run is resumed."""
        self._on_progress = on_progress
        self._goals_hold = goals_hold
        self._pipeline = pipeline
        self._max_attempts = max_attempts
        self._repeated = repeated_failures if repeated_failures is not None else RepeatedFailures(None, 0)
        self._log = log
        self._should_stop = should_stop
        self._lock = threading.Lock()
        self._phase = Phase.IDLE
        self._requested: str | None = None  # reason of a replan asked for during this attempt

    def run(self, resume: RunProgress | None = None) -> SupervisionResult:
        """One run from its first attempt, or, with ``resume``, the rest of a run a supervisor that
        died had begun."""
        progress = RunProgress() if resume is None else resume
        result = SupervisionResult(False, progress.attempts, list(progress.failures), list(progress.learned))
        why = progress.why
        try:
            if resume is not None:
                self._log(
                    f"going on with the run after a restart: {result.attempts} of {self._max_attempts} "
                    "attempt(s) spent"
                )
                if self._goals_hold():
                    self._log("the goals hold already: the run has reached them")
                    result.goal_achieved = True
                    return result
            while result.attempts < self._max_attempts and not self._should_stop():
                result.attempts += 1
                self._log(f"attempt {result.attempts}/{self._max_attempts}: {why}")
                interrupted = f"the supervisor was started again during attempt {result.attempts}"
                self._on_progress(
                    RunProgress(
                        result.attempts,
                        list(result.failures),
                        list(result.learned),
                        f"going on because {interrupted}",
                    )
                )
                failure = self._attempt()
                if failure is None:
                    result.goal_achieved = True
                    return result
                result.failures.append(failure.record())
                why = failure.next_attempt()
                lesson = self._lesson(failure)
                if lesson.learned:
                    result.learned.append(f"attempt {result.attempts}: {lesson.learned}")
                    why += f"; learned: {lesson.learned}"
                self._on_progress(
                    RunProgress(result.attempts, list(result.failures), list(result.learned), why)
                )
                if lesson.stop:
                    result.stopped_early = (
                        f"{lesson.stop}; stopping after attempt {result.attempts} of {self._max_attempts}"
                    )
                    self._log(result.stopped_early)
                    return result
        finally:
            self._enter(Phase.IDLE)
            for problem in self._repeated.end_of_run():
                self._log(problem)
        return result

    def _lesson(self, failure: _Failure) -> Lesson:
        if failure.requested:
            return self._repeated.after_dispatch(None)
        if failure.planning:
            return self._repeated.after_planning_failure(failure.reason)
        return self._repeated.after_dispatch(failure.action)

    def request_replan(self, reason: str) -> tuple[bool, str]:
        """Asks the run to drop its current plan and plan again; (accepted, what will happen)."""
        reason = reason.strip() or "no reason given"
        with self._lock:
            if self._phase is Phase.IDLE:
                return False, "no supervised run is planning or dispatching: there is nothing to replan"
            self._requested = reason if self._requested is None else f"{self._requested}; {reason}"
            dispatching = self._phase is Phase.DISPATCHING
        if not dispatching:
            return True, "the current attempt is still planning: it will plan again before dispatching"
        try:
            self._pipeline.cancel_dispatch()
        except StepFailed as error:
            with self._lock:
                self._requested = None
            return False, f"the running dispatch could not be cancelled: {error}"
        return (
            True,
            "the running dispatch is cancelled; the next attempt plans from the current knowledge base",
        )

    def _attempt(self) -> _Failure | None:
        """None when the goals are achieved, else why not."""
        # a request made before this attempt generates its problem is answered by that problem
        self._enter(Phase.PREPARING)
        try:
            self._pipeline.generate_problem()
        except StepFailed as error:
            return _Failure(str(error))
        try:
            self._pipeline.plan()
        except StepFailed as error:
            return _Failure(str(error), planning=True)
        try:
            self._pipeline.parse()
        except StepFailed as error:
            return _Failure(str(error))
        with self._lock:
            requested, self._requested = self._requested, None
            if requested is None:
                self._phase = Phase.DISPATCHING
        if requested is not None:
            return _Failure(requested, requested=True)
        try:
            failure = _judge(self._pipeline.dispatch())
        except StepFailed as error:
            failure = _Failure(str(error))
        with self._lock:
            requested, self._requested = self._requested, None
            self._phase = Phase.PREPARING
        if failure is not None and requested is not None:
            return _Failure(requested, requested=True)
        return failure

    def _enter(self, phase: Phase) -> None:
        with self._lock:
            self._phase = phase
            self._requested = None


def _judge(outcome: DispatchOutcome) -> _Failure | None:
    if outcome.success and outcome.goal_achieved:
        return None
    if not outcome.success:
        return _Failure(
            f"dispatch failed: {outcome.reason or 'no reason given'}", action=outcome.failed_action
        )
    return _Failure(
        "the plan was executed but the goals do not hold (the world differs from what the plan expected)"
    )
