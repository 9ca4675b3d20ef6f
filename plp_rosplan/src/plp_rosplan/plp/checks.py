"""Semantic checks of a loaded PLP, after the schema: what XML Schema cannot say.

Errors (the PLP cannot be used): a name declared twice, a probability outside [0, 1], probabilities
of the outcomes of one condition summing over 1, a distribution whose constant parameters are
impossible, a frequency that is not positive.  (An expression that does not parse is reported by the
reader, as a warning.)  Warnings (it loads, what depends on it is unusable): a
name used but declared nowhere, a PLP without its goal.

"Outcomes of one condition": a run of an achieve or maintain module ends in success or in one of its
failure modes, so for one condition, P(success | c) + sum of P(failure mode | c) cannot exceed 1
(entries are matched by their condition as written, whatever its key_description).  The entries of
one outcome for *different* conditions are not summed: P(s | c1) = 0.9 and P(s | c2) = 0.8 is fine.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import fields, is_dataclass
from typing import TypeVar

from plp_rosplan.plp.conditions import (
    AndCondition,
    AssignmentEffect,
    ConditionalEffect,
    ExistsCondition,
    ForallCondition,
    ForallEffect,
    FormulaCondition,
    NameUse,
    NotCondition,
    NotEffect,
    OrCondition,
    ParameterRef,
    PredicateCondition,
    PredicateEffect,
    QuantifiedVariable,
    Range,
    RangeCondition,
    condition_names,
    effect_names,
    format_condition,
)
from plp_rosplan.plp.diagnostics import DiagnosticSink
from plp_rosplan.plp.evaluation import constant_number
from plp_rosplan.plp.expression_tree import (
    Absolute,
    Arithmetic,
    Boolean,
    Call,
    Compare,
    Field,
    Index,
    Indexed,
    Logical,
    Name,
    Negate,
    Not,
    Null,
    Number,
    Pi,
    Previous,
    String,
    Unparsed,
    names_used,
)
from plp_rosplan.plp.plp_model import (
    PLP,
    AchievePLP,
    ConditionObservation,
    DetectPLP,
    Exponential,
    Gamma,
    MaintainPLP,
    Normal,
    ObservePLP,
    Parameter,
    Probability,
    ProbabilityTable,
    ProgressMeasure,
    Uniform,
)

_EXPRESSIONS = (
    Number,
    String,
    Boolean,
    Null,
    Pi,
    Name,
    Indexed,
    Call,
    Field,
    Index,
    Previous,
    Negate,
    Not,
    Absolute,
    Arithmetic,
    Compare,
    Logical,
    Unparsed,
)
_CONDITIONS = (
    PredicateCondition,
    FormulaCondition,
    RangeCondition,
    NotCondition,
    ForallCondition,
    ExistsCondition,
    AndCondition,
    OrCondition,
)
_EFFECTS = (PredicateEffect, NotEffect, AssignmentEffect, ForallEffect, ConditionalEffect)
# What holds no probability, distribution, progress measure or parameter: the checks that look
# for those need not walk into conditions and effects, the bulk of a PLP's model.
_WITHOUT_CHECKED_NODES = (*_EXPRESSIONS, *_CONDITIONS, *_EFFECTS, ParameterRef, QuantifiedVariable, Range)
_TOLERANCE = 1e-9
T = TypeVar("T")


class _PerClass(dict[type, T]):
    """``compute(kind)``, computed once per class and then looked up: the model walk asks for every
    node (``functools.cache`` would do, but its type declares a class an unusable key)."""

    def __init__(self, compute: Callable[[type], T]):
        super().__init__()
        self.compute = compute

    def __missing__(self, kind: type) -> T:
        value = self[kind] = self.compute(kind)
        return value


def _fields_of_node(kind: type) -> tuple[str, ...] | None:
    """The fields of a model class, None for what is not a model node (expressions included).

    Per class, because ``dataclasses.fields`` on every node made the checks the slowest part of
    loading a library."""
    if not is_dataclass(kind) or issubclass(kind, _EXPRESSIONS):
        return None
    return tuple(f.name for f in fields(kind))


def _checked_fields_of(kind: type) -> tuple[str, ...] | None:
    """The fields of a model class that may hold what :func:`_nodes` is for, None for the rest."""
    return None if issubclass(kind, _WITHOUT_CHECKED_NODES) else _node_fields[kind]


def _name_use_fields_of(kind: type) -> tuple[str, ...] | None:
    names = _node_fields[kind]
    return None if names is None else tuple(n for n in names if n not in ("name", "source"))


def _may_hold_names(kind: type) -> bool:
    """False for the plain values (text, numbers, None) that :func:`_name_uses` has nothing in."""
    return issubclass(kind, tuple) or is_dataclass(kind)


_node_fields = _PerClass(_fields_of_node)
_checked_fields = _PerClass(_checked_fields_of)
_name_use_fields = _PerClass(_name_use_fields_of)
_may_use_names = _PerClass(_may_hold_names)


def _nodes(root: object) -> list[object]:
    """Every model node under ``root`` (pre-order) that may be or hold a probability, distribution,
    progress measure or parameter: conditions, effects and expressions are left out."""
    found: list[object] = []
    pending: list[object] = [root]
    pop, push, fields_of = pending.pop, pending.append, _checked_fields
    while pending:
        node = pop()
        if isinstance(node, tuple):
            pending.extend(node[::-1])
            continue
        names = fields_of[type(node)]
        if names is not None:
            found.append(node)
            for name in names[::-1]:
                value = getattr(node, name)
                if _may_use_names[type(value)]:
                    push(value)
    return found


class _PerSection(dict[tuple[int, int], tuple[object, tuple[T, ...]]]):
    """``compute(section, line)`` per section object of a PLP (held, so that its id is not reused):
    the reader shares the sections that PLPs repeat, so a library's checks walk each one once."""

    def __init__(self, compute: Callable[[object, int], tuple[T, ...]]):
        super().__init__()
        self.compute = compute

    def of(self, section: object, line: int) -> tuple[T, ...]:
        found = self.get((id(section), line))
        if found is not None:
            return found[1]
        if len(self) >= _SECTIONS_KEPT:
            self.clear()
        computed = self.compute(section, line)
        self[id(section), line] = (section, computed)
        return computed


# Few enough that a long-running node checking new files does not grow without bound.
_SECTIONS_KEPT = 8_192


def _name_uses(node: object, line: int, uses: list[NameUse]) -> None:
    """Appends the names used under ``node`` to ``uses``, in document order (appending rather than
    yielding: a generator per model node made this walk a large part of loading a library)."""
    if isinstance(node, tuple):
        for item in node:
            _name_uses(item, line, uses)
    elif isinstance(node, _CONDITIONS):
        uses.extend(condition_names(node))
    elif isinstance(node, _EFFECTS):
        uses.extend(effect_names(node))
    elif isinstance(node, _EXPRESSIONS):
        uses.extend(NameUse(n, line) for n in names_used(node))
    elif isinstance(node, Parameter):
        uses.extend(NameUse(f, node.line) for f in node.fields)
    elif isinstance(node, ParameterRef):
        uses.extend(NameUse(n, node.line or line) for n in (node.name, *node.fields))
    elif isinstance(node, ConditionObservation):
        uses.append(NameUse(node.result_parameter_name, node.line))
        uses.extend(condition_names(node.condition))
    else:
        names = _name_use_fields[type(node)]
        if names is not None:
            here = getattr(node, "line", 0) or line
            for name in names:
                value = getattr(node, name)
                if _may_use_names[type(value)]:
                    _name_uses(value, here, uses)


def check_declarations(plp: PLP, sink: DiagnosticSink) -> None:
    first_line: dict[str, int] = {}
    for declaration in plp.declarations:
        if declaration.name in first_line:
            sink.error(
                declaration.line,
                f"'{declaration.name}' is declared twice (first at line "
                f"{first_line[declaration.name]}); names must be unique",
            )
        else:
            first_line[declaration.name] = declaration.line


def _uses_in(section: object, line: int) -> tuple[NameUse, ...]:
    uses: list[NameUse] = []
    _name_uses(section, line, uses)
    return tuple(uses)


_section_uses = _PerSection(_uses_in)


def _plp_name_uses(plp: PLP, uses: list[NameUse]) -> None:
    """:func:`_name_uses` of a PLP, from those of its sections."""
    here = plp.line
    for name in _name_use_fields[type(plp)] or ():
        value = getattr(plp, name)
        if _may_use_names[type(value)]:
            uses += _section_uses.of(value, here)


def check_names(plp: PLP, sink: DiagnosticSink) -> None:
    declared = plp.declared_names
    if isinstance(plp, DetectPLP) and plp.result_parameter_name:
        uses = [NameUse(plp.result_parameter_name, plp.line)]
    else:
        uses = []
    _plp_name_uses(plp, uses)
    seen: set[NameUse] = set()
    for use in uses:
        if use.name not in declared and use not in seen:
            seen.add(use)
            sink.warning(
                use.line,
                f"'{use.name}' is used but declared nowhere in {plp.name} (not a "
                "parameter, variable or constant)",
            )


def check_probabilities(nodes: Sequence[object], sink: DiagnosticSink) -> None:
    for node in nodes:
        if isinstance(node, Probability):
            value = constant_number(node.value)
            if value is not None and not 0 <= value <= 1:
                sink.error(node.line, f"probability {value:g} is outside [0, 1]")


def _outcome_errors(plp: AchievePLP | MaintainPLP) -> tuple[tuple[int, str], ...]:
    outcomes = [("success", plp.success_probability)]
    outcomes += [(f"failure mode at line {m.line}", m.probability) for m in plp.failure_modes]
    outcomes.append(("general failure", plp.general_failure_probability))
    sink = DiagnosticSink("")
    _check_outcome_sums([(name, t) for name, t in outcomes if t is not None], sink)
    return tuple((d.line, d.message) for d in sink.diagnostics)


def check_outcomes(plp: PLP, sink: DiagnosticSink) -> None:
    """The outcome sums of an achieve or maintain PLP, computed once per distinct set of its
    probability sections (held in the key's place, so that their ids are not reused)."""
    if not isinstance(plp, (AchievePLP, MaintainPLP)):
        return
    sections = (plp.success_probability, plp.failure_modes, plp.general_failure_probability)
    key = tuple(map(id, sections))
    found = _outcomes_checked.get(key)
    if found is None:
        if len(_outcomes_checked) >= _SECTIONS_KEPT:
            _outcomes_checked.clear()
        found = _outcomes_checked[key] = (sections, _outcome_errors(plp))
    for line, message in found[1]:
        sink.error(line, message)


_outcomes_checked: dict[tuple[int, ...], tuple[object, tuple[tuple[int, str], ...]]] = {}


def _check_outcome_sums(outcomes: list[tuple[str, ProbabilityTable]], sink: DiagnosticSink) -> None:
    by_condition: dict[str | None, list[tuple[str, float, int]]] = {}
    for outcome, table in outcomes:
        entries: list[tuple[str | None, Probability]] = (
            [(None, table.unconditional)] if table.unconditional else []
        )
        entries += [(format_condition(c.condition), c.probability) for c in table.conditional]
        for condition, probability in entries:
            value = constant_number(probability.value)
            if value is not None:
                by_condition.setdefault(condition, []).append((outcome, value, probability.line))
    for condition, terms in by_condition.items():
        total = sum(value for _, value, _ in terms)
        if len(terms) > 1 and total > 1 + _TOLERANCE:
            given = f" | {condition}" if condition is not None else ""
            parts = " + ".join(
                f"P({outcome}{given}) {value:g} (line {line})" for outcome, value, line in terms
            )
            sink.error(
                terms[-1][2],
                f"{parts} = {total:g} > 1: the outcomes of one condition "
                "cannot have probabilities summing over 1",
            )


def check_distributions(nodes: Sequence[object], sink: DiagnosticSink) -> None:
    for node in nodes:
        if isinstance(node, Uniform):
            low, high = constant_number(node.lower_bound), constant_number(node.upper_bound)
            if low is not None and high is not None and low > high:
                sink.error(
                    node.line, f"uniform distribution with lower_bound {low:g} above upper_bound {high:g}"
                )
        elif isinstance(node, Normal):
            variance = constant_number(node.variance)
            if variance is not None and variance < 0:
                sink.error(node.line, f"normal distribution with negative variance {variance:g}")
        elif isinstance(node, (Gamma, Exponential)):
            named = (
                {"k-shape": node.shape, "second parameter": node.scale}
                if isinstance(node, Gamma)
                else {"rate": node.rate}
            )
            for name, expr in named.items():
                value = constant_number(expr)
                if value is not None and value <= 0:
                    kind = "gamma" if isinstance(node, Gamma) else "exp"
                    sink.error(node.line, f"{kind} distribution with {name} {value:g}; it must be positive")


def check_frequencies(nodes: Sequence[object], sink: DiagnosticSink) -> None:
    for node in nodes:
        if isinstance(node, ProgressMeasure) and node.frequency <= 0:
            sink.error(
                node.line,
                f"progress_measure frequency {node.frequency:g} must be positive (checks per second)",
            )
        elif isinstance(node, Parameter) and node.read_frequency is not None and node.read_frequency <= 0:
            sink.error(node.line, f"read_frequency {node.read_frequency:g} of '{node.name}' must be positive")


_GOALS = {
    AchievePLP: "achievement_goal",
    ObservePLP: "observation_goal",
    MaintainPLP: "maintained_condition",
    DetectPLP: "detection_goal",
}


def check_goal(plp: PLP, sink: DiagnosticSink) -> None:
    attribute = _GOALS[type(plp)]
    if getattr(plp, attribute) is None:
        element = (
            "observation_goal_condition or observation_goal_parameter"
            if isinstance(plp, ObservePLP)
            else attribute
        )
        sink.warning(
            plp.line,
            f"{plp.kind.value} PLP {plp.name} has no {element}; it cannot be planned with or monitored",
        )


def _node_errors(section: object, _line: int) -> tuple[tuple[int, str], ...]:
    """The errors of the probabilities, distributions, progress measures and parameters in a
    section: none depends on anything outside it."""
    nodes = _nodes(section)
    sink = DiagnosticSink("")
    check_probabilities(nodes, sink)
    check_distributions(nodes, sink)
    check_frequencies(nodes, sink)
    return tuple((d.line, d.message) for d in sink.diagnostics)


_section_errors = _PerSection(_node_errors)


def check_plp_model(plp: PLP, sink: DiagnosticSink) -> None:
    """Runs every semantic check of one PLP, reporting into ``sink``."""
    check_declarations(plp, sink)
    check_names(plp, sink)
    for name in _checked_fields[type(plp)] or ():
        value = getattr(plp, name)
        if _may_use_names[type(value)]:
            for line, message in _section_errors.of(value, 0):
                sink.error(line, message)
    check_outcomes(plp, sink)
    check_goal(plp, sink)
