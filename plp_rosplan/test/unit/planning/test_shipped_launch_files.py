"""Every launch file plp_rosplan ships, and the dispatchers.launch ``plp generate`` writes: each argument
a user may set explains itself in ``roslaunch --ros-args``, and the defaults write no file into the
source tree.  Loaded with roslaunch's own loader (no master); the documentation also through the real
command."""

from __future__ import annotations

import os
import shutil
import subprocess
import xml.etree.ElementTree as ElementTree
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

roslaunch = pytest.importorskip("roslaunch")
rospkg = pytest.importorskip("rospkg")
from roslaunch.config import ROSLaunchConfig
from roslaunch.xmlloader import XmlLoader

from plp_rosplan.generator.codegen import generate

try:
    rospkg.RosPack().get_path("rosplan_planning_system")
except rospkg.ResourceNotFound:
    pytest.skip("the workspace is not sourced (source env.sh)", allow_module_level=True)

PACKAGE = Path(__file__).resolve().parents[3]  # plp_rosplan's package folder
REPO = PACKAGE.parent
SHIPPED = sorted([*PACKAGE.glob("launch/**/*.launch"), *REPO.glob("rosplan_packages/*/launch/**/*.launch")])
# The libraries whose generated dispatchers.launch the demo runs.
GENERATED_FROM = ("plps", "plps_fleet")
# Values for the arguments without a default (paths go to the test's own folder).
REQUIRED_VALUES = {"robot": "robot1", "pddl_action_name": "goto_waypoint"}
# Parameters naming a file or folder their node writes, whichever node takes them.
WRITTEN_BY_ANY_NODE = ("data_path", "persist_path", "out_dir")
# The nodes whose ~problem_path is written (the generated problem; the planner writes the problem it
# received there), unlike the knowledge base's and the demo's, which are read.
PROBLEM_WRITERS = {"problemInterface", "problem_interface", "popf_planner_interface", "planner_interface"}


def label(path: Path) -> str:
    """A shipped file's path as its package's users name it: plp_rosplan's from its package folder."""
    return str(path.relative_to(PACKAGE if path.is_relative_to(PACKAGE) else REPO))


@pytest.fixture(scope="module")
def launch_files(tmp_path_factory) -> dict[str, Path]:
    """Label -> path of every shipped launch file and of the generated ones."""
    files = {label(path): path for path in SHIPPED}
    out = tmp_path_factory.mktemp("generated")
    for library in GENERATED_FROM:
        generated = generate(PACKAGE / library, out / library)
        assert generated.ok, generated.diagnostics
        files[f"dispatchers.launch generated from {library}/"] = out / library / "dispatchers.launch"
    return files


def settable_arguments(path: Path) -> list[ElementTree.Element]:
    """The <arg> elements a user may set: those with a default or without any value."""
    return [arg for arg in ElementTree.parse(path).findall("arg") if arg.get("value") is None]


def test_the_walk_finds_the_launch_files_users_start():
    names = {label(path) for path in SHIPPED}
    assert {
        "launch/demo.launch",
        "launch/interfaced_planning_system.launch",
        "launch/includes/planner_interface.launch",
        "rosplan_packages/rosplan_planning_system/launch/interfaced_planning_system.launch",
        "rosplan_packages/rosplan_planning_system/launch/includes/simulated_action.launch",
        "rosplan_packages/rosplan_knowledge_base/launch/rosplan_knowledge_base.launch",
        "rosplan_packages/rosplan_sensing_interface/launch/rosplan_sensing_example.launch",
    } <= names


def test_every_argument_a_user_may_set_has_a_doc(launch_files):
    undocumented = [
        f"{label}: {arg.get('name')}"
        for label, path in launch_files.items()
        for arg in settable_arguments(path)
        if not (arg.get("doc") or "").strip()
    ]
    assert undocumented == []


def test_no_doc_holds_a_substitution(launch_files):
    """roslaunch resolves $(...) in doc= as in every attribute: the printed text would not be the one
    written, or the file would not load."""
    substituted = [
        f"{label}: {arg.get('name')}"
        for label, path in launch_files.items()
        for arg in ElementTree.parse(path).iter("arg")
        if "$(" in (arg.get("doc") or "")
    ]
    assert substituted == []


def test_rosplan_named_files_explain_an_argument_as_the_file_they_pass_it_to():
    differing = []
    for path in REPO.glob("rosplan_packages/*/launch/**/*.launch"):
        include = ElementTree.parse(path).find("include[@pass_all_args='true']")
        if include is None:
            continue
        target = PACKAGE / include.get("file").removeprefix("$(find plp_rosplan)/")
        theirs = {arg.get("name"): arg for arg in ElementTree.parse(target).findall("arg")}
        for arg in ElementTree.parse(path).findall("arg"):
            name = arg.get("name")
            assert name in theirs, f"{label(path)}: {name} is not an argument of {target.name}"
            if arg.get("default") == theirs[name].get("default") and arg.get("doc") != theirs[name].get(
                "doc"
            ):
                differing.append(f"{label(path)}: {name}")
    assert differing == []


def load(path: Path, **arguments: str) -> ROSLaunchConfig:
    config = ROSLaunchConfig()
    argv = [f"{key}:={value}" for key, value in arguments.items()]
    XmlLoader().load(str(path), config, argv=argv, verbose=False)
    return config


def written_paths(config: ROSLaunchConfig) -> dict[str, str]:
    """Parameter name -> value of every parameter that names what its node writes."""
    node_types = {f"{node.namespace}{node.name}": node.type for node in config.nodes}
    written = {}
    for key, parameter in config.params.items():
        node, _, name = key.rpartition("/")
        writer = name in WRITTEN_BY_ANY_NODE or (
            name == "problem_path" and node_types.get(node) in PROBLEM_WRITERS
        )
        if writer or (name == "log" and node_types.get(node) == "plp_monitor"):
            written[key] = parameter.value
    return written


def test_with_the_defaults_no_file_is_written_into_the_source_tree(launch_files, tmp_path, monkeypatch):
    ros_home, home = tmp_path / "ros_home", tmp_path / "home"
    monkeypatch.setenv("ROS_HOME", str(ros_home))
    monkeypatch.setenv("HOME", str(home))
    given = tmp_path / "given"
    dispatchers = launch_files["dispatchers.launch generated from plps/"]
    into_the_tree, checked = [], {}
    for label, path in launch_files.items():
        required = {
            arg.get("name"): REQUIRED_VALUES.get(arg.get("name"), str(given / arg.get("name")))
            for arg in settable_arguments(path)
            if arg.get("default") is None
        }
        if "dispatchers_launch" in required:
            required["dispatchers_launch"] = str(dispatchers)
        for name, value in written_paths(load(path, **required)).items():
            checked[f"{label}: {name}"] = value
            # Empty: nothing written (persist_path: the knowledge base keeps its state in memory).
            if value and not Path(value).resolve().is_relative_to(tmp_path):
                into_the_tree.append(f"{label}: {name} = {value}")
    assert into_the_tree == []
    rosplan = "rosplan_packages/rosplan_planning_system/launch"
    data = f"{ros_home}/plp_rosplan/"
    for name, value in {
        "/rosplan_planner_interface/data_path": data,
        "/rosplan_planner_interface/problem_path": f"{data}problem.pddl",
        "/rosplan_problem_interface/problem_path": f"{data}problem.pddl",
        "/rosplan_knowledge_base/persist_path": "",
    }.items():
        assert checked[f"{rosplan}/interfaced_planning_system.launch: {name}"] == value
    assert (
        checked[f"{rosplan}/includes/planner_interface.launch: /rosplan_planner_interface/data_path"] == data
    )
    assert (
        checked[f"{rosplan}/includes/problem_interface.launch: /rosplan_problem_interface/problem_path"]
        == f"{data}problem.pddl"
    )
    assert checked["launch/demo.launch: /plp_demo/out_dir"] == f"{home}/.ros/plp_rosplan_demo"
    monitored = load(dispatchers, monitor="true")
    assert written_paths(monitored) == {"/plp_monitor/log": f"{ros_home}/plp_monitor.jsonl"}


def test_without_ros_home_the_data_folder_is_in_the_home_folder(tmp_path, monkeypatch):
    monkeypatch.delenv("ROS_HOME", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    config = load(REPO / "rosplan_packages/rosplan_planning_system/launch/interfaced_planning_system.launch")
    data = f"{tmp_path}/.ros/plp_rosplan/"
    assert config.params["/rosplan_planner_interface/data_path"].value == data
    assert config.params["/rosplan_problem_interface/problem_path"].value == f"{data}problem.pddl"


def package_name(path: Path) -> str:
    folder = path.parent
    while not (folder / "package.xml").exists():
        folder = folder.parent
    return ElementTree.parse(folder / "package.xml").findtext("name")


def as_users_name_it(path: Path) -> list[str]:
    if not path.is_relative_to(REPO):  # a generated file: its own header says roslaunch FULL_PATH
        return [str(path)]
    return [package_name(path), path.name]


def ros_args(path: Path) -> tuple[list[str], subprocess.CompletedProcess]:
    command = ["roslaunch", "--ros-args", *as_users_name_it(path)]
    return command, subprocess.run(command, capture_output=True, text=True, timeout=120, check=False)


def test_roslaunch_ros_args_prints_no_undocumented_argument(launch_files):
    if shutil.which("roslaunch") is None:
        pytest.skip("roslaunch is not on PATH (source env.sh)")
    # One roslaunch process per file, as users run it; a few at a time, each mostly imports roslaunch.
    with ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
        printed = dict(zip(launch_files, pool.map(ros_args, launch_files.values()), strict=True))
    undocumented, unlisted = [], []
    for label, (command, result) in printed.items():
        assert result.returncode == 0, f"{' '.join(command)}: {result.stderr}"
        lines = result.stdout.splitlines()
        undocumented += [f"{label}: {line.strip()}" for line in lines if line.endswith(": undocumented")]
        listed = {line.split()[0].rstrip(":") for line in lines if line.startswith("  ")}
        unlisted += [
            f"{label}: {arg.get('name')}"
            for arg in settable_arguments(launch_files[label])
            if arg.get("name") not in listed
        ]
    assert undocumented == []
    assert unlisted == []
