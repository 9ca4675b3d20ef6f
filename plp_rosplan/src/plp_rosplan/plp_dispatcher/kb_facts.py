"""The facts a running PLP's predicate conditions are decided on: the knowledge base, through a port.

A fact that the running action's own effects write is *undecided* rather than looked up: the KB
holds it because this dispatcher wrote it (at start) or will write it (at end), so it says nothing
about what the module did.  A walk's goal ``at(areaB)`` is therefore decided by the module's result
or by a sensor that updates the KB, never by the dispatcher's own bookkeeping.  Each world answers a
fact once (one evaluation pass), so a condition read several times costs one KB query.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, Protocol

from plp_rosplan.compiler.naming import pddl_name
from plp_rosplan.kb.kb_services import KnowledgeBaseError
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.plans.action_effects import FactUpdate
from plp_rosplan.plp.conditions import QuantifiedVariable
from plp_rosplan.plp.evaluation import EvaluationError
from plp_rosplan.plp_dispatcher.kb_writes import Atom, atom_key


class KnowledgeBase(Protocol):
    def operator(self, name: str) -> OperatorDetails | None:
        """``domain/operator_details`` of ``name``; None when the domain has no such operator."""

    def labels(self, predicate: str) -> tuple[str, ...] | None:
        """The predicate's declared parameter names; None when the domain has no such predicate."""

    def update(self, updates: Sequence[FactUpdate]) -> str:
        """Applies the updates in one ``update_array``; returns "" or why they were refused."""

    def holds(self, predicate: str, args: Sequence[str]) -> bool:
        """``query_state`` of one fact; raises :class:`KnowledgeBaseError`."""

    def instances(self, type_name: str) -> Sequence[str]:
        """``state/instances`` of a type ("" for all); raises :class:`KnowledgeBaseError`."""


class KnowledgeWorld:
    """A :class:`~plp_rosplan.plp.conditions.World` over the KB, for one evaluation pass."""

    def __init__(self, kb: KnowledgeBase, written: Iterable[Atom] = ()):
        self.kb = kb
        self.written = frozenset(written)
        self._facts: dict[Atom, bool] = {}

    def holds(self, predicate: str, args: tuple[Any, ...]) -> bool:
        objects = []
        for arg in args:
            if not isinstance(arg, str):
                raise EvaluationError(
                    f"{predicate}(...) has an argument that is not an object name ({type(arg).__name__})"
                )
            objects.append(arg)
        name = pddl_name(predicate)
        key = atom_key(name, objects)
        if key in self.written:
            raise EvaluationError(
                f"({name} {' '.join(objects)}) is an effect of the running action: "
                "the knowledge base knows it from the dispatcher, not from the "
                "module"
            )
        if key not in self._facts:
            try:
                self._facts[key] = self.kb.holds(name, objects)
            except KnowledgeBaseError as error:
                raise EvaluationError(
                    f"cannot ask the knowledge base about ({name} {' '.join(objects)}): {error}"
                ) from None
        return self._facts[key]

    def objects(self, variable: QuantifiedVariable) -> Iterable[Any]:
        try:
            return tuple(self.kb.instances(variable.type or ""))
        except KnowledgeBaseError as error:
            raise EvaluationError(f"cannot list the objects '{variable.name}' ranges over: {error}") from None
