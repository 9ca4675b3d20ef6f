#!/usr/bin/env python3
"""Fault benchmark: the coffee demo (seed 0) with one process killed outright (SIGKILL) per run.

``python bench/fault_bench.py [--quick] [--nodes NAME,...]``.  A run without a kill comes first; it
also lists the nodes of the running system (all of them but plp_demo, which tells the story).
Then each node, and the fork server that forked them, is killed once the first dispatched action
runs, once a mid-plan one runs (the sixth, observe_cup), and twice in one run: at the first and,
the node started again in its place, at the sixth.  The table shows whether the coffee was
delivered, whether the killed node ran again after each kill, the planning attempts, the demo's time
and the time lost against the run without a kill.  ``--quick`` kills only the dispatcher host, the knowledge
base and the simulated world.  Prints numbers only; it never passes or fails.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from plp_rosplan.demo.fault_drill import FORK_SERVER, Drill, DrillResult, run_drill

MID_PLAN = 6  # the sixth dispatched action of the seed-0 plan: observe_cup in the kitchen
KILL_POINTS = ((1,), (MID_PLAN,), (1, MID_PLAN))
QUICK_NODES = ("plp_dispatchers", "rosplan_knowledge_base", "sim_world")
NOT_KILLED = ("plp_demo",)  # the demo's story teller: its end is the run's end
DEMO_TIMEOUT = 90.0  # s the demo waits for the goal; a run stuck on a lost feedback ends then


def row(result: DrillResult, baseline: float | None) -> str:
    drill = result.drill
    seconds = f"{result.seconds:6.1f}" if result.seconds is not None else "     -"
    lost = (
        f"{result.seconds - baseline:+6.1f}"
        if result.seconds is not None and baseline is not None and result.delivered
        else "     -"
    )
    back = {True: "yes", False: "NO", None: "-"}[result.came_back]
    verdict = (
        "delivered" if result.delivered else result.verdict.replace("coffee NOT delivered: ", "NOT: ")[:70]
    )
    if result.missed:
        verdict += f" (the run ended before dispatch {result.missed[0]}: no kill then)"
    return (
        f"{drill.target or '(no kill)':<28} {drill.at if drill.target else '':>3} {back:>5} "
        f"{result.attempts:>8} {seconds} {lost}  {verdict}"
    )


def main() -> None:
    arguments = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    arguments.add_argument("--quick", action="store_true", help=f"kill only {', '.join(QUICK_NODES)}")
    arguments.add_argument(
        "--nodes", help="comma-separated node names to kill (fork_server: the fork server)"
    )
    chosen = arguments.parse_args()
    work = Path(tempfile.mkdtemp(prefix="plp_fault_bench_"))
    print(
        f"{'killed':<28} {'at':>3} {'back':>5} {'attempts':>8} {'time':>6} {'lost':>6}  outcome  "
        "(seed 0; at: the dispatched action running at each kill; time and lost in s)",
        flush=True,
    )
    base = run_drill(Drill(""), work / "baseline", timeout=DEMO_TIMEOUT)
    print(row(base, base.seconds), flush=True)
    if chosen.nodes:
        targets = [n.strip() for n in chosen.nodes.split(",") if n.strip()]
    elif chosen.quick:
        targets = list(QUICK_NODES)
    else:
        targets = [n for n in base.nodes if n not in NOT_KILLED] + [FORK_SERVER]
    for target in targets:
        for points in KILL_POINTS:
            drill = Drill(target, points)
            result = run_drill(drill, work / f"{target}_{drill.at}", timeout=DEMO_TIMEOUT)
            print(row(result, base.seconds), flush=True)
    print(f"(runs' files: {work})")


if __name__ == "__main__":
    main()
