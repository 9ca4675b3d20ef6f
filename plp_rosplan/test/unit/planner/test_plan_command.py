"""``plan DOMAIN PROBLEM``: one exit status per outcome, the plan on stdout, one line on stderr."""

from pathlib import Path

import pytest

from plp_rosplan.planner.plan_command import main

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"
PDDL = FIXTURES / "pddl"
CORPUS = FIXTURES / "planning_corpus"


def run(capsys, *arguments):
    status = main([str(a) for a in arguments])
    out, err = capsys.readouterr()
    return status, out, err


def test_a_plan_exits_0_with_popf_lines_and_says_which_engine(capsys):
    status, out, err = run(
        capsys, PDDL / "test_domain" / "domain.pddl", PDDL / "test_domain" / "test_problem.pddl"
    )
    assert status == 0
    assert out == "0.000: (movetob ball)  [0.001]\n"
    assert err.startswith("fast-downward: plan found (1 actions) after ")
    assert err.rstrip().endswith("tamer, aries, enhsp not needed")
    assert len(err.splitlines()) == 1


def test_proven_unsolvable_exits_1(capsys):
    status, out, err = run(
        capsys, PDDL / "test_domain" / "domain.pddl", PDDL / "test_domain" / "test_problem_no_solution.pddl"
    )
    assert (status, out) == (1, "")
    assert "no plan exists for this problem" in err and "fast-downward proved that no plan exists" in err


def test_invalid_input_exits_2_with_file_and_line(capsys):
    problem = PDDL / "test_domain" / "test_problem_invalid_syntax.pddl"
    status, out, err = run(capsys, PDDL / "test_domain" / "domain.pddl", problem)
    assert (status, out) == (2, "")
    assert err == f"{problem}:1: expected 'define', found 'defie'\n"


def test_a_missing_file_is_invalid_input_not_a_traceback(capsys, tmp_path):
    status, _, err = run(capsys, PDDL / "test_domain" / "domain.pddl", tmp_path / "nope.pddl")
    assert status == 2
    assert "nope.pddl" in err and "Traceback" not in err


def test_an_engine_that_cannot_plan_the_problem_is_a_planner_failure(capsys):
    # fast-downward alone is not for temporal problems: nothing else is asked
    domain = CORPUS / "match_cellar" / "domain.pddl"
    status, out, err = run(capsys, domain, domain.with_name("problem.pddl"), "--engine", "fast-downward")
    assert (status, out) == (3, "")
    assert "fast-downward: planner crashed" in err and "not for temporal problems" in err


def test_a_timeout_exits_124(capsys):
    domain = PDDL / "turtlebot" / "domain.pddl"
    status, out, err = run(
        capsys,
        domain,
        domain.with_name("initial_state_problem.pddl"),
        "--engine",
        "tamer",
        "--timeout",
        "0.05",
    )
    assert (status, out) == (124, "")
    assert "tamer [temporal search]: planner timed out" in err or "tamer: planner timed out" in err


def test_a_type_and_an_object_may_share_a_name(capsys):
    domain = CORPUS / "shared_names" / "domain.pddl"
    for engine in ("", "aries"):  # tamer itself refuses the shared name: the portfolio moves on
        status, out, _ = run(
            capsys, domain, domain.with_name("problem.pddl"), *(["--engine", engine] * bool(engine))
        )
        assert status == 0
        assert "(ask hero oracle temple)" in out


@pytest.mark.parametrize("bad", ["0", "-1"])
def test_a_timeout_must_be_positive(capsys, bad):
    domain = PDDL / "test_domain" / "domain.pddl"
    with pytest.raises(SystemExit) as stop:
        main([str(domain), str(domain.with_name("test_problem.pddl")), "--timeout", bad])
    assert stop.value.code == 2
    assert "--timeout must be positive" in capsys.readouterr().err
