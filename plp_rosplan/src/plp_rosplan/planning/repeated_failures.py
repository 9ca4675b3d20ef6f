"""What the supervisor learns from an action that fails the same way attempt after attempt.

Replanning from the knowledge base alone gives the same plan again when a failure leaves the KB as
it was (the action interface rolls its at-start effects back), so a module that always fails the
same way would be retried until the attempts run out.  After ``limit`` attempts in a row that end
with the same grounded action failing in the same way (the same failure mode, or without one the
same reason), its module is taken out of service for the rest of the run: the module's lock
``(idle_<operator> ...)``, which the compiled domains' actions need at start, is removed from the
KB, so the next plan does without that module (of that robot, for a per-robot lock).  It is given
back when the run ends.  An operator without such a lock cannot be avoided this way: the next plan
would be the same, so the run stops there; and when no plan reaches the goals without the module,
the run stops at that attempt instead of using the remaining ones.  Each stop says why.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

from plp_rosplan.compiler import naming
from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE, KnowledgeItem, fact
from plp_rosplan.kb.kb_services import KnowledgeBaseError
from plp_rosplan.pddl.details import OperatorDetails, grounded
from plp_rosplan.plans.plan_model import PlanAction

DEFAULT_SAME_FAILURE_LIMIT = 2


@dataclass(frozen=True)
class ActionFailure:
    """The action whose failure ended a dispatch, as its action interface reported it."""

    action: PlanAction
    mode: str = ""  # the feedback's failure mode, "" when it names none
    reason: str = ""  # the failure in words

    @property
    def same_as(self) -> tuple[str, tuple[str, ...], str]:
        """What two failures share when they are the same: the grounded action and how it failed."""
        return self.action.name, self.action.argument_values, self.mode or self.reason

    def describe(self, times: int) -> str:
        how = self.mode or self.reason or "no reason given"
        return f"{self.action} failed {times} times in a row with '{how}'"


class ModuleKnowledge(Protocol):
    """The knowledge base as taking a module out of service needs it (``kb_client``'s calls); each
    raises ``KnowledgeBaseError`` when the KB does not answer or refuses."""

    def operator(self, name: str) -> OperatorDetails: ...

    def labels(self, predicate: str) -> Sequence[str]: ...

    def holds(self, item: KnowledgeItem) -> bool: ...

    def update(self, update_type: int, item: KnowledgeItem) -> None: ...


class CannotTakeOutOfService(Exception):
    """The failed action's module cannot be kept out of the next plan; the message says why."""


class ModuleLocks:
    """Takes modules out of service through their ``idle_`` locks, and gives back what it took."""

    def __init__(self, knowledge: ModuleKnowledge):
        self._knowledge = knowledge
        self._removed: list[KnowledgeItem] = []

    def take_out_of_service(self, action: PlanAction) -> str:
        """What was done; raises ``CannotTakeOutOfService`` when the module has no lock to remove."""
        lock_name = naming.IDLE_MODULE_PREFIX + action.name
        try:
            details = grounded(self._knowledge.operator(action.name), action.bindings)
            lock = next((ref for ref in details.at_start_simple_condition if ref.name == lock_name), None)
            if lock is None:
                raise CannotTakeOutOfService(
                    f"operator {action.name} has no at-start condition ({lock_name} ...) whose removal "
                    "would keep it out of the next plan, so the next plan would be the same"
                )
            values = [value for _, value in lock.typed_parameters]
            item = fact(lock_name, *zip(self._knowledge.labels(lock_name), values))
            if not self._knowledge.holds(item):
                return f"{item.describe()} is already out of the knowledge base"
            self._knowledge.update(REMOVE_KNOWLEDGE, item)
        except KnowledgeBaseError as error:
            raise CannotTakeOutOfService(
                f"the knowledge base cannot take it out of service: {error}"
            ) from error
        self._removed.append(item)
        return f"taken out of service for this run: removed {item.describe()}"

    @property
    def removed(self) -> list[KnowledgeItem]:
        """The locks taken so far in this run."""
        return list(self._removed)

    def adopt(self, removed: Sequence[KnowledgeItem]) -> None:
        """Locks a supervisor that died had taken in this run: they are given back at its end."""
        self._removed.extend(removed)

    def give_back(self) -> list[str]:
        """Puts every removed lock back; what could not be put back, in words."""
        problems = []
        for item in self._removed:
            try:
                self._knowledge.update(ADD_KNOWLEDGE, item)
            except KnowledgeBaseError as error:
                problems.append(f"{item.describe()} could not be given back: {error}")
        self._removed.clear()
        return problems


@dataclass(frozen=True)
class Lesson:
    """What one attempt taught: ``learned`` for the log, ``stop`` (why) when replanning cannot help."""

    learned: str = ""
    stop: str = ""


class RepeatedFailures:
    """Counts identical failures in a row and decides what the next attempt does about them.

    ``limit`` 0 turns the rule off: every failure is retried, as ROSPlan's users' loops do.
    """

    def __init__(self, locks: ModuleLocks | None, limit: int = DEFAULT_SAME_FAILURE_LIMIT):
        if limit < 0:
            raise ValueError(f"the same-failure limit is {limit}: use 0 (off) or the number of failures")
        self._locks = locks
        self._limit = limit
        self._last: ActionFailure | None = None
        self._times = 0
        self._out_of_service: list[str] = []  # why each module is out of service

    @property
    def out_of_service(self) -> list[str]:
        """Why each module taken out of service in this run is, in words."""
        return list(self._out_of_service)

    @property
    def removed_locks(self) -> list[KnowledgeItem]:
        return self._locks.removed if self._locks is not None else []

    def recall(self, out_of_service: Sequence[str], removed_locks: Sequence[KnowledgeItem]) -> None:
        """What a supervisor that died had learned in the run this one goes on with (the count of
        identical failures in a row starts again)."""
        self._out_of_service.extend(out_of_service)
        if self._locks is not None:
            self._locks.adopt(removed_locks)

    def after_dispatch(self, failure: ActionFailure | None) -> Lesson:
        """``failure``: the action whose failure ended the attempt; None when the attempt ended
        otherwise, which breaks the run of identical failures."""
        if failure is None or self._limit == 0:
            self._last, self._times = None, 0
            return Lesson()
        if self._last is not None and self._last.same_as == failure.same_as:
            self._times += 1
        else:
            self._last, self._times = failure, 1
        if self._times < self._limit:
            return Lesson()
        what = failure.describe(self._times)
        self._last, self._times = None, 0
        if self._locks is None:
            return Lesson(stop=f"{what}: the supervisor has no knowledge base to take it out of service")
        try:
            done = self._locks.take_out_of_service(failure.action)
        except CannotTakeOutOfService as error:
            return Lesson(stop=f"{what}: {error}")
        self._out_of_service.append(what)
        return Lesson(learned=f"{what}: {done}")

    def after_planning_failure(self, reason: str) -> Lesson:
        """With a module out of service, a failed plan means no plan reaches the goals without it."""
        self._last, self._times = None, 0
        if not self._out_of_service:
            return Lesson()
        whats = "; ".join(self._out_of_service)
        return Lesson(stop=f"{whats}: no other plan reaches the goals without it ({reason})")

    def end_of_run(self) -> list[str]:
        """Gives the modules back (they are out of service for one run); what could not be."""
        self._out_of_service.clear()
        self._last, self._times = None, 0
        return self._locks.give_back() if self._locks is not None else []
