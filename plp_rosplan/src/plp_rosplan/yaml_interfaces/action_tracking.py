"""Effect bookkeeping of the Python action interface: what each running action wrote and has to write.

Each dispatched action is tracked by ``(plan_id, action_id)``.  At dispatch its at-start effects are
written; on success its at-end effects; on a failure or a cancel the at-start effects are taken back,
so that a replan starts from the world as it is (ROSPlan leaves them).  Deletes come before adds and
facts are keyed by the predicates' declared parameter names, as with the C++ action interface.
"""

from __future__ import annotations

import threading
from collections.abc import Collection, Mapping
from dataclasses import dataclass

from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.plans.action_effects import FactUpdate, PredicateLabels, effect_updates, undo

ActionKey = tuple[int, int]  # (plan_id, action_id)


@dataclass
class RunningAction:
    key: ActionKey
    name: str
    start_effects: list[FactUpdate]
    end_effects: list[FactUpdate]


class ActionTracker:
    """The running actions of one interface node; safe to use from several threads."""

    def __init__(self, labels: PredicateLabels, sensed: Collection[str] = ()):
        self._labels = labels
        self._sensed = frozenset(sensed)
        self._running: dict[ActionKey, RunningAction] = {}
        self._lock = threading.Lock()

    def start(
        self, key: ActionKey, details: OperatorDetails, bindings: Mapping[str, str]
    ) -> list[FactUpdate]:
        """Tracks a dispatched action; returns its at-start updates.  ValueError for bad effects."""
        start = effect_updates(details, bindings, self._labels, self._sensed, "start")
        end = effect_updates(details, bindings, self._labels, self._sensed, "end")
        with self._lock:
            self._running[key] = RunningAction(key, details.formula.name, start, end)
        return start

    def succeeded(self, key: ActionKey) -> list[FactUpdate] | None:
        """The at-end updates, or None when the action is no longer tracked (it was cancelled)."""
        action = self._forget(key)
        return None if action is None else action.end_effects

    def failed(self, key: ActionKey) -> list[FactUpdate] | None:
        """The updates undoing the at-start effects, or None when the action is no longer tracked."""
        action = self._forget(key)
        return None if action is None else undo(action.start_effects)

    def is_running(self, key: ActionKey) -> bool:
        with self._lock:
            return key in self._running

    def running(self, action_id: int) -> list[ActionKey]:
        with self._lock:
            return [key for key in self._running if key[1] == action_id]

    def _forget(self, key: ActionKey) -> RunningAction | None:
        with self._lock:
            return self._running.pop(key, None)
