import json
import math
import re
from dataclasses import replace

import pytest

from plp_rosplan.mock.geometry import Point, Pose2D
from plp_rosplan.mock.world import FLOOR, GRIPPER, OPEN_ANGLE, World

CUP = Point(2.2, 5.7, 0.9)
BUTTON = Point(2.95, 5.2, 1.1)


def in_kitchen_facing_the_door(building) -> World:
    world = World(building, start_room="kitchen")
    world.pose = Pose2D(2.5, 4.5, 0.0)
    return world


def drive_straight(world: World, seconds: float, speed: float = 1.0) -> None:
    for _ in range(int(seconds / 0.05)):
        world.command_velocity(speed, 0.0)
        world.step(0.05)


def test_the_robot_starts_at_its_room_waypoint_with_the_door_closed(building):
    world = World(building, start_room="lab")
    assert world.pose == building.rooms["lab"].waypoint
    assert world.robot_room == "lab"
    assert not world.door_is_open("office_door")
    assert {s.name: s.support for s in world.object_states()} == {"coffee_cup": "kitchen_counter"}


def test_a_closed_door_stops_the_base(building):
    world = in_kitchen_facing_the_door(building)
    drive_straight(world, 2.0)
    assert world.robot_room == "kitchen"
    assert world.bumps > 0
    assert world.pose.x < 3.0


def test_an_open_door_lets_the_base_through(building):
    world = in_kitchen_facing_the_door(building)
    world.doors["office_door"].angle = OPEN_ANGLE
    drive_straight(world, 1.5)
    assert world.robot_room == "office"
    assert world.bumps == 0


def test_the_base_accelerates_within_its_limits_and_stops_without_commands(building):
    world = in_kitchen_facing_the_door(building)
    world.command_velocity(10.0, 0.0)
    world.step(0.05)
    assert world.linear_speed == pytest.approx(world.limits.linear_acceleration * 0.05)
    for _ in range(20):
        world.step(0.05)
    assert world.linear_speed == 0.0


def test_a_velocity_command_that_is_not_finite_stops_the_base(building):
    world = in_kitchen_facing_the_door(building)
    world.command_velocity(1.0, 0.0)
    world.step(0.2)
    assert not world.command_velocity(math.nan, 0.0)
    for _ in range(10):
        world.step(0.05)
    assert world.linear_speed == 0.0
    assert math.isfinite(world.pose.x)


def test_a_pushed_button_opens_its_door_over_its_opening_time(building):
    world = in_kitchen_facing_the_door(building)
    world.pose = Pose2D(2.2, 4.8, math.pi / 2)
    assert world.push(BUTTON) == "office_door_button"
    world.step(0.5)
    assert 0.0 < world.doors["office_door"].angle < OPEN_ANGLE
    assert not world.door_is_open("office_door")
    world.step(0.6)
    assert world.door_is_open("office_door")


def test_a_push_beside_the_button_or_out_of_reach_does_nothing(building):
    world = World(building, start_room="kitchen")
    assert world.push(Point(BUTTON.x, BUTTON.y + 0.06, BUTTON.z)) == ""
    world.pose = building.rooms["office"].waypoint
    assert world.push(BUTTON) == ""
    world.step(2.0)
    assert not world.door_is_open("office_door")


def test_a_door_with_close_after_closes_again(building):
    world = World(building, start_room="kitchen")
    door = world.doors["office_door"]
    door.opening = replace(door.opening, close_after=1.0)
    world.push(BUTTON)
    world.step(1.0)
    assert world.door_is_open("office_door")
    world.step(1.0)
    world.step(1.0)
    assert door.angle == 0.0


def test_the_gripper_closed_at_the_cup_holds_it_and_the_cup_moves_with_the_robot(building):
    world = World(building, start_room="kitchen")
    assert world.close_gripper(Point(CUP.x + 0.01, CUP.y, CUP.z)) == "coffee_cup"
    cup = world.object_states()[0]
    assert cup.support == GRIPPER
    assert cup.position == world.carry_position()
    assert world.close_gripper(CUP) == ""


def test_the_gripper_closed_away_from_the_cup_holds_nothing(building):
    world = World(building, start_room="kitchen")
    assert world.close_gripper(Point(CUP.x + 0.05, CUP.y, CUP.z)) == ""
    assert world.held is None


def test_a_cup_released_in_mid_air_falls_to_the_floor_of_the_room(building):
    world = World(building, start_room="kitchen")
    world.close_gripper(CUP)
    released, resting_on = world.open_gripper(world.carry_position())
    assert (released, resting_on) == ("coffee_cup", FLOOR)
    cup = world.object_states()[0]
    assert cup.position.z == 0.0
    assert building.room_at(cup.position) == "kitchen"


def test_a_cup_released_on_a_surface_stays_on_it(building):
    world = World(building, start_room="kitchen")
    world.close_gripper(CUP)
    world.pose = building.rooms["office"].waypoint
    assert world.open_gripper(Point(4.4, 5.35, 0.75)) == ("coffee_cup", "office_desk")
    assert world.object_states()[0].position == Point(4.4, 5.35, 0.75)
    assert world.open_gripper(Point(4.4, 5.35, 0.75)) == ("", "")


def test_a_world_started_again_from_its_snapshot_goes_on_where_the_first_was(building):
    world = in_kitchen_facing_the_door(building)
    assert world.push(BUTTON) == "office_door_button"
    world.step(0.5)
    world.pose = Pose2D(2.3, 5.2, 1.0)
    assert world.close_gripper(CUP) == "coffee_cup"
    saved = json.loads(json.dumps(world.snapshot()))  # as the node writes it
    again = World(building, start_room="lab")
    again.restore(saved)
    assert again.snapshot() == world.snapshot()
    assert (again.robot_room, again.held) == ("kitchen", "coffee_cup")
    assert again.doors["office_door"].opening_direction == 1


@pytest.mark.parametrize(
    "change, said",
    [
        (lambda s: s.pop("pose"), "not a saved state of the simulated world (KeyError"),
        (lambda s: s.update(held="teapot"), "holds 'teapot', which is no object of the map"),
        (lambda s: s["doors"].update(back_door=[0.0, 0, None]), "are not the map's"),
        (lambda s: s.update(pose="here"), "not a saved state of the simulated world"),
    ],
)
def test_a_snapshot_that_does_not_fit_the_map_changes_nothing(building, change, said):
    saved = World(building, start_room="kitchen").snapshot()
    change(saved)
    world = World(building, start_room="lab")
    before = world.snapshot()
    with pytest.raises(ValueError, match=re.escape(said)):
        world.restore(saved)
    assert world.snapshot() == before
