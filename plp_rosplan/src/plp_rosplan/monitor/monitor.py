"""The monitor of a PLP library: every module's executions, their conflicts, reports and the log.

It knows nothing of ROS: the node (:mod:`plp_rosplan.monitor.monitor_node`) turns messages into calls of
:meth:`Monitor.trigger`, :meth:`Monitor.update`, :meth:`Monitor.end` and :meth:`Monitor.tick`, and
publishes the :class:`Report` objects they return.  One :class:`ExecutionTracker` follows each
running execution; this class adds what needs several of them: a module triggered while a module it
is mutex with (``concurrent_modules``, ``complete_mutex``) is running, or while another module holds
one of its exclusive resources, gets a warning naming that module.  Each module's parameter values
(:class:`~plp_rosplan.runs.values.ParameterValues`) live across its runs, so the estimate at a
trigger sees the latest inputs.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from plp_rosplan.monitor.execution_report import Report, ReportEvent, show
from plp_rosplan.monitor.log import ExecutionRecord, LoggedWarning, LogSummary
from plp_rosplan.monitor.tracker import Alert, Ending, ExecutionTracker, Outcome, TrackerSettings, WarningKind
from plp_rosplan.plp.conditions import World
from plp_rosplan.plp.library_loader import Library
from plp_rosplan.plp.plp_model import PLP, Concurrency, Parameter, ResourceUse
from plp_rosplan.runs.values import ParameterValues
from plp_rosplan.runs.wiring import Route


@dataclass
class _Execution:
    id: str
    source: str
    parameters: dict[str, str]
    tracker: ExecutionTracker
    warnings: list[Alert] = field(default_factory=list)


def file_digest(plp: PLP) -> str:
    if plp.source is None:
        return ""
    try:
        return hashlib.sha256(plp.source.read_bytes()).hexdigest()
    except OSError:
        return ""


def mutex(a: PLP, b: PLP) -> bool:
    """Whether the two modules must not run at the same time, as either PLP declares it."""

    def excludes(first: PLP, second: PLP) -> bool:
        return first.complete_mutex or any(
            m.name == second.name and m.concurrency_type is Concurrency.MUTEX
            for m in first.concurrent_modules
        )

    return excludes(a, b) or excludes(b, a)


def shared_exclusive_resources(a: PLP, b: PLP) -> list[str]:
    """Resources both modules require, exclusively for at least one of them."""
    uses_b = {r.name: r.status for r in b.required_resources}
    return [
        r.name
        for r in a.required_resources
        if r.name in uses_b and ResourceUse.EXCLUSIVE in (r.status, uses_b[r.name])
    ]


def robot_module(name: str, robot: str) -> str:
    """How a robot's module is named in reports and execution ids: ``grasp_cup@robot1``."""
    return f"{name}@{robot}"


class Monitor:
    """Follows the executions of every PLP in ``library``; ``record`` receives each ended one."""

    def __init__(
        self,
        library: Library,
        world: World,
        record: Callable[[ExecutionRecord], None],
        settings: TrackerSettings = TrackerSettings(),
    ):
        self.library, self.world, self.record, self.settings = library, world, record, settings
        self.running: dict[str, _Execution] = {}
        self.values = {
            n: ParameterValues(p, g.variable_bindings if (g := library.glue_for(n)) else ())
            for n, p in library.plps.items()
        }
        self.counts: dict[str, int] = {n: 0 for n in library.plps}
        self.digests = {n: file_digest(p) for n, p in library.plps.items()}
        self.plp_names: dict[str, str] = {}  # a robot's module -> its PLP
        self.robots: dict[str, str] = {}  # a robot's module -> the robot

    def plp(self, name: str) -> PLP:
        return self.library.plps[self.plp_names.get(name, name)]

    def follow_robot(self, name: str, robot: str) -> str:
        """Module ``name`` of ``robot`` followed on its own: its runs, inputs and counts apart from
        the other robots' (two robots grasp at once without preempting each other).  Returns the
        name the events of that robot's module go by."""
        key = robot_module(name, robot)
        if key not in self.plp_names:
            self.plp_names[key], self.robots[key] = name, robot
            glue = self.library.glue_for(name)
            self.values[key] = ParameterValues(self.plp(name), glue.variable_bindings if glue else ())
            self.counts[key] = 0
            self.digests[key] = self.digests[name]
        return key

    def resume(self, summary: LogSummary) -> None:
        """Goes on from what the log already holds: each module's executions are numbered after
        its last logged one (a respawned monitor must not give an id twice)."""
        for name, last in summary.last_execution.items():
            if name in self.counts:
                self.counts[name] = max(self.counts[name], last)

    # ------------------------------------------------------------ events

    def trigger(self, name: str, arguments: Mapping[Parameter, Any], now: float, source: str) -> list[Report]:
        """Module ``name`` was started with these execution parameter values."""
        reports = []
        if name in self.running:
            reports += self.end(name, Outcome.PREEMPTED, now, f"triggered again ({source})")
        plp = self.plp(name)
        self.values[name].start_run(arguments)
        glue = self.library.glue_for(plp.name)
        sent = glue.done_when_sent if glue is not None else None
        tracker = ExecutionTracker(
            plp, self.values[name], self.world, now, self.settings, sent.settle_time if sent else None
        )
        self.counts[name] += 1
        shown = {str(p.ref): show(v) for p, v in arguments.items()}
        execution = _Execution(f"{name}#{self.counts[name]}", source, shown, tracker)
        reports.append(
            self._report(
                ReportEvent.TRIGGERED, name, execution, now, estimate=tracker.estimate, budget=tracker.budget
            )
        )
        for alert in self._conflicts(plp, name):
            reports.append(self._warn(name, execution, alert, now))
        self.running[name] = execution
        return reports

    def update(self, name: str, parameter: Parameter, value: Any, now: float) -> list[Report]:
        """A parameter of module ``name`` has a new value."""
        self.values[name].set(parameter, value)
        return self._changed(name, now)

    def read(
        self, name: str, routes: Sequence[Route], message: Any, now: float
    ) -> tuple[list[Report], list[str]]:
        """A message carrying parameters of module ``name``; also returns what could not be read."""
        problems = self.values[name].read(routes, message)
        return self._changed(name, now), problems

    def module_end(self, name: str, succeeded: bool, description: str, now: float) -> list[Report]:
        """Module ``name`` says it finished (an actionlib result)."""
        execution = self.running.get(name)
        if execution is None:
            return []
        return self._handle(name, execution, execution.tracker.module_end(succeeded, description, now), now)

    def end(
        self, name: str, outcome: Outcome, now: float, reason: str, failure_mode: str | None = None
    ) -> list[Report]:
        """Module ``name`` ended as seen elsewhere (a dispatcher's feedback, a stop, a cancel)."""
        execution = self.running.get(name)
        if execution is None:
            return []
        return self._handle(
            name, execution, [execution.tracker.finish(outcome, now, reason, failure_mode)], now
        )

    def tick(self, now: float) -> list[Report]:
        reports = []
        for name, execution in list(self.running.items()):
            reports += self._handle(name, execution, execution.tracker.tick(now), now)
        return reports

    def stop(self, now: float) -> list[Report]:
        """The monitor shuts down: the running executions end as preempted (and are logged)."""
        reports = []
        for name in list(self.running):
            reports += self.end(name, Outcome.PREEMPTED, now, "the monitor stopped")
        return reports

    # ------------------------------------------------------------ helpers

    def _changed(self, name: str, now: float) -> list[Report]:
        execution = self.running.get(name)
        if execution is None:
            return []
        return self._handle(name, execution, execution.tracker.changed(now), now)

    def _conflicts(self, plp: PLP, name: str) -> list[Alert]:
        alerts = []
        for other_name, other in self.running.items():
            if self._other_robots(name, other_name):
                continue  # a robot's locks and resources are its own
            other_plp = self.plp(other_name)
            if mutex(plp, other_plp):
                alerts.append(
                    Alert(
                        WarningKind.MUTEX,
                        f"{plp.name} started while {other.id}, which it is mutex with, is running",
                        0.0,
                    )
                )
            for resource in shared_exclusive_resources(plp, other_plp):
                alerts.append(
                    Alert(
                        WarningKind.RESOURCE,
                        f"{plp.name} started while {other.id} holds the exclusive resource {resource}",
                        0.0,
                    )
                )
        return alerts

    def _other_robots(self, name: str, other: str) -> bool:
        """Whether the two modules are per-robot modules of two robots."""
        ours, theirs = self.robots.get(name), self.robots.get(other)
        return ours is not None and theirs is not None and ours != theirs

    def _handle(
        self, name: str, execution: _Execution, events: list[Alert | Ending], now: float
    ) -> list[Report]:
        reports = []
        for event in events:
            if isinstance(event, Alert):
                reports.append(self._warn(name, execution, event, now))
            else:
                reports.append(self._report(ReportEvent.ENDED, name, execution, now, ending=event))
                self.record(self._record(name, execution, event))
                self.running.pop(name, None)
        return reports

    def _warn(self, name: str, execution: _Execution, alert: Alert, now: float) -> Report:
        execution.warnings.append(alert)
        return self._report(ReportEvent.WARNING, name, execution, now, alert=alert)

    @staticmethod
    def _report(event: str, name: str, execution: _Execution, now: float, **details: Any) -> Report:
        return Report(event, name, execution.id, now, execution.source, execution.parameters, **details)

    def _record(self, name: str, execution: _Execution, ending: Ending) -> ExecutionRecord:
        plp, tracker = self.plp(name), execution.tracker
        return ExecutionRecord(
            plp=plp.name,
            execution=execution.id,
            triggered_at=tracker.started_at,
            outcome=ending.outcome,
            runtime=ending.runtime,
            estimate=tracker.estimate,
            parameters=execution.parameters,
            warnings=tuple(LoggedWarning(a.kind, a.elapsed, a.message) for a in execution.warnings),
            failure_mode=ending.failure_mode,
            reason=ending.reason,
            source=execution.source,
            plp_file=str(plp.source or ""),
            plp_sha256=self.digests[name],
        )
