"""The knowledge-base updates an action interface writes for the effects of one dispatched action.

Shared by the simulated action and the PLP dispatchers, so that every action interface writes the
same facts, as ROSPlan's action interfaces write them:

- the effects are the operator's ``at start`` or ``at end`` lists, grounded with the dispatched
  parameters; deletes come before adds, as in the C++ action interface, so an action that deletes
  and adds the same fact leaves it true;
- each fact is keyed by the predicate's declared parameter names (``robot_at`` has keys ``v`` and
  ``wp`` whatever the action's own parameters are called), which is how the KB stores facts;
- sensed predicates are skipped: their values come from sensing, not from the plan;
- ``undo`` gives the updates that take a list back, for an action that failed or was cancelled
  after its at-start effects were written (ROSPlan leaves them, which can strand the robot).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping, Sequence
from typing import Literal, NamedTuple

from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE, KnowledgeItem, fact
from plp_rosplan.pddl.details import FormulaRef, OperatorDetails, grounded

When = Literal["start", "end"]
# A predicate's declared parameter names; None (or KeyError, as from ``dict.__getitem__``) when the
# domain has no such predicate.
PredicateLabels = Callable[[str], Sequence[str] | None]


class FactUpdate(NamedTuple):
    """One ``update_array`` entry: ``kind`` is ADD_KNOWLEDGE or REMOVE_KNOWLEDGE, ``item`` a FACT."""

    kind: int
    item: KnowledgeItem


def effect_updates(
    details: OperatorDetails,
    bindings: Mapping[str, str],
    labels: PredicateLabels,
    sensed: Collection[str] = (),
    when: When = "start",
) -> list[FactUpdate]:
    """The updates of the ``when`` effects of ``details`` grounded with ``bindings``.

    ``bindings`` maps the operator's parameter names (without ``?``, as in an ActionDispatch) to
    objects.  Raises ValueError when a predicate is unknown to ``labels`` or its declared arity
    differs from the effect's.
    """
    if when not in ("start", "end"):
        raise ValueError(f"effects are applied at 'start' or 'end', not {when!r}")
    ground = grounded(details, dict(bindings))
    if when == "start":
        deletes, adds = ground.at_start_del_effects, ground.at_start_add_effects
    else:
        deletes, adds = ground.at_end_del_effects, ground.at_end_add_effects
    action = details.formula.name
    return [
        FactUpdate(REMOVE_KNOWLEDGE, grounded_fact(ref, labels, action))
        for ref in deletes
        if ref.name not in sensed
    ] + [
        FactUpdate(ADD_KNOWLEDGE, grounded_fact(ref, labels, action))
        for ref in adds
        if ref.name not in sensed
    ]


def undo(updates: Sequence[FactUpdate]) -> list[FactUpdate]:
    """The updates that take ``updates`` back, last first."""
    return [
        FactUpdate(ADD_KNOWLEDGE if kind == REMOVE_KNOWLEDGE else REMOVE_KNOWLEDGE, item)
        for kind, item in reversed(updates)
    ]


def grounded_fact(ref: FormulaRef, labels: PredicateLabels, action: str) -> KnowledgeItem:
    """The KB fact of a grounded ``ref`` of ``action``, keyed by its predicate's labels; raises
    ValueError for a predicate ``labels`` does not know or an arity it does not declare."""
    try:
        keys = labels(ref.name)
    except KeyError:
        keys = None
    if keys is None:
        raise ValueError(f"action '{action}': effect on '{ref.name}', which is not a predicate of the domain")
    values = [value for _, value in ref.typed_parameters]
    if len(keys) != len(values):
        raise ValueError(
            f"action '{action}': effect ({ref.name} {' '.join(values)}) has {len(values)} "
            f"argument(s), the predicate declares {len(keys)} ({', '.join(keys) or 'none'})"
        )
    return fact(ref.name, *zip(keys, values))
