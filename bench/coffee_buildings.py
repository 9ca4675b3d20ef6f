"""Bigger coffee buildings for the planning benchmark: the demo's building with more rooms and cups.

The demo's five rooms (plps/problem_goal.pddl) stay as they are; the extra rooms form a chain
behind the hall (hall - room_1 - room_2 - ...), each with a table; the cups are spread over the
kitchen and the extra rooms in turn, and every cup must end on the office desk.
"""

from __future__ import annotations

import itertools

DEMO_ROOMS = ("lab", "corridor", "kitchen", "office", "hall")


def template_facts(template_text: str) -> str:
    """The ``:init`` facts of the compiler's problem template (its locks and ``total-cost``)."""
    body = template_text.split("(:init", 1)[1].split("(:goal", 1)[0]
    return " ".join(line.strip() for line in body.strip().rstrip(")").splitlines() if line.strip())


def coffee_problem(rooms: int, cups: int, bookkeeping: str) -> str:
    """The problem for ``rooms`` rooms (at least 5) and ``cups`` cups; ``bookkeeping``: the
    template's facts (``template_facts``)."""
    extra = [f"room_{i}" for i in range(1, max(rooms, len(DEMO_ROOMS)) - len(DEMO_ROOMS) + 1)]
    holders = ["kitchen", *extra]
    cup_names = [f"cup_{i}" for i in range(1, cups + 1)]
    tables = [f"table_{room}" for room in extra]
    links = [("lab", "corridor"), ("kitchen", "corridor"), ("corridor", "hall"), ("hall", "office")]
    chain = ["hall", *extra]
    links += list(itertools.pairwise(chain))
    init = ["(robot_at lab)", "(hand_empty)"]
    init += [f"(connected {a} {b}) (connected {b} {a})" for a, b in links]
    init += [
        "(door_between office_door kitchen office) (door_between office_door office kitchen)",
        "(button_in office_door_button kitchen)",
        "(button_of office_door_button office_door)",
        "(surface_in kitchen_counter kitchen)",
        "(surface_in office_desk office)",
    ]
    init += [f"(surface_in table_{room} {room})" for room in extra]
    init += [f"(cup_in {cup} {holders[i % len(holders)]})" for i, cup in enumerate(cup_names)]
    goal = " ".join(f"(cup_on {cup} office_desk)" for cup in cup_names)
    return (
        f"(define (problem coffee_{rooms}_rooms_{cups}_cups) (:domain plp_domain)\n"
        f"  (:objects {' '.join(DEMO_ROOMS)} {' '.join(extra)} - room\n"
        f"    office_door - door office_door_button - button\n"
        f"    {' '.join(cup_names)} - cup\n"
        f"    kitchen_counter office_desk {' '.join(tables)} - surface)\n"
        f"  (:init\n    " + "\n    ".join(init) + f"\n    {bookkeeping})\n"
        f"  (:goal (and {goal}))\n"
        "  (:metric minimize (total-cost)))\n"
    )
