"""Compiled domains are solved by the embedded planner, and the plans are the expected ones.

The coffee library (test/fixtures/compiler/coffee: every PLP kind, a repeat module, resources,
durative and classical, NFO and PO), and the reference examples (a forall effect).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest
from compiler_support import ALTERNATIVES, COFFEE, FIXTURES, REFERENCE

from plp_rosplan.compiler.compilation import compile_library, write_outputs
from plp_rosplan.compiler.options import CompileOptions, Mode
from plp_rosplan.pddl.reader import read_problem_file
from plp_rosplan.planner.backends import Planners, PlanningRequest
from plp_rosplan.plans.plan_lines import read_plan_lines
from plp_rosplan.plp.library_loader import load_library

DELIVERY = {
    ("localize", ()),
    ("observe_door", ("d1", "kitchen")),
    ("observe_cup", ("cup1", "kitchen")),
    ("grasp_top", ("cup1", "kitchen")),
    ("hold_door_open", ("d1",)),
    ("navigate", ("kitchen", "office", "d1")),
    ("place", ("cup1", "office")),
}


@dataclass(frozen=True)
class Step:
    start: float
    name: str
    args: tuple[str, ...]
    duration: float


def compile_to(library: Path, out: Path, problem: Path | None = None, **options) -> Path:
    compilation = compile_library(load_library(library), CompileOptions(**options))
    assert compilation.ok, compilation.report.diagnostics
    user = read_problem_file(str(problem), compilation.domain) if problem else None
    write_outputs(compilation, out, user)
    return out / "domain.pddl"


def without_locks(problem: Path, out: Path) -> Path:
    """The coffee problem for a classical domain, which has no lock facts."""
    lines = [
        line for line in problem.read_text().splitlines() if "(free_" not in line and "(idle_" not in line
    ]
    out.write_text("\n".join(lines) + "\n")
    return out


def by_name(steps: list[Step]) -> dict[str, Step]:
    named = {s.name: s for s in steps}
    assert len(named) == len(steps), f"an action appears twice: {steps}"
    return named


def assert_delivers(steps: list[Step], temporal: bool = True) -> None:
    grasp = "grasp_top"
    assert {(s.name, s.args) for s in steps} == DELIVERY
    step = by_name(steps)

    def end(name: str) -> float:
        return step[name].start + step[name].duration

    assert end("observe_cup") <= step[grasp].start
    assert end(grasp) <= step["navigate"].start
    assert end("localize") <= step["navigate"].start and end("observe_door") <= step["navigate"].start
    assert end("navigate") <= step["place"].start
    if temporal:  # the door is held open the whole way
        assert step["hold_door_open"].start < step["navigate"].start
        assert end("navigate") < end("hold_door_open")


@pytest.fixture(scope="module")
def embedded():
    planners = Planners()
    yield planners
    planners.close()


def plan_embedded(planners: Planners, domain: Path, problem: Path, out: Path) -> list[Step]:
    result = planners.plan(PlanningRequest(str(domain), str(problem), str(out) + "/", timeout=60))
    assert result.found, result.describe()
    return [
        Step(line.dispatch_time, line.name, line.arguments, line.duration)
        for line in read_plan_lines(result.plan)
    ]


def test_the_embedded_planner_delivers_the_cup(embedded, tmp_path):
    domain = compile_to(COFFEE, tmp_path)
    assert_delivers(plan_embedded(embedded, domain, COFFEE / "problem.pddl", tmp_path))


def test_the_embedded_planner_delivers_the_cup_with_classical_actions(embedded, tmp_path):
    domain = compile_to(COFFEE, tmp_path, temporal=False)
    problem = without_locks(COFFEE / "problem.pddl", tmp_path / "problem.pddl")
    steps = plan_embedded(embedded, domain, problem, tmp_path)
    names = [s.name for s in steps]
    assert names.index("hold_door_open") < names.index("navigate")
    assert_delivers(steps, temporal=False)


def library_with_alternative(folder: Path, grasp_top_probability: str) -> Path:
    shutil.copytree(COFFEE, folder)
    shutil.copy(ALTERNATIVES / "grasp_side.xml", folder)
    grasp_top = folder / "grasp_top.xml"
    text = grasp_top.read_text()
    grasp_top.write_text(
        text.replace('<probability value="0.9"/>', f'<probability value="{grasp_top_probability}"/>')
    )
    problem = folder / "problem.pddl"
    problem.write_text(problem.read_text().replace("(idle_grasp_top)", "(idle_grasp_side) (idle_grasp_top)"))
    return folder


def test_a_lower_success_probability_changes_the_chosen_plan(embedded, tmp_path):
    chosen = {}
    for probability in ("0.9", "0.3"):
        library = library_with_alternative(tmp_path / f"library_{probability}", probability)
        out = tmp_path / f"out_{probability}"
        domain = compile_to(library, out)
        steps = plan_embedded(embedded, domain, library / "problem.pddl", out)
        chosen[probability] = {s.name for s in steps} & {"grasp_top", "grasp_side"}
    assert chosen == {"0.9": {"grasp_top"}, "0.3": {"grasp_side"}}


@pytest.mark.parametrize("temporal", [True, False], ids=["temporal", "classical"])
def test_the_reference_examples_observe_the_gateway_then_walk_through_it(embedded, temporal, tmp_path):
    problem = (
        FIXTURES / "compiler" / ("gateway_problem.pddl" if temporal else "gateway_problem_classical.pddl")
    )
    domain = compile_to(REFERENCE, tmp_path, temporal=temporal)
    steps = plan_embedded(embedded, domain, problem, tmp_path)
    assert [(s.name, s.args) for s in steps] == [
        ("observe_gateway", ("a", "b", "g")),
        ("walk_through_gateway", ("a", "b", "g")),
    ]


def plan_satisficing(domain: Path, problem: Path) -> list[Step]:
    """The embedded planner's compilation of the problem, solved by aries without cost search."""
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner

    from plp_rosplan.planner.up_engines import choose_engine, configure_environment, plan_text

    configure_environment()
    choice = choose_engine(PDDLReader().parse_problem(str(domain), str(problem)), "aries")
    with OneshotPlanner(name=choice.engine) as planner:
        plan = planner.solve(choice.problem).plan
    assert plan is not None, "no plan"
    return [
        Step(line.dispatch_time, line.name, line.arguments, line.duration)
        for line in read_plan_lines(plan_text(choice.original_plan(plan)))
    ]


def test_po_mode_plans_with_known_facts_and_sensing(tmp_path, monkeypatch):
    # Two aries 0.5 panics, reported in request 1 of /work/notes/requests-compiler.md: on
    # know_p/know_not_p pairs unless this preprocessing is off, and, intermittently, in the
    # embedded planner's cost search ("stn/theory.rs: inactive constraint") on this problem.
    monkeypatch.setenv("ARIES_PLANNING_PREPRO_STATE_VARS", "false")
    domain = compile_to(COFFEE, tmp_path, COFFEE / "problem.pddl", mode=Mode.PO)
    assert_delivers(plan_satisficing(domain, tmp_path / "problem.pddl"))
