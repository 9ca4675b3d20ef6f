import random

import pytest

from plp_rosplan.mock.arm import SETTLING_TILT, Arm, CupLeveller
from plp_rosplan.mock.geometry import Point
from plp_rosplan.mock.world import FLOOR, GRIPPER, World

CUP = Point(2.2, 5.7, 0.9)
BUTTON = Point(2.95, 5.2, 1.1)


@pytest.fixture
def kitchen(building):
    return World(building, start_room="kitchen")


@pytest.fixture
def arm(kitchen, arm_hardware):
    return Arm(arm_hardware(kitchen), random.Random(3))


def cup_support(world: World) -> str:
    return world.object_states()[0].support


def test_a_grasp_at_the_observed_pose_holds_the_cup(kitchen, arm):
    result = arm.grasp(kitchen.pose, False, Point(2.21, 5.69, 0.9), slip_probability=0.0)
    assert result.success and result.message == "holding coffee_cup"
    assert cup_support(kitchen) == GRIPPER
    assert 1.6 <= arm.hardware.waited <= 2.0


def test_a_slipping_grasp_leaves_the_cup_on_the_floor_within_reach(kitchen, arm):
    result = arm.grasp(kitchen.pose, False, CUP, slip_probability=1.0)
    assert not result.success and "slipped" in result.message
    cup = kitchen.object_states()[0]
    assert (cup.support, cup.position.z) == (FLOOR, 0.0)
    assert kitchen.within_reach(cup.position)
    assert arm.grasp(kitchen.pose, False, cup.position, slip_probability=0.0).success


def test_a_grasp_at_a_stale_pose_closes_on_air(kitchen, arm):
    kitchen.objects["coffee_cup"].position = Point(1.0, 5.7, 0.9)
    result = arm.grasp(kitchen.pose, False, CUP, slip_probability=0.0)
    assert (result.success, result.message) == (False, "no cup at the given pose: gripper closed empty")
    assert kitchen.held is None


def test_a_grasp_is_refused_out_of_reach_or_with_a_full_gripper(building, arm):
    far = building.rooms["corridor"].waypoint
    assert arm.grasp(far, False, CUP, 0.0).message == "cup pose out of reach"
    assert arm.grasp(far, True, CUP, 0.0).message == "gripper already holds an object"
    assert arm.hardware.waited == 0.0


def test_pressing_reports_a_push_but_only_a_push_on_the_button_opens_the_door(kitchen, arm):
    assert arm.press(kitchen.pose, BUTTON, miss_probability=1.0).success
    kitchen.step(1.5)
    assert not kitchen.door_is_open("office_door")
    assert arm.press(kitchen.pose, BUTTON, miss_probability=0.0).success
    kitchen.step(1.0)
    assert kitchen.door_is_open("office_door")


def test_placing_on_the_desk_in_reach_leaves_the_cup_there(building, kitchen, arm):
    kitchen.close_gripper(CUP)
    kitchen.pose = building.rooms["office"].waypoint
    result = arm.place(kitchen.pose, True, building, "office_desk", failure_probability=0.0)
    assert (result.success, result.message) == (True, "coffee_cup placed on office_desk")
    assert cup_support(kitchen) == "office_desk"


def test_placing_can_fail_keeping_the_cup_in_hand(building, kitchen, arm):
    kitchen.close_gripper(CUP)
    assert arm.place(kitchen.pose, True, building, "office_desk", 0.0).message == "office_desk out of reach"
    assert arm.place(kitchen.pose, True, building, "sofa", 0.0).message == "unknown surface 'sofa'"
    planning_failure = arm.place(kitchen.pose, True, building, "kitchen_counter", 1.0)
    assert planning_failure.message == "no arm motion found to the place pose"
    assert cup_support(kitchen) == GRIPPER
    assert arm.place(kitchen.pose, False, building, "kitchen_counter", 0.0).message == "gripper is empty"


def test_the_leveller_settles_then_keeps_the_tilt_small():
    leveller = CupLeveller(random.Random(1), disturbance_probability=0.0)
    assert leveller.tilt(0.0, 0.0) == SETTLING_TILT  # off: the rest posture, not level, no spill
    leveller.start(0.0)
    assert leveller.tilt(0.0, 0.0) == pytest.approx(SETTLING_TILT)
    assert all(leveller.tilt(t / 10, 4.0) < 0.1 for t in range(10, 100))


def test_a_disturbance_tilts_the_cup_past_spilling_once():
    leveller = CupLeveller(random.Random(1), disturbance_probability=1.0)
    leveller.start(0.0)
    tilts = [leveller.tilt(t / 20, 0.0) for t in range(20, 160)]
    assert max(tilts) > 0.35
    assert 4 <= sum(t > 0.35 for t in tilts) <= 7


def test_a_carry_draws_the_same_chance_however_many_readings_the_one_before_took():
    def second_carry(readings: int) -> tuple[float, float | None]:
        leveller = CupLeveller(random.Random(5), disturbance_probability=0.5, noise=random.Random(6))
        leveller.start(0.0)
        for t in range(readings):
            leveller.tilt(1.0 + t / 10, 0.0)
        leveller.stop()
        assert leveller.tilt(99.0, 0.0) == SETTLING_TILT  # off again: no reading of the carry lingers
        leveller.start(100.0)
        return leveller.level_at, leveller.disturbance_at

    assert second_carry(3) == second_carry(40)
