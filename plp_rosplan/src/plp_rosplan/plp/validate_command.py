"""``plp validate PATH...``: check PLP and glue files and print ``file:line: error|warning: message``,
then one summary line, ``plps/: 10 PLPs, 10 glue files, 0 errors, 2 warnings`` (errors or not)."""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from plp_rosplan.plp.diagnostics import Diagnostic, as_errors, has_errors
from plp_rosplan.plp.library_loader import survey


@dataclass(frozen=True)
class Validation:
    """What ``plp validate`` found: the problems, and how many PLP and glue files it read."""

    diagnostics: list[Diagnostic]
    plp_files: int
    glue_files: int

    def summary(self, paths: Iterable[str | Path], diagnostics: list[Diagnostic] | None = None) -> str:
        """``PATHS: N PLPs, M glue files, E errors, W warnings`` (of ``diagnostics`` when given:
        the problem checks add theirs)."""
        found = self.diagnostics if diagnostics is None else diagnostics
        errors = sum(1 for d in found if d.is_error)
        counts = (
            (self.plp_files, "PLP"),
            (self.glue_files, "glue file"),
            (errors, "error"),
            (len(found) - errors, "warning"),
        )
        return f"{' '.join(str(p) for p in paths)}: " + ", ".join(_counted(n, what) for n, what in counts)


def _counted(number: int, what: str) -> str:
    return f"{number} {what}{'' if number == 1 else 's'}"


def validate(paths: Iterable[str | Path], strict: bool = False, *, check_imports: bool = False) -> Validation:
    """Every problem of the PLP and glue files in ``paths`` (files or folders), sorted by file and
    line; with ``strict`` every warning is an error."""
    library, diagnostics = survey(paths, check_imports=check_imports)
    return Validation(
        as_errors(diagnostics) if strict else diagnostics, library.plp_files, library.glue_files
    )


def validate_paths(
    paths: Iterable[str | Path], strict: bool = False, *, check_imports: bool = False
) -> list[Diagnostic]:
    """The diagnostics of :func:`validate`."""
    return validate(paths, strict, check_imports=check_imports).diagnostics


def run(arguments: argparse.Namespace) -> int:
    validation = validate(arguments.paths, arguments.strict, check_imports=arguments.check_imports)
    for diagnostic in validation.diagnostics:
        print(diagnostic)
    print(validation.summary(arguments.paths))
    return 1 if has_errors(validation.diagnostics) else 0


def add_command(subcommands: argparse._SubParsersAction) -> None:
    parser = subcommands.add_parser(
        "validate",
        help="check PLP and glue files",
        description="Check PLP and glue files (or every one in folders) against the schemas and "
        "the semantic rules; print each problem as file:line: error|warning: message, then "
        "a summary line (PATHS: N PLPs, M glue files, E errors, W warnings). "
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
