"""What the two driving modules do: navigate to a pose (move_base-like) and pass through a door.

Both build a :class:`DriveRun` and feed it the odometry pose at their control rate; the run answers
with the velocity command and, once over, the outcome.  Chance is drawn when the run is made: a
person blocking the way, the base grazing a door frame.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from enum import Enum

from plp_rosplan.mock.building import Building
from plp_rosplan.mock.chance import happens
from plp_rosplan.mock.geometry import Point, Pose2D
from plp_rosplan.mock.motion import PathFollower
from plp_rosplan.mock.world import RobotLimits

STUCK_WINDOW = 2.0  # s without getting this much closer to the goal means the base is stuck
STUCK_PROGRESS = 0.05  # m
BLOCKED_PATIENCE = 1.0  # s a navigation waits in front of a blocked opening before giving up
DOOR_REACH = 2.5  # m: how near a door the robot must be to start passing it
DOOR_EXIT = 1.0  # m beyond the door where passing ends


class Outcome(str, Enum):
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


@dataclass(frozen=True)
class Step:
    """One control step: the velocity command, the outcome so far and, when failed, why."""

    linear: float
    angular: float
    outcome: Outcome = Outcome.RUNNING
    reason: str = ""


class DriveRun:
    """Drives along ``path``; stops for good at ``stop_before`` (the index of the waypoint where an
    obstacle waits) and fails there with ``stop_reason`` after ``patience`` seconds."""

    def __init__(
        self,
        path: list[Point],
        limits: RobotLimits,
        stop_before: int | None = None,
        stop_reason: str = "",
        patience: float = 0.0,
    ):
        self.follower = PathFollower(path if stop_before is None else path[: stop_before + 1], limits)
        self.stopping = stop_before is not None
        self.stop_reason = stop_reason
        self.patience = patience
        self._stopped_since: float | None = None
        self._best = (float("inf"), 0.0)  # (closest remaining distance, when it was reached)

    def step(self, pose: Pose2D, now: float) -> Step:
        linear, angular = self.follower.command(pose)
        if self.follower.reached(pose):
            if not self.stopping:
                return Step(0.0, 0.0, Outcome.SUCCEEDED)
            if self._stopped_since is None:
                self._stopped_since = now
            if now - self._stopped_since >= self.patience:
                return Step(0.0, 0.0, Outcome.FAILED, self.stop_reason)
            return Step(0.0, 0.0)
        remaining = self.follower.remaining_distance(pose)
        if remaining < self._best[0] - STUCK_PROGRESS:
            self._best = (remaining, now)
        elif now - self._best[1] > STUCK_WINDOW:
            return Step(0.0, 0.0, Outcome.FAILED, "robot stuck: no progress towards the goal")
        return Step(linear, angular)


def navigation_run(
    building: Building,
    start: Pose2D,
    goal: Point,
    limits: RobotLimits,
    rng: random.Random,
    block_probability: float,
) -> DriveRun | str:
    """A run to ``goal`` through passages, or the reason there is none.

    With ``block_probability`` someone stands in the first opening on the way: the base waits in
    front of it and gives up, still in the room it started from.
    """
    path = building.route(start.point, goal)
    if path is None:
        return "no path to the goal through open passages"
    crosses_opening = len(path) > 1
    if crosses_opening and happens(rng, block_probability):
        return DriveRun(
            path, limits, stop_before=0, stop_reason="path blocked by an obstacle", patience=BLOCKED_PATIENCE
        )
    return DriveRun(path, limits)


def door_pass_run(
    building: Building,
    start: Pose2D,
    door: str,
    door_passable: bool,
    limits: RobotLimits,
    rng: random.Random,
    collision_probability: float,
) -> DriveRun | str:
    """A run through ``door`` to the room on its other side, or the reason it cannot start
    ("unknown door ...", "not at the door", "door closed").

    With ``collision_probability`` the base grazes the frame while lining up and stops.
    """
    opening = building.openings.get(door)
    if opening is None or not opening.is_door:
        return f"unknown door {door!r}"
    room = building.room_at(start.point)
    if room not in opening.rooms or start.point.planar_distance(opening.center) > DOOR_REACH:
        return "not at the door"
    if not door_passable:
        return "door closed"
    beyond = opening.other_room(room)
    path = [
        building.side_point(opening, room),
        building.side_point(opening, beyond),
        building.side_point(opening, beyond, DOOR_EXIT),
    ]
    if happens(rng, collision_probability):
        return DriveRun(path, limits, stop_before=0, stop_reason="collision with the door frame")
    return DriveRun(path, limits)
