import random

from plp_rosplan.mock.geometry import Point, Pose2D
from plp_rosplan.mock.sensing import Candidate, DoorDetector, Localiser, ObjectDetector
from plp_rosplan.mock.world import GRIPPER, OPEN_ANGLE

CUP = Candidate("coffee_cup", Point(2.2, 5.7, 0.9), "kitchen_counter")


def test_the_detector_sees_the_cup_in_the_robot_room_with_small_noise(building):
    detector = ObjectDetector(random.Random(1), miss_probability=0.0)
    seen = detector.look(building, building.rooms["kitchen"].waypoint, [CUP])
    assert seen.name == "coffee_cup"
    assert 0.0 < seen.position.distance(CUP.position) < 0.03


def test_the_detector_does_not_see_through_walls_far_away_or_into_the_gripper(building):
    detector = ObjectDetector(random.Random(1), miss_probability=0.0, max_range=1.0)
    assert detector.look(building, building.rooms["office"].waypoint, [CUP]) is None
    assert detector.look(building, Pose2D(0.5, 3.5), [CUP]) is None
    held = Candidate(CUP.name, CUP.position, GRIPPER)
    assert detector.look(building, building.rooms["kitchen"].waypoint, [held]) is None


def test_the_detector_misses_a_visible_cup_with_its_miss_probability(building):
    robot = building.rooms["kitchen"].waypoint
    always = ObjectDetector(random.Random(1), miss_probability=1.0)
    assert always.look(building, robot, [CUP]) is None
    sometimes = ObjectDetector(random.Random(1), miss_probability=0.3)
    misses = sum(sometimes.look(building, robot, [CUP]) is None for _ in range(2000))
    assert 500 < misses < 700


def test_the_door_detector_reads_a_door_only_from_the_rooms_it_joins(building):
    detector = DoorDetector(random.Random(1), false_negative=0.0)
    kitchen, lab = building.rooms["kitchen"].waypoint, building.rooms["lab"].waypoint
    assert detector.reading(building, kitchen, "office_door", OPEN_ANGLE) is True
    assert detector.reading(building, kitchen, "office_door", 0.0) is False
    assert detector.reading(building, lab, "office_door", OPEN_ANGLE) is None
    assert (
        DoorDetector(random.Random(1), false_negative=1.0).reading(
            building, kitchen, "office_door", OPEN_ANGLE
        )
        is False
    )


def test_the_localiser_gives_no_estimate_until_global_localisation_converged():
    localiser = Localiser(random.Random(1), failure_probability=0.0)
    truth = Pose2D(7.5, 0.75, 1.0)
    assert localiser.estimate(truth, 0.0) is None
    localiser.relocalise(10.0)
    assert localiser.estimate(truth, 10.4) is None
    pose, variance = localiser.estimate(truth, 11.0)
    assert variance < 0.001
    assert pose.point.planar_distance(truth.point) < 0.1


def test_a_failing_localisation_converges_only_after_the_slow_delay():
    localiser = Localiser(random.Random(1), failure_probability=1.0)
    localiser.relocalise(0.0)
    assert not localiser.localised(5.9)
    assert localiser.localised(6.0)


def test_a_localisation_draws_the_same_chance_however_many_estimates_the_one_before_gave():
    def second_convergence(estimates: int) -> float:
        localiser = Localiser(random.Random(3), failure_probability=0.5, noise=random.Random(4))
        localiser.relocalise(0.0)
        for t in range(estimates):
            localiser.estimate(Pose2D(7.5, 0.75, 1.0), 10.0 + t)
        localiser.relocalise(100.0)
        return localiser.converged_at

    assert second_convergence(2) == second_convergence(30)
