"""The embedded planner's worker process: unified-planning loaded once, one forked child per request.

Importing unified-planning and its engines takes seconds, and its engines cannot be interrupted from
inside the process.  So this worker imports everything once and then, per request, forks a child
(``forked``) that runs the portfolio (``portfolio.solve``); the worker kills the child's whole
process group when the time is up.  A request costs a fork instead of an interpreter start, and a
timeout really stops the search.

Protocol (one JSON object per line): the worker prints ``{"ready": true}`` once loaded; each request
``{"domain": path, "problem": path, "timeout": seconds, "quiet_window": seconds, "engine": name}``
on stdin gets one reply on stdout: a ``PlanningResult`` as ``PlanningResult.to_json`` writes it,
its ``outcome`` one of the ``Outcome`` values.
"""

from __future__ import annotations

import json
import signal
import sys
from collections.abc import Iterable
from typing import TextIO

from plp_rosplan.planning import portfolio, up_engines
from plp_rosplan.planning.engine_registry import ENGINES
from plp_rosplan.planning.forked import run_forked
from plp_rosplan.planning.planners import PlanningResult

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


def serve(requests: Iterable[str], replies: TextIO) -> None:
    for line in requests:
        if not line.strip():
            continue
        replies.write(json.dumps(answer(json.loads(line)).to_json()) + "\n")
        replies.flush()


def main() -> None:
    # Ctrl-C and roslaunch's SIGINT go to the whole process group: the node closes our stdin instead.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    up_engines.configure_environment()
    # Loading the engines here, once, is what makes every forked request cheap.
    up_engines.preload(engine.up_name for engine in ENGINES.values() if engine.up_name)
    sys.stdout.write(json.dumps({"ready": True}) + "\n")
    sys.stdout.flush()
    serve(iter(sys.stdin.readline, ""), sys.stdout)


if __name__ == "__main__":
    main()
