"""One profile per PLP kind: what the kind means, asked by the compiler, the dispatchers and the monitor.

Each profile answers from the PLP's own sections, so that the code using it never tells the kinds
apart itself: which condition a run makes true or holds, which one it senses, where its success
probability and runtimes are written, how its run ends.  ``profile(plp)`` finds the profile of a PLP
by its model class; a new kind is a model class and a profile registered here.

**The success probability** of a run, one rule for every user (:class:`SuccessTables`): the PLP's
success probability when it gives one, else the complement of its general failure probability (an
observe PLP: of its failure-to-observe probability).  The compiler and the monitor differ in two
places, on purpose:

- with neither given, the compiler uses one minus the sum of the failure modes' probabilities; the
  monitor does not, because it checks each number it reports against outcomes, and failure modes
  need not cover every way to fail, so their complement is no success probability to calibrate;
- for an observe PLP the compiler multiplies in the probability that the observation is correct
  (the planner sees one number per action, how likely its effect is true after it), falling back to
  a parameter observation's confidence level; the monitor reports correctness apart, as a table.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Generic, TypeVar

from plp_rosplan.plp.conditions import Condition, ParameterRef
from plp_rosplan.plp.plp_model import (
    PLP,
    AchievePLP,
    ConditionObservation,
    DetectPLP,
    FailureMode,
    MaintainPLP,
    ObservePLP,
    ParameterObservation,
    PLPKind,
    ProbabilityTable,
    Repeat,
    RuntimeTable,
    Termination,
    TimeException,
)


@dataclass(frozen=True)
class SuccessTables:
    """Where a PLP states how likely a run is to succeed; the module docstring gives the rule.

    ``success``: P(success); ``failure``: P(failure), whose complement is the success probability
    when ``success`` is not given; ``failure_modes``: the compiler's last resort; ``correctness`` and
    ``confidence_level``: how likely an observation is right (observe PLPs only)."""

    success: ProbabilityTable | None = None
    success_label: str = "success_probability"
    failure: ProbabilityTable | None = None
    failure_label: str = "general_failure_probability"
    failure_modes: tuple[FailureMode, ...] = ()
    correctness: ProbabilityTable | None = None
    correctness_label: str = ""
    confidence_level: float | None = None


P = TypeVar("P", bound=PLP)


class KindProfile(Generic[P]):
    """What one kind of PLP means.  The class attributes are the same for every PLP of the kind;
    the methods read one PLP's sections."""

    model: ClassVar[type[PLP]]
    kind: ClassVar[PLPKind]
    senses: ClassVar[bool] = False
    """A run makes something known (a condition's truth, a value) rather than changing the world."""
    holds_while_running: ClassVar[bool] = False
    """The module keeps a condition true while it runs (the planner protects it over the action)."""
    runs_on: ClassVar[bool] = False
    """A service answer only starts the module, which runs on until its PLP says it is done; it is
    stopped once it succeeded."""
    answer_awaits_evidence: ClassVar[bool] = True
    """A module's success answer while the PLP's own success condition is decidably false does not
    end the run: what the module did has not shown yet in the values the PLP reads."""
    all_failure_terminations: ClassVar[bool] = True
    """The failure termination conditions end a run together (a conjunction) rather than each."""

    def success_tables(self, plp: P) -> SuccessTables:
        return SuccessTables()

    def runtime_given_success(self, plp: P) -> RuntimeTable | None:
        return None

    def runtime_given_failure(self, plp: P) -> RuntimeTable | None:
        return None

    def planned_runtime(self, plp: P) -> tuple[RuntimeTable | None, str] | None:
        """The table whose mean is the action's duration and its element name; None when the
        kind has no runtime at all (the compiler's default applies)."""
        return self.runtime_given_success(plp), "runtime_given_success"

    def failure_modes(self, plp: P) -> tuple[FailureMode, ...]:
        return ()

    def failure_terminations(self, plp: P) -> tuple[Termination, ...]:
        return ()

    def success_terminations(self, plp: P) -> tuple[Condition, ...]:
        """Conditions that, besides the goal, say a run succeeded."""
        return ()

    def time_exceptions(self, plp: P) -> tuple[TimeException, ...]:
        """Terminations after a time, which a run's deadline must leave room for."""
        return tuple(t for t in self.failure_terminations(plp) if isinstance(t, TimeException))

    def made_true(self, plp: P) -> Condition | None:
        """The condition a successful run makes hold (read as the action's effects)."""
        return None

    def held_condition(self, plp: P) -> Condition | None:
        """The condition the module keeps true while it runs."""
        return None

    def initially_true(self, plp: P) -> bool | None:
        """Whether the held condition holds already when the module starts (None: not said)."""
        return None

    def time_until_true(self, plp: P) -> RuntimeTable | None:
        return None

    def sensed_condition(self, plp: P) -> Condition | None:
        """The condition a sensing run finds true or false."""
        return None

    def sensed_value_name(self, plp: P) -> str | None:
        """The name of the value a sensing run makes known (its result parameter)."""
        return None

    def observed_parameter(self, plp: P) -> ParameterRef | None:
        """The parameter whose value an observe-parameter run makes known."""
        return None

    def senses_truth(self, plp: P) -> bool:
        """Whether success itself says the sensed condition holds (a detection), rather than a
        result parameter telling whether it does."""
        return False

    def repeat(self, plp: P) -> Repeat | None:
        return None


E = TypeVar("E", AchievePLP, MaintainPLP)


class _ChangingProfile(KindProfile[E]):
    """What achieve and maintain PLPs share: they change the world, and state their success, a
    general failure and failure modes, and runtimes given success and given failure."""

    def success_tables(self, plp: E) -> SuccessTables:
        return SuccessTables(
            success=plp.success_probability,
            failure=plp.general_failure_probability,
            failure_modes=plp.failure_modes,
        )

    def runtime_given_success(self, plp: E) -> RuntimeTable | None:
        return plp.runtime_given_success

    def runtime_given_failure(self, plp: E) -> RuntimeTable | None:
        return plp.runtime_given_failure

    def failure_modes(self, plp: E) -> tuple[FailureMode, ...]:
        return plp.failure_modes


class AchieveProfile(_ChangingProfile[AchievePLP]):
    model = AchievePLP
    kind = PLPKind.ACHIEVE

    def failure_terminations(self, plp: AchievePLP) -> tuple[Termination, ...]:
        return plp.failure_termination_conditions

    def success_terminations(self, plp: AchievePLP) -> tuple[Condition, ...]:
        return plp.success_termination_conditions

    def made_true(self, plp: AchievePLP) -> Condition | None:
        return plp.achievement_goal

    def repeat(self, plp: AchievePLP) -> Repeat | None:
        return plp.repeat


class MaintainProfile(_ChangingProfile[MaintainPLP]):
    model = MaintainPLP
    kind = PLPKind.MAINTAIN
    holds_while_running = True
    runs_on = True
    answer_awaits_evidence = False
    all_failure_terminations = False

    def planned_runtime(self, plp: MaintainPLP) -> tuple[RuntimeTable | None, str] | None:
        if plp.runtime_given_success is None and plp.time_until_true is not None:
            return plp.time_until_true, "time_until_true"
        return plp.runtime_given_success, "runtime_given_success"

    def failure_terminations(self, plp: MaintainPLP) -> tuple[Termination, ...]:
        return plp.failure_termination_conditions

    def time_exceptions(self, plp: MaintainPLP) -> tuple[TimeException, ...]:
        ends = (plp.success_termination_condition, *plp.failure_termination_conditions)
        return tuple(t for t in ends if isinstance(t, TimeException))

    def made_true(self, plp: MaintainPLP) -> Condition | None:
        return plp.maintained_condition

    def held_condition(self, plp: MaintainPLP) -> Condition | None:
        return plp.maintained_condition

    def initially_true(self, plp: MaintainPLP) -> bool | None:
        return plp.initially_true

    def time_until_true(self, plp: MaintainPLP) -> RuntimeTable | None:
        return plp.time_until_true


class ObserveProfile(KindProfile[ObservePLP]):
    model = ObservePLP
    kind = PLPKind.OBSERVE
    senses = True

    def success_tables(self, plp: ObservePLP) -> SuccessTables:
        given = plp.correct_param_observation_probability
        correctness, label = (
            plp.correct_condition_observation_probability,
            "correct_condition_observation_probability",
        )
        if correctness is None and given is not None:
            correctness, label = given.probability_given_observed_value, "probability_given_observed_value"
        return SuccessTables(
            failure=plp.failure_to_observe_probability,
            failure_label="failure_to_observe_probability",
            correctness=correctness,
            correctness_label=label,
            confidence_level=given.confidence_level if given is not None else None,
        )

    def runtime_given_success(self, plp: ObservePLP) -> RuntimeTable | None:
        return plp.runtime_given_success

    def runtime_given_failure(self, plp: ObservePLP) -> RuntimeTable | None:
        return plp.runtime_given_failure

    def failure_terminations(self, plp: ObservePLP) -> tuple[Termination, ...]:
        return plp.failure_termination_conditions

    def sensed_condition(self, plp: ObservePLP) -> Condition | None:
        goal = plp.observation_goal
        return goal.condition if isinstance(goal, ConditionObservation) else None

    def sensed_value_name(self, plp: ObservePLP) -> str | None:
        goal = plp.observation_goal
        return goal.result_parameter_name if isinstance(goal, ConditionObservation) else None

    def observed_parameter(self, plp: ObservePLP) -> ParameterRef | None:
        goal = plp.observation_goal
        return goal.parameter if isinstance(goal, ParameterObservation) else None

    def repeat(self, plp: ObservePLP) -> Repeat | None:
        return plp.repeat


class DetectProfile(KindProfile[DetectPLP]):
    model = DetectPLP
    kind = PLPKind.DETECT
    senses = True
    runs_on = True

    def success_tables(self, plp: DetectPLP) -> SuccessTables:
        return SuccessTables(
            success=plp.success_prob_given_condition, success_label="success_prob_given_condition"
        )

    def planned_runtime(self, plp: DetectPLP) -> tuple[RuntimeTable | None, str] | None:
        return None  # the detect schema has no runtime

    def failure_terminations(self, plp: DetectPLP) -> tuple[Termination, ...]:
        return plp.failure_termination_conditions

    def sensed_condition(self, plp: DetectPLP) -> Condition | None:
        return plp.detection_goal

    def sensed_value_name(self, plp: DetectPLP) -> str | None:
        return plp.result_parameter_name or plp.name  # without a result parameter: its own name

    def senses_truth(self, plp: DetectPLP) -> bool:
        return True


PROFILES: dict[type[PLP], KindProfile[Any]] = {
    p.model: p for p in (AchieveProfile(), MaintainProfile(), ObserveProfile(), DetectProfile())
}
"""Model class -> the profile of its kind."""


def profile(plp: PLP) -> KindProfile[Any]:
    """The profile of ``plp``'s kind."""
    found = PROFILES.get(type(plp))
    if found is None:
        raise TypeError(f"no kind profile for {type(plp).__name__}: register one in plp_rosplan.plp.kinds")
    return found
