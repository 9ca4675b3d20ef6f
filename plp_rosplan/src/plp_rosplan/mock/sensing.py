"""What the sensing modules see: object detectors (cup, button), a door detector, a localiser."""

from __future__ import annotations

import random
from dataclasses import dataclass, field

from plp_rosplan.mock.building import Building
from plp_rosplan.mock.chance import happens
from plp_rosplan.mock.geometry import Point, Pose2D
from plp_rosplan.mock.world import GRIPPER, PASSABLE_ANGLE


@dataclass(frozen=True)
class Candidate:
    """Something a detector may see: where it is and what holds it."""

    name: str
    position: Point
    support: str = ""


@dataclass
class ObjectDetector:
    """A camera detector: sees candidates in the robot's room within ``max_range``, misses a visible
    one with ``miss_probability`` (occlusion, glare) and reports positions with Gaussian ``noise``."""

    rng: random.Random
    miss_probability: float
    noise: float = 0.005
    max_range: float = 4.0
    duration_range: tuple[float, float] = (0.6, 1.0)

    def duration(self) -> float:
        return self.rng.uniform(*self.duration_range)

    def look(self, building: Building, robot: Pose2D, candidates: list[Candidate]) -> Candidate | None:
        """The nearest candidate in view with its observed position, or None if none is seen."""
        room = building.room_at(robot.point)
        in_view = [
            c
            for c in candidates
            if c.support != GRIPPER
            and building.room_at(c.position) == room
            and robot.point.planar_distance(c.position) <= self.max_range
        ]
        if not in_view or happens(self.rng, self.miss_probability):
            return None
        seen = min(in_view, key=lambda c: robot.point.planar_distance(c.position))
        observed = Point(
            seen.position.x + self.rng.gauss(0.0, self.noise),
            seen.position.y + self.rng.gauss(0.0, self.noise),
            seen.position.z + self.rng.gauss(0.0, self.noise),
        )
        return Candidate(seen.name, observed, seen.support)


@dataclass
class DoorDetector:
    """A laser door detector: reads whether a door is open when the robot is in one of the rooms the
    door joins; each reading of an open door comes out "closed" with ``false_negative``."""

    rng: random.Random
    false_negative: float = 0.02
    max_range: float = 5.0

    def reading(self, building: Building, robot: Pose2D, door: str, angle: float) -> bool | None:
        """True (open), False (closed) or None when the door is not in view."""
        opening = building.openings.get(door)
        if opening is None or building.room_at(robot.point) not in opening.rooms:
            return None
        if robot.point.planar_distance(opening.center) > self.max_range:
            return None
        is_open = angle >= PASSABLE_ANGLE
        return is_open and not happens(self.rng, self.false_negative)


LOCALISED_NOISE = 0.02  # m: standard deviation of the position estimate


@dataclass
class Localiser:
    """A particle-filter localiser: not localised at start; a global localisation request converges
    after ``convergence_range`` seconds, or with ``failure_probability`` only after ``slow_convergence``.
    Until it has converged it has no estimate to give.

    The requests' chance comes from ``rng``, the estimates' noise from ``noise``: how many estimates
    were published depends on timing, and must not change what the next request draws."""

    rng: random.Random
    failure_probability: float = 0.05
    convergence_range: tuple[float, float] = (0.5, 1.0)
    slow_convergence: float = 6.0
    noise: random.Random = field(default_factory=random.Random)

    def __post_init__(self) -> None:
        self.converged_at: float | None = None

    def relocalise(self, now: float) -> None:
        delay = (
            self.slow_convergence
            if happens(self.rng, self.failure_probability)
            else self.rng.uniform(*self.convergence_range)
        )
        self.converged_at = now + delay

    def localised(self, now: float) -> bool:
        return self.converged_at is not None and now >= self.converged_at

    def estimate(self, truth: Pose2D, now: float) -> tuple[Pose2D, float] | None:
        """The estimated pose and its position variance (m^2), or None while not localised."""
        if not self.localised(now):
            return None
        return (
            Pose2D(
                truth.x + self.noise.gauss(0, LOCALISED_NOISE),
                truth.y + self.noise.gauss(0, LOCALISED_NOISE),
                truth.yaw,
            ),
            LOCALISED_NOISE**2,
        )
