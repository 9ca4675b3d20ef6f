"""What an observe-condition or detect module's success says about the world: facts and their value.

An observe-parameter PLP's knowledge (``kv_<value>``) is an ordinary effect of its compiled action,
applied with the other at-end effects; its value goes to the message store.  A condition observation
is different: whether ``open(door1)`` is true or false is only known when the result arrives, so the
dispatcher writes it then, with the literals the compiler says the action senses (a negated literal
is observed false when the condition is observed true).  A detection is a condition observed true.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from plp_rosplan.compiler.mapping import FactPattern
from plp_rosplan.plp.kinds import profile
from plp_rosplan.plp.plp_model import PLP
from plp_rosplan.runs.termination import truthy
from plp_rosplan.runs.values import ParameterValues


@dataclass(frozen=True)
class ObservedFact:
    predicate: str
    args: tuple[str, ...]
    value: bool

    def text(self) -> str:
        return f"({' '.join((self.predicate, *self.args))}) = {str(self.value).lower()}"


def condition_observed(plp: PLP, values: ParameterValues) -> bool | None:
    """The truth a successful run observed: the result parameter of a condition observation, True
    for a detection, None for PLPs that observe no condition."""
    kind = profile(plp)
    if kind.senses_truth(plp):
        return True
    name = kind.sensed_value_name(plp)
    result = plp.parameter(name) if name is not None else None
    if result is None or not values.has_fresh(result):
        return None
    return truthy(values.value(result))


def observed_facts(
    plp: PLP, sensed: Sequence[FactPattern], values: ParameterValues, bindings: Mapping[str, str]
) -> tuple[ObservedFact, ...]:
    """The sensed literals, grounded with the dispatched parameters, with the values observed."""
    truth = condition_observed(plp, values)
    if truth is None:
        return ()
    facts = []
    for pattern in sensed:
        predicate, args = pattern.ground(bindings)
        facts.append(ObservedFact(predicate, args, truth if pattern.positive else not truth))
    return tuple(facts)
