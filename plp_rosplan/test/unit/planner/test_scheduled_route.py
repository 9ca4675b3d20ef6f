"""Temporal problems planned classically and scheduled: valid temporal plans, overlapping where free."""

from fractions import Fraction
from pathlib import Path

import pytest
from unified_planning.io import PDDLReader
from unified_planning.plans import ActionInstance, TimeTriggeredPlan
from unified_planning.shortcuts import PlanValidator

from plp_rosplan.pddl.reader import read_domain, read_domain_file, read_problem, read_problem_file
from plp_rosplan.planner.fleet_split import FLEET_ROUTE
from plp_rosplan.planner.portfolio import NUMERIC_SCHEDULED_ROUTE, SCHEDULED_ROUTE, solve
from plp_rosplan.planner.sequential_form import RouteUnavailable, plan_steps, sequential_domain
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


@pytest.mark.parametrize(
    ("name", "route"), [("durative_logistics", FLEET_ROUTE), ("match_cellar", SCHEDULED_ROUTE)]
)
def test_scheduled_plans_validate(name, route):
    domain = CORPUS / name / "domain.pddl"
    result = solve(str(domain), str(domain.with_name("problem.pddl")), 30.0, 0.3)
    assert result.found and result.route == route, result.describe()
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


def test_a_duration_read_from_changing_fluents_is_planned_numerically_then_scheduled():
    domain = CORPUS / "charging" / "domain.pddl"
    result = solve(str(domain), str(domain.with_name("problem.pddl")), 20.0, 0.3)
    assert result.notes[0].startswith(
        "fast-downward-scheduled: refused (the problem needs a temporal planner: the duration of 'charge' "
        "reads state_of_charge"
    )
    assert (result.planner, result.route) == ("enhsp-scheduled", NUMERIC_SCHEDULED_ROUTE), result.describe()
    charge = next(line for line in read_plan_lines(result.plan) if line.name == "charge")
    assert charge.duration == 35.0  # (100 - 30) * 0.5: the charge the van starts with
    assert validate(domain, domain.with_name("problem.pddl"), result.plan) == "VALID"


def test_each_duration_is_read_in_the_state_its_action_starts_in():
    domain = read_domain_file(str(CORPUS / "charging" / "domain.pddl"))
    problem = read_problem_file(str(CORPUS / "charging" / "problem.pddl"), domain)
    form = sequential_domain(domain, problem, changing_durations=True)
    plan = [("charge", ("van", "depot")), ("drive", ("van", "depot", "shop")), ("charge", ("van", "shop"))]
    assert [step.duration for step in plan_steps(form, problem, plan)] == [35.0, 10.0, 30.0]
    assert ("state_of_charge", ("van",)) in plan_steps(form, problem, plan)[2].start.reads


def test_an_action_reading_at_end_a_number_it_changes_at_start_is_not_made_sequential():
    domain = read_domain(
        """(define (domain tank) (:requirements :durative-actions :numeric-fluents)
      (:predicates (done)) (:functions (level))
      (:durative-action drain :parameters () :duration (= ?duration 1)
        :condition (at end (>= (level) 0))
        :effect (and (at start (decrease (level) 5)) (at end (done)))))""",
        "d.pddl",
    )
    problem = read_problem(
        "(define (problem p) (:domain tank) (:init (= (level) 3)) (:goal (done)))", "p.pddl", domain
    )
    with pytest.raises(RouteUnavailable, match="'drain' reads level after changing it at start"):
        sequential_domain(domain, problem, changing_durations=True)
