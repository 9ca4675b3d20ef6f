"""The knowledge base behind the ROS node: state + validation + persistence + domain queries.

Every public method corresponds to one service of ROSPlan's knowledgeBase, takes and returns plain
items, and is meant to be called under one lock.  Mutating methods validate first (nothing changes
when they refuse, and they say why), apply, then commit to the store when ``persist_path`` is set, so
the change is on disk before the caller answers.  If the disk write fails, the in-memory state is
reloaded from the database, i.e. put back to the last committed state, and the call is refused.
"""

from __future__ import annotations

from collections.abc import Sequence

from plp_rosplan.kb.items import ADD_KNOWLEDGE, ADD_METRIC, INSTANCE, KnowledgeItem
from plp_rosplan.kb.problem_loader import problem_items
from plp_rosplan.kb.state import KnowledgeState
from plp_rosplan.kb.store import MessageStore, StateStore, StoreError, domain_digest, open_database
from plp_rosplan.kb.update_checks import Validator
from plp_rosplan.pddl.details import OperatorDetails, action_ref, operator_details, signature_ref
from plp_rosplan.pddl.model import Domain, Problem
from plp_rosplan.pddl.rosplan_formulas import FormulaRef


class KnowledgeBase:
    def __init__(self, domain: Domain, persist_path: str = "", durable: bool = False, domain_text: str = ""):
        self.domain = domain
        self.validator = Validator(domain)
        self.persist_path = persist_path
        self.state = KnowledgeState(domain)
        self.store: StateStore | None = None
        self._details: dict[str, OperatorDetails | None] = {}
        self._domain_digest = domain_digest(domain_text) if domain_text else ""
        db = open_database(persist_path or ":memory:", durable)
        self.messages = MessageStore(db, persist_path)
        self.resumed = False
        self.domain_changed = False  # resumed a state saved with a different domain text
        if persist_path:
            self.store = StateStore(db, persist_path)
            if self.store.meta("initialised"):
                self.store.load(self.state)
                self.resumed = True
                saved = self.store.meta("domain_sha256")
                self.domain_changed = bool(saved and self._domain_digest and saved != self._domain_digest)
            self.state.journal = self.store

    # ------------------------------------------------------------ loading

    def load_problem(self, problem: Problem | None, now: int) -> list[str]:
        """Fill an empty KB from a problem (None: just mark a persistent KB as started)."""
        warnings: list[str] = []
        if problem is not None:
            items = problem_items(self.domain, problem, now)
            warnings = items.warnings
            for item in items.instances + items.knowledge:
                self.state.add_knowledge(item, now)
            for goal in items.goals:
                self.state.add_goal(goal)
            if items.metric is not None:
                self.state.apply(ADD_METRIC, items.metric, now)
            for constraint in items.oneof:
                self.state.add_oneof(constraint)
        if self.store is not None:
            self.store.commit(
                {"initialised": "1", "domain": self.domain.name, "domain_sha256": self._domain_digest}
            )
        return warnings

    # ------------------------------------------------------------ updates

    def update(self, update_type: int, item: KnowledgeItem, now: int) -> str | None:
        """Apply one update; returns None, or why it was refused (and nothing changed)."""
        validator = self.validator
        reason = validator.check_update(update_type, item) or validator.check_against_state(
            update_type, item, self.state, now
        )
        if reason is not None:
            return reason
        self.state.apply(update_type, item, now)
        return self._commit()

    def update_array(
        self, update_types: Sequence[int], items: Sequence[KnowledgeItem], now: int
    ) -> str | None:
        """All or nothing: one invalid pair refuses the whole array; one commit for all of it.

        ``update_types[i]`` applies to ``items[i]``; lists of different lengths are refused
        (ROSPlan applies the pairs of the shorter one and drops the rest without a word).
        Instances added earlier in the array count as declared for the items after them."""
        if len(update_types) != len(items):
            return (
                f"update_type has {len(update_types)} entries and knowledge {len(items)}; "
                "each knowledge item needs its own update type"
            )
        validator, state = self.validator, self.state
        added: set[str] = set()

        def declared(name: str) -> bool:
            return state.declares(name) or name.lower() in added

        for i, (update_type, item) in enumerate(zip(update_types, items)):
            reason = validator.check_update(update_type, item) or validator.check_against_state(
                update_type, item, state, now, declared
            )
            if reason is not None:
                return f"knowledge[{i}] {item.describe()}: {reason}"
            if update_type == ADD_KNOWLEDGE and item.knowledge_type == INSTANCE and item.initial_time <= now:
                added.add(item.instance_name.lower())
        apply = state.apply
        for update_type, item in zip(update_types, items):
            apply(update_type, item, now)
        return self._commit()

    def update_oneof(self, items: Sequence[KnowledgeItem]) -> tuple[str | None, int]:
        """Store a one-of constraint; returns (refusal reason, how many of its items hold now)."""
        for i, item in enumerate(items):
            reason = self.validator.check_update(ADD_KNOWLEDGE, item)
            if reason is not None:
                return f"knowledge[{i}] {item.describe()}: {reason}", 0
        holding = self.state.add_oneof(list(items))
        return self._commit(), holding

    def clear(self) -> str | None:
        self.state.clear()
        return self._commit()

    def fire_due(self, now: int) -> tuple[int, str | None]:
        """Fire due timed knowledge; returns (how many fired, persistence error)."""
        fired = self.state.fire_due(now)
        return fired, (self._commit() if fired else None)

    def set_sensed(self, name: str, value: bool) -> str | None:
        self.state.set_sensed(name, value)
        return self._commit()

    # ------------------------------------------------------------ queries

    def query(self, items: Sequence[KnowledgeItem]) -> list[bool]:
        holds = self.state.holds
        return [holds(item) for item in items]

    def domain_name(self) -> str:
        return self.domain.name

    def domain_types(self) -> tuple[list[str], list[str]]:
        bare = set(self.domain.untyped_types)
        types = self.domain.types
        return [t.name for t in types], ["" if t.name in bare else t.type for t in types]

    def predicates(self) -> list[FormulaRef]:
        return [signature_ref(p) for p in self.domain.predicates]

    def functions(self) -> list[FormulaRef]:
        return [signature_ref(f) for f in self.domain.functions]

    def operators(self) -> list[FormulaRef]:
        return [action_ref(a) for a in self.domain.actions]

    def operator_details(self, name: str) -> OperatorDetails | None:
        if name not in self._details:
            self._details[name] = operator_details(self.domain, name)
        return self._details[name]

    def predicate_details(self, name: str) -> tuple[FormulaRef, bool] | None:
        """The predicate named exactly ``name`` and whether it is sensed (None if unknown)."""
        sig = self.domain.predicate(name)
        if sig is None:
            return None
        first_time = name not in self.state.sensed
        sensed = self.state.is_sensed(name)
        if first_time:
            self._commit()
        return signature_ref(sig), sensed

    # ------------------------------------------------------------ persistence

    def _commit(self) -> str | None:
        if self.store is None or not self.store.dirty:
            return None
        try:
            self.store.commit()
        except StoreError as exc:
            self._reload(self.store)
            return f"{exc}; the change was not applied"
        return None

    def _reload(self, store: StateStore) -> None:
        """Back to the last committed state after a failed write."""
        store.discard()
        self.state = KnowledgeState(self.domain)
        store.load(self.state)
        self.state.journal = store
