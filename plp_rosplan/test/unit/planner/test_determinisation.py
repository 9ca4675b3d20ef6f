"""PPDDL domains planned on their all-outcomes determinisation: the plan names the domain's own
actions, is the most likely one, and the determinised model is PDDL that an independent reader and
validator accept."""

from pathlib import Path

import pytest
from unified_planning.io import PDDLReader
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from plp_rosplan.pddl.model import And, Assign, Atom, Not, PDDLError, Probabilistic, Variable, When
from plp_rosplan.pddl.reader import read_domain, read_domain_file, read_problem, read_problem_file
from plp_rosplan.pddl.walk import effect_parts
from plp_rosplan.pddl.writer import write_domain, write_problem
from plp_rosplan.planner.determinisation import MAX_OUTCOMES, all_outcomes, original_plan
from plp_rosplan.planner.plan_command import main
from plp_rosplan.planner.portfolio import solve
from plp_rosplan.planner.up_engines import configure_environment
from plp_rosplan.plans.plan_lines import read_plan_lines

DOORS = Path(__file__).resolve().parents[2] / "fixtures" / "planning_corpus" / "ppddl_doors"
DOMAIN, PROBLEM = DOORS / "domain.ppddl", DOORS / "problem.ppddl"

COIN = """(define (domain coin) (:requirements :probabilistic-effects)
  (:predicates (heads) (tails) (edge) (tossed))
  (:action toss :parameters () :precondition (not (tossed))
    :effect (and (tossed) (probabilistic 0.5 (heads) 0.3 (tails))))
  (:action look :parameters () :precondition (tossed) :effect (edge)))"""


def coin(goal: str):
    domain = read_domain(COIN, "coin.ppddl")
    problem = read_problem(f"(define (problem p) (:domain coin) (:goal {goal}))", "p.ppddl", domain)
    return domain, problem


def test_a_pddl_problem_is_left_alone():
    domain = read_domain("(define (domain d) (:predicates (p)) (:action a :parameters () :effect (p)))")
    problem = read_problem("(define (problem q) (:domain d) (:goal (p)))", "", domain)
    assert all_outcomes(domain, problem) is None


def test_each_outcome_and_the_remainder_becomes_an_action_with_its_likelihood_as_cost():
    determinised = all_outcomes(*coin("(heads)"))
    assert determinised is not None
    toss = {a.name: a for a in determinised.domain.actions if a.name.startswith("toss")}
    assert sorted(toss) == ["toss_outcome1", "toss_outcome2", "toss_outcome3"]
    assert determinised.original_names == {name: "toss" for name in toss}

    def parts(name):
        return toss[name].effect.operands

    # 1 per action, plus round(-1000 ln p): 0.5 -> 693, 0.3 -> 1204, the remainder 0.2 -> 1609
    assert parts("toss_outcome1")[:2] == (Atom("tossed", ()), Atom("heads", ()))
    assert parts("toss_outcome1")[-1].value.value == 694
    assert parts("toss_outcome2")[1] == Atom("tails", ())
    assert parts("toss_outcome2")[-1].value.value == 1205
    assert parts("toss_outcome3")[:-1] == (Atom("tossed", ()), And(()))
    assert parts("toss_outcome3")[-1].value.value == 1610
    look = determinised.domain.action("look")
    assert look.effect.operands[0] == Atom("edge", ()) and look.effect.operands[1].value.value == 1
    assert determinised.problem.metric.optimization == "minimize"
    assert ":probabilistic-effects" not in determinised.domain.requirements


def test_the_users_metric_keeps_the_costs_as_written():
    domain = read_domain(COIN.replace("(:predicates", "(:functions (effort)) (:predicates"), "c.ppddl")
    problem = read_problem(
        "(define (problem p) (:domain coin) (:init (= (effort) 0)) (:goal (heads))"
        " (:metric minimize (effort)))",
        "p.ppddl",
        domain,
    )
    determinised = all_outcomes(domain, problem)
    assert determinised.problem.metric == problem.metric
    assert all(
        not isinstance(part, Assign)
        for a in determinised.domain.actions
        for part in getattr(a.effect, "operands", ())
    )


def test_a_nested_choice_and_one_under_a_condition_are_outcomes_too():
    text = """(define (domain n) (:requirements :probabilistic-effects :conditional-effects)
      (:predicates (a) (b) (c) (d))
      (:action go :parameters ()
        :effect (and (when (a) (probabilistic 0.5 (b)))
                     (probabilistic 0.6 (probabilistic 0.5 (c) 0.5 (d)) 0.4 (a)))))"""
    domain = read_domain(text)
    problem = read_problem("(define (problem p) (:domain n) (:goal (d)))", "", domain)
    determinised = all_outcomes(domain, problem)
    # (b or nothing) x (c, d, a): 6 actions
    assert len(determinised.domain.actions) == 6
    effects = [a.effect.operands[:-1] for a in determinised.domain.actions]
    assert (When(Atom("a", ()), Atom("b", ())), Atom("d", ())) in effects
    assert (When(Atom("a", ()), And(())), Atom("a", ())) in effects


def test_an_action_with_too_many_outcome_combinations_is_refused_with_its_name():
    branches = " ".join(f"(probabilistic 0.5 (p{i}))" for i in range(7))  # 2^7 = 128 combinations
    predicates = " ".join(f"(p{i})" for i in range(7))
    domain = read_domain(
        f"(define (domain big) (:predicates {predicates}) "
        f"(:action many :parameters () :effect (and {branches})))",
        "big.ppddl",
    )
    problem = read_problem("(define (problem p) (:domain big) (:goal (p0)))", "", domain)
    with pytest.raises(PDDLError, match=rf"action 'many' has .* more than {MAX_OUTCOMES}: split it"):
        all_outcomes(domain, problem)


def test_outcome_names_do_not_take_a_name_the_domain_has():
    text = COIN.replace(
        "(:action look", "(:action toss_outcome1 :parameters () :effect (edge)) (:action look"
    )
    domain = read_domain(text)
    problem = read_problem("(define (problem p) (:domain coin) (:goal (heads)))", "", domain)
    determinised = all_outcomes(domain, problem)
    names = [a.name for a in determinised.domain.actions]
    assert len(names) == len(set(names))
    assert determinised.original_names["toss_outcome1_2"] == "toss"
    assert "toss_outcome1" not in determinised.original_names  # the user's own action stays its own


def test_the_plan_names_the_domains_actions():
    plan = "0.000: (toss_outcome2)  [0.001]\n0.001: (look)  [0.001]\n"
    assert (
        original_plan(plan, {"toss_outcome2": "toss"}) == "0.000: (toss)  [0.001]\n0.001: (look)  [0.001]\n"
    )


# ---------------------------------------------------------------- the office rounds fixture


def _doors():
    domain = read_domain_file(str(DOMAIN))
    return domain, read_problem_file(str(PROBLEM), domain)


def _replay_most_likely(plan_text: str) -> set:
    """The plan run on the PPDDL model as written, each probabilistic effect taking its most likely
    outcome; fails on an inapplicable step."""
    domain = read_domain_file(str(DOMAIN))
    problem = read_problem_file(str(PROBLEM), domain)
    state = {(f.atom.predicate, tuple(t.name for t in f.atom.args)) for f in problem.facts}

    def holds(formula, bind):
        if isinstance(formula, And):
            return all(holds(f, bind) for f in formula.operands)
        if isinstance(formula, Not):
            return not holds(formula.operand, bind)
        return (formula.predicate, tuple(bind.get(t.name, t.name) for t in formula.args)) in state

    def apply(effect, bind, adds, deletes):
        if isinstance(effect, And):
            for part in effect.operands:
                apply(part, bind, adds, deletes)
        elif isinstance(effect, Probabilistic):
            best = max(range(len(effect.outcomes)), key=lambda i: effect.probabilities[i])
            apply(effect.outcomes[best], bind, adds, deletes)
        elif isinstance(effect, Not):
            deletes.add(
                (effect.operand.predicate, tuple(bind.get(t.name, t.name) for t in effect.operand.args))
            )
        elif isinstance(effect, Atom):
            adds.add((effect.predicate, tuple(bind.get(t.name, t.name) for t in effect.args)))

    for line in read_plan_lines(plan_text):
        action = domain.action(line.name)
        assert action is not None, f"{line.name} is not an action of the domain"
        bind = {p.name: value for p, value in zip(action.params, line.arguments)}
        assert holds(action.condition, bind), f"step {line.line} ({line.name}) is not applicable"
        adds, deletes = set(), set()
        apply(action.effect, bind, adds, deletes)
        state = (state - deletes) | adds
    return state


def test_the_office_rounds_plan_works_when_every_outcome_is_the_likely_one():
    result = solve(str(DOMAIN), str(PROBLEM), 20.0, 0.3)
    assert result.found, result.describe()
    assert "all-outcomes determinisation" in result.describe()
    state = _replay_most_likely(result.plan)
    assert ("visited", ("wp3",)) in state and ("robot_at", ("kenny", "wp2")) in state
    # the doors wp0->wp1->wp2->wp3 are shut: each is opened, none is counted on to be open already
    names = [line.name for line in read_plan_lines(result.plan)]
    assert names.count("open_door") == 3 and "dock" not in names


def test_the_determinised_model_and_its_plan_pass_an_independent_validator(tmp_path):
    determinised = all_outcomes(*_doors())
    domain_path, problem_path = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    domain_path.write_text(write_domain(determinised.domain))
    problem_path.write_text(write_problem(determinised.problem))
    result = solve(str(domain_path), str(problem_path), 20.0, 0.3)
    assert result.found, result.describe()
    configure_environment()
    parsed = PDDLReader().parse_problem(str(domain_path), str(problem_path))
    steps = [
        ActionInstance(parsed.action(line.name), [parsed.object(a) for a in line.arguments])
        for line in read_plan_lines(result.plan)
    ]
    with PlanValidator(problem_kind=parsed.kind) as validator:
        assert validator.validate(parsed, SequentialPlan(steps)).status.name == "VALID"


def test_plan_on_a_ppddl_pair_exits_0_with_the_domains_action_names(capsys):
    status = main([str(DOMAIN), str(PROBLEM)])
    out, err = capsys.readouterr()
    assert status == 0, err
    assert "_outcome" not in out and "(goto_waypoint kenny wp2 wp3 d23)" in out
    assert "PPDDL:" in err


def test_a_variable_outcome_keeps_its_parameters():
    determinised = all_outcomes(*_doors())
    goto = determinised.domain.action("goto_waypoint_outcome1")
    assert [p.name for p in goto.params] == ["?r", "?from", "?to", "?d"]
    assert Atom("visited", (Variable("?to"),)) in list(effect_parts(goto.effect))
    assert not any(isinstance(p, Assign) and p.target.name == "reward" for p in effect_parts(goto.effect))
    # the reward is a utility, not a state: gone from the determinised model
    assert determinised.domain.function("reward") is None
    assert all(f.term.name != "reward" for f in determinised.problem.functions)
