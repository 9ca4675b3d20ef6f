"""Fractional action costs made integers for Fast Downward, in the same order."""

from plp_rosplan.pddl.model import Assign, Number
from plp_rosplan.pddl.reader import read_domain, read_problem
from plp_rosplan.pddl.walk import nodes
from plp_rosplan.planner.integer_costs import integer_costs

DOMAIN = """(define (domain roads) (:requirements :typing :action-costs)
  (:types place)
  (:predicates (at ?p - place))
  (:functions (length ?a ?b - place) (total-cost))
  (:action drive :parameters (?a ?b - place) :precondition (at ?a)
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (length ?a ?b))))
  (:action wait :parameters (?a - place) :precondition (at ?a)
    :effect (increase (total-cost) 0.25)))
"""
PROBLEM = """(define (problem p) (:domain roads) (:objects x y - place)
  (:init (at x) (= (length x y) 2.5) (= (length y x) 3) (= (total-cost) 0))
  (:goal (at y)) (:metric minimize (total-cost)))
"""


def models(domain_text=DOMAIN, problem_text=PROBLEM):
    domain = read_domain(domain_text, "d.pddl")
    return domain, read_problem(problem_text, "p.pddl", domain)


def test_every_cost_is_multiplied_by_the_power_of_ten_that_makes_them_integers():
    scaled = integer_costs(*models())
    assert scaled is not None and scaled.factor == 100
    values = {(f.term.name, tuple(a.name for a in f.term.args)): f.value for f in scaled.problem.functions}
    assert values == {("length", ("x", "y")): 250, ("length", ("y", "x")): 300, ("total-cost", ()): 0}
    wait = scaled.domain.action("wait")
    assert [n.value for n in nodes(wait.effect) if isinstance(n, Assign)] == [Number(25)]


def test_integer_costs_are_left_as_they_are():
    assert integer_costs(*models(DOMAIN.replace("0.25", "1"), PROBLEM.replace("2.5", "2"))) is None


def test_a_cost_function_also_read_in_a_condition_is_not_scaled():
    domain_text = DOMAIN.replace(
        ":precondition (at ?a)\n", ":precondition (and (at ?a) (> (length ?a ?b) 1))\n", 1
    )
    assert integer_costs(*models(domain_text.replace(":action-costs", ":action-costs :fluents"))) is None


def test_costs_finer_than_the_bound_are_left_as_they_are():
    assert integer_costs(*models(problem_text=PROBLEM.replace("2.5", "2.00001"))) is None
