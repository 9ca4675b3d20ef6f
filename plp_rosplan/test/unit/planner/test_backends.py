import stat

import pytest

from plp_rosplan.planner.backends import (
    EmbeddedPlanner,
    Outcome,
    Planners,
    PlanningRequest,
    plan_with_command,
    substitute_placeholders,
)


@pytest.fixture(scope="module")
def embedded():
    planner = EmbeddedPlanner()
    planner.start()
    yield planner
    planner.close()


def request(pddl_dir, tmp_path, domain, problem, **kwargs):
    return PlanningRequest(
        str(pddl_dir / domain / "domain.pddl"), str(pddl_dir / domain / problem), str(tmp_path), **kwargs
    )


def test_embedded_planner_prints_popf_plan_text(embedded, pddl_dir, tmp_path):
    result = embedded.plan(request(pddl_dir, tmp_path, "test_domain", "test_problem.pddl"))
    assert result.outcome is Outcome.PLAN_FOUND
    assert result.plan == "0.000: (movetob ball)  [0.001]\n"
    assert (
        (tmp_path / "plan.pddl")
        .read_text()
        .endswith(f"; Time {result.seconds:.2f}\n0.000: (movetob ball)  [0.001]\n")
    )


def test_embedded_planner_solves_temporal_turtlebot(embedded, pddl_dir, tmp_path):
    result = embedded.plan(request(pddl_dir, tmp_path, "turtlebot", "initial_state_problem.pddl"))
    assert result.found and result.planner == "embedded fast-downward-scheduled"
    assert result.route == "classical plan, scheduled"
    lines = result.plan.splitlines()
    assert lines[0] == "0.000: (undock kenny wp0)  [2.000]"
    assert lines[-1].endswith("(dock kenny wp0)  [3.000]")
    assert {f"wp{i}" for i in range(5)} <= {line.split()[-3].rstrip(")") for line in lines if "goto" in line}


def test_embedded_planner_amazon_with_type_named_objects(embedded, pddl_dir, tmp_path):
    result = embedded.plan(request(pddl_dir, tmp_path, "amazon", "problem.pddl"))
    assert result.found
    assert result.plan.splitlines()[-1].endswith("(unload-truck mydvd truck myhouse)  [0.001]")


def test_three_distinct_failures(embedded, pddl_dir, tmp_path):
    unsolvable = embedded.plan(request(pddl_dir, tmp_path, "test_domain", "test_problem_no_solution.pddl"))
    assert unsolvable.outcome is Outcome.NO_PLAN and unsolvable.planner == "embedded fast-downward"
    assert unsolvable.message == "fast-downward proved that no plan exists"
    invalid = embedded.plan(request(pddl_dir, tmp_path, "test_domain", "test_problem_invalid_syntax.pddl"))
    assert invalid.outcome is Outcome.INVALID_INPUT and "test_problem_invalid_syntax.pddl" in invalid.message
    slow = embedded.plan(request(pddl_dir, tmp_path, "turtlebot", "initial_state_problem.pddl", timeout=0.01))
    assert slow.outcome is Outcome.TIMEOUT
    assert "timed out" in slow.describe()
    again = embedded.plan(request(pddl_dir, tmp_path, "test_domain", "test_problem.pddl"))
    assert again.found  # the worker survived killing the timed-out search


def test_missing_problem_file_is_invalid_input(embedded, pddl_dir, tmp_path):
    result = embedded.plan(request(pddl_dir, tmp_path, "test_domain", "nope.pddl"))
    assert result.outcome is Outcome.INVALID_INPUT and "nope.pddl" in result.message


def fake_planner(tmp_path, body):
    script = tmp_path / "planner.sh"
    script.write_text("#!/bin/sh\n" + body)
    script.chmod(script.stat().st_mode | stat.S_IEXEC)
    return str(script)


def test_external_command_gets_domain_and_problem(tmp_path, pddl_dir):
    script = fake_planner(
        tmp_path,
        'echo "domain $1 problem $2" >&2\n'
        'printf "; Plan found\\n; Time 0.00\\n0.000: (movetob ball)  [0.001]\\n"\n',
    )
    req = request(
        pddl_dir, tmp_path, "test_domain", "test_problem.pddl", planner_command=f"{script} DOMAIN PROBLEM"
    )
    result = Planners().plan(req)
    assert result.found and result.plan == "0.000: (movetob ball)  [0.001]\n"
    assert result.planner == "planner.sh"
    assert (tmp_path / "plan.pddl").read_text().startswith("; Plan found")


def test_external_ff_output(tmp_path, pddl_dir):
    script = fake_planner(
        tmp_path, 'printf "ff: found legal plan as follows\\n\\nstep    0: MOVETOB BALL\\n\\n"\n'
    )
    result = plan_with_command(
        request(
            pddl_dir,
            tmp_path,
            "test_domain",
            "test_problem.pddl",
            planner_command=f"{script} -o DOMAIN -f PROBLEM",
        )
    )
    assert result.plan == "0: (movetob ball)  [0.001]\n"


def test_external_outcomes(tmp_path, pddl_dir):
    def run(body, **kwargs):
        return plan_with_command(
            request(
                pddl_dir,
                tmp_path,
                "test_domain",
                "test_problem.pddl",
                planner_command=fake_planner(tmp_path, body),
                **kwargs,
            )
        )

    assert run("echo ';; Problem unsolvable!'\nexit 1\n").outcome is Outcome.NO_PLAN
    assert run("exit 124\n").outcome is Outcome.TIMEOUT
    assert run("sleep 5\n", timeout=0.3).outcome is Outcome.TIMEOUT
    crashed = run("kill -SEGV $$\n")
    assert crashed.outcome is Outcome.CRASHED and "signal 11" in crashed.message
    missing = plan_with_command(
        request(
            pddl_dir,
            tmp_path,
            "test_domain",
            "test_problem.pddl",
            planner_command="no-such-planner DOMAIN PROBLEM",
        )
    )
    assert missing.outcome is Outcome.CRASHED and "command not found" in missing.message


def test_placeholders_are_replaced_once_each():
    assert (
        substitute_placeholders("p -d DOMAIN PROBLEM PROBLEM", "/x/PROBLEM.pddl", "/y/p.pddl")
        == "p -d /x/PROBLEM.pddl /y/p.pddl /y/p.pddl"
    )


# A PLP-compiled domain in miniature: durative actions with a forall effect, a conditional effect and
# action costs, which neither tamer nor aries accepts as written.
CLEANING_DOMAIN = """(define (domain cleaning)
  (:requirements :typing :durative-actions :conditional-effects :action-costs)
  (:types room item)
  (:predicates (at ?r - room) (connected ?a ?b - room) (dirty ?i - item ?r - room) (clean ?r - room)
               (checked ?r - room))
  (:functions (total-cost))
  (:durative-action move
    :parameters (?from ?to - room)
    :duration (= ?duration 2)
    :condition (and (at start (at ?from)) (over all (connected ?from ?to)))
    :effect (and (at start (not (at ?from))) (at end (at ?to)) (at end (increase (total-cost) 3))))
  (:durative-action sweep
    :parameters (?r - room)
    :duration (= ?duration 1)
    :condition (over all (at ?r))
    :effect (and (at end (forall (?i - item) (not (dirty ?i ?r)))) (at end (clean ?r))
                 (at end (increase (total-cost) 3))))
  (:durative-action inspect
    :parameters (?r - room)
    :duration (= ?duration 1)
    :condition (over all (at ?r))
    :effect (and (at end (when (clean ?r) (checked ?r))) (at end (increase (total-cost) 3)))))
"""
CLEANING_PROBLEM = """(define (problem tidy) (:domain cleaning)
  (:objects hall kitchen - room cup plate - item)
  (:init (at hall) (connected hall kitchen) (connected kitchen hall)
         (dirty cup kitchen) (dirty plate kitchen) (= (total-cost) 0))
  (:goal (and (checked kitchen) (not (dirty cup kitchen)) (not (dirty plate kitchen)) (at kitchen)))
  (:metric minimize (total-cost)))
"""


def cleaning_request(tmp_path, domain_text, engine=""):
    (tmp_path / "domain.pddl").write_text(domain_text)
    (tmp_path / "problem.pddl").write_text(CLEANING_PROBLEM)
    return PlanningRequest(
        str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl"), str(tmp_path), engine=engine
    )


@pytest.mark.parametrize(
    "engine, planner",
    [
        ("", "embedded fast-downward-scheduled"),
        ("aries", "embedded aries (after compiling away quantifiers and conditional effects)"),
    ],
)
def test_forall_and_conditional_effects_are_planned_and_mapped_back(embedded, tmp_path, engine, planner):
    result = embedded.plan(cleaning_request(tmp_path, CLEANING_DOMAIN, engine))
    assert result.found, result.describe()
    assert result.planner == planner
    lines = result.plan.splitlines()
    assert lines[0] == "0.000: (move hall kitchen)  [2.000]"
    assert sorted(line.split(": ", 1)[1] for line in lines[1:]) == [
        "(inspect kitchen)  [1.000]",
        "(sweep kitchen)  [1.000]",
    ]
    starts = {line.split()[1].lstrip("("): float(line.split(":")[0]) for line in lines}
    assert starts["inspect"] > starts["sweep"]  # same durations: inspect ends once the room is clean
    assert result.warnings == ()


COSTS_DOMAIN = """(define (domain cleaning)
  (:requirements :typing :durative-actions :action-costs)
  (:types room item)
  (:predicates (at ?r - room) (connected ?a ?b - room) (dirty ?i - item ?r - room) (checked ?r - room))
  (:functions (total-cost))
  (:durative-action move
    :parameters (?from ?to - room)
    :duration (= ?duration 2)
    :condition (and (at start (at ?from)) (over all (connected ?from ?to)))
    :effect (and (at start (not (at ?from))) (at end (at ?to)) (at end (increase (total-cost) 3))))
  (:durative-action wipe
    :parameters (?i - item ?r - room)
    :duration (= ?duration 1)
    :condition (over all (at ?r))
    :effect (and (at end (not (dirty ?i ?r))) (at end (increase (total-cost) 3))))
  (:durative-action inspect
    :parameters (?r - room)
    :duration (= ?duration 1)
    :condition (over all (at ?r))
    :effect (and (at end (checked ?r)) (at end (increase (total-cost) 3)))))
"""


@pytest.mark.parametrize("engine", ["", "aries"])
def test_temporal_problem_with_action_costs(embedded, tmp_path, engine):
    result = embedded.plan(cleaning_request(tmp_path, COSTS_DOMAIN, engine))
    assert result.found, result.describe()
    assert result.planner == f"embedded {engine or 'fast-downward-scheduled'}"
    actions = [line.split(": ", 1)[1] for line in result.plan.splitlines()]
    assert actions[0] == "(move hall kitchen)  [2.000]"
    assert sorted(actions[1:]) == [
        "(inspect kitchen)  [1.000]",
        "(wipe cup kitchen)  [1.000]",
        "(wipe plate kitchen)  [1.000]",
    ]


def test_metric_is_dropped_with_a_warning_when_only_that_makes_the_problem_solvable_by_tamer(
    embedded, tmp_path
):
    # real-valued fuel: aries rejects it, tamer takes it but not with action costs
    (tmp_path / "domain.pddl").write_text("""(define (domain fuel)
      (:requirements :typing :durative-actions :numeric-fluents :action-costs)
      (:types room)
      (:predicates (at ?r - room) (connected ?a ?b - room))
      (:functions (fuel) (total-cost))
      (:durative-action move
        :parameters (?from ?to - room)
        :duration (= ?duration 2)
        :condition (and (at start (at ?from)) (at start (>= (fuel) 1.5)) (over all (connected ?from ?to)))
        :effect (and (at start (not (at ?from))) (at end (at ?to)) (at end (decrease (fuel) 1.5))
                     (at end (increase (total-cost) 3)))))""")
    (tmp_path / "problem.pddl").write_text("""(define (problem go) (:domain fuel)
      (:objects hall kitchen - room)
      (:init (at hall) (connected hall kitchen) (= (fuel) 2.5) (= (total-cost) 0))
      (:goal (at kitchen))
      (:metric minimize (total-cost)))""")
    files = (str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl"), str(tmp_path))
    result = embedded.plan(PlanningRequest(*files, engine="tamer"))
    assert result.found and result.planner == "embedded tamer"
    assert result.route == "temporal search"
    assert result.plan == "0.000: (move hall kitchen)  [2.000]\n"
    assert result.warnings == ("metric ignored: tamer does not support it with this problem",)
    # the portfolio plans it with its metric: numerically, then scheduled
    result = embedded.plan(PlanningRequest(*files))
    assert result.found and result.planner == "embedded enhsp-scheduled", result.describe()
    assert result.plan == "0.000: (move hall kitchen)  [2.000]\n"
    assert result.warnings == ()


# Two alternative ways to deliver, as a PLP compiler writes them: cost -1000 ln(success probability).
DELIVERY_DOMAIN = """(define (domain delivery)
  (:requirements :typing :durative-actions :action-costs)
  (:types parcel place)
  (:predicates (at ?p - parcel ?l - place) (free))
  (:functions (total-cost))
  (:durative-action carry_by_hand
    :parameters (?p - parcel ?from ?to - place)
    :duration (= ?duration 3)
    :condition (and (at start (at ?p ?from)) (at start (free)))
    :effect (and (at start (not (free))) (at start (not (at ?p ?from))) (at end (at ?p ?to)) (at end (free))
                 (at end (increase (total-cost) HAND))))
  (:durative-action carry_by_cart
    :parameters (?p - parcel ?from ?to - place)
    :duration (= ?duration 5)
    :condition (and (at start (at ?p ?from)) (at start (free)))
    :effect (and (at start (not (free))) (at start (not (at ?p ?from))) (at end (at ?p ?to)) (at end (free))
                 (at end (increase (total-cost) CART)))))
"""
DELIVERY_PROBLEM = """(define (problem deliver) (:domain delivery)
  (:objects box - parcel depot office - place)
  (:init (at box depot) (free) (= (total-cost) 0))
  (:goal (at box office))
  (:metric minimize (total-cost)))
"""


def delivery_request(tmp_path, hand, cart, problem=DELIVERY_PROBLEM, timeout=60.0, engine=""):
    (tmp_path / "domain.pddl").write_text(
        DELIVERY_DOMAIN.replace("HAND", str(hand)).replace("CART", str(cart))
    )
    (tmp_path / "problem.pddl").write_text(problem)
    return PlanningRequest(
        str(tmp_path / "domain.pddl"),
        str(tmp_path / "problem.pddl"),
        str(tmp_path),
        timeout=timeout,
        quiet_window=0.5,
        engine=engine,
    )


@pytest.mark.parametrize("engine", ["", "aries"])
@pytest.mark.parametrize("hand, cart, chosen", [(105, 511, "carry_by_hand"), (511, 105, "carry_by_cart")])
def test_the_cheaper_alternative_is_chosen_every_time(embedded, tmp_path, hand, cart, chosen, engine):
    duration = 3.0 if chosen == "carry_by_hand" else 5.0
    for _ in range(3):
        result = embedded.plan(delivery_request(tmp_path, hand, cart, engine=engine))
        assert result.found, result.describe()
        assert result.plan == f"0.000: ({chosen} box depot office)  [{duration:.3f}]\n"
        assert result.quality.startswith(("cost 105 ", "cost 105;", "cost 105,"))
        assert (
            result.quality.endswith("makespan 3.000" if chosen == "carry_by_hand" else "makespan 5.000")
            or engine
        )
        assert "not proven cost-optimal" in result.quality
        assert "plan found (1 actions; cost 105" in result.describe()


def test_improvements_over_the_first_plan_are_counted(embedded, tmp_path):
    # aries' first (shallowest) plan is the cruise; driving twice is cheaper, found one depth deeper
    (tmp_path / "domain.pddl").write_text("""(define (domain tour)
      (:requirements :typing :durative-actions :action-costs)
      (:types place)
      (:predicates (at ?p - place) (visited ?p - place) (harbour ?p - place))
      (:functions (total-cost))
      (:durative-action drive
        :parameters (?from ?to - place)
        :duration (= ?duration 2)
        :condition (at start (at ?from))
        :effect (and (at start (not (at ?from))) (at end (at ?to)) (at end (visited ?to))
                     (at end (increase (total-cost) 10))))
      (:durative-action cruise
        :parameters (?from ?via ?to - place)
        :duration (= ?duration 1)
        :condition (and (at start (at ?from)) (at start (harbour ?from)))
        :effect (and (at start (not (at ?from))) (at end (at ?to)) (at end (visited ?via))
                     (at end (visited ?to)) (at end (increase (total-cost) 100)))))""")
    (tmp_path / "problem.pddl").write_text("""(define (problem trip) (:domain tour)
      (:objects port museum island - place)
      (:init (at port) (harbour port) (= (total-cost) 0))
      (:goal (and (visited museum) (at island)))
      (:metric minimize (total-cost)))""")
    result = embedded.plan(
        PlanningRequest(
            str(tmp_path / "domain.pddl"),
            str(tmp_path / "problem.pddl"),
            str(tmp_path),
            quiet_window=0.5,
            engine="aries",
        )
    )
    assert result.found, result.describe()
    assert [line.split(": ", 1)[1] for line in result.plan.splitlines()] == [
        "(drive port museum)  [2.000]",
        "(drive museum island)  [2.000]",
    ]
    assert result.quality.startswith("cost 20 after 1 improvement on the first plan (cost 100, after ")


def test_cost_search_without_a_plan_answers_timeout_before_being_killed(embedded, tmp_path):
    unreachable = DELIVERY_PROBLEM.replace("(free) ", "")  # nothing can carry: aries deepens until the end
    result = embedded.plan(delivery_request(tmp_path, 105, 511, unreachable, timeout=2.0, engine="aries"))
    assert result.outcome is Outcome.TIMEOUT
    assert result.message.startswith("no plan within ")  # the search's own answer, with its depths
    assert "(depths 0-" in result.message
    again = embedded.plan(delivery_request(tmp_path, 105, 511))
    assert again.found
