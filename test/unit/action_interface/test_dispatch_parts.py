"""The pure parts of a dispatcher: parameter resolution, undoing effects, goals on their way."""

from __future__ import annotations

from pathlib import Path

from geometry_msgs.msg import Pose

from plp_rosplan.action_interface.resolution import output_keys, resolve
from plp_rosplan.plp.library_loader import load_library

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "dispatch"


# ---------------------------------------------------------------- resolution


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


# ---------------------------------------------------------------- undo


def test_undo_restores_world_facts_but_not_a_consumed_observation():
    from plp_rosplan.action_interface.kb_writes import undo
    from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE, fact
    from plp_rosplan.planning.action_effects import FactUpdate

    at_start = [
        FactUpdate(REMOVE_KNOWLEDGE, fact("kv_cup_pose", ("cup", "cup1"))),
        FactUpdate(REMOVE_KNOWLEDGE, fact("idle_grasp", ())),
        FactUpdate(ADD_KNOWLEDGE, fact("arm_busy", ())),
    ]
    assert [(kind, update.attribute_name) for kind, update in undo(at_start)] == [
        (REMOVE_KNOWLEDGE, "arm_busy"),
        (ADD_KNOWLEDGE, "idle_grasp"),
    ]


# ---------------------------------------------------------------- goals on their way


def test_a_cancel_that_overtakes_its_goal_withdraws_it():
    from plp_rosplan.action_interface.goal_gate import GoalGate

    gate, sent, cancelled = GoalGate(), [], []
    gate.hand_over("/move_base", 1)
    gate.cancel("/move_base", lambda: cancelled.append(1))  # the goal's thread still waits
    assert gate.send("/move_base", 1, lambda: sent.append(1)) is False
    assert (sent, cancelled) == ([], [])


def test_a_cancel_after_the_send_cancels_the_sent_goal():
    from plp_rosplan.action_interface.goal_gate import GoalGate

    gate, sent, cancelled = GoalGate(), [], []
    gate.hand_over("/move_base", 1)
    assert gate.send("/move_base", 1, lambda: sent.append(1)) is True
    gate.cancel("/move_base", lambda: cancelled.append(1))
    assert (sent, cancelled) == ([1], [1])


def test_a_goal_replaced_while_waiting_is_not_sent():
    from plp_rosplan.action_interface.goal_gate import GoalGate

    gate, sent = GoalGate(), []
    gate.hand_over("/move_base", 1)
    gate.hand_over("/move_base", 2)
    assert gate.send("/move_base", 1, lambda: sent.append(1)) is False
    assert gate.send("/move_base", 2, lambda: sent.append(2)) is True
    assert sent == [2]
