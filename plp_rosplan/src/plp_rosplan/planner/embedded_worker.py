"""The embedded planner's worker process: unified-planning loaded once, one forked child per request.

Importing unified-planning and its engines takes seconds, and its engines cannot be interrupted from
inside the process.  So, per request, this worker forks a child (``forked``) that runs the portfolio
(``portfolio.solve``), and kills the child's whole process group when the time is up: a timeout
really stops the search.  The worker is ready at once: Fast Downward, which answers most problems,
needs no unified-planning.  A child whose search needs unified-planning imports it itself; once a
request was answered other than by a Fast Downward engine (so that unified-planning may have been
needed), the worker loads unified-planning and its engines, at a moment no request waits, so that
later children get them with the fork instead of importing them.  A system whose problems Fast
Downward answers (the demo's) never pays the seconds of processor time they take.

Protocol (one JSON object per line): the worker prints ``{"ready": true}`` once loaded; each request
``{"domain": path, "problem": path, "timeout": seconds, "quiet_window": seconds, "engine": name}``
on stdin gets one reply on stdout: a ``PlanningResult`` as ``PlanningResult.to_json`` writes it,
its ``outcome`` one of the ``Outcome`` values.
"""

from __future__ import annotations

import json
import select
import signal
import sys
from collections.abc import Callable
from typing import TextIO

from plp_rosplan.planner import portfolio
from plp_rosplan.planner.backends import PlanningResult
from plp_rosplan.planner.engine_registry import ENGINES
from plp_rosplan.planner.forked import run_forked

# The child answers a little before this process would kill it, so its answer says which engines
# it tried instead of a bare timeout.
_CHILD_MARGIN = 0.3


def answer(request: dict) -> PlanningResult:
    """The portfolio's result for one request, run in a child killed at the request's timeout."""
    timeout = float(request["timeout"])
    return run_forked(
        lambda: portfolio.solve(
            request["domain"],
            request["problem"],
            max(timeout - _CHILD_MARGIN, timeout * 0.8),
            float(request.get("quiet_window", 0.0)),
            str(request.get("engine", "") or ""),
        ),
        timeout,
    )


def load_engines() -> None:
    """unified-planning and its engines, once: every child forked afterwards has them."""
    from plp_rosplan.planner import up_engines

    up_engines.configure_environment()
    up_engines.preload(engine.up_name for engine in ENGINES.values() if engine.up_name)


def may_have_needed_engines(result: PlanningResult) -> bool:
    """Whether answering may have taken unified-planning: every answer but a Fast Downward
    engine's (a bare timeout or crash names no engine)."""
    engine = ENGINES.get(result.planner)
    return engine is None or bool(engine.up_name)


def serve(requests: TextIO, replies: TextIO, when_idle: Callable[[], None] = load_engines) -> None:
    """Answers each request line; ``when_idle`` runs once, after the first answer that may have
    needed unified-planning, when no request waits."""
    idle_work: Callable[[], None] | None = when_idle
    engines_wanted = False
    while True:
        if idle_work is not None and engines_wanted and not select.select([requests], [], [], 0.0)[0]:
            idle_work()
            idle_work = None
        line = requests.readline()
        if not line:
            return
        if not line.strip():
            continue
        result = answer(json.loads(line))
        replies.write(json.dumps(result.to_json()) + "\n")
        replies.flush()
        engines_wanted = engines_wanted or may_have_needed_engines(result)


def main() -> None:
    # Ctrl-C and roslaunch's SIGINT go to the whole process group: the node closes our stdin instead.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    sys.stdout.write(json.dumps({"ready": True}) + "\n")
    sys.stdout.flush()
    serve(sys.stdin, sys.stdout)


if __name__ == "__main__":
    main()
