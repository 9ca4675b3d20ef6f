"""What the arm modules do with the 6-DOF arm and its gripper: grasp a cup, press a button, place a
cup on a surface, and keep a carried cup level.

The motions go through an :class:`ArmHardware` (the world's gripper and contact services in the
nodes, the :class:`~plp_rosplan.mock.world.World` itself in tests), so the world decides what
physically happens: a gripper closed away from the cup holds nothing, a cup let go in mid-air lands
on the floor.  Chance is the module's: the grip slips while lifting, the push lands beside the button,
the motion planner fails.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Protocol

from plp_rosplan.mock.building import Building
from plp_rosplan.mock.chance import happens
from plp_rosplan.mock.geometry import Point, Pose2D
from plp_rosplan.mock.world import FLOOR, RobotLimits

MISSED_PUSH_OFFSET = 0.06  # m beside the button a missed push lands
PLACE_MARGIN = 0.15  # m kept from a surface's edges when placing


class ArmHardware(Protocol):
    def wait(self, seconds: float) -> None: ...

    def close_gripper(self, at: Point) -> str: ...

    def open_gripper(self, at: Point) -> tuple[str, str]: ...

    def push(self, at: Point) -> str: ...


@dataclass(frozen=True)
class ArmResult:
    success: bool
    message: str


@dataclass
class Arm:
    hardware: ArmHardware
    rng: random.Random
    limits: RobotLimits = field(default_factory=RobotLimits)

    def _reachable(self, base: Pose2D, target: Point) -> bool:
        return (
            base.point.planar_distance(target) <= self.limits.arm_reach
            and self.limits.arm_min_height <= target.z <= self.limits.arm_max_height
        )

    def _move(self, low: float, high: float) -> None:
        self.hardware.wait(self.rng.uniform(low, high))

    def grasp(self, base: Pose2D, holding: bool, target: Point, slip_probability: float) -> ArmResult:
        """Reach ``target``, close the gripper and bring the cup to the carry posture; on the way it
        slips out with ``slip_probability`` and falls to the floor."""
        if holding:
            return ArmResult(False, "gripper already holds an object")
        if not self._reachable(base, target):
            return ArmResult(False, "cup pose out of reach")
        self._move(0.8, 1.2)
        grasped = self.hardware.close_gripper(target)
        self.hardware.wait(0.3)
        if not grasped:
            self._move(0.3, 0.5)
            return ArmResult(False, "no cup at the given pose: gripper closed empty")
        self.hardware.wait(0.5)
        if happens(self.rng, slip_probability):
            # The grip gives way on the way to the carry posture, over the floor in front of the base.
            self.hardware.open_gripper(base.ahead(self.limits.carry_offset, self.limits.carry_height))
            return ArmResult(False, "cup slipped from the gripper while lifting")
        return ArmResult(True, f"holding {grasped}")

    def press(self, base: Pose2D, target: Point, miss_probability: float) -> ArmResult:
        """Push the button at ``target``; with ``miss_probability`` the push lands beside it.

        The arm feels the contact either way, so a miss still answers success: only the door tells.
        """
        if not self._reachable(base, target):
            return ArmResult(False, "button out of reach")
        self._move(0.5, 0.8)
        at = (
            Point(target.x, target.y + MISSED_PUSH_OFFSET, target.z)
            if happens(self.rng, miss_probability)
            else target
        )
        self.hardware.push(at)
        self.hardware.wait(0.3)
        return ArmResult(True, "button pushed")

    def place(
        self, base: Pose2D, holding: bool, building: Building, surface: str, failure_probability: float
    ) -> ArmResult:
        """Put the held cup on ``surface`` at its point nearest the robot; with
        ``failure_probability`` the arm's motion planner finds no way and the cup stays in hand."""
        if not holding:
            return ArmResult(False, "gripper is empty")
        support = building.surfaces.get(surface)
        if support is None:
            return ArmResult(False, f"unknown surface {surface!r}")
        target = support.nearest_point(base.point, PLACE_MARGIN)
        if not self._reachable(base, target):
            return ArmResult(False, f"{surface} out of reach")
        if happens(self.rng, failure_probability):
            self._move(0.4, 0.6)
            return ArmResult(False, "no arm motion found to the place pose")
        self._move(0.8, 1.2)
        released, resting_on = self.hardware.open_gripper(target)
        self.hardware.wait(0.4)
        if not released:
            return ArmResult(False, "gripper was empty when opened")
        if resting_on == FLOOR:
            return ArmResult(False, f"{released} fell to the floor")
        return ArmResult(True, f"{released} placed on {resting_on}")


SETTLING_TILT = 0.25  # rad the cup leans in the arm's rest posture, before the levelling takes over
TILT_PER_ACCELERATION = 0.015  # rad of residual tilt per m/s^2 of base acceleration
DISTURBANCE_TILT = 0.45  # rad a disturbance (a bump, a jerk of the base) tilts the cup
DISTURBANCE_LENGTH = 0.3  # s


@dataclass
class CupLeveller:
    """Keeps a carried cup level against the base's accelerations; settles within ``settle_range``
    seconds of starting and suffers, with ``disturbance_probability`` per carry, one disturbance it
    cannot compensate.  Off, it leaves the wrist in its rest posture (``SETTLING_TILT``).

    Each carry's chance comes from ``rng``, the sensor noise from ``noise``: how many readings a
    carry takes depends on timing, and must not change what the next carry draws."""

    rng: random.Random
    disturbance_probability: float = 0.03
    settle_range: tuple[float, float] = (0.2, 0.4)
    disturbance_window: tuple[float, float] = (1.0, 6.0)
    noise: random.Random = field(default_factory=random.Random)

    def __post_init__(self) -> None:
        self.started: float | None = None
        self.level_at = 0.0
        self.disturbance_at: float | None = None

    @property
    def active(self) -> bool:
        return self.started is not None

    def start(self, now: float) -> None:
        self.started = now
        self.level_at = now + self.rng.uniform(*self.settle_range)
        self.disturbance_at = (
            now + self.rng.uniform(*self.disturbance_window)
            if happens(self.rng, self.disturbance_probability)
            else None
        )

    def stop(self) -> None:
        self.started = None

    def tilt(self, now: float, base_acceleration: float) -> float:
        """The wrist's tilt from vertical (rad) at ``now``."""
        if self.started is None:
            return SETTLING_TILT
        if (
            self.disturbance_at is not None
            and self.disturbance_at <= now < self.disturbance_at + DISTURBANCE_LENGTH
        ):
            return DISTURBANCE_TILT
        if now < self.level_at:
            return SETTLING_TILT * (self.level_at - now) / (self.level_at - self.started)
        return TILT_PER_ACCELERATION * abs(base_acceleration) + abs(self.noise.gauss(0.0, 0.003))
