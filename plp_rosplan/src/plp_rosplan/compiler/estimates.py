"""Action durations and costs from a PLP's runtime distributions and probabilities.

**Duration** = the expected runtime given success, in whole seconds (at least 1; the embedded
temporal engine, aries, takes integer durations only): the mean of ``uniform`` ((a+b)/2),
``normal`` (its mean), ``gamma`` (k * theta) or ``exp`` (1 / lambda), by the closed forms of
the PLP model (``mean_of`` of its distribution classes).  A conditional table uses the mean of its
entries' means (the planner cannot tell which condition will hold).  A distribution
that depends on run-time values (``gateway_location(gateway).distance``), ``other_dist``, or no
runtime at all gives :data:`DEFAULT_DURATION` seconds.  Maintain PLPs use ``runtime_given_success``,
else ``time_until_true``; detect PLPs have no runtime in their schema.

**Success probability** p: achieve and maintain ``success_probability``, else one minus
``general_failure_probability``, else one minus the sum of the failure modes' probabilities; observe:
(1 - ``failure_to_observe_probability``) times the probability the observation is correct;
detect: ``success_prob_given_condition``.  A conditional table uses the mean of its entries (the
conditions are mostly over non-observable parameters, so each is taken as equally likely).  With no
probability at all, p = 1.

**Cost** = round(-1000 ln p) (thousandths of a nat; integer costs, because aries takes no real
ones), so the cheapest plan is the most likely to succeed.  p is floored at
:data:`MIN_PROBABILITY` so that an impossible action still has a finite cost.  Every default and
every averaged table is reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TypeVar

from plp_rosplan.plp.evaluation import constant_number
from plp_rosplan.plp.expression_tree import Expr, Unparsed, format_expression, names_used
from plp_rosplan.plp.kinds import profile
from plp_rosplan.plp.plp_model import (
    PLP,
    Distribution,
    OtherDistribution,
    ProbabilityTable,
    RuntimeTable,
)

DEFAULT_DURATION = 10
COST_PER_NAT = 1000
MIN_PROBABILITY = 0.001


@dataclass(frozen=True)
class Estimate:
    """A number and, when it is not simply read from the PLP, why (to report) and where."""

    value: float
    note: str | None = None
    line: int = 0


class _NotConstant(Exception):
    pass


K = TypeVar("K")
V = TypeVar("V")


class _Kept(dict[K, V]):
    """What was computed per table object (the key holds its id, the value the table itself, so
    that the id is not reused): PLPs that repeat a section share its object."""

    def keep(self, key: K, value: V) -> V:
        if len(self) >= _KEPT:
            self.clear()
        self[key] = value
        return value


# Few enough that a long-running process compiling new libraries does not grow without bound.
_KEPT = 8_192
_runtimes: _Kept[tuple[int, str], tuple[object, Estimate]] = _Kept()
_probabilities: _Kept[tuple[int, str], tuple[object, float | None, tuple[Estimate, ...]]] = _Kept()


def _number(expr: Expr) -> float:
    value = constant_number(expr)
    if value is not None:
        return float(value)
    if isinstance(expr, Unparsed):
        raise _NotConstant(f"'{expr.text}' is not a readable expression")
    used = ", ".join(names_used(expr)) or format_expression(expr)
    raise _NotConstant(f"it depends on run-time values ({used})")


def distribution_mean(distribution: Distribution) -> float:
    """The closed-form mean; raises :class:`_NotConstant` with the reason when it is not a number
    here (the reasons the run-time distributions give too)."""
    if isinstance(distribution, OtherDistribution):
        raise _NotConstant(distribution.unusable)
    values = tuple(_number(expression) for expression in distribution.parameters)
    where = f"line {distribution.line}" if distribution.line else "distribution"
    shown = f"{distribution.family}({', '.join(f'{v:g}' for v in values)})"
    problem = (
        distribution.impossible(values)
        if all(math.isfinite(v) for v in values)
        else "parameters must be finite numbers"
    )
    if problem:
        raise _NotConstant(f"{where}: {shown}: {problem}")
    return distribution.mean_of(values)


def expected_runtime(table: RuntimeTable | None, what: str) -> Estimate:
    """The expected runtime of ``table`` in seconds (not rounded), or the default (noted)."""
    found = _runtimes.get((id(table), what))
    if found is None:
        found = _runtimes.keep((id(table), what), (table, _expected_runtime(table, what)))
    return found[1]


def _expected_runtime(table: RuntimeTable | None, what: str) -> Estimate:
    if table is None or (table.unconditional is None and not table.conditional):
        return Estimate(DEFAULT_DURATION, f"no {what} is given; the default {DEFAULT_DURATION} s is used")
    try:
        if table.unconditional is not None:
            return Estimate(distribution_mean(table.unconditional), None, table.line)
        means = [distribution_mean(entry.distribution) for entry in table.conditional]
    except _NotConstant as reason:
        return Estimate(
            DEFAULT_DURATION,
            f"{what} is not a constant ({reason}); the default {DEFAULT_DURATION} s is used",
            table.line,
        )
    mean = sum(means) / len(means)
    return Estimate(
        mean,
        f"{what} depends on conditions: the mean of its {len(means)} entries ({mean:g} s) is used",
        table.line,
    )


class _Probabilities:
    """Reads probability tables, keeping a note for each one that is not simply a number."""

    def __init__(self) -> None:
        self.notes: list[Estimate] = []

    def table(self, table: ProbabilityTable | None, what: str) -> float | None:
        """The probability (the mean of a conditional table), None when empty or not a constant."""
        found = _probabilities.get((id(table), what))
        if found is None:
            read = _Probabilities()
            found = _probabilities.keep((id(table), what), (table, read.read(table, what), tuple(read.notes)))
        self.notes += found[2]
        return found[1]

    def read(self, table: ProbabilityTable | None, what: str) -> float | None:
        if table is None or (table.unconditional is None and not table.conditional):
            return None
        try:
            if table.unconditional is not None:
                return _number(table.unconditional.value)
            values = [_number(entry.probability.value) for entry in table.conditional]
        except _NotConstant as reason:
            self.notes.append(
                Estimate(1.0, f"{what} is not a constant ({reason}); it is left out of the cost", table.line)
            )
            return None
        mean = sum(values) / len(values)
        self.notes.append(
            Estimate(
                mean,
                f"{what} depends on conditions: the mean of its {len(values)} entries ({mean:g}) is used",
                table.line,
            )
        )
        return mean

    def complement(self, table: ProbabilityTable | None, what: str) -> float | None:
        value = self.table(table, what)
        return None if value is None else 1 - value


def _success_factors(plp: PLP, read: _Probabilities) -> list[float | None]:
    """The factors whose product is p, each None when the PLP does not give it (the rule and why
    it differs from the monitor's: :mod:`plp_rosplan.plp.kinds`)."""
    tables = profile(plp).success_tables(plp)
    factors: list[float | None] = []
    success = read.table(tables.success, tables.success_label)
    if success is None:
        success = read.complement(tables.failure, tables.failure_label)
    if success is None and tables.failure_modes:
        modes = [read.table(m.probability, "a failure mode's probability") for m in tables.failure_modes]
        known = [m for m in modes if m is not None]
        success = 1 - sum(known) if known else None
    factors.append(success)
    if tables.correctness is not None or tables.confidence_level is not None:
        correct = read.table(tables.correctness, tables.correctness_label)
        factors.append(correct if correct is not None else tables.confidence_level)
    return factors


def success_probability(plp: PLP) -> tuple[float, list[Estimate]]:
    """p, and the notes on how it was estimated (to report)."""
    read = _Probabilities()
    factors = [f for f in _success_factors(plp, read) if f is not None]
    if not factors:
        read.notes.append(Estimate(1.0, "no success probability is given; p = 1 (cost 0) is used", plp.line))
    return min(1.0, max(0.0, math.prod(factors))), read.notes


def duration_estimate(plp: PLP) -> Estimate:
    planned = profile(plp).planned_runtime(plp)
    if planned is None:
        return Estimate(
            DEFAULT_DURATION,
            f"{plp.kind.value} PLPs give no runtime; the default {DEFAULT_DURATION} s is used",
        )
    return expected_runtime(*planned)


def whole_seconds(seconds: float) -> int:
    return max(1, round(seconds))


def action_cost(probability: float) -> int:
    return round(-COST_PER_NAT * math.log(max(probability, MIN_PROBABILITY)))
