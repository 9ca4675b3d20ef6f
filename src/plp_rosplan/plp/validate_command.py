"""``plp validate PATH...``: check PLP and glue files and print ``file:line: error|warning: message``."""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from pathlib import Path

from plp_rosplan.plp.diagnostics import Diagnostic, as_errors, has_errors
from plp_rosplan.plp.library_loader import survey


def validate_paths(
    paths: Iterable[str | Path], strict: bool = False, *, check_imports: bool = False
) -> list[Diagnostic]:
    """Every problem of the PLP and glue files in ``paths`` (files or folders), sorted by file and
    line; with ``strict`` every warning is an error."""
    diagnostics = survey(paths, check_imports=check_imports)[1]
    return as_errors(diagnostics) if strict else diagnostics


def run(arguments: argparse.Namespace) -> int:
    diagnostics = validate_paths(arguments.paths, arguments.strict, check_imports=arguments.check_imports)
    for diagnostic in diagnostics:
        print(diagnostic)
    return 1 if has_errors(diagnostics) else 0


def add_command(subcommands: argparse._SubParsersAction) -> None:
    parser = subcommands.add_parser(
        "validate",
        help="check PLP and glue files",
        description="Check PLP and glue files (or every one in folders) against the schemas and "
        "the semantic rules; print each problem as file:line: error|warning: message. "
        "Exit status 1 if there is any error.",
    )
    parser.add_argument("paths", nargs="+", metavar="PATH", help="a PLP or glue file, or a folder")
    parser.add_argument("--strict", action="store_true", help="treat warnings as errors")
    parser.add_argument(
        "--check-imports",
        action="store_true",
        help="also try to import every message type the glue files name",
    )
    parser.set_defaults(run=run)
