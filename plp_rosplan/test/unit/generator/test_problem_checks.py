"""plp generate --problem: every object a dispatcher looks a value up for must have it."""

import shutil
from pathlib import Path

from plp_rosplan import cli
from plp_rosplan.generator.codegen import GenerateOptions, generate
from plp_rosplan.generator.problem_checks import parameters_in_file

PLACES = Path(__file__).resolve().parents[2] / "fixtures" / "dispatch" / "places"


def test_objects_missing_from_the_table_and_the_init_are_named_with_the_files(tmp_path):
    generated = generate(PLACES, tmp_path / "out", GenerateOptions(problem_file=str(PLACES / "problem.pddl")))
    assert not generated.ok and generated.files == ()
    assert [str(d) for d in generated.diagnostics] == [
        f"{PLACES}/go_to_place_glue.xml:8: error: object 'wp3' ({PLACES}/problem.pddl:3) has no entry in "
        f"{PLACES}/places.yaml, which field_value 'target_pose.pose.position.x' reads as "
        "stored(destination): add 'wp3:' to the table",
        f"{PLACES}/go_to_place_glue.xml:9: error: object 'wp3' ({PLACES}/problem.pddl:3) has no value of "
        "(y_of wp3) in the problem's :init, which field_value 'target_pose.pose.position.y' reads: "
        "add (= (y_of wp3) VALUE)",
    ]


def test_a_problem_whose_objects_all_resolve_generates(tmp_path):
    problem = tmp_path / "problem.pddl"
    problem.write_text(
        "(define (problem p) (:domain plp_domain)\n (:objects wp1 WP2 - waypoint)\n"
        " (:init (robot_at wp1) (= (y_of wp1) 0) (= (y_of wp2) 1))\n (:goal (robot_at wp2)))\n"
    )
    generated = generate(PLACES, tmp_path / "out", GenerateOptions(problem_file=str(problem)))
    assert generated.ok, [str(d) for d in generated.diagnostics]


def test_a_problem_that_does_not_read_is_one_error(tmp_path):
    problem = tmp_path / "problem.pddl"
    problem.write_text(
        "(define (problem p) (:domain plp_domain)\n (:objects wp1 - waypoint)\n (:init (robot_at wp1)\n"
    )
    generated = generate(PLACES, tmp_path / "out", GenerateOptions(problem_file=str(problem)))
    assert [d.file for d in generated.diagnostics] == [str(problem)]


GO_TO_POINT = Path(__file__).resolve().parents[2] / "fixtures" / "go_to_point"


def test_a_waypoint_missing_from_the_table_is_one_error_naming_it_and_the_table(tmp_path):
    plps = tmp_path / "plps"
    shutil.copytree(GO_TO_POINT / "plps", plps)
    table = plps / "waypoints.yaml"
    table.write_text("".join(line for line in table.read_text().splitlines(True) if "wp2" not in line))
    problem = str(GO_TO_POINT / "problem.pddl")
    assert cli.run(["generate", str(plps), "-o", str(tmp_path / "out"), "--problem", problem]) == 1
    assert not (tmp_path / "out").exists()
    generated = generate(plps, tmp_path / "out", GenerateOptions(problem_file=problem))
    assert [str(d) for d in generated.diagnostics] == [
        f"{plps}/go_to_point_glue.xml:32: error: object 'wp2' ({problem}:4) has no entry in {table}, "
        "which field_values 'x', 'y' and 'theta' read as stored(destination): add 'wp2:' to the table"
    ]


def test_the_go_to_point_set_as_shipped_checks_clean(tmp_path):
    generated = generate(
        GO_TO_POINT / "plps",
        tmp_path / "out",
        GenerateOptions(problem_file=str(GO_TO_POINT / "problem.pddl")),
    )
    assert generated.ok, [str(d) for d in generated.diagnostics]


def test_validate_problem_names_the_missing_waypoint_and_the_table(tmp_path, capsys):
    plps = tmp_path / "plps"
    shutil.copytree(GO_TO_POINT / "plps", plps)
    table = plps / "waypoints.yaml"
    table.write_text(table.read_text().replace("wp1:", "wp9:"))
    problem = str(GO_TO_POINT / "problem.pddl")
    assert cli.run(["validate", str(plps), "--problem", problem]) == 1
    assert capsys.readouterr().out.splitlines() == [
        f"{plps}/go_to_point_glue.xml:32: error: object 'wp1' ({problem}:4) has no entry in {table}, "
        "which field_values 'x', 'y' and 'theta' read as stored(destination): add 'wp1:' to the table",
        f"{plps}: 1 PLP, 1 glue file, 1 error, 0 warnings",
    ]
    assert cli.run(["validate", str(GO_TO_POINT / "plps"), "--problem", problem]) == 0


def test_ros_parameters_are_checked_against_a_parameters_file(tmp_path, capsys):
    problem = tmp_path / "problem.pddl"
    problem.write_text(
        "(define (problem p) (:domain plp_domain)\n (:objects wp1 wp2 - waypoint)\n"
        " (:init (robot_at wp1) (= (y_of wp1) 0) (= (y_of wp2) 1))\n (:goal (robot_at wp2)))\n"
    )
    parameters = tmp_path / "parameters.yaml"
    parameters.write_text("waypoints:\n  wp1: {w: 1.0}\n  wp2: {x: 2.0}\n")
    arguments = ["validate", str(PLACES), "--problem", str(problem), "--parameters", str(parameters)]
    assert cli.run(arguments) == 1
    assert capsys.readouterr().out.splitlines() == [
        f"{PLACES}/go_to_place_glue.xml:11: error: object 'wp2' ({problem}:2) has no ROS parameter "
        "/waypoints/wp2/w, which field_value 'target_pose.pose.orientation.w' reads: set it (a <param> "
        "or <rosparam> in the launch file, and in the --parameters file)",
        f"{PLACES}: 1 PLP, 1 glue file, 1 error, 0 warnings",
    ]
    parameters.write_text("waypoints:\n  wp1: {w: 1.0}\n  wp2: {w: 0.5}\n")
    assert cli.run(arguments) == 0
    generated = generate(
        PLACES,
        tmp_path / "out",
        GenerateOptions(problem_file=str(problem), ros_parameters=parameters_in_file(parameters)),
    )
    assert generated.ok, [str(d) for d in generated.diagnostics]


def test_a_parameters_file_that_does_not_read_names_its_line(tmp_path, capsys):
    parameters = tmp_path / "parameters.yaml"
    parameters.write_text("waypoints:\n  wp1: {w: 1.0\n")
    problem = str(PLACES / "problem.pddl")
    assert cli.run(["validate", str(PLACES), "--problem", problem, "--parameters", str(parameters)]) == 1
    assert f"--parameters {parameters}:3: not YAML" in capsys.readouterr().err
