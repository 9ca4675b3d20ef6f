"""The PDDL writer: read -> write -> read gives an equal model, and the text is what it should be."""

import pytest

from plp_rosplan.pddl.model import (
    Action,
    And,
    Atom,
    Constant,
    Domain,
    InitFact,
    Problem,
    Signature,
    TypedName,
    Variable,
)
from plp_rosplan.pddl.reader import read_domain, read_domain_file, read_problem, read_problem_file
from plp_rosplan.pddl.writer import write_domain, write_problem

DOMAINS = ["amazon/domain.pddl", "turtlebot/domain.pddl", "test_domain/domain.pddl", "rich/domain.pddl"]
PROBLEMS = [
    ("amazon/domain.pddl", "amazon/problem.pddl"),
    ("turtlebot/domain.pddl", "turtlebot/initial_state_problem.pddl"),
    ("test_domain/domain.pddl", "test_domain/test_problem.pddl"),
    ("rich/domain.pddl", "rich/problem.pddl"),
]


@pytest.mark.parametrize("name", DOMAINS)
def test_domain_round_trip(fixture_path, name):
    domain = read_domain_file(fixture_path(name))
    text = write_domain(domain)
    again = read_domain(text, domain.source)
    assert again == domain
    assert write_domain(again) == text  # deterministic


@pytest.mark.parametrize("domain_name, problem_name", PROBLEMS)
def test_problem_round_trip(fixture_path, domain_name, problem_name):
    domain = read_domain_file(fixture_path(domain_name))
    problem = read_problem_file(fixture_path(problem_name), domain)
    text = write_problem(problem)
    assert read_problem(text, problem.source, domain) == problem


def test_domain_text_layout(fixture_path):
    text = write_domain(read_domain_file(fixture_path("turtlebot/domain.pddl")))
    assert text.startswith(
        "(define (domain turtlebot)\n  (:requirements :strips :typing :fluents "
        ":disjunctive-preconditions :durative-actions)\n  (:types\n    waypoint robot\n  )\n"
    )
    assert (
        """  (:durative-action goto_waypoint
    :parameters (?v - robot ?from ?to - waypoint)
    :duration (= ?duration 1)
    :condition (and
      (at start (robot_at ?v ?from))
      (at start (localised ?v))
      (over all (undocked ?v))
    )
    :effect (and
      (at end (visited ?to))
      (at end (robot_at ?v ?to))
      (at start (not (robot_at ?v ?from)))
    )
  )
"""
        in text
    )


def test_empty_precondition_and_parameters_are_written_as_parentheses():
    domain = Domain("d", predicates=[Signature("p")], actions=[Action("a", (), None, Atom("p"))])
    text = write_domain(domain)
    assert "    :parameters ()\n    :precondition ()\n    :effect (p)\n" in text
    assert read_domain(text) == domain


def test_models_built_in_code_round_trip():
    """Types, objects and parameters of type object, mixed with typed ones, keep their types."""
    domain = Domain(
        "d",
        types=[TypedName("a", "object"), TypedName("b", "a")],
        constants=[TypedName("k", "object"), TypedName("m", "b")],
        predicates=[Signature("p", (TypedName("?x", "object"), TypedName("?y", "b")))],
        actions=[
            Action(
                "act",
                (TypedName("?x", "object"), TypedName("?y", "b")),
                And((Atom("p", (Variable("?x"), Constant("m"))),)),
                None,
            )
        ],
    )
    text = write_domain(domain)
    assert "    a - object\n    b - a\n" in text
    assert "    k - object\n    m - b\n" in text
    assert "(p ?x - object ?y - b)" in text
    assert read_domain(text) == domain
    problem = Problem(
        "p",
        "d",
        objects=[TypedName("o1", "object"), TypedName("o2", "b")],
        facts=[InitFact(Atom("p", (Constant("o1"), Constant("o2"))), negative=True)],
    )
    ptext = write_problem(problem)
    assert "    o1 - object\n    o2 - b\n" in ptext and "    (not (p o1 o2))\n" in ptext
    assert read_problem(ptext, "", domain) == problem


def test_numbers_keep_full_precision():
    domain = read_domain(
        "(define (domain d) (:functions (f)) (:action a :parameters () "
        ":precondition (> (f) 0.1234567891) :effect (increase (f) 3)))"
    )
    text = write_domain(domain)
    assert "(> (f) 0.1234567891)" in text and "(increase (f) 3)" in text
