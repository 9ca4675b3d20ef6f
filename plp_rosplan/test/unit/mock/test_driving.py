import random

import pytest

from plp_rosplan.mock.driving import DriveRun, Outcome, door_pass_run, navigation_run
from plp_rosplan.mock.geometry import Pose2D
from plp_rosplan.mock.world import OPEN_ANGLE, World


def navigate(building, start: str, goal: str, block_probability: float = 0.0):
    world = World(building, start_room=start)
    run = navigation_run(
        building,
        world.pose,
        building.rooms[goal].waypoint.point,
        world.limits,
        random.Random(0),
        block_probability,
    )
    return world, run


def test_a_navigation_reaches_the_goal_moving_through_the_building(building, drive):
    world, run = navigate(building, "lab", "corridor")
    step, seconds, trail = drive(world, run)
    assert step.outcome is Outcome.SUCCEEDED
    goal = building.rooms["corridor"].waypoint.point
    assert world.pose.point.planar_distance(goal) <= 0.1
    assert world.bumps == 0
    start = building.rooms["lab"].waypoint.point
    assert any(p.planar_distance(start) > 1.0 and p.planar_distance(goal) > 1.0 for p in trail)
    assert seconds > 1.0


def test_a_blocked_navigation_gives_up_in_the_room_it_started_from(building, drive):
    world, run = navigate(building, "kitchen", "corridor", block_probability=1.0)
    step, _, _ = drive(world, run)
    assert step.outcome is Outcome.FAILED
    assert step.reason == "path blocked by an obstacle"
    assert world.robot_room == "kitchen"


def test_a_navigation_without_passage_to_the_goal_is_refused(building):
    outside = building.rooms["lab"].waypoint.point
    world = World(building, start_room="kitchen")
    world.pose = Pose2D(20.0, 20.0)
    assert (
        navigation_run(building, world.pose, outside, world.limits, random.Random(0), 0.0)
        == "no path to the goal through open passages"
    )


def test_a_base_that_cannot_get_closer_is_stuck(building, drive):
    world = World(building, start_room="kitchen")
    office = building.rooms["office"].waypoint.point
    run = DriveRun(building.route(world.pose.point, office, through_doors=True), world.limits)
    step, _, _ = drive(world, run)
    assert step.outcome is Outcome.FAILED
    assert step.reason.startswith("robot stuck")
    assert world.robot_room == "kitchen"


@pytest.mark.parametrize("start, beyond", [("kitchen", "office"), ("office", "kitchen")])
def test_passing_the_open_door_ends_in_the_room_behind_it(building, start, beyond, drive):
    world = World(building, start_room=start)
    world.doors["office_door"].angle = OPEN_ANGLE
    run = door_pass_run(building, world.pose, "office_door", True, world.limits, random.Random(0), 0.0)
    step, _, _ = drive(world, run)
    assert step.outcome is Outcome.SUCCEEDED
    assert world.robot_room == beyond


def test_passing_a_door_can_be_refused_before_moving(building):
    kitchen, lab = World(building, start_room="kitchen"), World(building, start_room="lab")
    arguments = (building.rooms["kitchen"].waypoint, "office_door")
    assert door_pass_run(building, *arguments, False, kitchen.limits, random.Random(0), 0.0) == "door closed"
    assert (
        door_pass_run(building, lab.pose, "office_door", True, lab.limits, random.Random(0), 0.0)
        == "not at the door"
    )
    assert (
        door_pass_run(building, kitchen.pose, "lab_corridor", True, kitchen.limits, random.Random(0), 0.0)
        == "unknown door 'lab_corridor'"
    )


def test_a_collision_with_the_door_frame_stops_the_base_before_the_door(building, drive):
    world = World(building, start_room="kitchen")
    world.doors["office_door"].angle = OPEN_ANGLE
    run = door_pass_run(building, world.pose, "office_door", True, world.limits, random.Random(0), 1.0)
    step, _, _ = drive(world, run)
    assert (step.outcome, step.reason) == (Outcome.FAILED, "collision with the door frame")
    assert world.robot_room == "kitchen"
