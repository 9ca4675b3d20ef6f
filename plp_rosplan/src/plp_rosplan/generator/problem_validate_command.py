"""``plp validate PATH... [--problem FILE [--parameters FILE]]``: the PLP layer's ``plp validate``
(:mod:`plp_rosplan.plp.validate_command`), and with ``--problem`` the check that every object of
the problem resolves (:mod:`plp_rosplan.generator.problem_checks`), which needs the compiler
and so cannot live in the PLP layer."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from plp_rosplan.plp import validate_command
from plp_rosplan.plp.diagnostics import Diagnostic, as_errors, has_errors


def problem_check(arguments: argparse.Namespace) -> list[Diagnostic]:
    from plp_rosplan.compiler.compilation import compile_library
    from plp_rosplan.generator.problem_checks import parameters_in_file, problem_diagnostics
    from plp_rosplan.plp.library_loader import survey

    library = survey(arguments.paths)[0]
    compilation = compile_library(library)
    if not compilation.ok:
        return [d for d in compilation.report.diagnostics if d.is_error]
    parameters = parameters_in_file(Path(arguments.parameters)) if arguments.parameters else None
    return problem_diagnostics(library, compilation.domain, Path(arguments.problem), parameters)


def run(arguments: argparse.Namespace) -> int:
    from plp_rosplan.generator.problem_checks import ParametersFileError

    validation = validate_command.validate(
        arguments.paths, arguments.strict, check_imports=arguments.check_imports
    )
    diagnostics = validation.diagnostics
    if arguments.problem and not has_errors(diagnostics):
        try:
            found = problem_check(arguments)
        except ParametersFileError as error:
            print(f"plp validate: --parameters {error}", file=sys.stderr)
            return 1
        diagnostics = sorted({*diagnostics, *(as_errors(found) if arguments.strict else found)})
    for diagnostic in diagnostics:
        print(diagnostic)
    print(validation.summary(arguments.paths, diagnostics))
    return 1 if has_errors(diagnostics) else 0


def add_problem_arguments(parser: argparse.ArgumentParser) -> None:
    """``--problem FILE`` and ``--parameters FILE``, as ``plp validate`` and ``plp generate`` take them."""
    parser.add_argument(
        "--problem",
        metavar="FILE",
        help="also check the library against a problem: every object a dispatcher looks a value up "
        "for (a table entry, a KB function value) must have it",
    )
    parser.add_argument(
        "--parameters",
        metavar="FILE",
        help="with --problem: the ROS parameters the system will have (a YAML file as rosparam load "
        "takes); every ros_param(...) a dispatcher reads must be set in it",
    )


def add_command(subcommands: argparse._SubParsersAction) -> None:
    validate_command.add_command(subcommands)
    parser = subcommands.choices["validate"]
    add_problem_arguments(parser)
    parser.set_defaults(run=run)
