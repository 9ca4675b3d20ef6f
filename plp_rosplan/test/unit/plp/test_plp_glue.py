"""Glue files: the original format, the extensions, and their errors and warnings."""

import pytest

from plp_rosplan.plp.conditions import ParameterRef
from plp_rosplan.plp.expression_tree import Call, Field, FieldPath, Name, Number, String
from plp_rosplan.plp.glue import Channel, ChannelKind, Glue, MessagePart, PythonImport, TypeName
from plp_rosplan.plp.library_loader import check_glue, load_glue, load_plp
from plp_rosplan.plp.plp_model import ParameterGroup


@pytest.fixture
def navigate(fixtures):
    return load_plp(fixtures / "good" / "navigate.xml")


def test_reference_glue_in_the_original_format(reference):
    folder = reference / "plp-examples"
    plp = load_plp(folder / "observe_gateway.xml")
    glue = load_glue(folder / "observe_gateway_glue.xml", plp)
    assert [i.module for i in glue.imports] == [
        "nav_msgs.msg",
        "service_robot_msgs.msg",
        "sensor_msgs.msg",
        "dynamixel_msgs.msg",
        "geometry_msgs.msg",
    ]
    gateway = glue.location(ParameterRef("gateway"))
    assert gateway.channel == Channel(ChannelKind.TOPIC, "/observe_gateway_cmd", "ObGWcmd")
    assert gateway.field.path == FieldPath(("gateway",))
    assert gateway.field.field_type == "String"
    assert gateway.part(ParameterGroup.EXECUTION) is MessagePart.MESSAGE
    located = glue.location(ParameterRef("gateway_location", ("gateway",)))
    assert located.channel.name == "/observe_gateway_res" and located.field is None
    assert glue.resolve_type(gateway.channel) == TypeName("service_robot_msgs.msg", "ObGWcmd")
    assert glue.trigger_channels(plp) == (gateway.channel,)
    walk_plp = load_plp(folder / "walk_through_gateway.xml")
    walk = load_glue(folder / "walk_through_gateway_glue.xml", walk_plp)
    result = walk.location(ParameterRef("result")).channel
    assert walk.resolve_type(result) == TypeName("std_msgs.msg", "String")


def test_actionlib_trigger_field_paths_bindings_and_stop(fixtures, navigate):
    glue = load_glue(fixtures / "good" / "navigate_glue.xml", navigate)
    action = Channel(ChannelKind.ACTION, "/navigate", "service_robot_msgs/NavigateAction")
    assert glue.trigger.channel == action
    assert glue.trigger.field_values[0].path == FieldPath(("speed_limit",))
    assert glue.trigger.field_values[0].value == Number(0.5)
    assert glue.trigger_channels(navigate) == (action,)
    assert glue.stop.channel == action and glue.stop.field_values == ()
    origin = glue.location(ParameterRef("origin"))
    assert origin.part(ParameterGroup.EXECUTION) is MessagePart.GOAL
    feedback = glue.location(ParameterRef("nav_feedback"))
    assert feedback.part(ParameterGroup.INPUT) is MessagePart.FEEDBACK
    result = glue.location(ParameterRef("nav_result"))
    assert result.part(ParameterGroup.OUTPUT) is MessagePart.RESULT
    assert result.field.path == FieldPath(("outcome", "text"))
    assert glue.binding("distance_to_wall").expression == Call("min", (Field(Name("laser_scan"), "ranges"),))
    assert glue.resolve_type(action) == TypeName("service_robot_msgs.msg", "NavigateAction")


def test_service_trigger_is_the_channel_of_the_execution_parameters(fixtures):
    plp = load_plp(fixtures / "good" / "keep_distance.xml")
    glue = load_glue(fixtures / "good" / "keep_distance_glue.xml", plp)
    start = Channel(ChannelKind.SERVICE, "/follow/start", "service_robot_msgs/Follow")
    assert glue.trigger is None and glue.trigger_channels(plp) == (start,)
    assert glue.location(ParameterRef("person")).part(ParameterGroup.EXECUTION) is MessagePart.REQUEST
    assert glue.resolve_type(start) == TypeName("service_robot_msgs.srv", "Follow")
    assert glue.stop.channel.kind is ChannelKind.SERVICE
    distance = glue.location(ParameterRef("person_distance"))
    assert distance.field.path == FieldPath(("pose", "position", "x"))


def test_output_in_a_service_response(fixtures):
    plp = load_plp(fixtures / "good" / "plan_path.xml")
    glue = load_glue(fixtures / "good" / "plan_path_glue.xml", plp)
    path = glue.location(ParameterRef("path", ("goal_area",)))
    assert path.part(ParameterGroup.OUTPUT) is MessagePart.RESPONSE


def test_type_resolution_rules():
    glue = Glue(imports=(PythonImport("nav_msgs.msg", ("Odometry",)),))
    topic = lambda name: Channel(ChannelKind.TOPIC, "/t", name)  # noqa: E731
    assert glue.resolve_type(topic("Odometry")) == TypeName("nav_msgs.msg", "Odometry")
    assert glue.resolve_type(topic("geometry_msgs/Pose")) == TypeName("geometry_msgs.msg", "Pose")
    assert glue.resolve_type(topic("geometry_msgs.msg.Pose")) == TypeName("geometry_msgs.msg", "Pose")
    assert glue.resolve_type(topic("Float64")) == TypeName("std_msgs.msg", "Float64")
    assert glue.resolve_type(topic("Pose")) is None
    assert glue.resolve_type(Channel(ChannelKind.SERVICE, "/s", "String")) is None


GLUE_ERRORS = [
    ("glue_unknown_parameter.xml", "parameter_location for 'speed', which is not a parameter of navigate"),
    (
        "glue_wrong_fields.xml",
        "parameter_location for 'laser_scan(origin)', but navigate declares "
        "'laser_scan' (line 11); the fields must match",
    ),
    ("glue_unknown_variable.xml", "variable_binding for 'speed', which is declared nowhere in navigate"),
    (
        "glue_wrong_part.xml",
        "'nav_result' (output_parameters) is read from the module, so it "
        "belongs in the result or feedback of /navigate, not in the goal",
    ),
    ("glue_duplicate_location.xml", "a second parameter_location for 'origin' (the first is at line 4)"),
    ("glue_bad_field_path.xml", 'field_name "ranges..min" is not a field path'),
    ("glue_two_triggers.xml", "a second <trigger> (the first is at line 16)"),
]


@pytest.mark.parametrize("name, message", GLUE_ERRORS)
def test_each_broken_glue_gives_one_precise_error(fixtures, navigate, line_of_marker, name, message):
    path = fixtures / "broken" / name
    glue, diagnostics = check_glue(path, navigate)
    errors = [d for d in diagnostics if d.is_error]
    assert glue is None and len(errors) == 1, [str(d) for d in diagnostics]
    assert errors[0].line == line_of_marker(path, "DEFECT")
    assert message in errors[0].message


def test_glue_warnings(fixtures, navigate, line_of_marker):
    path = fixtures / "broken" / "glue_warnings.xml"
    glue, diagnostics = check_glue(path, navigate)
    assert glue is not None
    assert [(d.line, d.message) for d in diagnostics] == [
        (
            line_of_marker(path, "UNIMPORTED"),
            "type 'LaserScan' of /scan is not imported: add <import from=\"package.msg\">"
            "<python_class>LaserScan</python_class></import> or write it as package/Type",
        ),
        (
            line_of_marker(path, "UNDECLARED"),
            "binding of 'distance_to_wall' uses 'scan', which navigate does not declare",
        ),
    ]
    unmapped = fixtures / "broken" / "glue_unmapped.xml"
    diagnostics = check_glue(unmapped, navigate)[1]
    assert [(d.line, d.message) for d in diagnostics] == [
        (
            line_of_marker(unmapped, "UNMAPPED"),
            "execution parameter 'origin' of navigate (line 7) has no source: no parameter_location "
            "sends it and no trigger field_value reads it; if only the planner needs it, add "
            '<planning_only><param name="origin"/></planning_only>',
        )
    ]


def test_check_imports_reports_types_that_do_not_import(fixtures, navigate, line_of_marker):
    path = fixtures / "broken" / "glue_imports.xml"
    assert check_glue(path, navigate)[1] == []
    diagnostics = check_glue(path, navigate, check_imports=True)[1]
    assert [(d.line, d.message) for d in diagnostics] == [
        (
            line_of_marker(path, "NOT-IMPORTABLE"),
            "cannot import no_such_package_xyz.msg.Thing: ModuleNotFoundError: No module named "
            "'no_such_package_xyz'",
        )
    ]


def test_check_imports_survives_a_module_that_fails_while_importing(tmp_path, monkeypatch):
    package = tmp_path / "exploding_msgs"
    (package / "msg").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "msg" / "__init__.py").write_text("raise RuntimeError('needs a ROS master')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    glue_file = tmp_path / "glue.xml"
    glue_file.write_text(
        '<plps:code_generator_glue xmlns:plps="PLP-schemas"><parameter_location>'
        '<param name="x"/><ROS_topic name="/x" message_type="exploding_msgs/Boom"/>'
        "</parameter_location></plps:code_generator_glue>"
    )
    diagnostics = check_glue(glue_file, check_imports=True)[1]
    assert [d.message for d in diagnostics] == [
        "cannot import exploding_msgs.msg.Boom: RuntimeError: needs a ROS master"
    ]


def test_glue_expressions_keep_quoted_strings(tmp_path):
    glue_file = tmp_path / "glue.xml"
    glue_file.write_text(
        '<plps:code_generator_glue xmlns:plps="PLP-schemas"><stop>'
        '<ROS_topic name="/cmd" message_type="String">'
        '<field_value field_name="data" value="\'stop\'"/></ROS_topic>'
        "</stop></plps:code_generator_glue>"
    )
    glue = load_glue(glue_file)
    assert glue.stop.field_values[0].value == String("stop")
