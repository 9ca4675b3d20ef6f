#!/usr/bin/env python3
"""Fleet benchmark: 1, 2, 4 and 8 robots and as many cups, in plps_fleet's building made larger.

The building is the demo's (lab, corridor, kitchen, office, hall) with four more rooms (store,
workshop, library, lounge), the same for every fleet size.  Robot i starts beside cup i, and every
cup goes to a surface in another room; the two-robot row is the demo's problem.  For each size the
PLPs are compiled once (per-robot locks for every robot of the problem) and the embedded planner
plans all deliveries; the table shows the planning time, the plan's makespan (the end of its last
action, in the compiled durations), and its ratio to the lower bound: no plan ends before its
slowest goal, each goal planned for the robot that reaches it soonest on its own (every robot
alone planned for every cup, one planning each).  Prints numbers only; it never passes or fails
(a size the planner does not solve in time says so).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from plp_rosplan.planner.backends import PlanningResult

ROOT = Path(__file__).resolve().parents[1] / "plp_rosplan"  # the catkin package
FLEET = ROOT / "plps_fleet"
FLEET_SIZES = (1, 2, 4, 8)
# room -> its surface; the demo's five rooms, then four more
SURFACES = {
    "lab": "lab_bench",
    "corridor": "corridor_shelf",
    "kitchen": "kitchen_counter",
    "office": "office_desk",
    "hall": "hall_table",
    "store": "store_rack",
    "workshop": "workshop_bench",
    "library": "library_desk",
    "lounge": "lounge_table",
}
DOORWAYS = (
    ("lab", "corridor"),
    ("kitchen", "corridor"),
    ("corridor", "hall"),
    ("hall", "office"),
    ("corridor", "store"),
    ("hall", "workshop"),
    ("store", "library"),
    ("office", "lounge"),
)
# (cup, the room it and robot i start in, the surface it goes to); the first two are the demo's
CUPS = (
    ("cup_2", "lab", "hall_table"),
    ("cup_1", "kitchen", "corridor_shelf"),
    ("cup_3", "office", "lab_bench"),
    ("cup_4", "hall", "kitchen_counter"),
    ("cup_5", "store", "workshop_bench"),
    ("cup_6", "workshop", "library_desk"),
    ("cup_7", "library", "lounge_table"),
    ("cup_8", "lounge", "store_rack"),
)
QUIET_WINDOW = 2.0  # s an engine that improves its plan's cost waits for a cheaper one
BOUND_QUIET_WINDOW = 0.2  # the same for the one-robot-one-cup plans of the bound
PLANNING_TIMEOUT = 120.0  # s per fleet size; a size without a plan in time is shown as such


def problem_text(robots: list[tuple[str, str]], cups: list[tuple[str, str, str]]) -> str:
    """The building with ``robots`` ((name, room)) and ``cups`` ((cup, room, goal surface))."""
    rooms = " ".join(SURFACES)
    surfaces = " ".join(SURFACES.values())
    init = [f"(robot_at {name} {room}) (hand_empty {name})" for name, room in robots]
    init += [f"(connected {a} {b}) (connected {b} {a})" for a, b in DOORWAYS]
    init += [f"(cup_in {cup} {room})" for cup, room, _ in cups]
    init += [f"(surface_in {surface} {room})" for room, surface in SURFACES.items()]
    goals = "\n    ".join(f"(cup_on {cup} {surface})" for cup, _, surface in cups)
    facts = "\n    ".join(init)
    return f"""(define (problem coffee_fleet_bench)
  (:domain plp_domain)
  (:objects
    {" ".join(name for name, _ in robots)} - robot
    {rooms} - room
    {" ".join(cup for cup, _, _ in cups)} - cup
    {surfaces} - surface
  )
  (:init
    {facts}
  )
  (:goal (and
    {goals}
  ))
)
"""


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


class Fleet:
    """The compiled library and the embedded planner, planning problems of the building."""

    def __init__(self) -> None:
        from plp_rosplan.compiler.compilation import compile_library
        from plp_rosplan.planner.backends import EmbeddedPlanner
        from plp_rosplan.plp.library_loader import load_library

        self.compilation = compile_library(load_library(FLEET))
        if not self.compilation.ok:
            sys.exit(f"fleet_bench: {FLEET} does not compile")
        self.planner = EmbeddedPlanner()

    def plan(self, text: str, name: str, quiet_window: float) -> PlanningResult:
        from plp_rosplan.compiler.compilation import write_outputs
        from plp_rosplan.pddl.reader import read_problem
        from plp_rosplan.planner.backends import PlanningRequest

        work = Path(tempfile.mkdtemp(prefix=f"fleet_bench_{name}_"))
        write_outputs(self.compilation, work, read_problem(text, name))
        request = PlanningRequest(
            str(work / "domain.pddl"),
            str(work / "problem.pddl"),
            str(work),
            timeout=PLANNING_TIMEOUT,
            quiet_window=quiet_window,
        )
        return self.planner.plan(request)

    def lower_bound(self, robots: list[tuple[str, str]], cups: list[tuple[str, str, str]]) -> float | None:
        """The slowest cup's makespan for the robot that delivers it alone soonest."""
        slowest = 0.0
        for cup in cups:
            spans = []
            for robot in robots:
                result = self.plan(problem_text([robot], [cup]), f"{robot[0]}_{cup[0]}", BOUND_QUIET_WINDOW)
                if result.found:
                    spans.append(makespan(result.plan))
            if not spans:
                return None
            slowest = max(slowest, min(spans))
        return slowest


def main() -> None:
    fleet = Fleet()
    rows: list[tuple[int, float, float | None, float | None, str]] = []
    try:
        for size in FLEET_SIZES:
            robots = [(f"robot{i + 1}", CUPS[i][1]) for i in range(size)]
            cups = list(CUPS[:size])
            result = fleet.plan(problem_text(robots, cups), f"{size}_robots", QUIET_WINDOW)
            bound = fleet.lower_bound(robots, cups)
            span = makespan(result.plan) if result.found else None
            if not result.found:
                print(f"  {size} robot(s): {result.describe()}", flush=True)
            rows.append((size, result.seconds, span, bound, engine(result)))
    finally:
        fleet.planner.close()
    print(
        f"fleet: plps_fleet/ building with {len(SURFACES)} rooms, robot i beside cup i, as many cups as"
        " robots; embedded planner"
    )
    header = f"{'robots':>6}  {'planning (s)':>12}  {'makespan (s)':>12}  {'bound (s)':>9}  {'ratio':>5}"
    print(f"  {header}  planned by")
    for size, seconds, span, bound, planned_by in rows:
        shown = f"{span:>12.1f}" if span is not None else f"{'no plan':>12}"
        bound_shown = f"{bound:>9.1f}" if bound is not None else f"{'-':>9}"
        ratio = f"{span / bound:>5.2f}" if span is not None and bound else f"{'-':>5}"
        print(f"  {size:>6}  {seconds:>12.2f}  {shown}  {bound_shown}  {ratio}  {planned_by}")


if __name__ == "__main__":
    main()
