"""The kind profiles: one per model class, and the one success rule they state."""

import pytest

from plp_rosplan.plp.conditions import ParameterRef
from plp_rosplan.plp.expression_tree import Number
from plp_rosplan.plp.kinds import PROFILES, profile
from plp_rosplan.plp.plp_model import (
    PLP,
    PLP_CLASSES,
    AchievePLP,
    ConditionObservation,
    CorrectParameterObservation,
    DetectPLP,
    FailureMode,
    MaintainPLP,
    ObservePLP,
    ParameterObservation,
    Probability,
    ProbabilityTable,
)


def p(value: float) -> ProbabilityTable:
    return ProbabilityTable(Probability(Number(value)))


def test_every_model_class_has_its_profile():
    assert set(PROFILES) == set(PLP_CLASSES.values())
    for model, kind in PROFILES.items():
        assert kind.model is model and kind.kind is model.kind


def test_a_kind_without_a_profile_says_where_to_register_it():
    class SurveyPLP(PLP):
        pass

    with pytest.raises(
        TypeError, match=r"no kind profile for SurveyPLP: register one in plp_rosplan\.plp\.kinds"
    ):
        profile(SurveyPLP(name="survey"))


def test_achieve_and_maintain_state_success_its_complement_and_failure_modes():
    modes = (FailureMode(None, "slip", p(0.1)),)
    for plp in (
        AchievePLP(
            name="a", success_probability=p(0.9), general_failure_probability=p(0.2), failure_modes=modes
        ),
        MaintainPLP(
            name="m", success_probability=p(0.9), general_failure_probability=p(0.2), failure_modes=modes
        ),
    ):
        tables = profile(plp).success_tables(plp)
        assert (tables.success, tables.failure, tables.failure_modes) == (p(0.9), p(0.2), modes)
        assert tables.correctness is None


def test_observe_success_is_the_complement_of_failing_to_observe_and_correctness_is_apart():
    condition = ObservePLP(
        name="o", failure_to_observe_probability=p(0.1), correct_condition_observation_probability=p(0.95)
    )
    tables = profile(condition).success_tables(condition)
    assert (tables.success, tables.failure, tables.correctness) == (None, p(0.1), p(0.95))
    assert tables.failure_label == "failure_to_observe_probability"
    interval = ObservePLP(
        name="i", correct_param_observation_probability=CorrectParameterObservation(confidence_level=0.8)
    )
    tables = profile(interval).success_tables(interval)
    assert (tables.correctness, tables.confidence_level) == (None, 0.8)


def test_what_each_kind_senses_holds_and_makes_true():
    goal = ParameterRef("door_open")
    observe = ObservePLP(name="o", observation_goal=ConditionObservation(goal, "open"))
    value = ObservePLP(name="v", observation_goal=ParameterObservation(ParameterRef("pose")))
    detect = DetectPLP(name="d", detection_goal=goal)
    keep = MaintainPLP(name="k", maintained_condition=goal, initially_true=False)
    go = AchievePLP(name="g", achievement_goal=goal)
    assert [profile(x).senses for x in (observe, detect, keep, go)] == [True, True, False, False]
    assert profile(observe).sensed_condition(observe) == goal
    assert profile(observe).sensed_value_name(observe) == "open"
    assert profile(value).observed_parameter(value) == ParameterRef("pose")
    assert profile(detect).sensed_value_name(detect) == "d"  # no result parameter: its own name
    assert profile(detect).senses_truth(detect) and not profile(observe).senses_truth(observe)
    assert profile(keep).holds_while_running and profile(keep).held_condition(keep) == goal
    assert profile(keep).initially_true(keep) is False
    assert profile(go).made_true(go) == goal and profile(go).held_condition(go) is None
    assert [profile(x).runs_on for x in (observe, detect, keep, go)] == [False, True, True, False]
