"""Three-valued truth of PLP conditions for monitoring: a condition holds, fails, or is undecided.

A monitor often cannot decide a condition: it reads a non-observable parameter, a topic has not
published yet, or a predicate needs a knowledge base the monitor does not have.  The PLP language's
evaluator raises :class:`EvaluationError` then; here that becomes ``None`` with the reason kept, so
estimates can say which conditions were unknown instead of guessing.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from plp_rosplan.plp.conditions import Condition, QuantifiedVariable, World, evaluate_condition
from plp_rosplan.plp.evaluation import Environment, EvaluationError


@dataclass(frozen=True)
class Truth:
    """``value`` is True, False or None (undecided, with ``reason``)."""

    value: bool | None
    reason: str = ""


def decide(condition: Condition, env: Environment, world: World) -> Truth:
    try:
        return Truth(bool(evaluate_condition(condition, env, world)))
    except EvaluationError as error:
        return Truth(None, str(error))


def decide_all(conditions: Iterable[Condition], env: Environment, world: World) -> Truth:
    """The conjunction (a PLP condition list): False if any fails, undecided if any is undecided."""
    undecided: Truth | None = None
    for condition in conditions:
        truth = decide(condition, env, world)
        if truth.value is False:
            return truth
        if truth.value is None and undecided is None:
            undecided = truth
    return undecided or Truth(True)


class NoFacts:
    """A world for a monitor without a knowledge base: every predicate and quantifier is undecided."""

    def holds(self, predicate: str, args: tuple[Any, ...]) -> bool:
        shown = ", ".join(str(a) for a in args)
        raise EvaluationError(
            f"the fact {predicate}({shown}) is not known to the monitor (no knowledge base)"
        )

    def objects(self, variable: QuantifiedVariable) -> Iterable[Any]:
        raise EvaluationError(
            f"the objects '{variable.name}' ranges over are not known to the monitor (no knowledge base)"
        )
