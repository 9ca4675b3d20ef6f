"""Plane geometry for the simulated building: poses, points, segment crossings."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Point:
    """A position in the map frame (metres); ``z`` is the height above the floor."""

    x: float
    y: float
    z: float = 0.0

    def planar_distance(self, other: Point) -> float:
        return math.hypot(self.x - other.x, self.y - other.y)

    def distance(self, other: Point) -> float:
        return math.sqrt((self.x - other.x) ** 2 + (self.y - other.y) ** 2 + (self.z - other.z) ** 2)


@dataclass(frozen=True)
class Pose2D:
    """The robot base in the map frame: position and heading (radians, counter-clockwise from x)."""

    x: float
    y: float
    yaw: float = 0.0

    @property
    def point(self) -> Point:
        return Point(self.x, self.y)

    def ahead(self, forward: float, height: float = 0.0) -> Point:
        """The point ``forward`` metres in front of the base at ``height``."""
        return Point(self.x + forward * math.cos(self.yaw), self.y + forward * math.sin(self.yaw), height)


def wrap_angle(angle: float) -> float:
    """The same angle in (-pi, pi]."""
    wrapped = math.atan2(math.sin(angle), math.cos(angle))
    return math.pi if wrapped == -math.pi else wrapped


def heading_to(start: Point, target: Point) -> float:
    return math.atan2(target.y - start.y, target.x - start.x)


def segment_intersection(a: Point, b: Point, c: Point, d: Point) -> Point | None:
    """Where segment a-b crosses segment c-d (endpoints included), or None (parallel or apart)."""
    rx, ry = b.x - a.x, b.y - a.y
    sx, sy = d.x - c.x, d.y - c.y
    denominator = rx * sy - ry * sx
    if abs(denominator) < 1e-12:
        return None
    qx, qy = c.x - a.x, c.y - a.y
    t = (qx * sy - qy * sx) / denominator
    u = (qx * ry - qy * rx) / denominator
    if -1e-9 <= t <= 1 + 1e-9 and -1e-9 <= u <= 1 + 1e-9:
        return Point(a.x + t * rx, a.y + t * ry)
    return None
