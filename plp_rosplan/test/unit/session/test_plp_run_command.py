"""``plp run``'s pure parts: its command line, the run it makes of it, what it generates, the launch
file, and how a run's end becomes an exit status and a reason."""

import argparse
import shutil
import signal
from pathlib import Path

import pytest

from plp_rosplan.cli import build_parser
from plp_rosplan.cli import run as plp
from plp_rosplan.kb.store import SavedState
from plp_rosplan.session.outcome import (
    ExitStatus,
    RunOutcome,
    interrupted_status,
    state_line,
    supervisor_outcome,
)
from plp_rosplan.session.preparation import RunFiles, StepError, dispatcher_nodes, message_tables, prepare
from plp_rosplan.session.run_command import default_out_dir, settings_of

ROOT = Path(__file__).resolve().parents[3]
LIBRARY = ROOT / "test" / "fixtures" / "go_to_point" / "plps"
PROBLEM = ROOT / "test" / "fixtures" / "go_to_point" / "problem.pddl"


def parsed(*argv: str) -> argparse.Namespace:
    return build_parser("run").parse_args(["run", *argv])


def test_the_output_folder_is_in_ros_home_by_default():
    assert default_out_dir({"ROS_HOME": "/data/ros", "HOME": "/home/u"}) == Path("/data/ros/plp_rosplan/run")
    assert default_out_dir({"HOME": "/home/u"}) == Path("/home/u/.ros/plp_rosplan/run")
    settings = settings_of(parsed(str(LIBRARY), "--problem", str(PROBLEM)), {"ROS_HOME": "/data/ros"})
    assert settings.out_dir == Path("/data/ros/plp_rosplan/run")


def test_the_defaults_are_no_timeout_resume_and_the_monitor_on(tmp_path):
    settings = settings_of(parsed(str(LIBRARY), "--problem", str(PROBLEM), "--out", str(tmp_path)), {})
    assert (settings.plp_dir, settings.problem, settings.out_dir) == (LIBRARY, PROBLEM, tmp_path)
    assert settings.timeout is None and not settings.fresh and settings.monitor
    assert (settings.max_attempts, settings.planner_timeout, settings.service_wait) == (10, 60.0, 5.0)
    assert settings.shared_flags == ("--mode=nfo", "--domain-name=plp_domain")
    assert settings.compile_flags == settings.generate_flags == ()


def test_relative_paths_are_made_absolute_for_the_launched_nodes(tmp_path, monkeypatch):
    monkeypatch.chdir(LIBRARY.parent)
    settings = settings_of(parsed("plps", "--problem", "problem.pddl", "--out", "out"), {})
    assert (settings.plp_dir, settings.problem) == (LIBRARY, PROBLEM)
    assert settings.out_dir == LIBRARY.parent / "out"


def test_the_compile_options_go_to_both_commands_and_po_finds_its_assumptions(tmp_path):
    classical = settings_of(
        parsed(
            str(LIBRARY), "--problem", str(PROBLEM), "--out", str(tmp_path), "--classical", "--no-numeric"
        ),
        {},
    )
    assert classical.shared_flags == ("--mode=nfo", "--domain-name=plp_domain", "--classical", "--no-numeric")
    po = settings_of(
        parsed(
            str(LIBRARY),
            "--problem",
            str(PROBLEM),
            "--out",
            str(tmp_path),
            "--mode",
            "po",
            "--assume",
            "p=true",
        ),
        {},
    )
    assert po.compile_flags == ("--assume=p=true",)
    assert po.generate_flags == (f"--assumptions={tmp_path / 'pddl' / 'assumptions.json'}",)


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--timeout", "0"], "--timeout 0: give a positive number of seconds"),
        (["--service-wait", "-1"], "--service-wait -1: give a positive number of seconds"),
        (["--max-attempts", "0"], "--max-attempts 0: give at least 1"),
        (["--assume", "p=true"], "--assume is for --mode po"),
    ],
)
def test_a_bad_value_is_refused_naming_the_option(extra, message, capsys):
    assert plp(["run", str(LIBRARY), "--problem", str(PROBLEM), *extra]) == ExitStatus.BAD_INPUT
    assert capsys.readouterr().err == f"plp run: {message}\n"


def test_missing_files_are_refused_before_anything_starts(tmp_path, capsys):
    assert plp(["run", str(tmp_path / "none"), "--problem", str(PROBLEM)]) == ExitStatus.BAD_INPUT
    assert capsys.readouterr().err == f"plp run: PLP_DIR {tmp_path / 'none'}: no such folder\n"
    assert plp(["run", str(LIBRARY), "--problem", str(tmp_path / "goal.pddl")]) == ExitStatus.BAD_INPUT
    assert capsys.readouterr().err == f"plp run: --problem {tmp_path / 'goal.pddl'}: no such file\n"
    with pytest.raises(SystemExit) as usage:
        parsed(str(LIBRARY))
    assert usage.value.code == ExitStatus.BAD_INPUT  # argparse's own status for a usage error


def test_the_launch_arguments_name_the_run_files(tmp_path):
    settings = settings_of(
        parsed(
            str(LIBRARY),
            "--problem",
            str(PROBLEM),
            "--out",
            str(tmp_path),
            "--no-monitor",
            "--service-wait",
            "30",
        ),
        {},
    )
    assert settings.launch_arguments() == [
        f"domain_path:={tmp_path}/pddl/domain.pddl",
        f"problem_path:={tmp_path}/pddl/problem.pddl",
        f"generated_problem_path:={tmp_path}/pddl/generated_problem.pddl",
        f"data_path:={tmp_path}/pddl/",
        f"persist_path:={tmp_path}/knowledge.sqlite",
        f"dispatchers_launch:={tmp_path}/dispatchers/dispatchers.launch",
        f"monitor_log:={tmp_path}/monitor_log.jsonl",
        "monitor:=false",
        "max_attempts:=10",
        "planner_timeout:=60",
        "service_wait:=30",
        "dashboard:=false",
        "dashboard_port:=8765",
        "load_tables:=false",
    ]


def test_the_dashboard_is_asked_for_with_its_port(tmp_path):
    arguments = parsed(str(LIBRARY), "--problem", str(PROBLEM), "--dashboard", "--dashboard-port", "9000")
    assert settings_of(arguments, {}).launch_arguments()[-3:-1] == ["dashboard:=true", "dashboard_port:=9000"]
    with pytest.raises(ValueError, match="--dashboard-port 0: give a TCP port, 1-65535"):
        settings_of(parsed(str(LIBRARY), "--problem", str(PROBLEM), "--dashboard-port", "0"), {})


def test_every_launch_argument_is_one_plp_system_launch_declares():
    import xml.etree.ElementTree as ElementTree

    declared = {
        a.get("name")
        for a in ElementTree.parse(ROOT / "launch" / "plp_system.launch").getroot().findall("arg")
    }
    settings = settings_of(parsed(str(LIBRARY), "--problem", str(PROBLEM)), {})
    assert {argument.split(":=")[0] for argument in settings.launch_arguments()} == declared


def test_preparation_writes_the_domain_the_completed_problem_and_the_dispatchers(tmp_path):
    files = RunFiles(tmp_path / "out")
    files.clear()
    reports = prepare(LIBRARY, PROBLEM, files, ("--mode=nfo",))
    assert reports[0].startswith("plp compile: 1 durative action(s), NFO mode")
    assert "(idle_go_to_point)" in files.initial_problem.read_text()
    assert files.dispatchers_launch.exists()
    assert dispatcher_nodes(LIBRARY, files.dispatchers, []) == ["/plp_go_to_point_dispatcher"]


def test_preparation_checks_the_problem_against_the_library(tmp_path):
    problem = tmp_path / "goal.pddl"
    problem.write_text(PROBLEM.read_text().replace("wp1 wp2 wp3 - waypoint", "wp1 wp2 wp3 wp9 - waypoint"))
    with pytest.raises(StepError, match=r"'wp9' .* has no entry in .*waypoints\.yaml"):
        prepare(LIBRARY, problem, RunFiles(tmp_path / "out"))


def test_clearing_keeps_only_the_saved_state(tmp_path):
    files = RunFiles(tmp_path)
    files.dispatchers.mkdir()
    (files.dispatchers / "plp_removed_dispatcher.py").write_text("")
    for made in (files.journal, files.summary, files.knowledge):
        made.write_text("old")
    files.clear()
    assert not files.dispatchers.exists() and not files.journal.exists() and not files.summary.exists()
    assert files.knowledge.read_text() == "old"


def test_the_supervisors_result_decides_the_status_and_reason():
    assert supervisor_outcome({"goal_achieved": True, "description": "done"}, None) == RunOutcome(0, "done")
    failed = supervisor_outcome({"goal_achieved": False, "description": "no plan: unsolvable"}, 30.0)
    assert failed == RunOutcome(ExitStatus.GOAL_NOT_ACHIEVED, "no plan: unsolvable")
    assert failed.verdict() == "goal NOT achieved: no plan: unsolvable"
    timeout = supervisor_outcome(None, 30.0)
    assert timeout.status == ExitStatus.TIMEOUT == 4
    assert timeout.verdict() == "goal NOT achieved (timeout): the supervisor published no result within 30 s"
    assert RunOutcome(0, "").verdict() == "goal achieved"
    assert (
        RunOutcome(ExitStatus.BAD_INPUT, "x.xml:3: error").verdict()
        == "goal NOT achieved (bad input): x.xml:3: error"
    )


def test_the_statuses_are_those_the_help_lists(capsys):
    assert [int(s) for s in ExitStatus] == [0, 1, 2, 3, 4]
    assert interrupted_status(signal.SIGINT) == 130 and interrupted_status(signal.SIGTERM) == 143
    with pytest.raises(SystemExit):
        parsed("--help")
    described = " ".join(capsys.readouterr().out.split())
    assert (
        "Exit status: 0 goal achieved, 1 the supervisor gave up, 2 bad input, 3 the system did not come up, "
        "4 timeout, 128+N interrupted by signal N." in described
    )


KNOWLEDGE, GOAL = Path("/out/knowledge.sqlite"), Path("/work/goal.pddl")


def test_a_rerun_says_it_resumes_naming_the_file_and_what_it_holds():
    saved = SavedState(str(KNOWLEDGE), {"fact": 2, "function": 1, "goal": 1, "instance": 3}, "abc")
    assert state_line(KNOWLEDGE, GOAL, saved, False, False, "abc") == (
        "knowledge base: resuming the state saved in /out/knowledge.sqlite: 2 facts, 1 function value, "
        "1 goal (/work/goal.pddl is not loaded; --fresh starts from it)"
    )
    assert "; it was saved with another domain (" in state_line(KNOWLEDGE, GOAL, saved, False, False, "def")


def test_a_first_run_and_a_fresh_one_say_they_start_from_the_problem():
    assert state_line(KNOWLEDGE, GOAL, None, False, False, "") == (
        "knowledge base: starting from /work/goal.pddl; its state is saved in /out/knowledge.sqlite "
        "(a rerun resumes it, --fresh starts over)"
    )
    saved = SavedState(str(KNOWLEDGE), {"fact": 2}, "")
    assert state_line(KNOWLEDGE, GOAL, saved, True, True, "") == (
        "knowledge base: --fresh: removed the saved state /out/knowledge.sqlite; "
        "starting from /work/goal.pddl"
    )
    assert state_line(KNOWLEDGE, GOAL, None, True, False, "").startswith(
        "knowledge base: --fresh: no saved state"
    )


def test_the_launch_file_runs_plp_run_with_its_arguments():
    import roslaunch.config

    launch = str(ROOT / "launch" / "plp_run.launch")

    def command(*arguments: str) -> list[str]:
        config = roslaunch.config.load_config_default(
            [(launch, list(arguments))], None, assign_machines=False
        )
        [node] = config.nodes
        assert (node.package, node.type, node.required) == ("plp_rosplan", "plp", True)
        return node.args.split()

    assert command("plp_dir:=/lib", "problem:=/goal.pddl", "out:=/out") == [
        *("run", "/lib", "--problem", "/goal.pddl", "--out", "/out"),
        *("--service-wait", "5", "--max-attempts", "10"),
    ]
    assert command(
        "plp_dir:=/lib", "problem:=/goal.pddl", "timeout:=30", "fresh:=true", "options:=--classical"
    )[-4:] == ["--timeout", "30", "--fresh", "--classical"]
    assert command("plp_dir:=/lib", "problem:=/goal.pddl", "dashboard:=true", "dashboard_port:=9000")[
        -3:
    ] == [*("--dashboard", "--dashboard-port", "9000")]


def test_the_run_stores_each_table_its_glues_name_once(tmp_path):
    assert message_tables(LIBRARY) == [LIBRARY / "waypoints.yaml"]
    library = tmp_path / "plps"
    shutil.copytree(LIBRARY, library)
    # a second PLP whose glue names the same table, as two PLPs reading one table of places do
    plp = (library / "go_to_point.xml").read_text()
    (library / "drive_to_point.xml").write_text(
        plp.replace('name="go_to_point"', 'name="drive_to_point"').replace(
            'glue_file_location="go_to_point_glue.xml"', 'glue_file_location="drive_to_point_glue.xml"'
        )
    )
    shutil.copy(library / "go_to_point_glue.xml", library / "drive_to_point_glue.xml")
    assert message_tables(library) == [library / "waypoints.yaml"]
    (library / "drive_to_point_glue.xml").write_text(
        (library / "go_to_point_glue.xml").read_text().replace("waypoints.yaml", "docks.yaml")
    )
    (library / "docks.yaml").write_text("type: geometry_msgs/Pose2D\nmessages:\n  dock: {x: 1.0}\n")
    assert sorted(message_tables(library)) == [library / "docks.yaml", library / "waypoints.yaml"]


def test_a_bad_table_stops_the_run_before_anything_is_started(tmp_path, capsys):
    from plp_rosplan.session.run_node import run_library

    library = tmp_path / "plps"
    shutil.copytree(LIBRARY, library)
    table = library / "waypoints.yaml"
    table.write_text(table.read_text().replace("wp1: {x: 0.0, y: 0.0, theta: 0.0}", "wp1: {x: 0.0, z: 0.0}"))
    out = tmp_path / "out"
    settings = settings_of(parsed(str(library), "--problem", str(PROBLEM), "--out", str(out)), {})
    assert run_library(settings) == ExitStatus.BAD_INPUT
    printed = capsys.readouterr().out.splitlines()[-1]
    assert printed.startswith(f"plp run: goal NOT achieved (bad input): {table}:4: entry 'wp1': ")
    assert "No field name [z]" in printed
    assert printed.endswith("nothing was started")
    assert not (out / "knowledge.sqlite").exists()
