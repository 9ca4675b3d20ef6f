"""What ROSPlan's ``simulatedAction`` does for one dispatched action, without the ROS plumbing.

An action is "executed" by applying its at-start effects, waiting its duration, and applying its
at-end effects on success.  A simulated failure rolls the at-start effects back (``effects.undo``;
ROSPlan leaves them, which strands e.g. a robot whose ``robot_at`` was deleted at start, so that no
replanning can help).
"""

from __future__ import annotations

import random
from collections.abc import Iterable

from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.plans.action_effects import FactUpdate, PredicateLabels, effect_updates
from plp_rosplan.plans.plan_model import PlanAction


class MalformedDispatch(ValueError):
    """An ActionDispatch that lacks parameters of the operator."""


class SimulatedBehaviour:
    def __init__(
        self,
        details: OperatorDetails,
        predicate_labels: PredicateLabels,
        duration: float = -1.0,
        duration_stddev: float = 0.0,
        probability: float = 1.0,
        seed: int | None = None,
        sensed: Iterable[str] = (),
    ):
        """``predicate_labels(name)``: the predicate's declared parameter names (the keys of the facts
        written to the KB); ``duration`` < 0 means "as planned"; sensed predicates are left alone."""
        self.action_name = details.formula.name
        self._details = details
        self._labels = predicate_labels
        self._duration = duration
        self._stddev = duration_stddev
        self._probability = probability
        self._random = random.Random(seed)
        self._sensed = frozenset(sensed)
        self.parameter_keys = tuple(key for key, _ in details.formula.typed_parameters)

    def bindings(self, action: PlanAction) -> dict[str, str]:
        given = action.bindings
        missing = [key for key in self.parameter_keys if key not in given]
        if missing:
            raise MalformedDispatch(
                f"action {action.action_id} {action.name}: no value for parameter(s) "
                f"{', '.join(missing)} (expected keys {', '.join(self.parameter_keys)})"
            )
        return given

    def start_effects(self, bindings: dict[str, str]) -> list[FactUpdate]:
        return effect_updates(self._details, bindings, self._labels, self._sensed, "start")

    def end_effects(self, bindings: dict[str, str]) -> list[FactUpdate]:
        return effect_updates(self._details, bindings, self._labels, self._sensed, "end")

    def duration(self, planned: float) -> float:
        mean = planned if self._duration < 0 else self._duration
        if self._stddev > 0:
            return max(0.0, self._random.gauss(mean, self._stddev))
        return max(0.0, mean)

    @property
    def probability(self) -> float:
        return self._probability

    def succeeds(self) -> bool:
        return self._random.random() < self._probability
