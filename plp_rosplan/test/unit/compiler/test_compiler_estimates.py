"""Durations from runtime distributions, costs from success probabilities."""

import math

import pytest
from compiler_support import compile_plps, messages

from plp_rosplan.compiler.estimates import action_cost, success_probability
from plp_rosplan.plp.conditions import FormulaCondition
from plp_rosplan.plp.expression_tree import Boolean, Comparison, Name, Number
from plp_rosplan.plp.plp_model import (
    AchievePLP,
    ConditionalDistribution,
    ConditionalProbability,
    CorrectParameterObservation,
    DetectPLP,
    Exponential,
    FailureMode,
    Gamma,
    MaintainPLP,
    Normal,
    ObservePLP,
    OtherDistribution,
    Probability,
    ProbabilityTable,
    RuntimeTable,
    Uniform,
)

CLEAR = FormulaCondition("clear", Name("clear_path"), Comparison.EQ, Boolean(True))


def p(value: float) -> ProbabilityTable:
    return ProbabilityTable(Probability(Number(value)))


def duration_of(runtime: RuntimeTable | None) -> int:
    compiled = compile_plps(AchievePLP(name="go", runtime_given_success=runtime))
    return compiled.schemas[0].duration


@pytest.mark.parametrize(
    "distribution, seconds",
    [
        (Uniform(Number(2), Number(5)), 4),  # 3.5 rounds to 4
        (Normal(Number(8), Number(5)), 8),
        (Gamma(Number(2), Number(1.5)), 3),
        (Exponential(Number(0.25)), 4),
    ],
)
def test_duration_is_the_expected_runtime_in_whole_seconds(distribution, seconds):
    assert duration_of(RuntimeTable(distribution)) == seconds


def test_conditional_runtime_uses_the_mean_of_the_entries_and_says_so():
    table = RuntimeTable(
        conditional=(
            ConditionalDistribution(CLEAR, Normal(Number(4), Number(1))),
            ConditionalDistribution(CLEAR, Normal(Number(8), Number(1))),
        ),
        line=3,
    )
    compiled = compile_plps(AchievePLP(name="go", runtime_given_success=table))
    assert compiled.schemas[0].duration == 6
    assert any(
        "runtime_given_success depends on conditions: the mean of its 2 entries (6 s)" in m
        for m in messages(compiled)
    )


@pytest.mark.parametrize(
    "runtime, reason",
    [
        (RuntimeTable(Uniform(Name("distance"), Number(5))), "depends on run-time values (distance)"),
        (RuntimeTable(OtherDistribution("bimodal")), "other_dist (bimodal) has no numbers to compute"),
        (RuntimeTable(Exponential(Number(0))), "the rate must be positive"),
        (None, "no runtime_given_success is given"),
    ],
)
def test_duration_falls_back_to_the_default_and_reports_why(runtime, reason):
    compiled = compile_plps(AchievePLP(name="go", runtime_given_success=runtime))
    assert compiled.schemas[0].duration == 10
    assert any(reason in m and "the default 10 s is used" in m for m in messages(compiled))


def test_maintain_uses_time_until_true_without_a_runtime_and_detect_the_default():
    maintain = MaintainPLP(name="hold", time_until_true=RuntimeTable(Uniform(Number(1), Number(3))))
    detect = DetectPLP(name="spot")
    compiled = compile_plps(maintain, detect)
    assert [s.duration for s in compiled.schemas] == [2, 10]
    assert any("detect PLPs give no runtime" in m for m in messages(compiled))


def test_cost_is_minus_thousand_natural_log_of_the_probability():
    assert action_cost(1.0) == 0
    assert action_cost(0.5) == round(1000 * math.log(2))
    assert action_cost(0.0) == action_cost(0.001) == 6908


def test_conditional_success_probability_is_the_mean_of_its_entries_and_reported():
    table = ProbabilityTable(
        conditional=(
            ConditionalProbability(CLEAR, Probability(Number(0.95))),
            ConditionalProbability(CLEAR, Probability(Number(0))),
        ),
        line=8,
    )
    probability, notes = success_probability(AchievePLP(name="go", success_probability=table))
    assert probability == pytest.approx(0.475)
    assert notes[0].line == 8 and "the mean of its 2 entries (0.475)" in notes[0].note


def test_success_probability_falls_back_on_failure_probabilities():
    general = AchievePLP(name="a", general_failure_probability=p(0.2))
    modes = AchievePLP(
        name="b", failure_modes=(FailureMode(None, "slip", p(0.1)), FailureMode(None, "drop", p(0.3)))
    )
    assert success_probability(general)[0] == pytest.approx(0.8)
    assert success_probability(modes)[0] == pytest.approx(0.6)


def test_observe_success_is_observing_and_observing_right():
    plp = ObservePLP(
        name="o",
        failure_to_observe_probability=p(0.1),
        correct_param_observation_probability=CorrectParameterObservation(p(0.9)),
    )
    interval = ObservePLP(
        name="i",
        failure_to_observe_probability=p(0.5),
        correct_param_observation_probability=CorrectParameterObservation(confidence_level=0.8),
    )
    assert success_probability(plp)[0] == pytest.approx(0.81)
    assert success_probability(interval)[0] == pytest.approx(0.4)


def test_no_probability_means_certain_success_and_is_reported():
    probability, notes = success_probability(AchievePLP(name="go"))
    assert probability == 1.0
    assert "no success probability is given; p = 1 (cost 0) is used" in notes[0].note


def test_a_probability_that_depends_on_run_time_values_is_left_out_and_reported():
    plp = DetectPLP(name="d", success_prob_given_condition=ProbabilityTable(Probability(Name("visibility"))))
    probability, notes = success_probability(plp)
    assert probability == 1.0
    assert (
        "success_prob_given_condition is not a constant (it depends on run-time values "
        "(visibility)); it is left out of the cost" in notes[0].note
    )
