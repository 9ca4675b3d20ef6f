"""Recognises commands running ``rosplan_planning_system/common/bin/popf`` (or ``Metric-FF``, ``ff``).

Those files are plp_rosplan's wrappers around the embedded planner.  Run as a shell command, each would
start a fresh interpreter and load the planning engines, which takes longer than the few seconds
ROSPlan projects give POPF (``timeout 3 .../popf -n DOMAIN PROBLEM``).  The planner interface asks
:func:`wrapper_call` first and, for such a command, plans with its warm embedded worker instead,
within the command's own ``timeout``.  A command naming any other program is left alone.

A command also arrives in every ``planning_server_params`` request and ``start_planning`` goal, and
ROSPlan runs it through the shell: anyone who can call the service runs any program as the node's
user.  :class:`RequestCommandPolicy` decides which request commands the node accepts.
"""

from __future__ import annotations

import os
import shlex
from collections.abc import Sequence
from dataclasses import dataclass

from plp_rosplan.planner.backends import EMBEDDED

# The wrappers carry this line; a real POPF or FF binary at another path is run as it is.
WRAPPER_MARKER = b"plp_rosplan embedded-planner wrapper"
_MARKER_SEARCH = 512  # bytes at the start of the file where the marker is looked for
_DURATION_UNITS = {"s": 1.0, "m": 60.0, "h": 3600.0, "d": 86400.0}
# Words with these make a line more than one simple command (expansion, substitution, redirection).
_SHELL_SYNTAX = frozenset("$`;&|<>(){}*?[]~#\n\\")
# The node parameter that lets a request run its own planner_command through the shell, as ROSPlan does.
ALLOW_REQUEST_COMMANDS = "allow_request_planner_commands"


@dataclass(frozen=True)
class WrapperCall:
    """A recognised command: which wrapper, the files it plans for, and the time it is given."""

    program: str  # popf, Metric-FF or ff
    domain_path: str
    problem_path: str
    time_limit: float | None  # seconds of the leading ``timeout``, None without one

    def note(self) -> str:
        """The log line saying what the planner interface does instead of running the command."""
        limit = f" within {self.time_limit:g} s" if self.time_limit is not None else ""
        return (
            f"planner_command runs plp_rosplan's {self.program} wrapper: planning in-process with the "
            f"warm embedded planner{limit} instead of starting it"
        )


class CommandLineError(ValueError):
    """Arguments a wrapper does not understand; the message says what the usage is."""


def split_files(program: str, arguments: list[str]) -> tuple[str, str]:
    """The domain and problem of a ``popf [options] DOMAIN PROBLEM`` or ``ff -o DOMAIN -f PROBLEM`` line."""
    if program == "popf":
        files = [a for a in arguments if not a.startswith("-")]
        if len(files) < 2:
            raise CommandLineError("usage: popf [-n] [options] DOMAIN PROBLEM")
        return files[-2], files[-1]
    domain = _option_value(arguments, "-o")
    problem = _option_value(arguments, "-f")
    if domain is None or problem is None:
        raise CommandLineError(f"usage: {program} -o DOMAIN -f PROBLEM [options]")
    return domain, problem


def wrapper_call(
    command: str, domain_path: str, problem_path: str, wrapper_folders: Sequence[str]
) -> WrapperCall | None:
    """The wrapper ``command`` runs, with ``DOMAIN`` and ``PROBLEM`` standing for the given paths;
    None when the command runs anything else, a program outside ``wrapper_folders``, or is not one
    simple command line (a ``;``, ``$(...)``, a redirection would be lost by planning in-process)."""
    if _SHELL_SYNTAX.intersection(command):
        return None
    try:
        words = shlex.split(command)
    except ValueError:
        return None
    time_limit, words = _without_timeout(words)
    if not words or not is_wrapper(words[0], wrapper_folders):
        return None
    program = os.path.basename(words[0])
    try:
        domain, problem = split_files(program, words[1:])
    except CommandLineError:
        return None
    placeholders = {"DOMAIN": domain_path, "PROBLEM": problem_path}
    return WrapperCall(
        program, placeholders.get(domain, domain), placeholders.get(problem, problem), time_limit
    )


def is_wrapper(path: str, wrapper_folders: Sequence[str]) -> bool:
    """True when ``path``, followed through links, is one of plp_rosplan's wrapper scripts in one of
    ``wrapper_folders`` (rosplan_planning_system's ``common/bin``): a file elsewhere that is named
    ``popf`` and carries the marker line is somebody else's program."""
    resolved = os.path.realpath(path)
    trusted = {os.path.realpath(folder) for folder in wrapper_folders}
    if os.path.dirname(resolved) not in trusted:
        return False
    try:
        with open(resolved, "rb") as program:
            return WRAPPER_MARKER in program.read(_MARKER_SEARCH)
    except OSError:
        return False


@dataclass(frozen=True)
class RequestCommandPolicy:
    """Which ``planner_command`` a request may carry.

    By default: the embedded planner, the wrappers in ``wrapper_folders`` (planned in-process, no
    process starts) and the node's own configured command, which its operator chose.  ``allow_any``
    (``~allow_request_planner_commands``) restores ROSPlan's behaviour of running any request command.
    """

    configured: str
    wrapper_folders: tuple[str, ...]
    allow_any: bool = False

    def refusal(self, requested: str) -> str | None:
        """None when ``requested`` may run; else the log line saying why not and what to do."""
        command = requested.strip()
        if (
            self.allow_any
            or command in ("", EMBEDDED)
            or command == self.configured.strip()
            or wrapper_call(command, "", "", self.wrapper_folders) is not None
        ):
            return None
        folders = ", ".join(self.wrapper_folders) or "none found"
        return (
            f"planner_command {requested!r} from the request refused: a request may name only "
            f"'{EMBEDDED}', this node's planner_command ({self.configured!r}) or a popf, "
            f"Metric-FF or ff wrapper in rosplan_planning_system's common/bin ({folders}); set "
            f"~{ALLOW_REQUEST_COMMANDS} to true to run request commands through the shell as ROSPlan does"
        )


def _option_value(arguments: list[str], option: str) -> str | None:
    for index, argument in enumerate(arguments[:-1]):
        if argument == option:
            return arguments[index + 1]
    return None


def _without_timeout(words: list[str]) -> tuple[float | None, list[str]]:
    """coreutils ``timeout [options] DURATION COMMAND...``: the duration and the command."""
    if not words or words[0] != "timeout":
        return None, words
    rest = words[1:]
    while rest and rest[0].startswith("-"):
        takes_value = rest[0] in ("-s", "-k", "--signal", "--kill-after")
        rest = rest[2:] if takes_value else rest[1:]
    if not rest:
        return None, []
    return _duration(rest[0]), rest[1:]


def _duration(text: str) -> float | None:
    unit = _DURATION_UNITS.get(text[-1:])
    number = text[:-1] if unit is not None else text
    try:
        seconds = float(number) * (unit or 1.0)
    except ValueError:
        return None
    return seconds if seconds > 0 else None  # "timeout 0" sets no limit
