#!/usr/bin/env python3
"""The coffee demo survives its processes killed outright (SIGKILL), one per run, each at chosen
dispatched actions (the kill comes once that action has started, set off by the event): the
dispatcher host while the first action runs and again, once started in its place, at the fifth (it
is respawned each time and reports the action it ran failed, "the dispatcher was restarted", and the
supervisor replans), the simulated robot's modules while the robot drives (the dispatcher sees the
action server go and fails the action at once), the PLP monitor mid-plan (respawned, it resumes its
log), and the simulated world later (respawned, it takes up the state it saved).  Each run must end
in "coffee delivered".

``demo_faults.py NODE:N[+M...] ...`` runs those drills instead (a node name, or fork_server, and
the dispatched actions at which it is killed), e.g. the knowledge base or the plan dispatcher,
whose restarts the planning system's launch files decide.
Exit 0: passed, 1: failed.  Every process a run starts is stopped at its end.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from plp_rosplan.demo.fault_drill import Drill, run_drill

DRILLS = (
    Drill("plp_dispatchers", (1, 5)),
    Drill("sim_modules", (2,)),
    Drill("plp_monitor", (4,)),
    Drill("sim_world", (6,)),
)


def parse(text: str) -> Drill:
    node, _, points = text.partition(":")
    try:
        return Drill(node, tuple(int(point) for point in points.split("+")))
    except ValueError:
        raise SystemExit(
            f"'{text}' is not NODE:N[+M...] (a node name and the dispatched actions, from 1, "
            "at which it is killed, e.g. plp_dispatchers:1+5)"
        ) from None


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
        if result.missed:
            problems.append(f"the run ended before dispatch {result.missed[0]}: no kill then")
        if result.came_back is False:
            problems.append(f"{drill.target} was not running again after a kill")
        if drill.target == "plp_dispatchers" and result.restarted_failures < len(drill.dispatches):
            problems.append(
                f"{result.restarted_failures} action(s) reported failed with 'the dispatcher was restarted' "
                f"for {len(drill.dispatches)} kill(s)"
            )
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
