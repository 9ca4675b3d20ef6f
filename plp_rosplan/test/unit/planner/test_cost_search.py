"""The cost search's bookkeeping: the value of a plan under the metric, improvements, why it stopped."""

from fractions import Fraction

from unified_planning.io import PDDLReader
from unified_planning.plans import ActionInstance, TimeTriggeredPlan

from plp_rosplan.planner.cost_search import CostSearch, plan_cost

ROADS = """(define (domain roads)
  (:requirements :typing :durative-actions :action-costs)
  (:types place)
  (:predicates (at ?p - place))
  (:functions (distance ?a ?b - place) (total-cost))
  (:durative-action drive
    :parameters (?from ?to - place)
    :duration (= ?duration 2)
    :condition (at start (at ?from))
    :effect (and (at start (not (at ?from))) (at end (at ?to))
                 (at end (increase (total-cost) (distance ?from ?to))))))
"""
TRIP = """(define (problem trip) (:domain roads)
  (:objects home shop park - place)
  (:init (at home) (= (distance home shop) 7) (= (distance shop park) 5) (= (total-cost) 0))
  (:goal (at park))
  (:metric METRIC))
"""


def problem_and_plan(tmp_path, metric):
    (tmp_path / "domain.pddl").write_text(ROADS)
    (tmp_path / "problem.pddl").write_text(TRIP.replace("METRIC", metric))
    problem = PDDLReader().parse_problem(str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl"))
    drive = problem.action("drive")
    home, shop, park = (problem.object(name) for name in ("home", "shop", "park"))
    plan = TimeTriggeredPlan(
        [
            (Fraction(0), ActionInstance(drive, (home, shop)), Fraction(2)),
            (Fraction(21, 10), ActionInstance(drive, (shop, park)), Fraction(2)),
        ]
    )
    return problem, plan


def test_action_costs_from_static_fluents_of_the_parameters(tmp_path):
    assert plan_cost(*problem_and_plan(tmp_path, "minimize (total-cost)")) == 12


def test_makespan(tmp_path):
    assert plan_cost(*problem_and_plan(tmp_path, "minimize (total-time)")) == Fraction(41, 10)


def test_only_cheaper_plans_count_as_improvements():
    search = CostSearch(quiet_window=1.5)
    assert search.offer("cruise", Fraction(100), 0.25)
    assert not search.offer("cruise again", Fraction(100), 0.5)
    assert not search.offer("unknown cost", None, 0.6)
    assert search.offer("drive twice", Fraction(20), 0.7)
    search.depth, search.stopped_by_window = 3, True
    assert (search.plan, search.cost, search.improvements) == ("drive twice", 20, 1)
    assert search.describe() == (
        "cost 20 after 1 improvement on the first plan (cost 100, after 0.25 s); "
        "no cheaper plan within 1.5 s; depths 0-3 searched"
    )


def test_a_search_that_lost_aries_too_often_gives_up():
    search = CostSearch(quiet_window=1.5, failures=["depth 1: Socket closed"] * 3)
    assert search.gave_up and not search.ran_out_of_time and not search.proven_unsolvable
    search.offer("plan", Fraction(7), 0.1)
    assert (
        search.describe() == "cost 7 (the first plan, after 0.10 s); stopped as aries failed at 3 depths; "
        "no depth searched to its end"
    )
