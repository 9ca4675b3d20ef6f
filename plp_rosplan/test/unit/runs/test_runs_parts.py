"""The ROS-free rules of a run: message introspection, wiring, termination of a maintain PLP."""

from __future__ import annotations

from pathlib import Path

import pytest
from geometry_msgs.msg import Pose, PoseStamped
from sensor_msgs.msg import LaserScan

from plp_rosplan.plp.expressions import parse_field_path
from plp_rosplan.plp.glue import ChannelKind, MessagePart
from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.runs.message_types import (
    MessageTypeError,
    convert_value,
    field_type,
)
from plp_rosplan.runs.termination import RunMonitor, TimeoutPolicy
from plp_rosplan.runs.transports import channel_types
from plp_rosplan.runs.truth import NoFacts
from plp_rosplan.runs.values import ParameterValues
from plp_rosplan.runs.wiring import wire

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


# ---------------------------------------------------------------- termination


def test_a_maintained_condition_that_never_becomes_true_fails_at_its_time_until_true():
    # keep_distance: initially false, time_until_true exp(rate 0.5), 0.99 quantile 9.21 s.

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

    plp = load_library(FIXTURES.parent / "plp" / "good").plps["keep_distance"]
    values = ParameterValues(plp)
    values.start_run({plp.parameter("person"): "alice"})
    monitor = RunMonitor.start(plp, values, NoFacts(), 0.0, TimeoutPolicy())
    values.set(plp.parameter("person_distance"), 1.0)
    assert monitor.check(NoFacts(), 1.0) is None
    assert monitor.check(NoFacts(), 20.0) is None
    values.set(plp.parameter("person_distance"), 6.0)
    assert monitor.check(NoFacts(), 21.0).reason.startswith("failure termination condition")
