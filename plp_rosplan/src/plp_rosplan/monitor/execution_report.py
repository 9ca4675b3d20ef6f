"""What the monitor says about an execution: :class:`Report` objects, and the fields of the
``plp_rosplan/PLPExecutionReport`` message the node publishes for each (``msg/PLPExecutionReport.msg``
documents every field)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from plp_rosplan.monitor.tracker import Alert, Ending
from plp_rosplan.runs.run_estimate import (
    QUANTILE_LEVELS,
    ProbabilityEstimate,
    RunEstimate,
    unknown_conditions,
)


class ReportEvent:
    TRIGGERED = "triggered"
    WARNING = "warning"
    ENDED = "ended"


@dataclass(frozen=True)
class Report:
    """One thing to tell about one execution: its trigger (with the estimate), a warning or its end."""

    event: str
    plp: str
    execution: str
    time: float
    source: str
    parameters: Mapping[str, str]
    estimate: RunEstimate | None = None
    budget: str = ""
    alert: Alert | None = None
    ending: Ending | None = None


def show(value: Any) -> str:
    """A value as one short line of text, for reports and the log."""
    text = value if isinstance(value, str) else repr(value)
    text = " ".join(text.split())
    return text if len(text) <= 200 else text[:197] + "..."


def _describe_probability(estimate: ProbabilityEstimate | None) -> str:
    if estimate is None:
        return "not given"
    if estimate.exact:
        return f"{estimate.point:.2f}"
    return f"{estimate.point:.2f} (between {estimate.low:.2f} and {estimate.high:.2f})"


def report_text(report: Report) -> str:
    """The one-line ``message`` of a report."""
    if report.ending is not None:
        ending = report.ending
        mode = f", failure mode {ending.failure_mode}" if ending.failure_mode else ""
        return (
            f"{report.execution} ended: {ending.outcome.value} after {ending.runtime:.2f} s"
            f"{mode}: {ending.reason}"
        )
    if report.alert is not None:
        return f"{report.execution}: {report.alert.message}"
    estimate = report.estimate
    runtime = estimate.runtime_given_success if estimate else None
    expected = (
        f"{runtime.mean():.2f} s ({runtime.describe()})"
        if runtime is not None and runtime.distribution is not None
        else "unknown"
    )
    return (
        f"{report.execution} triggered ({report.source}): success probability "
        f"{_describe_probability(estimate.success if estimate else None)}, expected runtime "
        f"{expected}"
    )


def report_fields(report: Report, levels: Sequence[float] = QUANTILE_LEVELS) -> dict[str, Any]:
    """The fields of a ``plp_rosplan/PLPExecutionReport`` message, except ``stamp``; ``parameters``
    is a list of (key, value) pairs."""
    nan = float("nan")
    fields: dict[str, Any] = {
        "plp_name": report.plp,
        "execution_id": report.execution,
        "event": report.event,
        "source": report.source,
        "parameters": list(report.parameters.items()),
        "message": report_text(report),
        "elapsed": 0.0,
        "success_probability": nan,
        "success_probability_low": nan,
        "success_probability_high": nan,
        "success_probability_exact": False,
        "unknown_conditions": [],
        "failure_modes": [],
        "failure_mode_probabilities": [],
        "runtime_distribution": "",
        "expected_runtime": nan,
        "runtime_quantile_levels": [],
        "runtime_quantiles": [],
        "timeout": report.budget,
        "warning_kind": "",
        "outcome": "",
        "failure_mode": "",
    }
    estimate = report.estimate
    if estimate is not None:
        if estimate.success is not None:
            fields.update(
                success_probability=estimate.success.point,
                success_probability_low=estimate.success.low,
                success_probability_high=estimate.success.high,
                success_probability_exact=estimate.success.exact,
            )
        fields["unknown_conditions"] = list(unknown_conditions(estimate))
        fields["failure_modes"] = list(estimate.failure_modes)
        fields["failure_mode_probabilities"] = [p.point for p in estimate.failure_modes.values()]
        runtime = estimate.runtime_given_success
        fields["runtime_distribution"] = runtime.describe() if runtime is not None else "unknown"
        if runtime is not None and runtime.distribution is not None:
            fields.update(
                expected_runtime=runtime.mean(),
                runtime_quantile_levels=list(levels),
                runtime_quantiles=list(runtime.quantiles(levels)),
            )
    if report.alert is not None:
        fields.update(elapsed=report.alert.elapsed, warning_kind=report.alert.kind.value)
    if report.ending is not None:
        fields.update(
            elapsed=report.ending.runtime,
            outcome=report.ending.outcome.value,
            failure_mode=report.ending.failure_mode or "",
        )
    return fields
