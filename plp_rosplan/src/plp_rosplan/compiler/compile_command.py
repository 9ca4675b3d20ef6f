"""``plp compile PLP_DIR -o OUT_DIR [--mode nfo|po] [--classical] [--check] ...``.

Writes ``OUT_DIR/domain.pddl`` and ``OUT_DIR/problem_template.pddl``; with ``--problem FILE``
also ``problem.pddl`` (the user's problem completed with the template's facts and metric); in PO
mode always ``problem.pddl`` (at knowledge level) and ``assumptions.json``.  Then it prints the
actions made and every PLP element the planner does not see, with its file and line.  It never asks
anything.  Exit status 0 when written,
1 when a PLP has an error (nothing is written) or ``--check`` finds a compiler bug.
"""

from __future__ import annotations

import argparse
import gc
import os
import threading
from pathlib import Path

from plp_rosplan.compiler.check import check_written
from plp_rosplan.compiler.compilation import DOMAIN_FILE, Compilation, compile_library, write_outputs
from plp_rosplan.compiler.options import CompileOptions, Mode, add_compile_arguments, compile_options
from plp_rosplan.compiler.po_problem import ProblemError
from plp_rosplan.pddl.model import PDDLError
from plp_rosplan.pddl.reader import read_problem_file
from plp_rosplan.plp.library_loader import survey


def _assumption(text: str) -> tuple[str, bool]:
    predicate, sign, value = text.partition("=")
    if not sign or value.strip().lower() not in ("true", "false") or not predicate.strip():
        raise argparse.ArgumentTypeError(f"'{text}' is not PREDICATE=true or PREDICATE=false")
    return predicate.strip().lower(), value.strip().lower() == "true"


def summary(compilation: Compilation) -> list[str]:
    """The report lines: one per action, then every finding."""
    options = compilation.options
    form = "durative" if options.temporal else "classical"
    lines = [f"plp compile: {len(compilation.schemas)} {form} action(s), {options.mode.value.upper()} mode"]
    for schema in compilation.schemas:
        timing = f"{schema.duration} s, " if options.temporal else ""
        lines.append(
            f"  {schema.name} ({schema.plp.kind.value}): {timing}"
            f"p = {schema.probability:.4g}, cost {schema.cost}"
        )
    findings = compilation.report.diagnostics
    if findings:
        lines.append(
            f"{len(findings)} finding(s): what the planner does not see, or sees "
            "approximated (the dispatchers still monitor it):"
        )
        lines += [f"  {d}" for d in findings]
    return lines


def run(arguments: argparse.Namespace) -> int:
    if arguments.assume and arguments.mode != Mode.PO.value:
        print("plp compile: --assume is for --mode po")
        return 1
    # Loading and compiling a library makes many long-lived objects and no garbage cycles worth
    # collecting before this one-shot command ends: the cyclic collector's rescans of them cost
    # about a third of compiling.
    gc.disable()
    library, diagnostics = survey([arguments.plp_dir], workers=_processes())
    errors = [d for d in diagnostics if d.is_error]
    for diagnostic in errors:
        print(diagnostic)
    if errors or not library.plps:
        print(
            f"plp compile: nothing written: "
            f"{'fix the errors above' if errors else f'no PLP in {arguments.plp_dir}'}"
        )
        return 1
    options = compile_options(arguments)
    compilation = compile_library(library, options)
    for line in summary(compilation):
        print(line)
    if not compilation.ok:
        print("plp compile: nothing written: fix the errors above")
        return 1
    try:
        problem = read_problem_file(arguments.problem, compilation.domain) if arguments.problem else None
        written = write_outputs(compilation, arguments.output, problem, dict(arguments.assume))
    except (PDDLError, ProblemError) as error:
        print(f"plp compile: {error}")
        return 1
    print("wrote " + ", ".join(str(p) for p in written))
    if diagnostics:
        print(f"({len(diagnostics)} loader warning(s): 'plp validate {arguments.plp_dir}' lists them)")
    if arguments.check:
        return _check(written, options)
    return 0


def _processes() -> int:
    """How many processes read the library: one per processor core this process may run on, or
    only this one when it runs threads (``run`` called inside a node), as a forked copy of a
    threaded process may hang on a lock another thread held."""
    if threading.active_count() > 1:
        return 1
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _check(written: list[Path], options: CompileOptions) -> int:
    domain = next(p for p in written if p.name == DOMAIN_FILE)
    problems = [p for p in written if p.suffix == ".pddl" and p != domain]
    rejections = check_written(domain, problems, classical=not options.temporal)
    for rejection in rejections:
        print(f"compiler bug: {rejection}")
    if not rejections:
        print("check: every reader accepts the output")
    return 1 if rejections else 0


def add_command(subcommands: argparse._SubParsersAction) -> None:
    parser = subcommands.add_parser(
        "compile",
        help="compile PLPs to a PDDL domain and problem template",
        description="Compile every PLP in PLP_DIR to OUT_DIR/domain.pddl and "
        "OUT_DIR/problem_template.pddl (PO mode: also problem.pddl and assumptions.json)."
        " Durative actions by default, with durations from runtime_given_success and "
        "costs -1000 ln(success probability).",
    )
    parser.add_argument("plp_dir", metavar="PLP_DIR", help="folder of PLP and glue files")
    parser.add_argument("-o", "--output", required=True, metavar="OUT_DIR", help="output folder")
    add_compile_arguments(parser, "the kind of PDDL written")
    parser.add_argument(
        "--check",
        action="store_true",
        help="re-read the output with unified-planning (and the pddl package for "
        "classical output); a rejection is reported as a compiler bug",
    )
    parser.add_argument(
        "--problem",
        metavar="FILE",
        help="your problem (objects, init, goal): written to OUT_DIR/problem.pddl "
        "completed with the template's locks, total-cost and metric; in PO "
        "mode at knowledge level ('(not p)' in :init: known false), with "
        "OUT_DIR/assumptions.json",
    )
    parser.add_argument(
        "--assume",
        type=_assumption,
        action="append",
        default=[],
        metavar="PREDICATE=true|false",
        help="PO mode: the value assumed for unstated facts of PREDICATE",
    )
    parser.set_defaults(run=run, quick_exit=True)
