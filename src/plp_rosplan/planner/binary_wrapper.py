"""``common/bin/popf``, ``Metric-FF`` and ``ff``: those planners' command lines and output formats, planned
by the embedded planner, for projects that run ROSPlan's planner binaries by path.

``popf [options] DOMAIN PROBLEM`` prints POPF's ``; Plan found`` / ``; Time`` block of
``<time>: (<action> <args>)  [<duration>]`` lines; ``Metric-FF``/``ff -o DOMAIN -f PROBLEM`` print FF's
``ff: found legal plan as follows`` and ``step N: ACTION ARGS`` lines.  Exit status 0 with a plan, 1
without one, 2 for a bad command line.  Run by plp_rosplan's planner interface, these commands do not
start at all: it recognises them (:mod:`plp_rosplan.planner.binary_commands`) and plans in-process.
"""

from __future__ import annotations

import os
import re
import sys

from plp_rosplan.planner import plan_command
from plp_rosplan.planner.backends import PlanningResult
from plp_rosplan.planner.binary_commands import CommandLineError, split_files

STANDALONE_TIME_LIMIT = 60.0  # s; a caller's ``timeout`` ends the process earlier
_POPF_LINE = re.compile(r"^\s*([0-9.]+)\s*:\s*\(([^)]*)\)\s*(?:\[([0-9.]+)\])?")
_PROGRAMS = {"popf": "popf", "metric-ff": "Metric-FF", "ff": "ff"}


def plan_files(domain_path: str, problem_path: str, time_limit: float) -> PlanningResult:
    """Plans for two PDDL files with the embedded portfolio, in this process (no worker to start)."""
    return plan_command.plan_files(domain_path, problem_path, time_limit)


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
    result = plan_files(domain, problem, STANDALONE_TIME_LIMIT)
    sys.stdout.write(popf_output(result) if program == "popf" else ff_output(result))
    sys.stdout.flush()
    return 0 if result.found else 1
