"""What a PLP promises for one run, given what is known when the module is triggered.

Tables of conditional probabilities (and of conditional runtime distributions) are read row by row:
each row's condition is decided with :func:`plp_rosplan.runs.truth.decide`.

- Rows whose condition holds apply.  If none holds, the rows whose condition is **undecided** (a
  non-observable parameter, a value not received yet) may apply; if none of those either, the table
  says nothing about the situation and all its rows are kept, with a note.
- A probability estimate reports the range (``low``..``high``) of the rows that may apply and their
  mean (``point``: a uniform prior over the undecided rows); ``exact`` is True only when the rows that
  apply were decided and agree.  A runtime is the equal-weight mixture of the rows that may apply.

Which tables give the success probability and the runtimes is the PLP kind's
(:mod:`plp_rosplan.plp.kinds`): an observe PLP's success is the complement of its failure-to-observe
probability, an achieve or maintain PLP with only a general failure probability likewise; detect
PLPs have no runtimes.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from plp_rosplan.plp.conditions import Condition, FormulaCondition, RangeCondition, World, format_condition
from plp_rosplan.plp.evaluation import Environment, EvaluationError, evaluate
from plp_rosplan.plp.kinds import profile
from plp_rosplan.plp.plp_model import PLP, FailureMode, ProbabilityTable, RuntimeTable
from plp_rosplan.runs.distributions import DistributionError, Mixture, concrete
from plp_rosplan.runs.truth import Truth, decide

QUANTILE_LEVELS = (0.5, 0.9, 0.95, 0.99)


@dataclass(frozen=True)
class ProbabilityEstimate:
    """A probability known exactly (``low == high == point``) or only as a range.

    ``rows`` are the indices of the table's conditional rows that may apply (empty for an
    unconditional probability); ``unknown`` names the conditions that could not be decided."""

    low: float
    high: float
    point: float
    exact: bool
    rows: tuple[int, ...] = ()
    unknown: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()

    def complement(self) -> ProbabilityEstimate:
        return ProbabilityEstimate(
            1.0 - self.high, 1.0 - self.low, 1.0 - self.point, self.exact, self.rows, self.unknown, self.notes
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "low": self.low,
            "high": self.high,
            "point": self.point,
            "exact": self.exact,
            "rows": list(self.rows),
            "unknown": list(self.unknown),
            "notes": list(self.notes),
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> ProbabilityEstimate:
        return cls(
            float(data["low"]),
            float(data["high"]),
            float(data["point"]),
            bool(data["exact"]),
            tuple(int(r) for r in data.get("rows", ())),
            tuple(str(u) for u in data.get("unknown", ())),
            tuple(str(n) for n in data.get("notes", ())),
        )


@dataclass(frozen=True)
class RuntimeEstimate:
    """A runtime distribution for this run, or None with the reason in ``notes``."""

    distribution: Mixture | None
    rows: tuple[int, ...] = ()
    unknown: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()

    def mean(self) -> float:
        return self.distribution.mean() if self.distribution else float("nan")

    def quantiles(self, levels: Sequence[float] = QUANTILE_LEVELS) -> tuple[float, ...]:
        if self.distribution is None:
            return tuple(float("nan") for _ in levels)
        return tuple(self.distribution.quantile(q) for q in levels)

    def describe(self) -> str:
        return self.distribution.describe() if self.distribution else "unknown"

    def to_json(self) -> dict[str, Any]:
        return {
            "distribution": self.distribution.to_json() if self.distribution else None,
            "rows": list(self.rows),
            "unknown": list(self.unknown),
            "notes": list(self.notes),
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> RuntimeEstimate:
        raw = data.get("distribution")
        return cls(
            Mixture.from_json(raw) if raw is not None else None,
            tuple(int(r) for r in data.get("rows", ())),
            tuple(str(u) for u in data.get("unknown", ())),
            tuple(str(n) for n in data.get("notes", ())),
        )


@dataclass(frozen=True)
class RunEstimate:
    """The PLP's numbers for one run.  ``success`` is the probability that the run succeeds;
    ``failure_modes`` maps each mode's name (:func:`failure_mode_name`) to its probability;
    ``correct_observation`` is an Observe PLP's probability that what it reports is right."""

    success: ProbabilityEstimate | None = None
    failure_modes: Mapping[str, ProbabilityEstimate] = field(default_factory=dict)
    correct_observation: ProbabilityEstimate | None = None
    runtime_given_success: RuntimeEstimate | None = None
    runtime_given_failure: RuntimeEstimate | None = None

    def to_json(self) -> dict[str, Any]:
        def opt(item: Any) -> Any:
            return item.to_json() if item is not None else None

        return {
            "success": opt(self.success),
            "failure_modes": {n: p.to_json() for n, p in self.failure_modes.items()},
            "correct_observation": opt(self.correct_observation),
            "runtime_given_success": opt(self.runtime_given_success),
            "runtime_given_failure": opt(self.runtime_given_failure),
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> RunEstimate:
        def opt(kind: Any, key: str) -> Any:
            raw = data.get(key)
            return kind.from_json(raw) if raw is not None else None

        return cls(
            opt(ProbabilityEstimate, "success"),
            {str(n): ProbabilityEstimate.from_json(p) for n, p in (data.get("failure_modes") or {}).items()},
            opt(ProbabilityEstimate, "correct_observation"),
            opt(RuntimeEstimate, "runtime_given_success"),
            opt(RuntimeEstimate, "runtime_given_failure"),
        )


def failure_mode_name(mode: FailureMode, index: int) -> str:
    """A mode's name in reports and logs: its description, the key of its formula condition, or
    its condition written out; ``failure_mode_<n>`` when it has none of these."""
    if mode.description:
        return mode.description
    if isinstance(mode.condition, (FormulaCondition, RangeCondition)):
        return mode.condition.key_description
    if mode.condition is not None:
        return format_condition(mode.condition)
    return f"failure_mode_{index + 1}"


def failure_mode_names(plp: PLP) -> tuple[str, ...]:
    return tuple(failure_mode_name(m, i) for i, m in enumerate(profile(plp).failure_modes(plp)))


def _applying_rows(
    conditions: Sequence[Condition], env: Environment, world: World
) -> tuple[tuple[int, ...], bool, tuple[str, ...], tuple[str, ...]]:
    """(rows that may apply, whether they were decided, unknown conditions, notes)."""
    truths: list[Truth] = [decide(c, env, world) for c in conditions]
    holding = tuple(i for i, t in enumerate(truths) if t.value is True)
    undecided = tuple(i for i, t in enumerate(truths) if t.value is None)
    unknown = tuple(f"{format_condition(conditions[i])}: {truths[i].reason}" for i in undecided)
    if holding:
        return holding, True, unknown, ()
    if undecided:
        return undecided, False, unknown, ()
    return (
        tuple(range(len(conditions))),
        False,
        unknown,
        ("no row's condition holds: the table says nothing about this situation; all rows kept",),
    )


def _probability_value(expr: Any, env: Environment, where: str) -> float:
    try:
        value = evaluate(expr, env)
    except EvaluationError as error:
        raise EvaluationError(f"probability at {where}: {error}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 1.0:
        raise EvaluationError(f"probability at {where} is {value!r}, not a number in [0, 1]")
    return float(value)


def probability(table: ProbabilityTable | None, env: Environment, world: World) -> ProbabilityEstimate | None:
    """The probability a table gives now; None when the PLP gives no probability at all."""
    if table is None or (table.unconditional is None and not table.conditional):
        return None
    if table.unconditional is not None:
        try:
            value = _probability_value(table.unconditional.value, env, f"line {table.unconditional.line}")
        except EvaluationError as error:
            return ProbabilityEstimate(0.0, 1.0, 0.5, False, notes=(str(error),))
        return ProbabilityEstimate(value, value, value, True)
    rows, decided, unknown, notes = _applying_rows([r.condition for r in table.conditional], env, world)
    values, problems = [], []
    for i in rows:
        row = table.conditional[i]
        try:
            values.append(_probability_value(row.probability.value, env, f"line {row.probability.line}"))
        except EvaluationError as error:
            problems.append(str(error))
    if problems:
        return ProbabilityEstimate(0.0, 1.0, 0.5, False, rows, unknown, notes + tuple(problems))
    low, high = min(values), max(values)
    return ProbabilityEstimate(
        low, high, sum(values) / len(values), decided and low == high, rows, unknown, notes
    )


def runtime(table: RuntimeTable | None, env: Environment, world: World) -> RuntimeEstimate | None:
    """The runtime distribution a table gives now; None when the PLP gives none."""
    if table is None or (table.unconditional is None and not table.conditional):
        return None
    rows: tuple[int, ...] = ()
    unknown: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    if table.unconditional is not None:
        candidates = [table.unconditional]
    else:
        rows, _, unknown, notes = _applying_rows([r.condition for r in table.conditional], env, world)
        candidates = [table.conditional[i].distribution for i in rows]
    try:
        return RuntimeEstimate(Mixture(tuple(concrete(d, env) for d in candidates)), rows, unknown, notes)
    except DistributionError as error:
        return RuntimeEstimate(None, rows, unknown, (*notes, str(error)))


def estimate_run(plp: PLP, env: Environment, world: World) -> RunEstimate:
    """Everything the PLP says about a run that starts in ``env`` (the success rule, and why it
    is not quite the compiler's: :mod:`plp_rosplan.plp.kinds`)."""
    kind = profile(plp)
    tables = kind.success_tables(plp)
    modes = {
        failure_mode_name(m, i): p
        for i, m in enumerate(tables.failure_modes)
        if (p := probability(m.probability, env, world)) is not None
    }
    success = probability(tables.success, env, world)
    if success is None:
        failure = probability(tables.failure, env, world)
        success = failure.complement() if failure is not None else None
    return RunEstimate(
        success,
        modes,
        probability(tables.correctness, env, world),
        runtime(kind.runtime_given_success(plp), env, world),
        runtime(kind.runtime_given_failure(plp), env, world),
    )


def unknown_conditions(estimate: RunEstimate) -> tuple[str, ...]:
    """Every condition an estimate could not decide, once each, in a stable order."""
    seen: dict[str, None] = {}
    parts: Iterable[Any] = (
        estimate.success,
        *estimate.failure_modes.values(),
        estimate.correct_observation,
        estimate.runtime_given_success,
        estimate.runtime_given_failure,
    )
    for part in parts:
        for item in getattr(part, "unknown", ()):
            seen.setdefault(item, None)
    return tuple(seen)
