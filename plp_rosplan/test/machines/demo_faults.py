#!/usr/bin/env python3
"""The coffee demo survives its processes killed outright (SIGKILL), one per run, each at a chosen
dispatched action (the kill comes once that action has started, set off by the event): the
dispatcher host while the first action runs (it is respawned and reports that action failed, "the
dispatcher was restarted", and the supervisor replans), the simulated robot's modules while the
robot drives (the dispatcher sees the action server go and fails the action at once), the PLP
monitor mid-plan (respawned, it resumes its log), and the simulated world later (respawned, it
takes up the state it saved).  Each run must end in "coffee delivered".

``demo_faults.py NODE:N ...`` runs those drills instead (a node name, or fork_server), e.g. the
knowledge base or the plan dispatcher, whose restarts the planning system's launch files decide.
Exit 0: passed, 1: failed.  Every process a run starts is stopped at its end.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from plp_rosplan.demo.fault_drill import Drill, run_drill

DRILLS = (
    Drill("plp_dispatchers", 1),
    Drill("sim_modules", 2),
    Drill("plp_monitor", 4),
    Drill("sim_world", 6),
)


def parse(text: str) -> Drill:
    node, _, index = text.partition(":")
    if not node or not index.isdigit() or int(index) < 1:
        raise SystemExit(f"'{text}' is not NODE:N (a node name and the dispatched action, from 1)")
    return Drill(node, int(index))


def main(arguments: list[str]) -> int:
    drills = [parse(a) for a in arguments] or list(DRILLS)
    work = Path(tempfile.mkdtemp(prefix="plp_demo_faults_"))
    failed = 0
    for number, drill in enumerate(drills, start=1):
        result = run_drill(drill, work / f"drill{number}")
        print(
            f"{drill.label()}: killed {result.killed}; back: {result.came_back}; {result.verdict}; "
            f"attempts {result.attempts}; {result.seconds} s (files: {result.out_dir})",
            flush=True,
        )
        problems = []
        if not result.delivered:
            problems.append(f"not delivered: {result.verdict}")
        if result.came_back is False:
            problems.append(f"{drill.target} was not running again after the kill")
        if drill.target == "plp_dispatchers" and result.restarted_failures < 1:
            problems.append("no action was reported failed with 'the dispatcher was restarted'")
        if drill.target == "plp_monitor":
            problems += monitor_log_problems(result.out_dir / "monitor_log.jsonl")
        for problem in problems:
            print(f"FAIL {drill.label()}: {problem}", flush=True)
        failed += bool(problems)
    print(f"{'PASS' if not failed else 'FAIL'} demo_faults: {len(drills) - failed} of {len(drills)} drills")
    return 1 if failed else 0


def monitor_log_problems(path: Path) -> list[str]:
    """A resumed monitor's log: every line a record, no execution id twice."""
    from plp_rosplan.monitor.log import LogError, read_log

    try:
        ids = [r.execution for r in read_log(path)]
    except LogError as error:
        return [str(error)]
    twice = sorted({i for i in ids if ids.count(i) > 1})
    return [f"execution ids logged twice: {', '.join(twice)}"] if twice else []


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
