#!/usr/bin/env python3
"""Fleet benchmark: the same building and cups (plps_fleet/) with 1, 2 and 4 robots.

For each fleet size the PLPs are compiled once (per-robot locks for every robot of the problem),
and the embedded planner plans the two deliveries; the table shows the planning time, the plan's
length, its makespan (the end of its last action, in the compiled durations) and the makespan as a
ratio to the one-robot plan.  More robots share the work, so the makespan falls.  Prints numbers
only; it never passes or fails (a size the planner does not solve in time says so).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FLEET = ROOT / "plps_fleet"
START_ROOMS = ("lab", "kitchen", "office", "hall")
QUIET_WINDOW = 2.0  # s the cost search waits for a cheaper plan
PLANNING_TIMEOUT = 300.0  # s per fleet size; a size without a plan in time is shown as such


def problem_text(robots: int) -> str:
    """plps_fleet/problem_goal.pddl with ``robots`` robots, the i-th starting in START_ROOMS[i]."""
    text = (FLEET / "problem_goal.pddl").read_text()
    names = [f"robot{i + 1}" for i in range(robots)]
    text = text.replace("robot1 robot2 - robot", " ".join(names) + " - robot")
    start = "(robot_at robot1 lab) (hand_empty robot1)\n    (robot_at robot2 kitchen) (hand_empty robot2)"
    assert start in text, (
        "plps_fleet/problem_goal.pddl no longer starts robot1 in the lab and robot2 in the kitchen"
    )
    facts = "\n    ".join(f"(robot_at {n} {START_ROOMS[i]}) (hand_empty {n})" for i, n in enumerate(names))
    return text.replace(start, facts)


def makespan(plan: str) -> float:
    """The end of the last action of a POPF-style plan (``t: (action ...)  [d]`` lines)."""
    ends = []
    for line in plan.splitlines():
        if ":" in line and "[" in line:
            start = float(line.split(":", 1)[0])
            duration = float(line.rsplit("[", 1)[1].rstrip("] \n"))
            ends.append(start + duration)
    return max(ends, default=0.0)


def main() -> None:
    from plp_rosplan.compiler.compilation import compile_library, write_outputs
    from plp_rosplan.pddl.reader import read_problem
    from plp_rosplan.planning.planners import EmbeddedPlanner, PlanningRequest
    from plp_rosplan.plp.library_loader import load_library

    compilation = compile_library(load_library(FLEET))
    if not compilation.ok:
        sys.exit(f"fleet_bench: {FLEET} does not compile")
    planner = EmbeddedPlanner()
    rows: list[tuple[int, float, int, float | None]] = []
    try:
        for robots in (1, 2, 4):
            work = Path(tempfile.mkdtemp(prefix=f"fleet_bench_{robots}_"))
            write_outputs(compilation, work, read_problem(problem_text(robots), f"{robots} robots"))
            request = PlanningRequest(
                str(work / "domain.pddl"),
                str(work / "problem.pddl"),
                str(work),
                timeout=PLANNING_TIMEOUT,
                quiet_window=QUIET_WINDOW,
            )
            result = planner.plan(request)
            if result.found:
                rows.append((robots, result.seconds, len(result.plan.splitlines()), makespan(result.plan)))
            else:
                rows.append((robots, result.seconds, 0, None))
                print(f"  {robots} robot(s): {result.describe()}", flush=True)
    finally:
        planner.close()
    single = rows[0][3]
    none = "-"
    print(
        f"fleet: plps_fleet/ building, 2 cups, embedded planner (cost search quiet window {QUIET_WINDOW:g} s)"
    )
    print(f"  {'robots':>6}  {'planning (s)':>12}  {'actions':>7}  {'makespan (s)':>12}  {'vs 1 robot':>10}")
    for robots, seconds, actions, span in rows:
        shown = f"{span:>12.1f}" if span is not None else f"{'no plan':>12}"
        ratio = f"{span / single:>10.2f}" if span is not None and single else f"{none:>10}"
        print(f"  {robots:>6}  {seconds:>12.2f}  {actions:>7}  {shown}  {ratio}")


if __name__ == "__main__":
    main()
