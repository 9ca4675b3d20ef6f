"""Several robots in one simulated building: own bases and grippers, shared doors and cups."""

from pathlib import Path

import pytest
import yaml

from plp_rosplan.mock.building import load_building
from plp_rosplan.mock.fleet_world import fleet_worlds, parse_robots

BUILDING = Path(__file__).resolve().parents[3] / "plps_fleet" / "building.yaml"


@pytest.fixture
def worlds():
    building = load_building(yaml.safe_load(BUILDING.read_text()))
    return fleet_worlds(building, parse_robots("robot1:lab, robot2:kitchen"))


def test_each_robot_starts_in_its_room_and_moves_alone(worlds):
    assert {n: w.robot_room for n, w in worlds.items()} == {"robot1": "lab", "robot2": "kitchen"}
    robot2_start = worlds["robot2"].pose
    worlds["robot1"].command_velocity(1.0, 0.0)
    for world in worlds.values():
        world.step(0.2)
    assert worlds["robot1"].linear_speed > 0 and worlds["robot2"].pose == robot2_start


def test_a_cup_one_robot_takes_is_gone_for_the_other(worlds):
    cup = worlds["robot1"].objects["cup_2"]
    assert worlds["robot1"].close_gripper(cup.position) == "cup_2"
    assert worlds["robot2"].objects["cup_2"].support == "gripper"
    assert worlds["robot2"].held is None


def test_doors_are_shared_and_swing_once_per_step(worlds):
    assert worlds["robot1"].doors is worlds["robot2"].doors
    assert [w.moves_doors for w in worlds.values()] == [True, False]


@pytest.mark.parametrize(
    ("text", "problem"),
    [("robot1", "is not ROBOT:ROOM"), ("r:lab r:hall", "given twice"), ("", "no robots given")],
)
def test_bad_robot_lists_say_what_to_write(text, problem):
    with pytest.raises(ValueError, match=problem):
        parse_robots(text)


def test_an_unknown_start_room_is_named(worlds):
    building = load_building(yaml.safe_load(BUILDING.read_text()))
    with pytest.raises(ValueError, match="robot3: roof"):
        fleet_worlds(building, {"robot3": "roof"})
