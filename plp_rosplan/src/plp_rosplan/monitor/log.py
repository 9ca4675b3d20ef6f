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


class ExecutionLog:
    """Appends records to a JSON lines file (its folder is created if needed)."""

    def __init__(self, path: str | Path):
        self.path = Path(path).expanduser()
        self.path.parent.mkdir(parents=True, exist_ok=True)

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
            if not line.strip():
                continue
            try:
                yield ExecutionRecord.from_json(json.loads(line))
            except json.JSONDecodeError as error:
                raise LogError(f"{path}:{number}: not JSON: {error.msg} (column {error.colno})") from None
            except (KeyError, TypeError, ValueError, AttributeError, DistributionError) as error:
                what = f"missing key {error}" if isinstance(error, KeyError) else str(error)
                raise LogError(
                    f"{path}:{number}: not an execution record of the PLP monitor: {what}"
                ) from None
