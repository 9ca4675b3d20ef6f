"""Shared fixtures of the simulated-world tests: the demo's building and a way to drive in it."""

from pathlib import Path

import pytest
import yaml

from plp_rosplan.mock.building import Building, load_building
from plp_rosplan.mock.driving import DriveRun, Outcome, Step
from plp_rosplan.mock.geometry import Point
from plp_rosplan.mock.world import World

PLPS = Path(__file__).resolve().parents[3] / "plps"
STEP = 0.05  # s, the world node's period


@pytest.fixture(scope="session")
def building() -> Building:
    return load_building(yaml.safe_load((PLPS / "building.yaml").read_text()), "plps/building.yaml")


def _drive(world: World, run: DriveRun, limit: float = 30.0) -> tuple[Step, float, list[Point]]:
    """Runs ``run`` in ``world`` at the control rate until it ends: its last step, the simulated
    seconds it took and the positions the base went through."""
    elapsed, trail = 0.0, []
    while elapsed < limit:
        step = run.step(world.pose, world.time)
        if step.outcome is not Outcome.RUNNING:
            return step, elapsed, trail
        world.command_velocity(step.linear, step.angular)
        world.step(STEP)
        elapsed += STEP
        trail.append(world.pose.point)
    raise AssertionError(f"the run did not end within {limit} s of simulated time")


class WorldArmHardware:
    """The arm acting directly on a World, with simulated time passing while it moves."""

    def __init__(self, world: World):
        self.world = world
        self.waited = 0.0

    def wait(self, seconds: float) -> None:
        self.waited += seconds
        self.world.step(seconds)

    def close_gripper(self, at: Point) -> str:
        return self.world.close_gripper(at)

    def open_gripper(self, at: Point) -> tuple[str, str]:
        return self.world.open_gripper(at)

    def push(self, at: Point) -> str:
        return self.world.push(at)


@pytest.fixture
def drive():
    return _drive


@pytest.fixture
def arm_hardware():
    return WorldArmHardware
