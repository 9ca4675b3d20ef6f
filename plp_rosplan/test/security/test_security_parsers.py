"""Hostile PDDL files: the reader refuses them with ``file:line: reason``, never a traceback, and the
``plan`` command answers 2 (invalid input) or 124 (reading used up --timeout)."""

import itertools
import time
from pathlib import Path

import pytest

from plp_rosplan.pddl.input_limits import (
    MAX_DOMAIN_FILE_BYTES,
    MAX_NESTING_DEPTH,
    MAX_PROBLEM_FILE_BYTES,
    ReadingTimedOut,
)
from plp_rosplan.pddl.model import PDDLError
from plp_rosplan.pddl.reader import read_domain, read_domain_file, read_problem, read_problem_file
from plp_rosplan.planner.plan_command import main

DOMAIN = """(define (domain d) (:requirements :strips :typing :numeric-fluents)
  (:types place)
  (:predicates (at ?p - place) (link ?a ?b - place))
  (:functions (f) (g ?p - place))
  (:action go :parameters (?a ?b - place)
    :precondition (and (at ?a) (link ?a ?b))
    :effect (and (not (at ?a)) (at ?b))))
"""


def problem(init: str = "(at a) (link a b)", goal: str = "(at b)") -> str:
    return f"(define (problem p) (:domain d) (:objects a b - place) (:init {init}) (:goal {goal}))\n"


def nested(depth: int, head: str, inner: str) -> str:
    return f"({head} " * depth + inner + ")" * depth


@pytest.fixture
def domain_file(tmp_path):
    path = tmp_path / "domain.pddl"
    path.write_text(DOMAIN)
    return path


def plan(capsys, domain: Path, problem_path: Path, *extra: str):
    status = main([str(domain), str(problem_path), *extra])
    out, err = capsys.readouterr()
    return status, out, err


HOSTILE_PROBLEMS = {
    "goal nested 100,000 deep": (problem(goal=nested(100_000, "and", "(at b)")), "nested more than"),
    "goal under 100,000 nots": (problem(goal=nested(100_000, "not", "(at b)")), "nested more than"),
    "value nested 100,000 deep": (
        problem(init="(at a) " + "(= (f) " + nested(100_000, "-", "1") + ")"),
        "nested more than",
    ),
    "value with 100,000 operands": (
        problem(init="(at a) (= (f) (+ " + "1 " * 100_000 + "))"),
        "nested more than",
    ),
    "1e999": (problem(init="(at a) (= (f) 1e999)"), "'1e999' is too large"),
    "huge integer": (problem(init="(at a) (= (f) 1" + "0" * 400 + ")"), "is too large"),
    "product beyond a float": (problem(init="(at a) (= (f) (* 1e200 1e200))"), "beyond ±1.8e308"),
    "huge timed literal": (problem(init="(at a) (at 1e999 (at b))"), "'1e999' is too large"),
    "nan": (problem(init="(at a) (= (f) nan)"), "expected a number"),
    "inf": (problem(init="(at a) (= (f) inf)"), "expected a number"),
}


@pytest.mark.parametrize("name", HOSTILE_PROBLEMS)
def test_hostile_problem_is_a_pddl_error_with_a_line(name):
    text, words = HOSTILE_PROBLEMS[name]
    with pytest.raises(PDDLError) as err:
        read_problem(text, "p.pddl", read_domain(DOMAIN, "d.pddl"))
    assert str(err.value).startswith("p.pddl:1: ") and words in str(err.value)


def test_deep_domain_is_a_pddl_error_with_the_line():
    deep = DOMAIN.replace("(at ?b))))", "\n" + nested(5_000, "and", "(at ?b)") + ")))")
    with pytest.raises(PDDLError) as err:
        read_domain(deep, "d.pddl")
    assert str(err.value).startswith("d.pddl:8: ") and f"more than {MAX_NESTING_DEPTH} levels" in str(
        err.value
    )


def test_nesting_up_to_the_bound_is_read():
    # the problem's goal counts as one level, each 'and' as one more
    goal = nested(MAX_NESTING_DEPTH - 1, "and", "(at b)")
    assert read_problem(problem(goal=goal), "p.pddl", read_domain(DOMAIN)).goal is not None
    with pytest.raises(PDDLError, match="nested more than"):
        read_problem(problem(goal=f"(and {goal})"), "p.pddl", read_domain(DOMAIN))


@pytest.mark.parametrize("name", HOSTILE_PROBLEMS)
def test_plan_answers_invalid_input_for_a_hostile_problem(capsys, tmp_path, domain_file, name):
    text, words = HOSTILE_PROBLEMS[name]
    path = tmp_path / "problem.pddl"
    path.write_text(text)
    status, out, err = plan(capsys, domain_file, path, "--timeout", "30")
    assert (status, out) == (2, "")
    assert err.startswith(f"{path}:1: ") and words in err and "Traceback" not in err


def test_a_file_over_the_size_bound_is_refused_before_it_is_read(capsys, tmp_path, domain_file):
    path = tmp_path / "big.pddl"
    facts = "(link a b)\n" * (MAX_PROBLEM_FILE_BYTES // 11 + 1)
    path.write_text(problem(init=facts))
    size = path.stat().st_size / 1e6
    limit = f"{MAX_PROBLEM_FILE_BYTES / 1e6:g} MB"
    with pytest.raises(PDDLError) as err:
        read_problem_file(str(path))
    assert str(err.value).startswith(f"{path}:1: problem file is {size:.1f} MB; the limit is {limit}")
    status, _, err_text = plan(capsys, domain_file, path, "--timeout", "5")
    assert status == 2 and err_text.startswith(f"{path}:1: problem file is {size:.1f} MB")
    domain_path = tmp_path / "big_domain.pddl"
    domain_path.write_text(DOMAIN + ";" * MAX_DOMAIN_FILE_BYTES)
    with pytest.raises(PDDLError, match=r"domain file is .* MB; the limit is"):
        read_domain_file(str(domain_path))


def test_a_text_over_the_size_bound_is_refused():
    with pytest.raises(PDDLError, match=r"^topic:1: problem file is .* MB; the limit is"):
        read_problem(problem(init="(link a b) " * (MAX_PROBLEM_FILE_BYTES // 11 + 1)), "topic")


def test_reading_stops_at_the_deadline():
    text = problem(init="(link a b)\n" * 20_000)
    with pytest.raises(ReadingTimedOut):
        read_problem(text, "p.pddl", read_domain(DOMAIN), deadline=time.monotonic() - 1)
    assert (
        len(read_problem(text, "p.pddl", read_domain(DOMAIN), deadline=time.monotonic() + 600).facts)
        == 20_000
    )


def test_reading_counts_inside_the_plan_timeout(capsys, tmp_path, domain_file, monkeypatch):
    path = tmp_path / "problem.pddl"
    path.write_text(problem(init="(at a) " + "(link a b)\n" * 20_000))
    # a clock on which every look takes 10 s: the deadline has passed at the reader's first look
    clock = itertools.count(start=0.0, step=10.0)
    monkeypatch.setattr(time, "monotonic", lambda: next(clock))
    status, out, err = plan(capsys, domain_file, path, "--timeout", "5")
    assert (status, out) == (124, "")
    assert "used up the time limit" in err
