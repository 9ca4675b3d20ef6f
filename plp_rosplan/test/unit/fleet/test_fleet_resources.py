"""Per-robot locks: the compiled fleet domain, the completed problem, and what the planner may overlap."""

from pathlib import Path

import pytest

from plp_rosplan.compiler.compilation import compile_library, write_outputs
from plp_rosplan.pddl.reader import read_problem_file
from plp_rosplan.pddl.writer import write_domain
from plp_rosplan.plp.library_loader import load_library

ROOT = Path(__file__).resolve().parents[3]
FLEET = ROOT / "plps_fleet"


@pytest.fixture(scope="module")
def compilation():
    result = compile_library(load_library(FLEET))
    assert result.ok, result.report
    return result


def test_locks_of_per_robot_modules_take_the_robot(compilation):
    declared = {p.name: [(a.name, a.type) for a in p.params] for p in compilation.domain.predicates}
    for lock in ("free_arm", "free_camera", "free_robot_base", "idle_grasp_cup", "idle_navigate"):
        assert declared[lock] == [("?robot", "robot")], lock
    text = write_domain(compilation.domain)
    grasp = text[text.index("(:durative-action grasp_cup") :].split("(:durative-action")[1]
    for part in (
        "(at start (free_arm ?robot))",
        "(at start (not (free_arm ?robot)))",
        "(at end (free_arm ?robot))",
        "(at start (idle_grasp_cup ?robot))",
        "(at end (idle_grasp_cup ?robot))",
    ):
        assert part in grasp
    assert "(free_arm)" not in text and "(idle_grasp_cup)" not in text


def test_template_keeps_no_per_robot_lock_and_the_problem_gets_one_per_robot(compilation, tmp_path):
    assert compilation.template.facts == []
    problem = read_problem_file(str(FLEET / "problem_goal.pddl"))
    write_outputs(compilation, tmp_path, problem)
    text = (tmp_path / "problem.pddl").read_text()
    for robot in ("robot1", "robot2"):
        for lock in (
            "free_arm",
            "free_camera",
            "free_robot_base",
            "idle_grasp_cup",
            "idle_navigate",
            "idle_observe_cup",
            "idle_place_cup",
        ):
            assert f"({lock} {robot})" in text


def test_the_one_robot_library_keeps_its_shared_locks():
    compilation = compile_library(load_library(ROOT / "plps"))
    declared = {p.name: p.params for p in compilation.domain.predicates}
    assert declared["free_arm"] == () and declared["idle_navigate"] == ()
    assert any(f.atom.predicate == "free_arm" for f in compilation.template.facts)
