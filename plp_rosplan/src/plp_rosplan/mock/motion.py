"""Following a path with a differential-drive base: turn towards the next waypoint, then drive."""

from __future__ import annotations

import math
from dataclasses import dataclass

from plp_rosplan.mock.geometry import Point, Pose2D, heading_to, wrap_angle
from plp_rosplan.mock.world import RobotLimits

TURN_GAIN = 4.0  # rad/s of turn per radian of heading error
BRAKE_GAIN = 2.0  # m/s of speed per metre left to the goal, so the base stops on the goal
DRIVE_HEADING_ERROR = 0.6  # beyond this heading error the base turns in place (rad)


@dataclass
class PathFollower:
    """Gives the velocity command that takes the base along ``path`` (waypoints in order).

    Intermediate waypoints count as passed within ``pass_tolerance``; the last one is reached within
    ``goal_tolerance``.
    """

    path: list[Point]
    limits: RobotLimits
    goal_tolerance: float = 0.1
    pass_tolerance: float = 0.25

    def __post_init__(self) -> None:
        if not self.path:
            raise ValueError("a path needs at least one waypoint")
        self.index = 0

    @property
    def target(self) -> Point:
        return self.path[self.index]

    @property
    def on_last_leg(self) -> bool:
        return self.index == len(self.path) - 1

    def reached(self, pose: Pose2D) -> bool:
        return self.on_last_leg and pose.point.planar_distance(self.target) <= self.goal_tolerance

    def remaining_distance(self, pose: Pose2D) -> float:
        distance = pose.point.planar_distance(self.target)
        for before, after in zip(self.path[self.index :], self.path[self.index + 1 :]):
            distance += before.planar_distance(after)
        return distance

    def command(self, pose: Pose2D) -> tuple[float, float]:
        """(linear m/s, angular rad/s) for the base at ``pose``; (0, 0) once the goal is reached."""
        while not self.on_last_leg and pose.point.planar_distance(self.target) <= self.pass_tolerance:
            self.index += 1
        if self.reached(pose):
            return 0.0, 0.0
        error = wrap_angle(heading_to(pose.point, self.target) - pose.yaw)
        angular = max(-self.limits.max_angular_speed, min(self.limits.max_angular_speed, TURN_GAIN * error))
        if abs(error) > DRIVE_HEADING_ERROR:
            return 0.0, angular
        linear = self.limits.max_linear_speed * (1.0 - abs(error) / DRIVE_HEADING_ERROR * 0.5)
        return min(
            linear, self._corner_speed(pose) + BRAKE_GAIN * pose.point.planar_distance(self.target)
        ), angular

    def _corner_speed(self, pose: Pose2D) -> float:
        """The speed at which the base may pass its target: zero at the goal, lower the sharper the
        turn there, so that it crosses an opening near its middle instead of cutting the corner."""
        if self.on_last_leg:
            return 0.0
        here, after = self.target, self.path[self.index + 1]
        turn = wrap_angle(heading_to(here, after) - heading_to(pose.point, here))
        return self.limits.max_linear_speed * max(0.0, math.cos(turn))
