"""The ``plp`` command: ``plp validate|compile|generate|run|calibrate ...``.

Each subcommand lives in its own package as a module with ``add_command(subcommands)``, which adds
its parser and sets ``run`` (a function from the parsed arguments to an exit status).  To add one,
add its name and module to :data:`COMMAND_MODULES`.
"""

from __future__ import annotations

import argparse
import atexit
import importlib
import os
import sys

COMMAND_MODULES: dict[str, str] = {
    "validate": "plp_rosplan.generator.problem_validate_command",  # and --problem
    "compile": "plp_rosplan.compiler.compile_command",
    "generate": "plp_rosplan.generator.generate_command",
    "load-table": "plp_rosplan.kb.load_table_command",
    "scaffold": "plp_rosplan.generator.scaffold_command",
    "calibrate": "plp_rosplan.monitor.calibrate_command",
    "run": "plp_rosplan.session.run_command",
}


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of every command, or of ``command`` alone when it is one: then only its module
    is imported (the others cost ``plp compile`` a fiftieth of a second)."""
    parser = argparse.ArgumentParser(prog="plp", description="PLP toolchain for plp_rosplan")
    subcommands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    names = [command] if command in COMMAND_MODULES else list(COMMAND_MODULES)
    for name in names:
        importlib.import_module(COMMAND_MODULES[name]).add_command(subcommands)
    return parser


def _arguments(argv: list[str] | None) -> argparse.Namespace:
    # roslaunch appends remappings (__name:=..., __log:=...) when it starts a command as a node.
    argv = [a for a in (sys.argv[1:] if argv is None else argv) if ":=" not in a]
    return build_parser(argv[0] if argv else None).parse_args(argv)


def run(argv: list[str] | None = None) -> int:
    arguments = _arguments(argv)
    status: int = arguments.run(arguments)
    return status


def main(argv: list[str] | None = None) -> None:
    arguments = _arguments(argv)
    status: int = arguments.run(arguments)
    if getattr(arguments, "quick_exit", False):
        _exit_without_teardown(status)
    sys.exit(status)


def _exit_without_teardown(status: int) -> None:
    """Ends the process once its output is out and its exit handlers have run, without the
    interpreter freeing every object one by one: a command that sets ``quick_exit`` (``plp
    compile``) leaves a library's models, millions of objects, whose freeing costs a tenth of a
    second and changes nothing."""
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except OSError:
        return  # the output cannot be written: the interpreter's exit reports it as it always has
    atexit._run_exitfuncs()
    os._exit(status)


if __name__ == "__main__":
    main()
