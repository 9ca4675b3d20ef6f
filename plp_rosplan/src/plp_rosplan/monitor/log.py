"""The execution log: one JSON object per line for every module execution the monitor saw end.

A line (keys in this order; ``format`` names the version of this layout)::

    {"format": "plp_rosplan.monitor/1", "plp": "walk", "execution": "walk#3",
     "plp_file": "/path/plps/walk.xml", "plp_sha256": "<hex>", "source": "topic /walk_cmd",
     "triggered_at": 1712.5, "parameters": {"area": "kitchen"},
     "estimate": {...RunEstimate.to_json()...},
     "warnings": [{"kind": "late", "elapsed": 9.1, "message": "..."}],
     "outcome": "success", "runtime": 9.4, "failure_mode": null, "reason": "success condition holds"}

Lines are appended and flushed one at a time, so a monitor that is killed loses only the executions
still running.  ``triggered_at`` is in seconds of the ROS clock; ``runtime`` in seconds.

A monitor started again on the same log (roslaunch respawns it) first reads what is there
(:meth:`ExecutionLog.resume`): each module's executions go on being numbered after the last one
logged, so no execution id is given twice and the statistics read from the log count each run once.
A last line cut short by a kill while it was written is removed (it holds no whole record), so the
next record starts on a line of its own; a bad line elsewhere is reported and left in place.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from plp_rosplan.monitor.tracker import Outcome, WarningKind
from plp_rosplan.runs.distributions import DistributionError
from plp_rosplan.runs.run_estimate import RunEstimate

FORMAT = "plp_rosplan.monitor/1"
_REQUIRED = ("plp", "execution", "triggered_at", "outcome", "runtime", "estimate")


class LogError(ValueError):
    """A log line that is not an execution record; the message names the file and line."""


@dataclass(frozen=True)
class LoggedWarning:
    kind: WarningKind
    elapsed: float
    message: str


@dataclass(frozen=True)
class ExecutionRecord:
    plp: str
    execution: str
    triggered_at: float
    outcome: Outcome
    runtime: float
    estimate: RunEstimate
    parameters: Mapping[str, str] = field(default_factory=dict)
    warnings: tuple[LoggedWarning, ...] = ()
    failure_mode: str | None = None
    reason: str = ""
    source: str = ""
    plp_file: str = ""
    plp_sha256: str = ""

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "plp": self.plp,
            "execution": self.execution,
            "plp_file": self.plp_file,
            "plp_sha256": self.plp_sha256,
            "source": self.source,
            "triggered_at": self.triggered_at,
            "parameters": dict(self.parameters),
            "estimate": self.estimate.to_json(),
            "warnings": [
                {"kind": w.kind.value, "elapsed": round(w.elapsed, 3), "message": w.message}
                for w in self.warnings
            ],
            "outcome": self.outcome.value,
            "runtime": round(self.runtime, 3),
            "failure_mode": self.failure_mode,
            "reason": self.reason,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> ExecutionRecord:
        if data.get("format") != FORMAT:
            raise ValueError(f"format is {data.get('format')!r}, expected {FORMAT!r}")
        missing = [key for key in _REQUIRED if key not in data]
        if missing:
            raise ValueError(f"missing {', '.join(missing)}")
        runtime = float(data["runtime"])
        if not math.isfinite(runtime) or runtime < 0:
            raise ValueError(f"runtime {runtime} is not a duration")
        return cls(
            plp=str(data["plp"]),
            execution=str(data["execution"]),
            triggered_at=float(data["triggered_at"]),
            outcome=Outcome(data["outcome"]),
            runtime=runtime,
            estimate=RunEstimate.from_json(data["estimate"]),
            parameters={str(k): str(v) for k, v in (data.get("parameters") or {}).items()},
            warnings=tuple(
                LoggedWarning(WarningKind(w["kind"]), float(w["elapsed"]), str(w["message"]))
                for w in data.get("warnings", ())
            ),
            failure_mode=data.get("failure_mode"),
            reason=str(data.get("reason", "")),
            source=str(data.get("source", "")),
            plp_file=str(data.get("plp_file", "")),
            plp_sha256=str(data.get("plp_sha256", "")),
        )


@dataclass(frozen=True)
class LogSummary:
    """What a log already holds: per module, the number of its last logged execution and how many
    ended in each outcome; and the lines that could not be read."""

    last_execution: Mapping[str, int] = field(default_factory=dict)
    outcomes: Mapping[str, Mapping[Outcome, int]] = field(default_factory=dict)
    problems: tuple[str, ...] = ()

    def describe(self) -> str:
        if not self.outcomes:
            return "no executions logged yet"
        return "; ".join(
            f"{plp}: " + ", ".join(f"{count} {outcome.value}" for outcome, count in sorted(counts.items()))
            for plp, counts in sorted(self.outcomes.items())
        )


def execution_number(record: ExecutionRecord) -> int:
    """The N of an execution id ``PLP#N`` (0 when the id has another form)."""
    _, sep, number = record.execution.rpartition("#")
    return int(number) if sep and number.isdigit() else 0


class ExecutionLog:
    """Appends records to a JSON lines file (its folder is created if needed)."""

    def __init__(self, path: str | Path):
        self.path = Path(path).expanduser()
        self.path.parent.mkdir(parents=True, exist_ok=True)

    def resume(self) -> LogSummary:
        """Reads the records already logged, removing a last line cut short, before any append."""
        try:
            data = self.path.read_bytes()
        except FileNotFoundError:
            return LogSummary()
        problems: list[str] = []
        whole = data.rfind(b"\n") + 1
        if whole < len(data):
            with self.path.open("r+b") as stream:
                stream.truncate(whole)
            problems.append(
                f"{self.path}: the last line was cut short ({len(data) - whole} bytes, the monitor was "
                "stopped while writing it): removed"
            )
        last: dict[str, int] = {}
        outcomes: dict[str, dict[Outcome, int]] = {}
        for number, line in enumerate(data[:whole].decode("utf-8", errors="replace").splitlines(), start=1):
            if not line.strip():
                continue
            try:
                record = parse_line(line, self.path, number)
            except LogError as error:
                problems.append(f"{error}; skipped")
                continue
            # keyed as the monitor numbers them: a robot's own module (``grasp_cup@robot1#2``) apart
            followed = record.execution.rpartition("#")[0] or record.plp
            last[followed] = max(last.get(followed, 0), execution_number(record))
            counts = outcomes.setdefault(record.plp, {})
            counts[record.outcome] = counts.get(record.outcome, 0) + 1
        return LogSummary(last, outcomes, tuple(problems))

    def append(self, record: ExecutionRecord) -> None:
        line = json.dumps(record.to_json(), ensure_ascii=False, allow_nan=False)
        with self.path.open("a", encoding="utf-8") as stream:
            stream.write(line + "\n")
            stream.flush()


def read_log(path: str | Path) -> Iterator[ExecutionRecord]:
    """Every record of a log file, in order; raises :class:`LogError` at the first bad line."""
    path = Path(path)
    try:
        stream = path.open(encoding="utf-8")
    except OSError as error:
        raise LogError(f"{path}: cannot read the execution log: {error.strerror}") from None
    with stream:
        for number, line in enumerate(stream, start=1):
            if line.strip():
                yield parse_line(line, path, number)


def parse_line(line: str, path: Path, number: int) -> ExecutionRecord:
    """The record of line ``number`` of the log ``path``; raises :class:`LogError` naming both."""
    try:
        return ExecutionRecord.from_json(json.loads(line))
    except json.JSONDecodeError as error:
        raise LogError(f"{path}:{number}: not JSON: {error.msg} (column {error.colno})") from None
    except (KeyError, TypeError, ValueError, AttributeError, DistributionError) as error:
        what = f"missing key {error}" if isinstance(error, KeyError) else str(error)
        raise LogError(f"{path}:{number}: not an execution record of the PLP monitor: {what}") from None
