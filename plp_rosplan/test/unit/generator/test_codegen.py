"""plp generate: short, valid, TODO-free dispatchers and a launch file; all errors with file:line."""

from __future__ import annotations

import py_compile
import shutil
import xml.etree.ElementTree as ElementTree
from dataclasses import replace
from pathlib import Path

from plp_rosplan import cli
from plp_rosplan.compiler.compilation import compile_library
from plp_rosplan.compiler.mapping import mappings
from plp_rosplan.compiler.options import CompileOptions, Mode
from plp_rosplan.generator.codegen import GenerateOptions, check_dispatcher, generate
from plp_rosplan.generator.templates import TEMPLATE_DIR
from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.plp_dispatcher.configure import beside

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "dispatch"
REFERENCE = FIXTURES.parent / "reference" / "plp-examples"  # the 2017 examples, unchanged


def test_one_short_valid_dispatcher_per_plp_and_a_launch_file(tmp_path):
    generated = generate(FIXTURES / "fetch", tmp_path)
    assert generated.ok, generated.diagnostics
    scripts = sorted(p.name for p in tmp_path.glob("*.py"))
    assert scripts == [
        "plp_goto_cup_dispatcher.py",
        "plp_grasp_cup_dispatcher.py",
        "plp_locate_cup_dispatcher.py",
    ]
    for script in tmp_path.glob("*.py"):
        text = script.read_text()
        py_compile.compile(str(script), doraise=True)
        assert "TODO" not in text
        assert len(text.splitlines()) <= 30
        assert max(len(line) for line in text.splitlines()) <= 100
        assert script.stat().st_mode & 0o111
    text = (tmp_path / "plp_goto_cup_dispatcher.py").read_text()
    assert 'action="goto_cup"' in text and 'plp="goto_cup"' in text and 'mode="nfo"' in text
    assert "Dispatched action: (goto_cup ?cup)" in text
    assert "ROS_action /toy/move_base (MoveBaseAction) with cup, cup_pose(cup)" in text


def test_the_generated_paths_resolve_to_the_plp_folder(tmp_path):
    generate(FIXTURES / "fetch", tmp_path / "out")
    text = (tmp_path / "out" / "plp_locate_cup_dispatcher.py").read_text()
    written = text.split('plp_dir="')[1].split('"')[0]
    assert written == "$(find plp_rosplan)/test/fixtures/dispatch/fetch"
    script = str(tmp_path / "elsewhere" / "plp_locate_cup_dispatcher.py")
    assert Path(beside(script, written)) == (FIXTURES / "fetch").resolve()


def test_the_templates_hold_no_todo():
    for template in TEMPLATE_DIR.glob("*.j2"):
        assert "TODO" not in template.read_text(), template


def test_a_todo_in_the_users_own_folder_name_is_only_a_name(tmp_path):
    library = tmp_path / "TODO" / "plps"
    shutil.copytree(FIXTURES / "fetch", library)
    generated = generate(library, tmp_path / "out")
    assert generated.ok, generated.diagnostics
    assert "/TODO/plps" in (tmp_path / "out" / "plp_locate_cup_dispatcher.py").read_text()


def test_outside_a_package_the_paths_are_relative_to_the_generated_files(tmp_path):
    shutil.copytree(FIXTURES / "fetch", tmp_path / "plps")
    generate(tmp_path / "plps", tmp_path / "out")
    text = (tmp_path / "out" / "plp_locate_cup_dispatcher.py").read_text()
    assert 'plp_dir="../plps"' in text
    launch = (tmp_path / "out" / "dispatchers.launch").read_text()
    assert 'args="$(dirname)/../plps"' in launch


def test_the_launch_file_starts_every_dispatcher_with_rosplan_defaults(tmp_path):
    generate(FIXTURES / "fetch", tmp_path)
    root = ElementTree.parse(tmp_path / "dispatchers.launch").getroot()
    arguments = {a.get("name"): a.get("default") for a in root.findall("arg")}
    assert arguments["knowledge_base"] == "rosplan_knowledge_base"
    assert arguments["action_dispatch_topic"] == "/rosplan_plan_dispatcher/action_dispatch"
    assert arguments["action_feedback_topic"] == "/rosplan_plan_dispatcher/action_feedback"
    assert arguments["replan_service"] == "/rosplan_plan_supervisor/request_replan"
    assert arguments["monitor"] == "false"
    assert arguments["one_process"] == "true"
    nodes = {n.get("name"): n for n in root.findall("node")}
    assert set(nodes) == {
        "plp_dispatchers",
        "plp_goto_cup_dispatcher",
        "plp_grasp_cup_dispatcher",
        "plp_locate_cup_dispatcher",
        "plp_load_tables",
        "plp_monitor",
    }
    host = nodes["plp_dispatchers"]
    assert (host.get("pkg"), host.get("type")) == ("plp_rosplan", "plp_dispatchers")
    assert host.get("args").split() == [
        f"$(dirname)/plp_{name}_dispatcher.py" for name in ("goto_cup", "grasp_cup", "locate_cup")
    ]
    assert host.get("if") == "$(eval arg('one_process') and arg('robot') == '')"
    assert {p.get("name"): p.get("value") for p in host.findall("param")}["tick_rate"] == "$(arg tick_rate)"
    locate = nodes["plp_locate_cup_dispatcher"]
    assert (locate.get("pkg"), locate.get("type")) == ("plp_rosplan", "plp_dispatcher")
    assert locate.get("args") == "$(dirname)/plp_locate_cup_dispatcher.py"
    assert locate.get("if") == "$(eval not arg('one_process') and arg('robot') == '')"
    assert {p.get("name"): p.get("value") for p in locate.findall("param")}[
        "knowledge_base"
    ] == "$(arg knowledge_base)"
    monitor = nodes["plp_monitor"]
    assert monitor.get("if") == "$(arg monitor)"
    assert monitor.get("args") == "$(find plp_rosplan)/test/fixtures/dispatch/fetch"
    assert {p.get("name") for p in monitor.findall("param")} == {
        "log",
        "report_topic",
        "action_dispatch_topic",
        "action_feedback_topic",
    }


def test_every_error_is_reported_at_once_with_file_and_line_and_nothing_is_written(tmp_path):
    generated = generate(FIXTURES / "broken", tmp_path / "out")
    assert not generated.ok and generated.files == ()
    glue = str(FIXTURES / "broken" / "carry_box_glue.xml")
    errors = [(d.file, d.line, d.message) for d in generated.diagnostics if d.is_error]
    assert [(f, line) for f, line, _ in errors] == [(glue, 12), (glue, 17), (glue, 19)]
    assert "std_msgs/String has no field 'speed'; its fields: data" in errors[0][2]
    assert "has no type NoSuchType" in errors[1][2]
    assert "which the dispatcher does not call" in errors[2][2]
    assert not (tmp_path / "out").exists()


def test_a_parameter_with_no_way_to_be_set_is_an_error():
    library = load_library(FIXTURES / "fetch")
    mapping = mappings(compile_library(library))["grasp_cup"]
    unmapped = replace(mapping, parameters=())  # as if the action did not pass the cup
    diagnostics = check_dispatcher(
        library.plps["grasp_cup"], library.glue_for("grasp_cup"), unmapped, library, allow_missing_types=False
    )
    [error] = diagnostics
    assert error.line == 6 and error.file.endswith("grasp_cup_glue.xml")
    assert "'cup' has no way to be set" in error.message


def test_an_output_of_another_plp_is_a_way_to_set_a_parameter():
    library = load_library(FIXTURES / "fetch")
    mapping = mappings(compile_library(library))["goto_cup"]
    without_pose = replace(
        mapping, parameters=tuple(p for p in mapping.parameters if p.plp_name != "cup_pose")
    )
    assert (
        check_dispatcher(
            library.plps["goto_cup"],
            library.glue_for("goto_cup"),
            without_pose,
            library,
            allow_missing_types=False,
        )
        == []
    )


def test_reference_examples_name_the_missing_message_type(tmp_path):
    generated = generate(REFERENCE, tmp_path)
    errors = [d for d in generated.diagnostics if d.is_error]
    assert errors and not generated.files
    assert any(
        d.file.endswith("observe_gateway_glue.xml") and d.line == 24 and "service_robot_msgs" in d.message
        for d in errors
    )


def test_reference_examples_generate_with_allow_missing_types(tmp_path):
    generated = generate(REFERENCE, tmp_path, GenerateOptions(allow_missing_types=True))
    assert generated.ok
    assert any("generated anyway" in d.message for d in generated.diagnostics)
    for name in ("observe_gateway", "walk_through_gateway"):
        py_compile.compile(str(tmp_path / f"plp_{name}_dispatcher.py"), doraise=True)


def test_a_catkin_package(tmp_path):
    generated = generate(FIXTURES / "fetch", tmp_path, GenerateOptions(package="fetch_dispatchers"))
    assert generated.ok
    package = ElementTree.parse(tmp_path / "package.xml").getroot()
    assert package.findtext("name") == "fetch_dispatchers"
    depends = {d.text for d in package.findall("exec_depend")}
    assert {"plp_rosplan", "move_base_msgs", "geometry_msgs", "diagnostic_msgs"} <= depends
    cmake = (tmp_path / "CMakeLists.txt").read_text()
    assert "project(fetch_dispatchers)" in cmake and "scripts/plp_grasp_cup_dispatcher.py" in cmake
    launch = ElementTree.parse(tmp_path / "launch" / "dispatchers.launch").getroot()
    node = next(n for n in launch.findall("node") if n.get("name") == "plp_grasp_cup_dispatcher")
    assert (node.get("pkg"), node.get("type"), node.get("args")) == (
        "fetch_dispatchers",
        "plp_grasp_cup_dispatcher.py",
        None,
    )
    py_compile.compile(str(tmp_path / "scripts" / "plp_grasp_cup_dispatcher.py"), doraise=True)


def test_po_mode_names_the_assumptions_file(tmp_path):
    options = GenerateOptions(CompileOptions(Mode.PO))
    generate(FIXTURES / "kinds", tmp_path, options)
    text = (tmp_path / "plp_check_door_dispatcher.py").read_text()
    assert 'mode="po"' in text and 'assumptions="assumptions.json"' in text


def test_the_plp_command_prints_errors_and_exits_1(tmp_path, capsys):
    assert cli.run(["generate", str(FIXTURES / "broken"), "-o", str(tmp_path)]) == 1
    printed = capsys.readouterr().out
    assert "carry_box_glue.xml:12: error:" in printed
    assert printed.strip().endswith("nothing written: 3 error(s)")


def test_the_plp_command_writes_and_exits_0(tmp_path, capsys):
    assert (
        cli.run(
            [
                "generate",
                str(FIXTURES / "kinds"),
                "-o",
                str(tmp_path),
                "--mode",
                "po",
                "--default-timeout",
                "30",
            ]
        )
        == 0
    )
    assert capsys.readouterr().out.startswith("wrote ")
    assert "default_timeout=30.0" in (tmp_path / "plp_spot_person_dispatcher.py").read_text()


def test_the_launch_file_loads_the_tables_the_glues_name(tmp_path):
    places = FIXTURES / "places"
    generate(places, tmp_path)
    root = ElementTree.parse(tmp_path / "dispatchers.launch").getroot()
    arguments = {a.get("name"): a.get("default") for a in root.findall("arg")}
    assert arguments["message_tables"] == "$(find plp_rosplan)/test/fixtures/dispatch/places/places.yaml"
    assert arguments["load_tables"] == "true"
    loader = next(n for n in root.findall("node") if n.get("name") == "plp_load_tables")
    assert loader.get("args") == "load-table --knowledge-base $(arg knowledge_base) $(arg message_tables)"
    generate(FIXTURES / "fetch", tmp_path / "fetch")
    root = ElementTree.parse(tmp_path / "fetch" / "dispatchers.launch").getroot()
    assert {a.get("name"): a.get("default") for a in root.findall("arg")}["load_tables"] == "false"


def test_a_misspelt_action_type_is_one_error_naming_the_actions_of_its_package(tmp_path):
    shutil.copytree(FIXTURES / "places", tmp_path / "plps")
    glue = tmp_path / "plps" / "go_to_place_glue.xml"
    glue.write_text(glue.read_text().replace("move_base_msgs/MoveBaseAction", "move_base_msgs/MoveBaseActon"))
    generated = generate(tmp_path / "plps", tmp_path / "out")
    assert [d.message for d in generated.diagnostics] == [
        "ROS_action /move_base: move_base_msgs.msg has no action type MoveBaseActon (its actions: "
        "MoveBaseAction); did you mean MoveBaseAction? (--allow-missing-types generates anyway)"
    ]
