"""``common/bin/popf``, ``Metric-FF`` and ``ff``: those planners' command lines and output formats, planned
by the embedded planner, for projects that run ROSPlan's planner binaries by path.

``popf [options] DOMAIN PROBLEM`` prints POPF's ``; Plan found`` / ``; Time`` block of
``<time>: (<action> <args>)  [<duration>]`` lines; ``Metric-FF``/``ff -o DOMAIN -f PROBLEM`` print FF's
``ff: found legal plan as follows`` and ``step N: ACTION ARGS`` lines.  Exit status as the ``plan``
command's: 0 with a plan, 1 when the problem has none (POPF's ``;; Problem unsolvable!``, FF's ``goal can
be simplified to FALSE``), 2 for a bad command line or input the planner rejects, 3 when the planner
crashed, 124 when it ran out of time; anything but a plan or a proof of none is said on stderr, as
POPF reports an internal error, and never printed as unsolvable.  Stopped by SIGTERM (``timeout``), the
search is killed and the process ends by that signal; a reader that closed its end of stdout ends the
process silently with 141, as a shell pipeline would.  Run by plp_rosplan's planner interface, these
commands do not start at all: it recognises them (:mod:`plp_rosplan.planner.binary_commands`) and plans
in-process.
"""

from __future__ import annotations

import os
import re
import signal
import sys
from types import FrameType

from plp_rosplan.planner import plan_command
from plp_rosplan.planner.backends import Outcome, PlanningResult
from plp_rosplan.planner.binary_commands import CommandLineError, split_files

STANDALONE_TIME_LIMIT = 60.0  # s; a caller's ``timeout`` ends the process earlier
_POPF_LINE = re.compile(r"^\s*([0-9.]+)\s*:\s*\(([^)]*)\)\s*(?:\[([0-9.]+)\])?")
_PROGRAMS = {"popf": "popf", "metric-ff": "Metric-FF", "ff": "ff"}
BROKEN_PIPE_EXIT = 128 + signal.SIGPIPE


def plan_files(domain_path: str, problem_path: str, time_limit: float) -> PlanningResult:
    """Plans for two PDDL files with the embedded portfolio, in this process (no worker to start)."""
    return plan_command.plan_files(domain_path, problem_path, time_limit)


class _Terminated(Exception):
    """SIGTERM arrived: unwinding kills the running search before the process ends by the signal."""


def _terminate(signum: int, frame: FrameType | None) -> None:
    raise _Terminated


def popf_output(result: PlanningResult) -> str:
    if not result.found:
        return f";; Problem unsolvable!\n; {result.describe()}\n"
    return f"; Plan found by {result.planner}\n; Time {result.seconds:.2f}\n{result.plan}"


def ff_output(result: PlanningResult) -> str:
    if not result.found:
        return f"ff: goal can be simplified to FALSE. No plan will solve it\n; {result.describe()}\n"
    steps: list[str] = []
    for line in result.plan.splitlines():
        match = _POPF_LINE.match(line)
        if match:
            label = "step" if not steps else ""
            steps.append(f"{label:>4} {len(steps):4d}: {match.group(2).upper()}")
    return (
        "ff: found legal plan as follows\n\n"
        + "\n".join(steps)
        + (f"\n\ntime spent: {result.seconds:7.2f} seconds total\n")
    )


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv if argv is None else argv
    program = _PROGRAMS.get(os.path.basename(argv[0]).lower(), "popf")
    try:
        domain, problem = split_files(program, argv[1:])
    except CommandLineError as error:
        print(f"{program}: {error}", file=sys.stderr)
        return 2
    for path in (domain, problem):
        if not os.path.isfile(path):
            print(f"{program}: cannot read '{path}': no such file", file=sys.stderr)
            return 2
    signal.signal(signal.SIGTERM, _terminate)
    try:
        result = plan_files(domain, problem, STANDALONE_TIME_LIMIT)
        if result.found or result.outcome is Outcome.NO_PLAN:
            sys.stdout.write(popf_output(result) if program == "popf" else ff_output(result))
            sys.stdout.flush()
        else:
            print(f"{program}: no plan, and no proof there is none: {result.describe()}", file=sys.stderr)
    except _Terminated:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        os.kill(os.getpid(), signal.SIGTERM)
        return 128 + signal.SIGTERM  # only if the signal is blocked
    except BrokenPipeError:
        # stdout's reader is gone: nothing more can reach it, and Python must not flush into it at exit
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return BROKEN_PIPE_EXIT
    return plan_command.EXIT_STATUS[result.outcome]
