"""``plp generate PLP_DIR -o OUT_DIR [--mode nfo|po] [--classical] [--package NAME] ...``.

Writes one dispatcher per PLP (``OUT_DIR/plp_<name>_dispatcher.py``, a node of its own when run
alone) and ``OUT_DIR/dispatchers.launch``, which runs them all in one process; with ``--package
NAME`` a catkin package in OUT_DIR (``scripts/``, ``launch/``, package.xml, CMakeLists.txt).  The
compile options must be those the domain loaded by the KB was compiled with.  Exit status 0 when
written, 1 when any file has an error (all of them are printed, each with its file and line, and
nothing is written).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from plp_rosplan.compiler.options import add_compile_arguments, compile_options
from plp_rosplan.generator.problem_validate_command import add_problem_arguments
from plp_rosplan.runs.timeouts import ROS_LATENCY_MARGIN, TimeoutPolicy


def run(arguments: argparse.Namespace) -> int:
    # Imported here: the generator pulls in jinja2, the compiler and the message classes, which
    # the other plp subcommands do not need.
    from plp_rosplan.generator.codegen import GenerateOptions, describe, generate
    from plp_rosplan.generator.problem_checks import ParametersFileError, parameters_in_file

    try:
        ros_parameters = parameters_in_file(Path(arguments.parameters)) if arguments.parameters else None
    except ParametersFileError as error:
        print(f"plp generate: --parameters {error}", file=sys.stderr)
        return 1
    options = GenerateOptions(
        compile_options(arguments),
        arguments.assumptions or "",
        TimeoutPolicy(
            arguments.timeout_quantile,
            arguments.timeout_floor,
            arguments.default_timeout,
            arguments.timeout_margin,
        ),
        arguments.package or "",
        arguments.allow_missing_types,
        arguments.problem or "",
        ros_parameters,
    )
    generated = generate(arguments.plp_dir, arguments.output, options)
    for line in describe(generated):
        print(line)
    return 0 if generated.ok else 1


def add_command(subcommands: argparse._SubParsersAction) -> None:
    defaults = TimeoutPolicy()
    parser = subcommands.add_parser(
        "generate",
        help="generate a dispatcher per PLP and a launch file",
        description="Write OUT_DIR/plp_<name>_dispatcher.py for every PLP in PLP_DIR and "
        "OUT_DIR/dispatchers.launch starting them all in one process. Use the compile options the "
        "knowledge base's domain was compiled with.",
    )
    parser.add_argument("plp_dir", metavar="PLP_DIR", help="folder of PLP and glue files")
    parser.add_argument("-o", "--output", required=True, metavar="OUT_DIR", help="output folder")
    add_compile_arguments(
        parser, "those plp compile wrote the knowledge base's domain with: the dispatchers expect its actions"
    )
    parser.add_argument(
        "--assumptions",
        metavar="FILE",
        help="PO mode: the compiler's assumptions.json (default: OUT_DIR/assumptions.json)",
    )
    parser.add_argument("--package", metavar="NAME", help="write a complete catkin package NAME into OUT_DIR")
    add_problem_arguments(parser)
    parser.add_argument(
        "--allow-missing-types",
        action="store_true",
        help="generate even when a glue message type cannot be imported here; "
        "the dispatcher then fails the actions that need it, naming it",
    )
    parser.add_argument(
        "--timeout-quantile",
        type=float,
        default=defaults.quantile,
        metavar="Q",
        help="runtime quantile after which a run times out (default: %(default)s)",
    )
    parser.add_argument(
        "--timeout-floor",
        type=float,
        default=defaults.floor,
        metavar="SECONDS",
        help="shortest timeout (default: %(default)s)",
    )
    parser.add_argument(
        "--default-timeout",
        type=float,
        default=defaults.default,
        metavar="SECONDS",
        help="timeout of a PLP without runtime distributions (default: %(default)s)",
    )
    parser.add_argument(
        "--timeout-margin",
        type=float,
        default=ROS_LATENCY_MARGIN,
        metavar="SECONDS",
        help="seconds added to the quantile for the ROS round "
        "trips and scheduling delays a profile's runtimes "
        "do not include (default: %(default)s)",
    )
    parser.set_defaults(run=run)
