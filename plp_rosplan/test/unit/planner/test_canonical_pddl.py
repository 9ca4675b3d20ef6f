"""The engines get the user's PDDL in the plain dialect, and only when the rewrite loses nothing."""

from pathlib import Path

from plp_rosplan.pddl.reader import read_domain_file, read_problem_file
from plp_rosplan.planner import canonical_pddl
from plp_rosplan.planner.canonical_pddl import canonical_files
from plp_rosplan.planner.plan_command import plan_files

DIALECT = Path(__file__).resolve().parents[2] / "fixtures" / "pddl" / "dialect"


def pair(name):
    return str(DIALECT / f"{name}_domain.pddl"), str(DIALECT / f"{name}_problem.pddl")


def test_a_dash_glued_to_the_type_is_planned_not_proven_unsolvable():
    result = plan_files(*pair("glued_dash"), timeout=30)
    assert result.found, result.describe()
    assert "(inspect r2 pump)" in result.plan


def test_requirements_the_engines_do_not_know_are_left_out_of_what_they_read(tmp_path):
    domain_path, problem_path = pair("requirements")
    domain = read_domain_file(domain_path)
    written = canonical_files(domain, read_problem_file(problem_path, domain), tmp_path)
    assert written is not None
    plain = Path(written[0]).read_text()
    assert all(r in plain for r in domain.requirements if r in canonical_pddl.KNOWN_REQUIREMENTS)
    assert any(r not in canonical_pddl.KNOWN_REQUIREMENTS for r in domain.requirements)
    assert not any(r in plain for r in domain.requirements if r not in canonical_pddl.KNOWN_REQUIREMENTS)


def test_a_rewrite_that_reads_back_differently_is_not_used(tmp_path, monkeypatch):
    domain_path, problem_path = pair("glued_dash")
    domain = read_domain_file(domain_path)
    problem = read_problem_file(problem_path, domain)
    monkeypatch.setattr(
        canonical_pddl, "write_problem", lambda p: "(define (problem other) (:domain inspection))"
    )
    assert canonical_files(domain, problem, tmp_path) is None
    assert list(tmp_path.iterdir()) == []
