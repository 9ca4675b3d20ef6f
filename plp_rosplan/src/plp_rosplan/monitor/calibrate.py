"""Does each module perform as its PLP says?  Statistics over the execution log, per module.

- **Probabilities** (success, each failure mode): the observed rate among the runs that ended
  (success, failure, timeout; preempted runs are left out) with its Wilson score interval, against
  the declared probability, which is the mean over the runs of what the monitor estimated at each
  trigger (so conditional tables count each run under the row that applied).  When conditions were
  undecided the declaration is a range; a quantity is flagged when the declared range and the
  interval do not meet.
- **Runtimes** (given success, given failure; timeouts are censored and left out): each run's
  runtime ``t_i`` is mapped through the distribution declared for that run, ``u_i = F_i(t_i)``, which
  is uniform on [0, 1] if the PLP is right (the probability integral transform), so one
  Kolmogorov–Smirnov test covers distributions whose parameters differ between runs.  Flagged when
  its p-value is below ``alpha``.
- Fewer than ``min_runs`` runs: shown, never flagged.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

from plp_rosplan.monitor.log import ExecutionRecord
from plp_rosplan.monitor.tracker import Outcome
from plp_rosplan.runs.run_estimate import ProbabilityEstimate, RuntimeEstimate

ENDED = (Outcome.SUCCESS, Outcome.FAILURE, Outcome.TIMEOUT)


@dataclass(frozen=True)
class Settings:
    confidence: float = 0.95
    alpha: float = 0.05
    min_runs: int = 5


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion."""
    if trials <= 0:
        return 0.0, 1.0
    z = float(stats.norm.ppf(1.0 - (1.0 - confidence) / 2.0))
    p = successes / trials
    denominator = 1.0 + z * z / trials
    centre = (p + z * z / (2.0 * trials)) / denominator
    half = z * math.sqrt(p * (1.0 - p) / trials + z * z / (4.0 * trials * trials)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


@dataclass(frozen=True)
class ProbabilityCheck:
    """An observed rate (``count`` of ``trials``) against the declared probability."""

    name: str
    count: int
    trials: int
    interval: tuple[float, float]
    declared_low: float
    declared_high: float
    declared_point: float
    flagged: bool
    declared_runs: int

    @property
    def rate(self) -> float:
        return self.count / self.trials if self.trials else float("nan")


@dataclass(frozen=True)
class RuntimeCheck:
    """Observed runtimes given one outcome against the declared distributions."""

    name: str
    runtimes: tuple[float, ...]
    declared_mean: float
    declared: str
    statistic: float | None
    p_value: float | None
    flagged: bool
    note: str = ""

    @property
    def observed_mean(self) -> float:
        return float(np.mean(self.runtimes)) if self.runtimes else float("nan")


@dataclass(frozen=True)
class ModuleCalibration:
    plp: str
    records: tuple[ExecutionRecord, ...]
    probabilities: tuple[ProbabilityCheck, ...] = ()
    runtimes: tuple[RuntimeCheck, ...] = ()
    unrecognised_failures: int = 0
    notes: tuple[str, ...] = ()

    @property
    def ended(self) -> tuple[ExecutionRecord, ...]:
        return tuple(r for r in self.records if r.outcome in ENDED)

    @property
    def preempted(self) -> int:
        return sum(1 for r in self.records if r.outcome is Outcome.PREEMPTED)

    @property
    def checks(self) -> tuple[ProbabilityCheck | RuntimeCheck, ...]:
        return (*self.probabilities, *self.runtimes)

    @property
    def flags(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.checks if c.flagged)

    def check(self, name: str) -> ProbabilityCheck | RuntimeCheck | None:
        return next((c for c in self.checks if c.name == name), None)


def check_probability(
    name: str, hits: Sequence[bool], declared: Sequence[ProbabilityEstimate], settings: Settings
) -> ProbabilityCheck:
    """``hits`` (one per ended run) against the per-run declarations (those the PLP gave)."""
    count, trials = sum(hits), len(hits)
    low, high = wilson_interval(count, trials, settings.confidence)
    if declared:
        d_low = float(np.mean([d.low for d in declared]))
        d_high = float(np.mean([d.high for d in declared]))
        d_point = float(np.mean([d.point for d in declared]))
    else:
        d_low = d_high = d_point = float("nan")
    flagged = bool(declared) and trials >= settings.min_runs and (d_high < low or d_low > high)
    return ProbabilityCheck(name, count, trials, (low, high), d_low, d_high, d_point, flagged, len(declared))


def check_runtime(
    name: str, runs: Sequence[tuple[float, RuntimeEstimate | None]], settings: Settings
) -> RuntimeCheck:
    """Runtimes with the runtime estimate each run was given."""
    runtimes = tuple(t for t, _ in runs)
    declared = [(t, e.distribution) for t, e in runs if e is not None and e.distribution is not None]
    if not declared:
        return RuntimeCheck(
            name,
            runtimes,
            float("nan"),
            "not declared",
            None,
            None,
            False,
            "the PLP gives no distribution that could be computed",
        )
    descriptions = sorted({d.describe() for _, d in declared})
    shown = descriptions[0] if len(descriptions) == 1 else f"{len(descriptions)} distributions"
    mean = float(np.mean([d.mean() for _, d in declared]))
    note = (
        f"{len(runs) - len(declared)} run(s) had no computable distribution"
        if len(declared) < len(runs)
        else ""
    )
    if len(declared) < settings.min_runs:
        return RuntimeCheck(
            name, runtimes, mean, shown, None, None, False, note or f"fewer than {settings.min_runs} runs"
        )
    transformed = np.array([d.cdf(t) for t, d in declared])
    result = stats.kstest(transformed, "uniform")
    return RuntimeCheck(
        name,
        runtimes,
        mean,
        shown,
        float(result.statistic),
        float(result.pvalue),
        bool(result.pvalue < settings.alpha),
        note,
    )


def calibrate_module(
    plp: str,
    records: Iterable[ExecutionRecord],
    failure_modes: Sequence[str],
    settings: Settings = Settings(),
    digest: str = "",
) -> ModuleCalibration:
    """The checks of one module; ``failure_modes`` are the PLP's mode names, ``digest`` the sha256
    of its file now (to warn when the log was made with another version)."""
    records = tuple(records)
    ended = [r for r in records if r.outcome in ENDED]
    notes = []
    if digest and any(r.plp_sha256 and r.plp_sha256 != digest for r in records):
        notes.append(
            "the PLP file changed since some runs were logged: declared numbers are those "
            "the monitor used then"
        )
    checks = []
    success = [r.estimate.success for r in ended if r.estimate.success is not None]
    if success:
        checks.append(
            check_probability(
                "success probability", [r.outcome is Outcome.SUCCESS for r in ended], success, settings
            )
        )
    names = list(dict.fromkeys([*failure_modes, *(n for r in ended for n in r.estimate.failure_modes)]))
    for name in names:
        declared = [r.estimate.failure_modes[name] for r in ended if name in r.estimate.failure_modes]
        checks.append(
            check_probability(
                f"failure mode {name}", [r.failure_mode == name for r in ended], declared, settings
            )
        )
    runtimes = [
        check_runtime(
            "runtime given success",
            [(r.runtime, r.estimate.runtime_given_success) for r in ended if r.outcome is Outcome.SUCCESS],
            settings,
        ),
        check_runtime(
            "runtime given failure",
            [(r.runtime, r.estimate.runtime_given_failure) for r in ended if r.outcome is Outcome.FAILURE],
            settings,
        ),
    ]
    unrecognised = sum(1 for r in ended if r.outcome is not Outcome.SUCCESS and r.failure_mode not in names)
    return ModuleCalibration(plp, records, tuple(checks), tuple(runtimes), unrecognised, tuple(notes))


# ---------------------------------------------------------------- printing


def _number(value: float, digits: int = 3) -> str:
    return "-" if value is None or math.isnan(value) else f"{value:.{digits}f}"


def _declared(check: ProbabilityCheck) -> str:
    if not check.declared_runs:
        return "not declared"
    if abs(check.declared_high - check.declared_low) < 1e-12:
        return _number(check.declared_point)
    return (
        f"{_number(check.declared_point)} in [{_number(check.declared_low)}, {_number(check.declared_high)}]"
    )


def _verdict(flagged: bool, enough: bool) -> str:
    return "OFF" if flagged else ("ok" if enough else "few runs")


def format_table(calibration: ModuleCalibration, source: str, settings: Settings) -> str:
    """The module's table: one line per quantity, with the verdict."""
    ended = calibration.ended
    rows = [("quantity", "declared", "observed", "verdict")]
    for check in calibration.probabilities:
        observed = (
            f"{_number(check.rate)} [{_number(check.interval[0])}, "
            f"{_number(check.interval[1])}] ({check.count}/{check.trials})"
        )
        rows.append(
            (
                check.name,
                _declared(check),
                observed,
                _verdict(check.flagged, check.trials >= settings.min_runs),
            )
        )
    for timing in calibration.runtimes:
        declared = (
            f"mean {_number(timing.declared_mean, 2)} {timing.declared}"
            if timing.declared != "not declared"
            else "not declared"
        )
        observed = f"mean {_number(timing.observed_mean, 2)} (n={len(timing.runtimes)})"
        if timing.p_value is not None:
            observed += f" KS D={timing.statistic:.2f} p={timing.p_value:.2g}"
        rows.append((timing.name, declared, observed, _verdict(timing.flagged, timing.p_value is not None)))
    widths = [max(len(row[i]) for row in rows) for i in range(4)]
    lines = [f"{calibration.plp}: {len(ended)} ended run(s), {calibration.preempted} preempted ({source})"]
    lines += [
        "  " + "  ".join(cell.ljust(width) for cell, width in zip(row, widths)).rstrip() for row in rows
    ]
    failures = sum(1 for r in ended if r.outcome is not Outcome.SUCCESS)
    if failures:
        lines.append(f"  failures with no recognised mode: {calibration.unrecognised_failures} of {failures}")
    lines += [f"  note: {note}" for note in calibration.notes]
    lines += [f"  note: {c.name}: {c.note}" for c in calibration.runtimes if c.note]
    return "\n".join(lines)
