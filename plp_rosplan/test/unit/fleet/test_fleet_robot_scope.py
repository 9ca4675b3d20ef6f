"""Robot namespaces in glue files: templates, the namespace attribute, their checks, one robot's glue."""

import shutil
from pathlib import Path

import pytest

from plp_rosplan.cli import run
from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.plp.robot_scope import for_robot, is_templated, robot_parameter, template_names

FLEET = Path(__file__).resolve().parents[3] / "plps_fleet"


@pytest.fixture
def library_copy(tmp_path: Path) -> Path:
    copy = tmp_path / "plps"
    shutil.copytree(FLEET, copy)
    return copy


def test_the_fleet_library_validates_without_errors(capsys):
    assert run(["validate", str(FLEET)]) == 0
    assert ": error: " not in capsys.readouterr().out


def test_robot_parameter_is_the_execution_parameter_of_type_robot():
    library = load_library(FLEET)
    assert {name: robot_parameter(plp).name for name, plp in library.plps.items()} == {
        "grasp_cup": "robot",
        "navigate": "robot",
        "observe_cup": "robot",
        "place_cup": "robot",
    }
    assert robot_parameter(load_library(FLEET.parent / "plps").plps["navigate"]) is None


def test_namespace_attribute_prefixes_every_channel_and_templates_are_filled():
    library = load_library(FLEET)
    navigate = for_robot(library.glue_for("navigate"), "robot2")
    assert {c.name for c in navigate.channels()} == {
        "/robot2/move_base",
        "/robot2/odom",
        "/robot2/move_base/result",
    }
    grasp = for_robot(library.glue_for("grasp_cup"), "robot1")
    assert {c.name for c in grasp.channels()} == {"/robot1/arm/grasp_cup", "/robot1/gripper/object_detected"}
    assert not is_templated(grasp) and is_templated(library.glue_for("grasp_cup"))
    assert (
        grasp.trigger_channels(library.plps["grasp_cup"])[0].line
        == library.glue_for("grasp_cup").channels()[0].line
    )


def test_template_names():
    assert template_names("/${robot}/arm/${ side }") == ["robot", "side"]
    assert template_names("/move_base") == []


def test_validate_reports_a_template_naming_an_unknown_parameter_with_file_and_line(library_copy, capsys):
    glue = library_copy / "grasp_cup_glue.xml"
    text = glue.read_text()
    glue.write_text(text.replace('name="/${robot}/arm/grasp_cup"', 'name="/${robto}/arm/grasp_cup"', 1))
    line = next(n for n, t in enumerate(glue.read_text().splitlines(), 1) if "${robto}" in t)
    assert run(["validate", str(library_copy)]) == 1
    out = capsys.readouterr().out.splitlines()
    assert (
        f'{glue}:{line}: error: ROS_service name "/${{robto}}/arm/grasp_cup" names ${{robto}}, which is '
        "not a parameter of grasp_cup (its execution parameters: robot, cup, room, cup_pose); "
        "templates name the robot parameter"
    ) in out


def test_validate_refuses_a_template_on_a_parameter_that_is_not_the_robot(library_copy, capsys):
    glue = library_copy / "navigate_glue.xml"
    glue.write_text(glue.read_text().replace('namespace="/${robot}"', 'namespace="/${origin}"', 1))
    assert run(["validate", str(library_copy)]) == 1
    out = capsys.readouterr().out
    assert (
        f'{glue}:4: error: namespace "/${{origin}}" names ${{origin}}, '
        "which is not navigate's robot parameter" in out
    )


def test_validate_refuses_a_stray_dollar(library_copy, capsys):
    glue = library_copy / "place_cup_glue.xml"
    glue.write_text(glue.read_text().replace('namespace="/${robot}"', 'namespace="/$robot"', 1))
    assert run(["validate", str(library_copy)]) == 1
    assert 'has a "$" outside a template: write ${parameter}' in capsys.readouterr().out


def test_the_namespace_is_the_source_of_the_robot_parameter(library_copy, capsys):
    assert run(["validate", str(FLEET)]) == 0
    assert "'robot'" not in capsys.readouterr().out
    glue = library_copy / "navigate_glue.xml"
    glue.write_text(glue.read_text().replace(' namespace="/${robot}"', "", 1))
    assert run(["validate", str(library_copy)]) == 0
    assert (
        f"{glue}:4: warning: execution parameter 'robot' of navigate (line 9) has no source: no "
        "parameter_location sends it and no trigger field_value reads it; if only the planner needs it, "
        'add <planning_only><param name="robot"/></planning_only>'
    ) in capsys.readouterr().out.splitlines()
