"""PO mode: the plan's assumptions about facts nobody has observed, and their revision.

The compiler lists, for a PO problem, each fact it assumed (true or false) without knowing it, and
how (:mod:`plp_rosplan.compiler.assumption_file`): STRONG (treated as known), WEAK (an action can
change it), WEAKNC (it can only be sensed).
When the world refutes one, the dispatcher corrects the KB and asks the supervisor to replan:

- an observation of an assumed fact with the other value refutes it at once (the observation itself
  is already written to the KB);
- a failed action refutes an assumption among its preconditions: the first one not yet revised, in
  the operator's precondition order, STRONG before WEAK and WEAKNC (a weak assumption had to be
  made known before the plan could rely on it, so it is the less likely culprit).  It becomes known
  with the other value.

Each assumption is revised at most once; a confirmed one (observed with the assumed value) is no
longer an assumption.  Unlike the 2017 assumption manager there is no enumeration of assignments:
the next failure revises the next candidate.

An observation is checked against the running plan first (:func:`plan_relies_on`): a replan is
asked for only when an action of the plan not yet dispatched has a condition on the refuted fact
with the assumed value (the fact itself, or its ``know_`` / ``know_not_`` atom), so that it is
replanned before that action fails; a refuted fact that no coming action needs changes only the
KB.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass

from plp_rosplan.compiler.assumption_file import Assumption, Strength
from plp_rosplan.compiler.naming import know_false, know_true
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.plans.action_effects import FactUpdate
from plp_rosplan.plans.plan_model import PlanAction
from plp_rosplan.plp_dispatcher.kb_writes import Atom, atom_key, observed_updates

STRENGTH_ORDER = (Strength.STRONG, Strength.WEAK, Strength.WEAKNC)


def _atom(assumption: Assumption) -> Atom:
    return atom_key(assumption.predicate, assumption.args)


def _text(assumption: Assumption) -> str:
    return f"({' '.join((assumption.predicate, *assumption.args))})"


@dataclass(frozen=True)
class Revision:
    assumption: Assumption

    @property
    def new_value(self) -> bool:
        return not self.assumption.value

    def describe(self) -> str:
        a = self.assumption
        return (
            f"the {a.strength.value} assumption {_text(a)} = {str(a.value).lower()} is revised to "
            f"{str(self.new_value).lower()}"
        )

    def updates(self, labels: Callable[[str], Sequence[str] | None]) -> list[FactUpdate]:
        a = self.assumption
        declared = labels(a.predicate)
        if declared is None or len(declared) != len(a.args):
            return []
        return observed_updates(a.predicate, a.args, declared, self.new_value, True)


class AssumptionBook:
    """The assumptions still standing, by fact."""

    def __init__(self, assumptions: Iterable[Assumption]):
        self._open: dict[Atom, Assumption] = {_atom(a): a for a in assumptions}

    def __len__(self) -> int:
        return len(self._open)

    def refuted_by_observation(self, fact: tuple[str, Sequence[str]], value: bool) -> Revision | None:
        assumption = self._open.pop(atom_key(fact[0], fact[1]), None)
        if assumption is None or assumption.value == value:
            return None
        return Revision(assumption)

    def refuted_by_failure(self, details: OperatorDetails, bindings: Mapping[str, str]) -> Revision | None:
        positive = (
            *details.at_start_simple_condition,
            *details.over_all_simple_condition,
            *details.at_end_simple_condition,
        )
        negative = (
            *details.at_start_neg_condition,
            *details.over_all_neg_condition,
            *details.at_end_neg_condition,
        )
        relied_on: list[Assumption] = []
        for refs, value in ((positive, True), (negative, False)):
            for ref in refs:
                atom = atom_key(ref.name, (bindings.get(k, k) for k, _ in ref.typed_parameters))
                assumption = self._open.get(atom)
                if assumption is not None and assumption.value == value:
                    relied_on.append(assumption)
        if not relied_on:
            return None
        culprit = min(relied_on, key=lambda a: STRENGTH_ORDER.index(a.strength))
        del self._open[_atom(culprit)]
        return Revision(culprit)


def _conditions(details: OperatorDetails, bindings: Mapping[str, str]) -> tuple[set[Atom], set[Atom]]:
    """The action's (positive, negative) condition atoms, grounded."""

    def ground(refs) -> set[Atom]:
        return {atom_key(r.name, (bindings.get(k, k) for k, _ in r.typed_parameters)) for r in refs}

    positive = ground(
        (
            *details.at_start_simple_condition,
            *details.over_all_simple_condition,
            *details.at_end_simple_condition,
        )
    )
    negative = ground(
        (*details.at_start_neg_condition, *details.over_all_neg_condition, *details.at_end_neg_condition)
    )
    return positive, negative


def plan_relies_on(
    assumption: Assumption,
    actions: Iterable[PlanAction],
    operator: Callable[[str], OperatorDetails | None],
) -> PlanAction | None:
    """The first of ``actions`` with a condition on the assumed fact at its assumed value."""
    name, args = assumption.predicate, assumption.args
    if assumption.value:
        wanted, unwanted = {atom_key(name, args), atom_key(know_true(name), args)}, set()
    else:
        wanted, unwanted = {atom_key(know_false(name), args)}, {atom_key(name, args)}
    for action in actions:
        details = operator(action.name)
        if details is None:
            continue
        positive, negative = _conditions(details, action.bindings)
        if positive & wanted or negative & unwanted:
            return action
    return None
