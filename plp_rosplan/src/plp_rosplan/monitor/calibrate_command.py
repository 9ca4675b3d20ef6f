"""``plp calibrate LOG PLP_DIR [-o NEW_DIR] [--plot FILE.png]``: compare the execution log with the PLPs.

Prints one table per module that has runs in the log (see :func:`calibrate.format_table`), then the
modules whose numbers are off.  ``--plot`` writes the picture, ``-o`` a calibrated copy of
``PLP_DIR`` (see :mod:`plp_rosplan.monitor.rewrite`).  Exit status: 0, or 1 if a rewritten file
does not load, or 2 if the log, the PLPs or the output folder cannot be used.
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path
from typing import TYPE_CHECKING

from plp_rosplan.plp.diagnostics import PLPError
from plp_rosplan.plp.library_loader import Library, load_library

if TYPE_CHECKING:
    from plp_rosplan.monitor.calibrate import ModuleCalibration, Settings
    from plp_rosplan.monitor.log import ExecutionRecord

# The calibration modules are imported where they are used: they load scipy (a second here),
# which the other plp subcommands, built into the same parser, must not pay for.


def calibrate_library(
    library: Library, records: list[ExecutionRecord], settings: Settings
) -> tuple[list[ModuleCalibration], list[str]]:
    """The calibration of every PLP that has runs in ``records``, and notes about the others."""
    from plp_rosplan.monitor.calibrate import calibrate_module
    from plp_rosplan.monitor.monitor import file_digest
    from plp_rosplan.runs.run_estimate import failure_mode_names

    by_plp: dict[str, list[ExecutionRecord]] = defaultdict(list)
    for record in records:
        by_plp[record.plp].append(record)
    calibrations = [
        calibrate_module(name, by_plp[name], failure_mode_names(plp), settings, file_digest(plp))
        for name, plp in sorted(library.plps.items())
        if by_plp.get(name)
    ]
    notes = []
    unknown = sorted(set(by_plp) - set(library.plps))
    if unknown:
        notes.append(
            "runs of PLPs not in the folder (ignored): "
            + ", ".join(f"{n} ({len(by_plp[n])})" for n in unknown)
        )
    idle = sorted(set(library.plps) - set(by_plp))
    if idle:
        notes.append("no runs logged for: " + ", ".join(idle))
    return calibrations, notes


def run(arguments: argparse.Namespace) -> int:
    from plp_rosplan.monitor.calibrate import Settings, format_table
    from plp_rosplan.monitor.log import LogError, read_log
    from plp_rosplan.monitor.rewrite import RewriteError, rewrite_library

    settings = Settings(arguments.confidence, arguments.alpha, arguments.min_runs)
    plp_dir = Path(arguments.plp_dir)
    try:
        records = list(read_log(arguments.log))
        library = load_library(plp_dir)
    except LogError as error:
        print(f"error: {error}")
        return 2
    except PLPError as error:
        print(error)
        print(f"error: the PLPs in {plp_dir} do not load; fix them (plp validate {plp_dir})")
        return 2
    calibrations, notes = calibrate_library(library, records, settings)
    for calibration in calibrations:
        plp = library.plps[calibration.plp]
        print(format_table(calibration, str(plp.source), settings))
        print()
    for note in notes:
        print(note)
    flagged = [c for c in calibrations if c.flags]
    print(
        "flagged: " + "; ".join(f"{c.plp} ({', '.join(c.flags)})" for c in flagged)
        if flagged
        else f"no PLP flagged ({len(calibrations)} checked, confidence "
        f"{settings.confidence:g}, alpha {settings.alpha:g})"
    )
    if arguments.plot:
        from plp_rosplan.monitor.plot import plot_calibrations  # matplotlib only when asked for

        print(f"plot: {plot_calibrations(calibrations, arguments.plot)}")
    if arguments.output is None:
        return 0
    try:
        result = rewrite_library(
            library, calibrations, plp_dir, Path(arguments.output), settings, Path(arguments.log).name
        )
    except RewriteError as error:
        print(f"error: {error}")
        return 2
    for line in (*result.changes, *result.notes):
        print(line)
    for problem in result.problems:
        print(f"error: {problem}")
    print(f"calibrated PLPs: {arguments.output} ({len(result.written)} file(s) changed, the rest copied)")
    return 1 if result.problems else 0


def _fraction(text: str) -> float:
    value = float(text)
    if not 0.0 < value < 1.0:
        raise argparse.ArgumentTypeError(f"{text} is not a number between 0 and 1")
    return value


def _count(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text} is not a positive whole number")
    return value


def add_command(subcommands: argparse._SubParsersAction) -> None:
    parser = subcommands.add_parser(
        "calibrate",
        help="compare an execution log with the PLPs",
        description="Compare what the PLP monitor logged with each PLP: success rate and failure "
        "modes (Wilson interval) and runtimes (Kolmogorov-Smirnov), flag the PLPs "
        "whose numbers are off, optionally plot and write calibrated PLPs to a new "
        "folder.",
    )
    parser.add_argument("log", metavar="LOG", help="the monitor's execution log (JSON lines)")
    parser.add_argument("plp_dir", metavar="PLP_DIR", help="the folder of PLP and glue files")
    parser.add_argument(
        "-o",
        "--output",
        metavar="NEW_DIR",
        help="write a calibrated copy of PLP_DIR here (a new or empty folder)",
    )
    parser.add_argument("--plot", metavar="FILE.png", help="write the calibration picture")
    parser.add_argument(
        "--confidence", type=_fraction, default=0.95, help="confidence of the Wilson intervals (default 0.95)"
    )
    parser.add_argument(
        "--alpha", type=_fraction, default=0.05, help="significance of the runtime test (default 0.05)"
    )
    parser.add_argument(
        "--min-runs",
        type=_count,
        default=5,
        help="fewer runs than this are shown but never flagged (default 5)",
    )
    parser.set_defaults(run=run)
