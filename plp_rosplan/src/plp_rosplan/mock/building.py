"""The building map shared by the simulated world and the modules (as a map server's map would be).

Rooms are axis-aligned rectangles that meet along walls; an *opening* is a gap in a shared wall,
either a passage (always open) or a door (open or closed, see :mod:`plp_rosplan.mock.world`).  The
map is read from a plain dict (``plps/building.yaml`` loaded as the ROS parameter ``/building``).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from plp_rosplan.mock.geometry import Point, Pose2D, segment_intersection

# How far in front of an opening the robot lines up before crossing it.
APPROACH_OFFSET = 0.5


class BuildingError(ValueError):
    """A building map that cannot be used; names the entry and what is wrong."""


@dataclass(frozen=True)
class Room:
    name: str
    min_x: float
    min_y: float
    max_x: float
    max_y: float
    waypoint: Pose2D

    def contains(self, point: Point) -> bool:
        # Half-open, so a point on a shared wall belongs to exactly one room.
        return self.min_x <= point.x < self.max_x and self.min_y <= point.y < self.max_y


@dataclass(frozen=True)
class Opening:
    """A gap from ``start`` to ``end`` in the wall between ``rooms``; a door when ``is_door``."""

    name: str
    rooms: tuple[str, str]
    start: Point
    end: Point
    is_door: bool = False
    opening_time: float = 1.0
    initially_open: bool = False
    close_after: float | None = None

    @property
    def center(self) -> Point:
        return Point((self.start.x + self.end.x) / 2, (self.start.y + self.end.y) / 2)

    @property
    def width(self) -> float:
        return self.start.planar_distance(self.end)

    def other_room(self, room: str) -> str:
        return self.rooms[1] if room == self.rooms[0] else self.rooms[0]


@dataclass(frozen=True)
class Button:
    name: str
    door: str
    room: str
    position: Point


@dataclass(frozen=True)
class Surface:
    """A horizontal support (counter, desk) of ``height`` over a rectangle of the floor."""

    name: str
    room: str
    min_x: float
    min_y: float
    max_x: float
    max_y: float
    height: float

    def supports(self, point: Point, tolerance: float = 0.05) -> bool:
        return (
            self.min_x <= point.x <= self.max_x
            and self.min_y <= point.y <= self.max_y
            and abs(point.z - self.height) <= tolerance
        )

    def nearest_point(self, to: Point, margin: float) -> Point:
        """The point of the surface (``margin`` inside its edges) closest to ``to``, on its top."""
        x = min(max(to.x, self.min_x + margin), self.max_x - margin)
        y = min(max(to.y, self.min_y + margin), self.max_y - margin)
        return Point(x, y, self.height)


@dataclass(frozen=True)
class Placement:
    """Where an object starts: on ``surface`` at ``x``, ``y``."""

    name: str
    x: float
    y: float
    surface: str


@dataclass(frozen=True)
class Building:
    frame: str
    rooms: Mapping[str, Room]
    openings: Mapping[str, Opening]
    buttons: Mapping[str, Button]
    surfaces: Mapping[str, Surface]
    objects: Mapping[str, Placement]

    # ------------------------------------------------------------------ queries

    def room_at(self, point: Point) -> str | None:
        for room in self.rooms.values():
            if room.contains(point):
                return room.name
        return None

    def in_map_frame(self, frame: str, local: Pose2D) -> Pose2D | None:
        """``local``, a pose given in ``frame``, in the map frame; None for an unknown frame.

        Besides the map's own frame, each room's waypoint is a named frame (origin at the waypoint,
        x along its heading), so that "the origin of frame kitchen" is where to go in the kitchen.
        """
        if frame in ("", self.frame):
            return local
        room = self.rooms.get(frame)
        if room is None:
            return None
        origin = room.waypoint
        cos, sin = math.cos(origin.yaw), math.sin(origin.yaw)
        return Pose2D(
            origin.x + cos * local.x - sin * local.y,
            origin.y + sin * local.x + cos * local.y,
            origin.yaw + local.yaw,
        )

    def doors(self) -> list[Opening]:
        return [opening for opening in self.openings.values() if opening.is_door]

    def openings_between(self, room_a: str, room_b: str) -> list[Opening]:
        return [o for o in self.openings.values() if set(o.rooms) == {room_a, room_b}]

    def side_point(self, opening: Opening, room: str, offset: float = APPROACH_OFFSET) -> Point:
        """The point ``offset`` metres from the opening's centre into ``room``."""
        center = opening.center
        dx, dy = opening.end.x - opening.start.x, opening.end.y - opening.start.y
        length = math.hypot(dx, dy)
        normal_x, normal_y = -dy / length, dx / length
        candidate = Point(center.x + offset * normal_x, center.y + offset * normal_y)
        if self.room_at(candidate) == room:
            return candidate
        return Point(center.x - offset * normal_x, center.y - offset * normal_y)

    def crossing(self, start: Point, end: Point, clearance: float) -> Opening | None:
        """The opening the straight move start->end passes through with ``clearance`` to its edges."""
        for opening in self.openings.values():
            hit = segment_intersection(start, end, opening.start, opening.end)
            if hit is None:
                continue
            if (
                hit.planar_distance(opening.start) >= clearance
                and hit.planar_distance(opening.end) >= clearance
            ):
                return opening
        return None

    def route(self, start: Point, goal: Point, through_doors: bool = False) -> list[Point] | None:
        """Waypoints from ``start`` to ``goal`` through passages (and doors when ``through_doors``),
        shortest first; None when the goal cannot be reached that way."""
        start_room, goal_room = self.room_at(start), self.room_at(goal)
        if start_room is None or goal_room is None:
            return None
        # Dijkstra over (room, position where the robot entered it).
        frontier: list[tuple[float, int, str, Point, tuple[Point, ...]]] = [(0.0, 0, start_room, start, ())]
        settled: set[tuple[str, Point]] = set()
        tie = 0
        while frontier:
            cost, _, room, here, path = heapq.heappop(frontier)
            if room == goal_room:
                return [*path, goal]
            if (room, here) in settled:
                continue
            settled.add((room, here))
            for opening in self.openings.values():
                if room not in opening.rooms or (opening.is_door and not through_doors):
                    continue
                beyond = opening.other_room(room)
                approach = self.side_point(opening, room)
                exit_point = self.side_point(opening, beyond)
                step = here.planar_distance(approach) + approach.planar_distance(exit_point)
                tie += 1
                heapq.heappush(
                    frontier, (cost + step, tie, beyond, exit_point, (*path, approach, exit_point))
                )
        return None


# ---------------------------------------------------------------------- loading


def load_building(data: Mapping[str, Any], source: str = "building map") -> Building:
    """The building described by ``data``; raises :class:`BuildingError` listing every problem."""
    problems: list[str] = []
    reader = _Reader(source, problems)
    rooms = {name: reader.room(name, entry) for name, entry in reader.section(data, "rooms").items()}
    openings: dict[str, Opening] = {}
    for kind in ("passages", "doors"):
        for name, entry in reader.section(data, kind, required=False).items():
            openings[name] = reader.opening(name, entry, kind == "doors", rooms)
    buttons = {
        name: reader.button(name, entry, rooms, openings)
        for name, entry in reader.section(data, "buttons", required=False).items()
    }
    surfaces = {
        name: reader.surface(name, entry, rooms)
        for name, entry in reader.section(data, "surfaces", required=False).items()
    }
    objects = {
        name: reader.placement(name, entry, surfaces)
        for name, entry in reader.section(data, "objects", required=False).items()
    }
    if problems:
        raise BuildingError(f"{source}: " + "; ".join(problems))
    return Building(str(data.get("frame", "map")), rooms, openings, buttons, surfaces, objects)


class _Reader:
    """Reads the entries of one map, noting each problem with the entry it comes from."""

    def __init__(self, source: str, problems: list[str]):
        self.source = source
        self.problems = problems

    def section(self, data: Mapping[str, Any], key: str, required: bool = True) -> Mapping[str, Any]:
        value = data.get(key) if isinstance(data, Mapping) else None
        if value is None:
            if required:
                self.problems.append(f"'{key}' is missing: add a mapping of {key} by name")
            return {}
        if not isinstance(value, Mapping):
            self.problems.append(f"'{key}' must be a mapping of {key} by name")
            return {}
        return value

    def numbers(self, where: str, value: Any, count: int) -> tuple[float, ...]:
        if (
            isinstance(value, (list, tuple))
            and len(value) == count
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
        ):
            return tuple(float(v) for v in value)
        self.problems.append(f"{where} must be a list of {count} numbers, got {value!r}")
        return (0.0,) * count

    def known(self, where: str, name: Any, names: Mapping[str, Any], what: str) -> str:
        if name not in names:
            self.problems.append(f"{where} names unknown {what} {name!r} (known: {', '.join(sorted(names))})")
        return str(name)

    def room(self, name: str, entry: Mapping[str, Any]) -> Room:
        min_x, min_y = self.numbers(f"rooms.{name}.min", entry.get("min"), 2)
        max_x, max_y = self.numbers(f"rooms.{name}.max", entry.get("max"), 2)
        if min_x >= max_x or min_y >= max_y:
            self.problems.append(f"rooms.{name}: min must be below max on both axes")
        x, y, yaw = self.numbers(f"rooms.{name}.waypoint", entry.get("waypoint"), 3)
        room = Room(name, min_x, min_y, max_x, max_y, Pose2D(x, y, yaw))
        if not room.contains(Point(x, y)):
            self.problems.append(f"rooms.{name}.waypoint ({x}, {y}) is outside the room")
        return room

    def opening(
        self, name: str, entry: Mapping[str, Any], is_door: bool, rooms: Mapping[str, Room]
    ) -> Opening:
        kind = "doors" if is_door else "passages"
        pair = entry.get("rooms")
        if not (isinstance(pair, (list, tuple)) and len(pair) == 2):
            self.problems.append(f"{kind}.{name}.rooms must list the two rooms it joins")
            pair = ("?", "?")
        joined = tuple(self.known(f"{kind}.{name}.rooms", room, rooms, "room") for room in pair)
        start = Point(*self.numbers(f"{kind}.{name}.from", entry.get("from"), 2))
        end = Point(*self.numbers(f"{kind}.{name}.to", entry.get("to"), 2))
        if start.x != end.x and start.y != end.y:
            self.problems.append(f"{kind}.{name}: from and to must lie on one axis-aligned wall")
        close_after = entry.get("close_after")
        return Opening(
            name,
            (joined[0], joined[1]),
            start,
            end,
            is_door,
            float(entry.get("opening_time", 1.0)),
            bool(entry.get("open", False)),
            None if close_after is None else float(close_after),
        )

    def button(
        self, name: str, entry: Mapping[str, Any], rooms: Mapping[str, Room], openings: Mapping[str, Opening]
    ) -> Button:
        door = self.known(f"buttons.{name}.door", entry.get("door"), openings, "door")
        room = self.known(f"buttons.{name}.room", entry.get("room"), rooms, "room")
        return Button(
            name, door, room, Point(*self.numbers(f"buttons.{name}.position", entry.get("position"), 3))
        )

    def surface(self, name: str, entry: Mapping[str, Any], rooms: Mapping[str, Room]) -> Surface:
        room = self.known(f"surfaces.{name}.room", entry.get("room"), rooms, "room")
        min_x, min_y = self.numbers(f"surfaces.{name}.min", entry.get("min"), 2)
        max_x, max_y = self.numbers(f"surfaces.{name}.max", entry.get("max"), 2)
        height = entry.get("height")
        if not isinstance(height, (int, float)):
            self.problems.append(f"surfaces.{name}.height must be a number of metres")
            height = 0.0
        return Surface(name, room, min_x, min_y, max_x, max_y, float(height))

    def placement(self, name: str, entry: Mapping[str, Any], surfaces: Mapping[str, Surface]) -> Placement:
        x, y = self.numbers(f"objects.{name}.position", entry.get("position"), 2)
        surface = self.known(f"objects.{name}.surface", entry.get("surface"), surfaces, "surface")
        return Placement(name, x, y, surface)
