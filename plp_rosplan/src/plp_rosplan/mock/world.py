"""The simulated world: robot base, doors, objects and the gripper, kept physically consistent.

Deterministic on purpose: the modules bring the chance (a slipping grasp, a missed button), the
world only applies physics to what they do.  A cup that is released in mid-air falls to the floor;
a robot cannot drive through a wall or a closed door; a pushed button opens its door over
``opening_time`` seconds.  Time advances only through :meth:`World.step`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from plp_rosplan.mock.building import Building, Opening
from plp_rosplan.mock.geometry import Point, Pose2D, wrap_angle

OPEN_ANGLE = math.pi / 2  # a door's hinge angle when fully open (radians)
PASSABLE_ANGLE = 0.9 * OPEN_ANGLE
FLOOR = "floor"
GRIPPER = "gripper"


@dataclass(frozen=True)
class RobotLimits:
    """The mobile manipulator's physical limits."""

    max_linear_speed: float = 2.5  # m/s
    max_angular_speed: float = 4.0  # rad/s
    linear_acceleration: float = 4.0  # m/s^2
    angular_acceleration: float = 12.0  # rad/s^2
    arm_reach: float = 1.3  # horizontal distance from the base centre the gripper can reach (m)
    arm_max_height: float = 1.5  # m
    arm_min_height: float = -0.05  # m: a little below the floor, as observed floor poses are noisy
    clearance: float = 0.2  # half the base width: distance kept from an opening's edges (m)
    command_timeout: float = 0.5  # a base stops when no velocity command came for this long (s)
    carry_offset: float = 0.3  # a carried object sits this far in front of the base (m)
    carry_height: float = 0.9  # m
    grip_tolerance: float = 0.03  # how close to an object the closing gripper must be (m)
    push_tolerance: float = 0.03  # how close to a button a push must land (m)


@dataclass
class ObjectState:
    name: str
    position: Point
    support: str  # a surface name, FLOOR, or GRIPPER


@dataclass
class DoorState:
    opening: Opening
    angle: float
    opening_direction: int = 0  # +1 opening, -1 closing, 0 still
    open_since: float | None = None

    @property
    def passable(self) -> bool:
        return self.angle >= PASSABLE_ANGLE


@dataclass
class World:
    building: Building
    limits: RobotLimits = field(default_factory=RobotLimits)
    start_room: str | None = None
    # False for every robot of a fleet but one, which swings the doors they share (mock.fleet_world)
    moves_doors: bool = True

    def __post_init__(self) -> None:
        room = (
            self.building.rooms[self.start_room]
            if self.start_room
            else next(iter(self.building.rooms.values()))
        )
        self.time = 0.0
        self.pose = room.waypoint
        self.linear_speed = 0.0
        self.angular_speed = 0.0
        self.bumps = 0
        self._command = (0.0, 0.0)
        self._command_time = -math.inf
        self.held: str | None = None
        self.doors = {
            door.name: DoorState(door, OPEN_ANGLE if door.initially_open else 0.0)
            for door in self.building.doors()
        }
        self.objects = {}
        for placement in self.building.objects.values():
            surface = self.building.surfaces[placement.surface]
            self.objects[placement.name] = ObjectState(
                placement.name, Point(placement.x, placement.y, surface.height), surface.name
            )

    # ----------------------------------------------------------------- saving

    def snapshot(self) -> dict:
        """What a world started again needs to go on where this one is (JSON data): the time, the
        base, the gripper, each door and each object; the building itself is the map's."""
        return {
            "time": self.time,
            "pose": [self.pose.x, self.pose.y, self.pose.yaw],
            "held": self.held,
            "doors": {n: [d.angle, d.opening_direction, d.open_since] for n, d in self.doors.items()},
            "objects": {
                n: [o.position.x, o.position.y, o.position.z, o.support] for n, o in self.objects.items()
            },
        }

    def restore(self, saved: dict) -> None:
        """Takes up a :meth:`snapshot` of this building; raises ValueError naming what does not
        fit, before anything is changed.  Doors and objects are changed in place, as a fleet's
        worlds share them."""
        try:
            time = float(saved["time"])
            x, y, yaw = (float(v) for v in saved["pose"])
            held = saved["held"]
            doors = {
                str(n): (float(a), int(d), None if o is None else float(o))
                for n, (a, d, o) in saved["doors"].items()
            }
            objects = {
                str(n): (Point(float(x_), float(y_), float(z_)), str(support))
                for n, (x_, y_, z_, support) in saved["objects"].items()
            }
        except (KeyError, TypeError, ValueError, AttributeError) as error:
            raise ValueError(
                f"not a saved state of the simulated world ({type(error).__name__}: {error})"
            ) from None
        if held is not None and held not in self.objects:
            raise ValueError(f"the saved gripper holds {held!r}, which is no object of the map")
        if set(doors) != set(self.doors) or set(objects) != set(self.objects):
            raise ValueError(
                "the saved doors or objects are not the map's (was it saved for another building?)"
            )
        self.time, self.pose, self.held = time, Pose2D(x, y, yaw), held
        for name, (angle, direction, since) in doors.items():
            door = self.doors[name]
            door.angle, door.opening_direction, door.open_since = angle, direction, since
        for name, (position, support) in objects.items():
            self.objects[name].position, self.objects[name].support = position, support

    # ----------------------------------------------------------------- queries

    @property
    def robot_room(self) -> str | None:
        return self.building.room_at(self.pose.point)

    def door_is_open(self, name: str) -> bool:
        return self.doors[name].passable

    def within_reach(self, point: Point) -> bool:
        return (
            self.pose.point.planar_distance(point) <= self.limits.arm_reach
            and self.limits.arm_min_height <= point.z <= self.limits.arm_max_height
        )

    def carry_position(self) -> Point:
        return self.pose.ahead(self.limits.carry_offset, self.limits.carry_height)

    def object_states(self) -> list[ObjectState]:
        return list(self.objects.values())

    # ------------------------------------------------------------------ motion

    def command_velocity(self, linear: float, angular: float) -> bool:
        """A base velocity command (as on /cmd_vel), obeyed up to the robot's limits; a command that
        is not a pair of finite numbers is refused (False) and the base stops."""
        if not (math.isfinite(linear) and math.isfinite(angular)):
            self._command = (0.0, 0.0)
            return False
        self._command = (linear, angular)
        self._command_time = self.time
        return True

    def step(self, dt: float) -> None:
        """Advance time by ``dt`` seconds: doors swing, the base follows its last command."""
        self.time += dt
        for door in self.doors.values() if self.moves_doors else ():
            self._swing(door, dt)
        linear, angular = self._command
        if self.time - self._command_time > self.limits.command_timeout:
            linear, angular = 0.0, 0.0
        linear = max(-self.limits.max_linear_speed, min(self.limits.max_linear_speed, linear))
        angular = max(-self.limits.max_angular_speed, min(self.limits.max_angular_speed, angular))
        self.linear_speed = _towards(self.linear_speed, linear, self.limits.linear_acceleration * dt)
        self.angular_speed = _towards(self.angular_speed, angular, self.limits.angular_acceleration * dt)
        yaw = wrap_angle(self.pose.yaw + self.angular_speed * dt)
        moved = Pose2D(
            self.pose.x + self.linear_speed * dt * math.cos(yaw),
            self.pose.y + self.linear_speed * dt * math.sin(yaw),
            yaw,
        )
        if self._may_move(self.pose.point, moved.point):
            self.pose = moved
        else:
            self.pose = Pose2D(self.pose.x, self.pose.y, yaw)
            self.linear_speed = 0.0
            self.bumps += 1
        if self.held is not None:
            self.objects[self.held].position = self.carry_position()

    def _may_move(self, start: Point, end: Point) -> bool:
        start_room, end_room = self.building.room_at(start), self.building.room_at(end)
        if end_room is None:
            return False
        if start_room == end_room:
            return True
        opening = self.building.crossing(start, end, self.limits.clearance)
        if opening is None or set(opening.rooms) != {start_room, end_room}:
            return False
        return not opening.is_door or self.doors[opening.name].passable

    def _swing(self, door: DoorState, dt: float) -> None:
        speed = OPEN_ANGLE / max(door.opening.opening_time, 1e-6)
        if door.opening_direction:
            door.angle = min(OPEN_ANGLE, max(0.0, door.angle + door.opening_direction * speed * dt))
            if door.angle in (0.0, OPEN_ANGLE):
                door.opening_direction = 0
                door.open_since = self.time if door.angle == OPEN_ANGLE else None
        close_after = door.opening.close_after
        if (
            door.open_since is not None
            and close_after is not None
            and self.time - door.open_since >= close_after
        ):
            door.opening_direction, door.open_since = -1, None

    # --------------------------------------------------------------- the arm

    def close_gripper(self, at: Point) -> str:
        """Close the gripper at ``at``; the name of the object now held, or "" if it closed on air."""
        if self.held is not None or not self.within_reach(at):
            return ""
        for state in self.objects.values():
            if state.support != GRIPPER and state.position.distance(at) <= self.limits.grip_tolerance:
                state.support, state.position = GRIPPER, self.carry_position()
                self.held = state.name
                return state.name
        return ""

    def open_gripper(self, at: Point) -> tuple[str, str]:
        """Open the gripper at ``at``: the object released and what it now rests on ("" if none held).

        An object released on a surface stays there; anywhere else it falls to the floor below the
        gripper (or in front of the robot if the gripper was over a wall).
        """
        if self.held is None:
            return "", ""
        state = self.objects[self.held]
        self.held = None
        for surface in self.building.surfaces.values():
            if surface.supports(at):
                state.position, state.support = Point(at.x, at.y, surface.height), surface.name
                return state.name, surface.name
        below = Point(at.x, at.y)
        if self.building.room_at(below) != self.robot_room:
            below = self.pose.ahead(self.limits.carry_offset)
        state.position, state.support = below, FLOOR
        return state.name, FLOOR

    def push(self, at: Point) -> str:
        """Push at ``at`` with the gripper; the button pressed (its door starts opening) or ""."""
        if not self.within_reach(at):
            return ""
        for button in self.building.buttons.values():
            if button.position.distance(at) <= self.limits.push_tolerance:
                door = self.doors[button.door]
                if door.angle < OPEN_ANGLE:
                    door.opening_direction = 1
                elif door.open_since is not None:
                    door.open_since = self.time
                return button.name
        return ""


def _towards(current: float, target: float, max_change: float) -> float:
    if abs(target - current) <= max_change:
        return target
    return current + math.copysign(max_change, target - current)
