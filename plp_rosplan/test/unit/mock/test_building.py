import itertools
import re

import pytest

from plp_rosplan.mock.building import BuildingError, load_building
from plp_rosplan.mock.geometry import Point, Pose2D

SMALL = {
    "rooms": {
        "a": {"min": [0, 0], "max": [2, 2], "waypoint": [1, 1, 0]},
        "b": {"min": [2, 0], "max": [4, 2], "waypoint": [3, 1, 0]},
    },
    "passages": {"ab": {"rooms": ["a", "b"], "from": [2, 0.5], "to": [2, 1.5]}},
}


def test_the_demo_building_has_its_rooms_doors_and_objects(building):
    assert set(building.rooms) == {"lab", "corridor", "kitchen", "office", "hall"}
    assert [d.name for d in building.doors()] == ["office_door"]
    assert building.buttons["office_door_button"].door == "office_door"
    assert building.objects["coffee_cup"].surface == "kitchen_counter"


def test_a_point_on_a_shared_wall_belongs_to_one_room(building):
    assert building.room_at(Point(1.5, 3.0)) == "kitchen"
    assert building.room_at(Point(1.5, 2.99)) == "corridor"
    assert building.room_at(Point(10.0, 1.0)) is None


def test_routes_use_passages_and_avoid_the_door_unless_asked(building):
    kitchen, office = building.rooms["kitchen"].waypoint.point, building.rooms["office"].waypoint.point
    around = building.route(kitchen, office)
    rooms_visited = [building.room_at(p) for p in around]
    assert "hall" in rooms_visited and "corridor" in rooms_visited
    through = building.route(kitchen, office, through_doors=True)
    assert [building.room_at(p) for p in through] == ["kitchen", "office", "office"]


def test_a_route_crosses_each_opening_between_its_side_points(building):
    path = building.route(building.rooms["lab"].waypoint.point, building.rooms["kitchen"].waypoint.point)
    crossings = [building.crossing(a, b, clearance=0.2) for a, b in itertools.pairwise(path)]
    assert [c.name for c in crossings if c is not None] == ["lab_corridor", "kitchen_corridor"]


def test_room_frames_place_a_goal_relative_to_the_room_waypoint(building):
    kitchen = building.rooms["kitchen"].waypoint
    assert building.in_map_frame("kitchen", Pose2D(0, 0, 0)) == kitchen
    ahead = building.in_map_frame("kitchen", Pose2D(1.0, 0, 0))
    assert ahead.x == pytest.approx(kitchen.x, abs=1e-3) and ahead.y == pytest.approx(
        kitchen.y + 1.0, abs=1e-3
    )
    assert building.in_map_frame("map", Pose2D(1, 2, 0)) == Pose2D(1, 2, 0)
    assert building.in_map_frame("basement", Pose2D(0, 0, 0)) is None


def test_a_small_map_loads():
    small = load_building(SMALL)
    assert small.route(Point(1, 1), Point(3, 1)) is not None


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda m: m.pop("rooms"), "'rooms' is missing"),
        (lambda m: m["passages"]["ab"].update(rooms=["a", "c"]), "passages.ab.rooms names unknown room 'c'"),
        (
            lambda m: m["rooms"]["a"].update(waypoint=[5, 5, 0]),
            "rooms.a.waypoint (5.0, 5.0) is outside the room",
        ),
        (lambda m: m["rooms"]["b"].update(min=[2]), "rooms.b.min must be a list of 2 numbers, got [2]"),
        (
            lambda m: m["passages"]["ab"].update(to=[3, 1.5]),
            "passages.ab: from and to must lie on one axis-aligned wall",
        ),
    ],
)
def test_a_bad_map_is_refused_naming_the_entry(change, message):
    broken = {
        "rooms": {k: dict(v) for k, v in SMALL["rooms"].items()},
        "passages": {k: dict(v) for k, v in SMALL["passages"].items()},
    }
    change(broken)
    with pytest.raises(BuildingError, match="^small map: .*" + re.escape(message)):
        load_building(broken, "small map")
