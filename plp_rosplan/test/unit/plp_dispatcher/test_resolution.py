"""Where each execution parameter's value comes from: the message store, glue constants, output keys."""

from __future__ import annotations

from pathlib import Path

from geometry_msgs.msg import Pose

from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.plp_dispatcher.resolution import output_keys, resolve

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "dispatch"


class Store(dict):
    def get(self, name, ros_type=None):
        value = super().get(name)
        return value if ros_type is None or getattr(value, "_type", None) == ros_type else None

    def put(self, name, value):
        self[name] = value


def test_an_indexed_parameter_tries_its_index_before_the_planners_object():
    goto = load_library(FIXTURES / "fetch").plps["goto_cup"]
    right, wrong = Pose(), Pose()
    store = Store({"output_cup_pose(cup1)": right, "cup2": wrong})
    wanted = {"cup": "string", "cup_pose": "geometry_msgs/Pose"}
    resolution = resolve(
        goto,
        {"cup": "cup", "cup_pose": "cup_pose"},
        {"cup": "cup1", "cup_pose": "cup2"},
        store,
        lambda p: wanted[p.name],
        lambda p: False,
    )
    assert resolution.problems == ()
    assert {p.name: v for p, v in resolution.values.items()} == {"cup": "cup1", "cup_pose": right}
    assert resolution.sources["cup_pose"] == "message store 'output_cup_pose(cup1)'"


def test_an_object_name_maps_to_a_stored_message():
    goto = load_library(FIXTURES / "fetch").plps["goto_cup"]
    pose = Pose()
    store = Store({"cup1": pose})
    resolution = resolve(
        goto,
        {"cup": "cup", "cup_pose": "cup_pose"},
        {"cup": "cup1"},
        store,
        lambda p: "geometry_msgs/Pose",
        lambda p: False,
    )
    assert resolution.problems == ()
    assert all(v is pose for v in resolution.values.values())


def test_a_glue_constant_sets_a_parameter_nothing_else_gives():
    goto = load_library(FIXTURES / "fetch").plps["goto_cup"]
    resolution = resolve(goto, {}, {}, Store(), lambda p: "string", lambda p: True)
    assert resolution.problems == () and resolution.values == {}
    assert set(resolution.sources.values()) == {"glue trigger constant"}


def test_output_keys():
    library = load_library(FIXTURES / "fetch")
    pose = library.plps["locate_cup"].parameter("cup_pose")
    grasped = library.plps["grasp_cup"].parameter("grasped")
    assert output_keys(pose, ("cup1",)) == ["output_cup_pose(cup1)", "cup1"]
    assert output_keys(grasped, ()) == ["output_grasped"]
