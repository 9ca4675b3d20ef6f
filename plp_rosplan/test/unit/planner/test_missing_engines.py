"""An engine that is not installed is reported as not installed, not as a refusal or a crash."""

from pathlib import Path

import pytest

from plp_rosplan.planner import enhsp, fast_downward, up_engines
from plp_rosplan.planner.backends import Outcome
from plp_rosplan.planner.plan_command import main
from plp_rosplan.planner.portfolio import solve

TEST_DOMAIN = Path(__file__).resolve().parents[2] / "fixtures" / "pddl" / "test_domain"
DOMAIN, PROBLEM = TEST_DOMAIN / "domain.pddl", TEST_DOMAIN / "test_problem.pddl"


@pytest.fixture
def no_fast_downward(monkeypatch):
    monkeypatch.setattr(fast_downward, "driver", lambda: None)


def test_the_engine_asked_for_not_installed_is_said_so_and_exits_3(no_fast_downward, capsys):
    result = solve(str(DOMAIN), str(PROBLEM), 10.0, 0.3, engine="fast-downward")
    assert (result.outcome, result.planner, result.message) == (
        Outcome.NOT_INSTALLED,
        "fast-downward",
        "pip package up-fast-downward",
    )
    assert main([str(DOMAIN), str(PROBLEM), "--engine", "fast-downward"]) == 3
    out, err = capsys.readouterr()
    assert out == ""
    assert err.startswith("fast-downward: planner not installed after ")
    assert err.rstrip().endswith(": pip package up-fast-downward")


def test_a_missing_engine_of_the_portfolio_is_noted_as_not_installed_and_the_next_plans(no_fast_downward):
    result = solve(str(DOMAIN), str(PROBLEM), 30.0, 0.3)
    assert result.found and result.planner == "tamer"
    assert result.notes[0] == "fast-downward: not installed (pip package up-fast-downward)"


def test_no_engine_installed_is_not_installed(no_fast_downward, monkeypatch):
    monkeypatch.setattr(up_engines, "installed", lambda name: False)
    monkeypatch.setattr(enhsp, "jar", lambda: None)
    result = solve(str(DOMAIN), str(PROBLEM), 10.0, 0.3)
    assert (result.outcome, result.message) == (
        Outcome.NOT_INSTALLED,
        "no engine for this problem is installed",
    )
    assert result.notes == (
        "fast-downward: not installed (pip package up-fast-downward)",
        "tamer: not installed (pip package up-tamer)",
        "aries: not installed (pip package up-aries)",
        "enhsp: not installed (pip package up-enhsp)",
    )
