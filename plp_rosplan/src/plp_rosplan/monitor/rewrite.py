"""Writing calibrated PLPs into a new folder: the input folder is copied, then flagged PLPs edited.

What changes, for a PLP whose calibration flags something (the others are copied as they are):

- **Outcome probabilities**, if any probability is flagged: all of them are replaced together (the
  success probability, each failure mode, a general failure or failure-to-observe probability), so
  that success and failure modes still add up.  An unconditional probability becomes the observed
  rate over all ended runs; a row of a conditional table becomes the rate over the runs that were
  decided to be under that row alone at their trigger.  A row with fewer than ``min_runs`` such
  runs keeps its number (rows whose condition reads a non-observable parameter never have any).
- **A runtime distribution**, if its check is flagged, unconditional and with constant parameters:
  refitted, same kind, to the observed runtimes (:func:`plp_rosplan.runs.distributions.fit`).
  Distributions that depend on run parameters or conditions are left, with a note.

Elements are found by tag and source line (the model keeps both); only their ``value`` attributes
change in the text, and a comment line before each says what it was, so a diff shows just that.  Each
rewritten file is checked again with the PLP loader.
"""

from __future__ import annotations

import math
import re
import shutil
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import cast

from lxml import etree

from plp_rosplan.monitor.calibrate import ENDED, ModuleCalibration, RuntimeCheck, Settings
from plp_rosplan.monitor.log import ExecutionRecord
from plp_rosplan.monitor.tracker import Outcome
from plp_rosplan.plp.evaluation import constant_number
from plp_rosplan.plp.expression_tree import Expr
from plp_rosplan.plp.kinds import profile
from plp_rosplan.plp.library_loader import Library, check_plp
from plp_rosplan.plp.plp_model import (
    PLP,
    ProbabilityTable,
    RuntimeTable,
)
from plp_rosplan.runs.distributions import XML_ELEMENTS, DistributionError, fit, parameter_expressions
from plp_rosplan.runs.run_estimate import ProbabilityEstimate, failure_mode_name


class RewriteError(ValueError):
    """The output folder cannot be used (it is the input, inside it, or not empty)."""


@dataclass(frozen=True)
class Edit:
    """New ``value`` attributes for the element ``tag`` at ``line`` (several: its children's)."""

    line: int
    tag: str
    values: tuple[str, ...]
    comment: str


@dataclass(frozen=True)
class RewriteResult:
    written: tuple[Path, ...]
    changes: tuple[str, ...]
    notes: tuple[str, ...]
    problems: tuple[str, ...]


Hit = Callable[[ExecutionRecord], bool]
Declared = Callable[[ExecutionRecord], "ProbabilityEstimate | None"]


def _format(value: float) -> str:
    return f"{value:.4g}"


def _format_probability(value: float) -> str:
    # Rounded down to 4 decimals, so the outcomes of one condition still sum to at most 1.
    return f"{math.floor(value * 1e4 + 1e-6) / 1e4:g}"


def _succeeded(record: ExecutionRecord) -> bool:
    return record.outcome is Outcome.SUCCESS


def _success_estimate(record: ExecutionRecord) -> ProbabilityEstimate | None:
    return record.estimate.success


def _no_estimate(record: ExecutionRecord) -> None:
    return None


def _outcome_tables(plp: PLP) -> list[tuple[str, ProbabilityTable | None, Hit, Declared, bool]]:
    """(label, table, what counts as a hit, the logged estimate the rows refer to, complement)."""
    succeeded, success = _succeeded, _success_estimate
    tables = profile(plp).success_tables(plp)
    # The failure table's complement is the logged success estimate only when no success table
    # is given (the success rule of plp_rosplan.plp.kinds).
    failure_estimate = success if tables.success is None else _no_estimate
    outcomes: list[tuple[str, ProbabilityTable | None, Hit, Declared, bool]] = [
        ("success probability", tables.success, succeeded, success, False),
        (tables.failure_label.replace("_", " "), tables.failure, succeeded, failure_estimate, True),
    ]
    for index, mode in enumerate(tables.failure_modes):
        name = failure_mode_name(mode, index)
        outcomes.append(
            (
                f"failure mode {name}",
                mode.probability,
                _mode_hit(name),
                _mode_estimate(name),
                False,
            )
        )
    return outcomes


def _table_edits(
    label: str,
    table: ProbabilityTable | None,
    runs: Sequence[ExecutionRecord],
    hit: Hit,
    declared: Declared,
    complement: bool,
    settings: Settings,
    log_name: str,
) -> tuple[list[Edit], list[str]]:
    if table is None:
        return [], []

    def edit(line: int, group: Sequence[ExecutionRecord], old: str, where: str) -> Edit:
        rate = sum(1 for r in group if hit(r)) / len(group)
        value = 1.0 - rate if complement else rate
        return Edit(
            line,
            "probability",
            (_format_probability(value),),
            f"plp calibrate: {label}{where} was {old}; {len(group)} ended runs in {log_name}",
        )

    if table.unconditional is not None:
        if len(runs) < settings.min_runs:
            return [], [f"{label}: {len(runs)} runs, fewer than {settings.min_runs}: unchanged"]
        return [edit(table.unconditional.line, runs, _old(table.unconditional.value), "")], []
    edits, notes = [], []
    for index, row in enumerate(table.conditional):
        group = [r for r in runs if (e := declared(r)) is not None and e.exact and e.rows == (index,)]
        if len(group) < settings.min_runs:
            notes.append(
                f"{label}, row {index + 1} (line {row.line}): {len(group)} runs decided "
                f"under it, fewer than {settings.min_runs}: unchanged"
            )
            continue
        edits.append(edit(row.probability.line, group, _old(row.probability.value), f" (row {index + 1})"))
    return edits, notes


def _mode_hit(name: str) -> Hit:
    return lambda record: record.failure_mode == name


def _mode_estimate(name: str) -> Declared:
    return lambda record: record.estimate.failure_modes.get(name)


def _old(expr: Expr) -> str:
    value = constant_number(expr)
    return _format(value) if value is not None else "an expression"


def _runtime_edit(
    label: str, table: RuntimeTable | None, check: RuntimeCheck, log_name: str
) -> tuple[list[Edit], list[str]]:
    if table is None or table.unconditional is None:
        return [], [f"{label}: conditional runtime tables are not rewritten"]
    distribution = table.unconditional
    try:
        kind, expressions = parameter_expressions(distribution)
    except DistributionError as error:
        return [], [f"{label}: {error}; not rewritten"]
    constants = [constant_number(e) for e in expressions]
    if any(c is None for c in constants):
        return [], [f"{label}: its parameters depend on the run; not rewritten"]
    try:
        fitted = fit(kind, check.runtimes)
    except DistributionError as error:
        return [], [f"{label}: {error}; not rewritten"]
    old = ", ".join(_format(c) for c in constants if c is not None)
    return [
        Edit(
            distribution.line,
            XML_ELEMENTS[kind],
            tuple(_format(p) for p in fitted.parameters),
            f"plp calibrate: {label} was {kind}({old}), refitted to "
            f"{len(check.runtimes)} runtimes in {log_name}",
        )
    ], []


def plan_edits(
    plp: PLP, calibration: ModuleCalibration, settings: Settings, log_name: str
) -> tuple[list[Edit], list[str]]:
    """What to change in ``plp``'s file, and notes on what could not be changed."""
    edits: list[Edit] = []
    notes: list[str] = []
    runs = [r for r in calibration.records if r.outcome in ENDED]
    if any(c.flagged for c in calibration.probabilities):
        for label, table, hit, declared, complement in _outcome_tables(plp):
            more, why = _table_edits(label, table, runs, hit, declared, complement, settings, log_name)
            edits += more
            notes += why
    for check in calibration.runtimes:
        if check.flagged:
            kind = profile(plp)
            runtimes = (
                kind.runtime_given_success(plp)
                if check.name == "runtime given success"
                else kind.runtime_given_failure(plp)
            )
            more, why = _runtime_edit(check.name, runtimes, check, log_name)
            edits += more
            notes += why
    return edits, [f"{plp.name}: {n}" for n in notes]


def _parser() -> etree.XMLParser:
    return etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)


def _set_value(line: str, tag: str, value: str) -> str | None:
    """The line with the ``value`` attribute of its only ``<tag`` element replaced, else None."""
    starts = [m.start() for m in re.finditer(rf"<{re.escape(tag)}(?=[\s/>])", line)]
    if len(starts) != 1:
        return None
    end = line.find(">", starts[0])
    end = len(line) if end < 0 else end
    element, count = _VALUE.subn(
        lambda m: f"value={m.group(1)}{value}{m.group(1)}", line[starts[0] : end], count=1
    )
    return line[: starts[0]] + element + line[end:] if count else None


_VALUE = re.compile(r"""value\s*=\s*(["'])[^"']*\1""")


def apply_edits(path: Path, edits: Sequence[Edit]) -> list[str]:
    """Edits the file in place, changing only the edited attributes and adding one comment line
    before each edited element; returns the edits that could not be located."""
    tree = etree.parse(str(path), _parser())
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    comments: dict[int, list[str]] = {}
    missing = []
    for edit in edits:
        found = [e for e in tree.iter(edit.tag) if e.sourceline == edit.line]
        targets = (
            [found[0]]
            if edit.tag == "probability" and len(found) == 1
            else [c for c in found[0] if isinstance(c.tag, str)]
            if len(found) == 1
            else []
        )
        changed = list(lines)
        for target, value in zip(targets, edit.values):
            at = cast(int, target.sourceline) - 1  # lxml's stubs leave the line number untyped
            new = _set_value(changed[at], target.tag, value)
            if new is None:
                break
            changed[at] = new
        else:
            if targets:
                lines = changed
                comments.setdefault(edit.line, []).append(edit.comment)
                continue
        missing.append(f"{path}:{edit.line}: cannot locate the <{edit.tag}> values; not changed")
    for line in sorted(comments, reverse=True):
        text = lines[line - 1].lstrip("\ufeff")
        indent = text[: len(text) - len(text.lstrip())]
        ending = "\r\n" if lines[line - 1].endswith("\r\n") else "\n"
        lines[line - 1 : line - 1] = [
            f"{indent}<!-- {c.replace('--', '- -')} -->{ending}" for c in comments[line]
        ]
    path.write_text("".join(lines), encoding="utf-8")
    return missing


def prepare_output(source_dir: Path, output_dir: Path) -> None:
    source, output = source_dir.resolve(), output_dir.resolve()
    if output == source:
        raise RewriteError(
            f"{output_dir}: the output folder is the input folder; calibrated PLPs "
            "go to a new folder (-o NEW_DIR)"
        )
    if source in output.parents:
        raise RewriteError(
            f"{output_dir} is inside {source_dir}: the copies would be loaded with "
            "the originals; choose a folder outside it"
        )
    if output.exists() and (not output.is_dir() or any(output.iterdir())):
        raise RewriteError(
            f"{output_dir} exists and is not an empty folder; choose a new one (nothing is ever overwritten)"
        )
    shutil.copytree(source, output, dirs_exist_ok=True)


def rewrite_library(
    library: Library,
    calibrations: Sequence[ModuleCalibration],
    source_dir: Path,
    output_dir: Path,
    settings: Settings,
    log_name: str,
) -> RewriteResult:
    """Copies ``source_dir`` to ``output_dir`` and writes the calibrated PLPs there."""
    prepare_output(source_dir, output_dir)
    written, changes, notes, problems = [], [], [], []
    for calibration in calibrations:
        plp = library.plps.get(calibration.plp)
        if plp is None or plp.source is None or not calibration.flags:
            continue
        edits, why = plan_edits(plp, calibration, settings, log_name)
        notes += why
        if not edits:
            continue
        target = output_dir / plp.source.resolve().relative_to(source_dir.resolve())
        problems += apply_edits(target, edits)
        written.append(target)
        changes += [f"{target}: {e.comment}" for e in edits]
        problems += [str(d) for d in check_plp(target)[1] if d.is_error]
    return RewriteResult(tuple(written), tuple(changes), tuple(notes), tuple(problems))
