"""Several robots in one simulated building: one :class:`~plp_rosplan.mock.world.World` per robot,
all sharing the building's doors and objects.

Each robot has its own base, gripper and velocity command; a door one robot opens is open for all,
and a cup one robot picks up is gone from the counter for the others.  The first robot's world swings
the shared doors, so they move once per time step.  Robots do not collide with each other (the
building is wide enough for the demo's two and four).
"""

from __future__ import annotations

from collections.abc import Mapping

from plp_rosplan.mock.building import Building
from plp_rosplan.mock.world import World


def parse_robots(text: str) -> dict[str, str]:
    """``"robot1:lab, robot2:kitchen"`` -> robot name -> start room (raises ValueError)."""
    robots: dict[str, str] = {}
    for entry in text.replace(",", " ").split():
        name, sep, room = entry.partition(":")
        if not sep or not name or not room:
            raise ValueError(f"'{entry}' is not ROBOT:ROOM (e.g. robot1:lab)")
        if name in robots:
            raise ValueError(f"robot '{name}' is given twice")
        robots[name] = room
    if not robots:
        raise ValueError("no robots given: write ROBOT:ROOM pairs, e.g. robot1:lab robot2:kitchen")
    return robots


def fleet_worlds(building: Building, robots: Mapping[str, str]) -> dict[str, World]:
    """One world per robot (in ``robots`` order), sharing doors and objects."""
    unknown = [f"{name}: {room}" for name, room in robots.items() if room not in building.rooms]
    if unknown:
        raise ValueError(
            f"start rooms not in the map ({', '.join(unknown)}); rooms: {', '.join(building.rooms)}"
        )
    worlds: dict[str, World] = {}
    for name, room in robots.items():
        world = World(building, start_room=room, moves_doors=not worlds)
        if worlds:
            first = next(iter(worlds.values()))
            world.doors, world.objects = first.doors, first.objects
        worlds[name] = world
    return worlds
