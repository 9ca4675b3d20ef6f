#!/usr/bin/env python3
"""Fleet benchmark: the same building and four cups (plps_fleet/) with 1, 2 and 4 robots.

For each fleet size the PLPs are compiled once (per-robot locks for every robot of the problem),
and the embedded planner (the portfolio) plans the four deliveries; the table shows the planning
time, the plan's length, its makespan (the end of its last action, in the compiled durations), the
makespan as a ratio to the one-robot plan and the engine that planned it.  More robots share the
work, so the makespan falls.  Prints numbers
only; it never passes or fails (a size the planner does not solve in time says so).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from plp_rosplan.planner.backends import PlanningResult

ROOT = Path(__file__).resolve().parents[1] / "plp_rosplan"  # the catkin package
FLEET = ROOT / "plps_fleet"
# The demo's cups (cup_1 from the kitchen to the corridor shelf, cup_2 from the lab to the hall
# table) and two more, so that four robots have work for four: each robot starts beside one cup.
START_ROOMS = ("lab", "kitchen", "office", "hall")
EXTRA_CUPS = (("cup_3", "office", "lab_bench"), ("cup_4", "hall", "kitchen_counter"))  # cup, room, goal
QUIET_WINDOW = 2.0  # s an engine that improves its plan's cost waits for a cheaper one
PLANNING_TIMEOUT = 120.0  # s per fleet size; a size without a plan in time is shown as such


def substituted(text: str, old: str, new: str) -> str:
    """``text`` with ``old`` replaced by ``new``; says which text is gone if the demo's problem changed."""
    if old not in text:
        sys.exit(f"fleet_bench: plps_fleet/problem_goal.pddl no longer contains {old!r}")
    return text.replace(old, new)


def problem_text(robots: int) -> str:
    """plps_fleet/problem_goal.pddl with EXTRA_CUPS and ``robots`` robots, the i-th in START_ROOMS[i]."""
    text = (FLEET / "problem_goal.pddl").read_text()
    names = [f"robot{i + 1}" for i in range(robots)]
    text = substituted(text, "robot1 robot2 - robot", " ".join(names) + " - robot")
    starts = "\n    ".join(f"(robot_at {n} {START_ROOMS[i]}) (hand_empty {n})" for i, n in enumerate(names))
    text = substituted(
        text,
        "(robot_at robot1 lab) (hand_empty robot1)\n    (robot_at robot2 kitchen) (hand_empty robot2)",
        starts,
    )
    cups = " ".join(cup for cup, _, _ in EXTRA_CUPS)
    text = substituted(text, "cup_1 cup_2 - cup", f"cup_1 cup_2 {cups} - cup")
    places = " ".join(f"(cup_in {cup} {room})" for cup, room, _ in EXTRA_CUPS)
    text = substituted(
        text,
        "(cup_in cup_1 kitchen) (cup_in cup_2 lab)",
        f"(cup_in cup_1 kitchen) (cup_in cup_2 lab) {places}",
    )
    goals = "\n    ".join(f"(cup_on {cup} {surface})" for cup, _, surface in EXTRA_CUPS)
    return substituted(text, "(cup_on cup_2 hall_table)", f"(cup_on cup_2 hall_table)\n    {goals}")


def makespan(plan: str) -> float:
    """The end of the last action of a POPF-style plan (``t: (action ...)  [d]`` lines)."""
    ends = []
    for line in plan.splitlines():
        if ":" in line and "[" in line:
            start = float(line.split(":", 1)[0])
            duration = float(line.rsplit("[", 1)[1].rstrip("] \n"))
            ends.append(start + duration)
    return max(ends, default=0.0)


def engine(result: PlanningResult) -> str:
    """The engine that answered, and for a temporal problem how it was planned."""
    return f"{result.planner} [{result.route}]" if result.route else result.planner


def main() -> None:
    from plp_rosplan.compiler.compilation import compile_library, write_outputs
    from plp_rosplan.pddl.reader import read_problem
    from plp_rosplan.planner.backends import EmbeddedPlanner, PlanningRequest
    from plp_rosplan.plp.library_loader import load_library

    compilation = compile_library(load_library(FLEET))
    if not compilation.ok:
        sys.exit(f"fleet_bench: {FLEET} does not compile")
    planner = EmbeddedPlanner()
    rows: list[tuple[int, float, int, float | None, str]] = []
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
                actions = len(result.plan.splitlines())
                rows.append((robots, result.seconds, actions, makespan(result.plan), engine(result)))
            else:
                rows.append((robots, result.seconds, 0, None, engine(result)))
                print(f"  {robots} robot(s): {result.describe()}", flush=True)
    finally:
        planner.close()
    single = rows[0][3]
    none = "-"
    print(
        f"fleet: plps_fleet/ building, {2 + len(EXTRA_CUPS)} cups,"
        f" robots starting in {', '.join(START_ROOMS)}; embedded planner"
    )
    print(
        f"  {'robots':>6}  {'planning (s)':>12}  {'actions':>7}  {'makespan (s)':>12}  {'vs 1 robot':>10}"
        "  planned by"
    )
    for robots, seconds, actions, span, planned_by in rows:
        shown = f"{span:>12.1f}" if span is not None else f"{'no plan':>12}"
        ratio = f"{span / single:>10.2f}" if span is not None and single else f"{none:>10}"
        print(f"  {robots:>6}  {seconds:>12.2f}  {actions:>7}  {shown}  {ratio}  {planned_by}")


if __name__ == "__main__":
    main()
