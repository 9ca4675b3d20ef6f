"""ENHSP run on the files directly: plans, proofs that none exists, parse errors and timeouts tell
apart, and a file its parser refuses is planned through unified-planning instead."""

from pathlib import Path

import pytest

from plp_rosplan.planner import enhsp, portfolio
from plp_rosplan.planner.backends import Outcome
from plp_rosplan.plans.plan_lines import read_plan_lines

CORPUS = Path(__file__).resolve().parents[2] / "fixtures" / "planning_corpus"

pytestmark = pytest.mark.skipif(enhsp.jar() is None, reason="up-enhsp or java is not installed")

DOMAIN = """(define (domain tank) (:requirements :typing :numeric-fluents)
  (:types spot) (:predicates (at ?s - spot) (road ?a ?b - spot)) (:functions (fuel))
  (:action drive :parameters (?a ?b - spot)
    :precondition (and (at ?a) (road ?a ?b) (>= (fuel) 1))
    :effect (and (not (at ?a)) (at ?b) (decrease (fuel) 1))))"""


def problem(fuel: int) -> str:
    return f"""(define (problem p) (:domain tank) (:objects a b c - spot)
      (:init (at a) (road a b) (road b c) (= (fuel) {fuel})) (:goal (at c)))"""


def files(tmp_path, domain_text, problem_text):
    domain, problem_file = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    domain.write_text(domain_text)
    problem_file.write_text(problem_text)
    return domain, problem_file


def test_a_numeric_plan_comes_as_popf_lines(tmp_path):
    result = enhsp.search(*files(tmp_path, DOMAIN, problem(2)), timeout=30.0)
    assert result.outcome is Outcome.PLAN_FOUND, result.message
    assert [(line.name, line.arguments) for line in read_plan_lines(result.plan)] == [
        ("drive", ("a", "b")),
        ("drive", ("b", "c")),
    ]
    assert result.plan.splitlines()[1] == "0.001: (drive b c)  [0.001]"


def test_not_enough_fuel_is_no_plan_not_a_crash(tmp_path):
    result = enhsp.search(*files(tmp_path, DOMAIN, problem(1)), timeout=30.0)
    assert result.outcome is Outcome.NO_PLAN


def test_a_file_its_parser_refuses_is_invalid_input_with_its_words(tmp_path):
    result = enhsp.search(*files(tmp_path, "(define (domain", problem(2)), timeout=30.0)
    assert result.outcome is Outcome.INVALID_INPUT
    assert result.message.startswith("enhsp: ") and "Syntax Error" in result.message


def test_a_search_beyond_its_time_is_killed_and_a_timeout(tmp_path):
    result = enhsp.search(*files(tmp_path, DOMAIN, problem(2)), timeout=0.05)
    assert result.outcome is Outcome.TIMEOUT


def test_without_the_package_it_is_not_installed(tmp_path, monkeypatch):
    monkeypatch.setattr(enhsp.importlib.util, "find_spec", lambda name: None)
    assert enhsp.search(*files(tmp_path, DOMAIN, problem(2)), timeout=5.0).outcome is Outcome.NOT_INSTALLED


def test_the_portfolio_asks_unified_planning_when_enhsp_refuses_its_files(monkeypatch):
    refused = enhsp.PlanningResult(Outcome.INVALID_INPUT, message="enhsp: Some Syntax Error", planner="enhsp")
    monkeypatch.setattr(enhsp, "search", lambda *args, **kwargs: refused)
    domain = CORPUS / "rover_energy" / "domain.pddl"
    result = portfolio.solve(str(domain), str(domain.with_name("problem.pddl")), 60.0, 0.3)
    assert result.found and result.planner == "enhsp", result.describe()
    assert (
        "enhsp on plp_rosplan's files: refused (enhsp: Some Syntax Error); asked again" in result.describe()
    )


def test_the_users_charging_domain_is_planned_without_unified_planning(monkeypatch):
    from plp_rosplan.planner import up_engines

    def no_unified_planning(*args, **kwargs):
        raise AssertionError("unified-planning was asked")

    monkeypatch.setattr(up_engines, "read_problem", no_unified_planning)
    domain = CORPUS / "charging" / "domain.pddl"
    result = portfolio.solve(str(domain), str(domain.with_name("problem.pddl")), 60.0, 0.3)
    assert result.found and result.planner == "enhsp-scheduled", result.describe()
