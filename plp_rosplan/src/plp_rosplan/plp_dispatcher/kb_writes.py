"""Knowledge-base updates of one dispatched action: its effects as the compiled domain states them,
and the values observe and detect modules report.

Effects come from the KB's ``domain/operator_details`` (the KB loaded the compiled domain), grounded
with the dispatched parameters and keyed by each predicate's declared labels, deletes before adds,
exactly as ROSPlan's action interfaces write them (:mod:`plp_rosplan.plans.action_effects`, shared with
the simulated action).  An action that fails or is cancelled has its at-start updates undone, so
that replanning starts from where the world was, but for the observed values it consumed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from plp_rosplan.compiler.naming import KNOWN_VALUE_PREFIX, know_false, know_true
from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE, fact
from plp_rosplan.pddl.details import OperatorDetails, grounded
from plp_rosplan.plans.action_effects import FactUpdate, PredicateLabels, effect_updates, grounded_fact
from plp_rosplan.plans.action_effects import undo as undo_updates

Atom = tuple[str, tuple[str, ...]]


def atom_key(name: str, args: Iterable[str]) -> Atom:
    """Facts compare case-insensitively in the KB (ROSPlan's matching rule), so keys are lower-cased."""
    return name.lower(), tuple(str(a).lower() for a in args)


class ActionEffects:
    """The updates of one operator, for any grounding of its parameters.  ``at_start`` and
    ``at_end`` raise ValueError for an effect on a predicate the KB does not declare."""

    def __init__(self, details: OperatorDetails, labels: PredicateLabels):
        self.details = details
        self._labels = labels
        self.parameter_keys = tuple(key for key, _ in details.formula.typed_parameters)

    def missing(self, bindings: Mapping[str, str]) -> list[str]:
        """Operator parameters the dispatched action does not give."""
        return [key for key in self.parameter_keys if key not in bindings]

    def at_start(self, bindings: Mapping[str, str]) -> list[FactUpdate]:
        return effect_updates(self.details, bindings, self._labels, when="start")

    def at_end(self, bindings: Mapping[str, str]) -> list[FactUpdate]:
        return effect_updates(self.details, bindings, self._labels, when="end")

    def known_value_conditions(self, bindings: Mapping[str, str], names: Iterable[str]) -> list[FactUpdate]:
        """The removals of the grounded at-start conditions ``kv_<name>`` for ``names``: the facts
        that promised the action a stored value of each of those parameters.  Raises ValueError
        as :func:`grounded_fact` does."""
        wanted = {f"{KNOWN_VALUE_PREFIX}{name}".lower() for name in names}
        conditions = grounded(self.details, dict(bindings)).at_start_simple_condition
        action = self.details.formula.name
        return [
            FactUpdate(REMOVE_KNOWLEDGE, grounded_fact(ref, self._labels, action))
            for ref in conditions
            if ref.name.lower() in wanted
        ]

    def written_atoms(self, bindings: Mapping[str, str]) -> frozenset[Atom]:
        """Every fact this action's effects write: the KB knows them from the dispatcher, so they
        are no evidence of what the module did."""
        d = self.details
        refs = (
            *d.at_start_add_effects,
            *d.at_start_del_effects,
            *d.at_end_add_effects,
            *d.at_end_del_effects,
        )
        return frozenset(atom_key(r.name, (bindings.get(k, k) for k, _ in r.typed_parameters)) for r in refs)


def undo(updates: Sequence[FactUpdate]) -> list[FactUpdate]:
    """The updates that take an aborted action's at-start ``updates`` back, except that a value
    the action forgot (a deleted ``kv_`` fact: a grasp consumes the observed cup pose) stays
    forgotten: after a failure the old observation is no evidence of where things are now."""
    return undo_updates(
        [
            u
            for u in updates
            if not (u.kind == REMOVE_KNOWLEDGE and u.item.attribute_name.startswith(KNOWN_VALUE_PREFIX))
        ]
    )


def observed_updates(
    predicate: str, args: Sequence[str], labels: Sequence[str], value: bool, partially_observable: bool
) -> list[FactUpdate]:
    """The updates saying an observed fact is ``value``; in PO mode also that it is now known."""
    values = tuple(zip(labels, args))
    add_if_true = ADD_KNOWLEDGE if value else REMOVE_KNOWLEDGE
    updates = [FactUpdate(add_if_true, fact(predicate, *values))]
    if partially_observable:
        updates += [
            FactUpdate(add_if_true, fact(know_true(predicate), *values)),
            FactUpdate(REMOVE_KNOWLEDGE if value else ADD_KNOWLEDGE, fact(know_false(predicate), *values)),
        ]
    return updates
