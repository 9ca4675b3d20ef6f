"""The pure parts of a dispatcher: message introspection, wiring, parameter resolution."""

from __future__ import annotations

from pathlib import Path

import pytest
from geometry_msgs.msg import Pose, PoseStamped
from sensor_msgs.msg import LaserScan

from plp_rosplan.action_interface.message_types import (
    MessageTypeError,
    channel_types,
    convert_value,
    field_type,
)
from plp_rosplan.action_interface.resolution import output_keys, resolve
from plp_rosplan.action_interface.wiring import wire
from plp_rosplan.plp.expressions import parse_field_path
from plp_rosplan.plp.glue import ChannelKind, MessagePart
from plp_rosplan.plp.library_loader import load_library

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "dispatch"


def path(text: str):
    return parse_field_path(text)


# ---------------------------------------------------------------- messages


def test_field_types_come_from_the_generated_classes():
    assert field_type(PoseStamped, path("pose.position.x")) == "float64"
    assert field_type(PoseStamped, path("header")) == "std_msgs/Header"
    assert field_type(PoseStamped, path("header.frame_id")) == "string"
    assert field_type(LaserScan, path("ranges")) == "float32[]"
    assert field_type(LaserScan, path("ranges[0]")) == "float32"


def test_a_missing_field_names_the_fields_there_are():
    with pytest.raises(
        MessageTypeError,
        match=r"geometry_msgs/Pose has no field 'postion' "
        r"\(in 'pose'\); its fields: position, orientation",
    ):
        field_type(PoseStamped, path("pose.postion.x"))
    with pytest.raises(MessageTypeError, match=r"'pose\.position\.x' is a float64: it has no field"):
        field_type(PoseStamped, path("pose.position.x.y"))
    with pytest.raises(MessageTypeError, match="not an array"):
        field_type(PoseStamped, path("pose[0]"))


def test_values_are_converted_to_the_field_type():
    assert convert_value("3", "float64") == 3.0
    assert convert_value("3", "int32") == 3
    assert convert_value("TRUE", "bool") is True
    assert convert_value("door1", "string") == "door1"
    pose = Pose()
    assert convert_value(pose, "geometry_msgs/Pose") is pose
    with pytest.raises(ValueError, match="a float64 field cannot hold the text 'kitchen'"):
        convert_value("kitchen", "float64")
    with pytest.raises(
        ValueError, match="a geometry_msgs/Point field cannot hold a geometry_msgs/Pose message"
    ):
        convert_value(pose, "geometry_msgs/Point")


def test_channel_types_of_a_topic_a_service_and_an_action():
    library = load_library(FIXTURES / "fetch")
    glue = library.glue_for("goto_cup")
    [action] = glue.channels()
    types = channel_types(glue, action)
    assert types.handle.__name__ == "MoveBaseAction"
    assert types.new(MessagePart.GOAL).target_pose.header.frame_id == ""
    grasp = library.glue_for("grasp_cup")
    service = channel_types(grasp, grasp.channels()[0])
    assert service.part_class(MessagePart.RESPONSE).__name__ == "AddDiagnosticsResponse"
    with pytest.raises(MessageTypeError, match="has no goal"):
        service.part_class(MessagePart.GOAL)


# ---------------------------------------------------------------- wiring


def test_legacy_glue_triggers_on_the_execution_parameters_topic():
    library = load_library(FIXTURES.parent / "reference" / "plp-examples")
    wiring = wire(library.plps["observe_gateway"], library.glue_for("observe_gateway"))
    [trigger] = wiring.triggers
    assert (trigger.channel.name, trigger.part) == ("/observe_gateway_cmd", MessagePart.MESSAGE)
    assert [str(w.parameter.ref) for w in trigger.writings] == ["areaA", "areaB", "gateway"]
    assert {str(r.parameter.ref) for r in wiring.readings} == {
        "rgb_image",
        "odometry",
        "arm_controller",
        "gateway_location(gateway)",
    }
    assert not wiring.cancels_action


def test_an_explicit_trigger_and_stop():
    library = load_library(FIXTURES / "kinds")
    wiring = wire(library.plps["hold_position"], library.glue_for("hold_position"))
    [trigger] = wiring.triggers
    assert (trigger.channel.kind, trigger.part) == (ChannelKind.SERVICE, MessagePart.REQUEST)
    assert [str(c.path) for c in trigger.constants] == ["data"]
    assert wiring.stop.channel.name == "/hold/start"
    assert [c.name for c in wiring.subscriptions] == ["/hold/drift"]


def test_an_action_trigger_reads_nothing_else_and_is_stopped_by_cancelling():
    library = load_library(FIXTURES / "fetch")
    wiring = wire(library.plps["goto_cup"], library.glue_for("goto_cup"))
    assert wiring.cancels_action and wiring.readings == () and wiring.subscriptions == ()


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


# ---------------------------------------------------------------- termination


def test_a_maintained_condition_that_never_becomes_true_fails_at_its_time_until_true():
    # keep_distance: initially false, time_until_true exp(rate 0.5), 0.99 quantile 9.21 s.
    from plp_rosplan.action_interface.termination import RunMonitor, TimeoutPolicy
    from plp_rosplan.action_interface.values import ParameterValues
    from plp_rosplan.monitor.truth import NoFacts

    plp = load_library(FIXTURES.parent / "plp" / "good").plps["keep_distance"]
    values = ParameterValues(plp)
    values.start_run({plp.parameter("person"): "alice"})
    monitor = RunMonitor.start(plp, values, NoFacts(), 0.0, TimeoutPolicy())
    values.set(plp.parameter("person_distance"), 3.0)  # out of range: not yet established
    assert monitor.check(NoFacts(), 9.1) is None
    verdict = monitor.check(NoFacts(), 9.3)
    assert (verdict.succeeded, verdict.mode) == (False, "maintained_condition")
    assert "did not become true within 9.21 s" in verdict.reason
    assert monitor.deadline >= 121.0  # the failure time exception at 120 s still fits in


def test_once_established_the_time_until_true_no_longer_applies():
    from plp_rosplan.action_interface.termination import RunMonitor, TimeoutPolicy
    from plp_rosplan.action_interface.values import ParameterValues
    from plp_rosplan.monitor.truth import NoFacts

    plp = load_library(FIXTURES.parent / "plp" / "good").plps["keep_distance"]
    values = ParameterValues(plp)
    values.start_run({plp.parameter("person"): "alice"})
    monitor = RunMonitor.start(plp, values, NoFacts(), 0.0, TimeoutPolicy())
    values.set(plp.parameter("person_distance"), 1.0)
    assert monitor.check(NoFacts(), 1.0) is None
    assert monitor.check(NoFacts(), 20.0) is None
    values.set(plp.parameter("person_distance"), 6.0)
    assert monitor.check(NoFacts(), 21.0).reason.startswith("failure termination condition")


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
