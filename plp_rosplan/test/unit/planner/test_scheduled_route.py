"""Temporal problems planned classically and scheduled: valid temporal plans, overlapping where free."""

from fractions import Fraction
from pathlib import Path

import pytest
from unified_planning.io import PDDLReader
from unified_planning.plans import ActionInstance, TimeTriggeredPlan
from unified_planning.shortcuts import PlanValidator

from plp_rosplan.planner.portfolio import SCHEDULED_ROUTE, solve
from plp_rosplan.planner.up_engines import configure_environment
from plp_rosplan.plans.plan_lines import read_plan_lines

CORPUS = Path(__file__).resolve().parents[2] / "fixtures" / "planning_corpus"


def validate(domain: Path, problem: Path, plan_text: str) -> str:
    """unified-planning's own temporal validator on the POPF text."""
    configure_environment()
    parsed = PDDLReader().parse_problem(str(domain), str(problem))
    timed = []
    for line in read_plan_lines(plan_text):
        action = parsed.action(line.name)
        objects = [parsed.object(a) for a in line.arguments]
        timed.append(
            (Fraction(str(line.dispatch_time)), ActionInstance(action, objects), Fraction(str(line.duration)))
        )
    plan = TimeTriggeredPlan(timed)
    with PlanValidator(problem_kind=parsed.kind, plan_kind=plan.kind) as validator:
        return validator.validate(parsed, plan).status.name


@pytest.mark.parametrize("name", ["durative_logistics", "match_cellar"])
def test_scheduled_plans_validate(name):
    domain = CORPUS / name / "domain.pddl"
    result = solve(str(domain), str(domain.with_name("problem.pddl")), 30.0, 0.3)
    assert result.found and result.route == SCHEDULED_ROUTE, result.describe()
    assert validate(domain, domain.with_name("problem.pddl"), result.plan) == "VALID"


def test_independent_robots_work_at_the_same_time():
    domain = CORPUS / "durative_logistics" / "domain.pddl"
    result = solve(str(domain), str(domain.with_name("problem.pddl")), 30.0, 0.3)
    lines = read_plan_lines(result.plan)
    first = {
        robot: min(line.dispatch_time for line in lines if line.arguments[0] == robot)
        for robot in ("r1", "r2")
    }
    assert first == {"r1": 0.0, "r2": 0.0}


def test_a_match_burns_while_the_fuse_is_mended():
    domain = CORPUS / "match_cellar" / "domain.pddl"
    result = solve(str(domain), str(domain.with_name("problem.pddl")), 30.0, 0.3)
    lines = read_plan_lines(result.plan)
    for mend in (line for line in lines if line.name == "mend_fuse"):
        assert any(
            light.dispatch_time < mend.dispatch_time
            and mend.dispatch_time + mend.duration <= light.dispatch_time + light.duration
            for light in lines
            if light.name == "light_match"
        )


def test_a_duration_read_from_changing_fluents_goes_to_the_temporal_engines():
    domain = CORPUS / "charging" / "domain.pddl"
    result = solve(str(domain), str(domain.with_name("problem.pddl")), 20.0, 0.3)
    assert result.notes[0].startswith(
        "fast-downward-scheduled: refused (the problem needs a temporal planner: the duration of 'charge' "
        "reads state_of_charge"
    )
    # tamer's internal error is a planner failure, and the next engine is asked
    assert any(note.startswith("tamer: failed (") for note in result.notes)
    assert any(note.startswith("aries: ") for note in result.notes)
