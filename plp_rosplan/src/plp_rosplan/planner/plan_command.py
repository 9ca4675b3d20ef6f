"""``rosrun plp_rosplan plan DOMAIN PROBLEM [--timeout S] [--engine NAME]``: the embedded planner.

The same portfolio the planner node's worker runs (``portfolio.solve``), in this process.  The plan
goes to stdout as POPF plan lines (``0.000: (action args)  [duration]``); one line on stderr says
which engine answered, in how long, by which route, and why the other engines were not used.

Exit status: 0 a plan, 1 proven unsolvable, 2 invalid input (``file:line: reason``), 3 planner
failure (no installed engine could plan it, one crashed, or none is installed), 124 timeout (as
coreutils ``timeout``).
"""

from __future__ import annotations

import argparse
import sys

from plp_rosplan.planner.backends import Outcome, PlanningResult
from plp_rosplan.planner.engine_registry import ENGINES

DEFAULT_TIMEOUT = 60.0
DEFAULT_QUIET_WINDOW = 0.5
EXIT_STATUS = {
    Outcome.PLAN_FOUND: 0,
    Outcome.NO_PLAN: 1,
    Outcome.INVALID_INPUT: 2,
    Outcome.CRASHED: 3,
    Outcome.NOT_INSTALLED: 3,
    Outcome.TIMEOUT: 124,
}


def plan_files(
    domain: str,
    problem: str,
    timeout: float = DEFAULT_TIMEOUT,
    engine: str = "",
    quiet_window: float = DEFAULT_QUIET_WINDOW,
) -> PlanningResult:
    """The embedded planner on two PDDL files: a plan, or the reason there is none (never raises
    for bad input).  ``engine``: one name of ``engine_registry.ENGINES`` instead of the portfolio."""
    from plp_rosplan.planner import portfolio

    return portfolio.solve(domain, problem, timeout, quiet_window, engine)


def _arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog="plan",
        description="Plan with the embedded planner: POPF plan lines on stdout, one log line on stderr.",
        epilog="exit status: 0 plan, 1 proven unsolvable, 2 invalid input, 3 planner failure, 124 timeout",
    )
    parser.add_argument("domain")
    parser.add_argument("problem")
    parser.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT, help="seconds (default 60)")
    parser.add_argument(
        "--engine", default="", choices=sorted(ENGINES), help="one engine instead of the portfolio"
    )
    parser.add_argument(
        "--quiet-window",
        type=float,
        default=DEFAULT_QUIET_WINDOW,
        help="with a metric: stop once no cheaper plan came for this long (default 0.5 s)",
    )
    arguments = parser.parse_args(argv)
    if arguments.timeout <= 0:
        parser.error("--timeout must be positive")
    return arguments


def main(argv: list[str] | None = None) -> int:
    arguments = _arguments(argv)
    try:
        result = plan_files(
            arguments.domain, arguments.problem, arguments.timeout, arguments.engine, arguments.quiet_window
        )
    except KeyboardInterrupt:
        return 130
    except Exception as error:  # a planner bug must still end in one line, not a traceback
        print(f"plan: planner failure: {type(error).__name__}: {error}", file=sys.stderr)
        return EXIT_STATUS[Outcome.CRASHED]
    sys.stdout.write(result.plan)
    for warning in result.warnings:
        print(f"plan: warning: {warning}", file=sys.stderr)
    print(
        result.describe() if result.outcome is not Outcome.INVALID_INPUT else result.message, file=sys.stderr
    )
    return EXIT_STATUS[result.outcome]
