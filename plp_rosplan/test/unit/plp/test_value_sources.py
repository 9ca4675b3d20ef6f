"""Glue values from data: the message store, KB functions and ROS parameters, and planning-only marks."""

from dataclasses import dataclass, field
from typing import Any

import pytest

from plp_rosplan.plp.evaluation import Environment, EvaluationError, evaluate
from plp_rosplan.plp.expressions import parse_expression
from plp_rosplan.plp.library_loader import check_glue, load_plp
from plp_rosplan.plp.value_sources import (
    SourceEnvironment,
    SourceKind,
    describe_use,
    ros_parameter_name,
    source_uses,
)


@dataclass
class FakeLookups:
    messages: dict[str, Any] = field(default_factory=dict)
    parameters: dict[str, Any] = field(default_factory=dict)
    functions: dict[tuple[str, ...], float] = field(default_factory=dict)

    def stored(self, name: str) -> Any | None:
        return self.messages.get(name)

    def ros_parameter(self, name: str) -> Any | None:
        return self.parameters.get(name)

    def kb_function(self, function: str, args: tuple[str, ...]) -> float | None:
        return self.functions.get((function, *args))


@pytest.fixture
def navigate(fixtures):
    return load_plp(fixtures / "good" / "navigate.xml")


def test_a_glue_with_values_from_data_and_a_planning_only_parameter_has_no_warning(fixtures, navigate):
    glue, diagnostics = check_glue(fixtures / "sources" / "navigate_glue.xml", navigate)
    assert [str(d) for d in diagnostics] == []
    assert [t.path.name for t in glue.message_tables] == ["places.yaml"]
    assert glue.message_tables[0].path.parent == fixtures / "sources"
    assert glue.is_planning_only(navigate.parameter("origin").ref)
    kinds = [u.kind for v in glue.trigger.field_values for u in source_uses(v.value, navigate.declared_names)]
    assert kinds == [SourceKind.MESSAGE_STORE, SourceKind.KB_FUNCTION, SourceKind.ROS_PARAMETER]


def test_each_lookup_answers_from_its_source():
    lookups = FakeLookups(
        messages={"wp3": {"x": 2.5}},
        parameters={"/waypoints/wp3/theta": 1.57},
        functions={("y_of", "wp3"): -1.0},
    )
    env = SourceEnvironment.over(Environment({"destination": "wp3"}), lookups, {"destination"})

    def read(text: str) -> Any:
        return evaluate(parse_expression(text), env)

    assert read("stored(destination).x") == 2.5
    assert read("y_of(destination) * 2") == -2.0
    assert read("ros_param('/waypoints/', destination, 'theta')") == 1.57


@pytest.mark.parametrize(
    "text, message",
    [
        ("stored(destination).x", "the message store has nothing under 'wp9'"),
        ("x_of(destination)", "the knowledge base has no value for (x_of wp9)"),
        ("ros_param('/waypoints', destination, 'x')", "ROS parameter /waypoints/wp9/x is not set"),
    ],
)
def test_a_missing_value_names_what_was_looked_up(text, message):
    env = SourceEnvironment.over(Environment({"destination": "wp9"}), FakeLookups(), {"destination"})
    with pytest.raises(EvaluationError, match=message.replace("(", r"\(").replace(")", r"\)")):
        evaluate(parse_expression(text), env)


def test_an_indexed_parameter_of_the_plp_is_not_a_kb_function():
    expr = parse_expression("gateway_location(gateway)")
    assert source_uses(expr, {"gateway", "gateway_location"}) == ()
    env = SourceEnvironment.over(
        Environment({"gateway": "door1", "gateway_location": {"door1": 4}}),
        FakeLookups(),
        {"gateway_location"},
    )
    assert evaluate(expr, env) == 4


def test_lookups_are_described_with_their_objects():
    (use,) = source_uses(parse_expression("ros_param('/waypoints', destination, 'x')"), ())
    assert describe_use(use, {"destination": "wp2"}) == "ROS parameter /waypoints/wp2/x"
    (use,) = source_uses(parse_expression("x_of(destination)"), ())
    assert describe_use(use, {}) == "(x_of <destination>)"
    assert ros_parameter_name(("/a/", "b", "c/")) == "/a/b/c"


def test_planning_only_must_name_an_unsent_execution_parameter(tmp_path, navigate):
    glue_file = tmp_path / "navigate_glue.xml"
    glue_file.write_text(
        '<plps:code_generator_glue xmlns:plps="PLP-schemas">\n'
        '<parameter_location><param name="destination"/>\n'
        '<ROS_topic name="/go" message_type="String"><field_in_message field_name="data"/></ROS_topic>\n'
        "</parameter_location>\n"
        '<planning_only><param name="destination"/><param name="origin"/>\n'
        '<param name="nav_result"/></planning_only>\n'
        "<done_when_sent/>\n"
        "</plps:code_generator_glue>\n"
    )
    diagnostics = check_glue(glue_file, navigate)[1]
    assert [(d.line, d.message) for d in diagnostics] == [
        (
            5,
            "'destination' is marked planning_only, but the glue also sends it to the module; "
            "remove one of the two",
        ),
        (6, "planning_only 'nav_result' is not an execution parameter of navigate"),
    ]
