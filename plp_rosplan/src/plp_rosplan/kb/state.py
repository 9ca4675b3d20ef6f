"""The knowledge base's state and ROSPlan's update and query semantics.

Pure Python, no ROS.  Facts and functions live in insertion-ordered dictionaries keyed by
``matching.item_key`` plus a per-predicate index, so ground look-ups are O(1) while listings keep
ROSPlan's insertion order.  ROSPlan's rules guarantee at most one stored fact per key (adding a fact
whose key exists either does nothing or flips the stored polarity) and one stored function per key
and polarity, which is what makes the index exact.

Items passed in are owned by the state afterwards (they are stored, not copied).  Every change is
reported to an optional ``journal`` (the SQLite store) as put/delete/clear of a record id in a named
collection; record ids grow monotonically, so ordering by id restores insertion order.

Times are integer nanoseconds.  Updates are checked against the domain before they get here
(``update_checks``).
"""

from __future__ import annotations

from typing import Any, Protocol

from plp_rosplan.kb.items import (
    ADD_GOAL,
    ADD_KNOWLEDGE,
    ADD_METRIC,
    AP_ASSIGN,
    AP_DECREASE,
    AP_INCREASE,
    AP_SCALE_DOWN,
    AP_SCALE_UP,
    FACT,
    FUNCTION,
    INEQUALITY,
    INSTANCE,
    REMOVE_GOAL,
    REMOVE_KNOWLEDGE,
    REMOVE_METRIC,
    KnowledgeItem,
)
from plp_rosplan.kb.matching import contains_instance, ground_key, item_key, matches
from plp_rosplan.pddl.model import Domain, type_members
from plp_rosplan.pddl.rosplan_formulas import ExpressionError, FormulaRef, compare, evaluate

METRIC_RID = 0


class Journal(Protocol):
    def put(self, collection: str, rid: int, payload: object) -> None: ...

    def delete(self, collection: str, rid: int) -> None: ...

    def clear(self, collection: str) -> None: ...


class _Entry:
    __slots__ = ("item", "rid")

    def __init__(self, rid: int, item: KnowledgeItem):
        self.rid = rid
        self.item = item


class KnowledgeState:
    def __init__(self, domain: Domain | None = None):
        self.domain = domain
        self.journal: Journal | None = None
        # Constants and instances of an (either a b) type belong to each member type.
        self.constants: dict[str, list[str]] = {}
        for const in domain.constants if domain else ():
            for member in type_members(const.type):
                self.constants.setdefault(member, []).append(const.name)
        self.constant_names = frozenset(c.name for c in domain.constants) if domain else frozenset()
        self.instances: dict[str, dict[str, int]] = {}  # type -> name -> rid, insertion order
        # Lower-cased instance name -> how many types it is an instance of: which names a fact may use.
        self.instance_types: dict[str, int] = {}
        self.facts: dict[tuple, _Entry] = {}
        self.fact_index: dict[str, dict[tuple, _Entry]] = {}
        self.functions: dict[tuple, _Entry] = {}  # key + (is_negative,)
        self.function_index: dict[str, dict[tuple, _Entry]] = {}
        self.goals: dict[int, KnowledgeItem] = {}
        self.timed: dict[int, KnowledgeItem] = {}
        self.metric = KnowledgeItem()
        self.oneof: dict[int, list[KnowledgeItem]] = {}
        self.sensed: dict[str, tuple[int, bool]] = {}
        self.next_due: int | None = None  # earliest pending timed item, read without a lock
        self._next_rid = 1

    # ------------------------------------------------------------ bookkeeping

    def _rid(self) -> int:
        rid = self._next_rid
        self._next_rid += 1
        return rid

    def _put(self, collection: str, rid: int, payload: object) -> None:
        if self.journal is not None:
            self.journal.put(collection, rid, payload)

    def _delete(self, collection: str, rid: int) -> None:
        if self.journal is not None:
            self.journal.delete(collection, rid)

    def _refresh_due(self) -> None:
        self.next_due = min((i.initial_time for i in self.timed.values()), default=None)

    # ------------------------------------------------------------ updates

    def apply(self, update_type: int, item: KnowledgeItem, now: int) -> None:
        if update_type == ADD_KNOWLEDGE:
            self.add_knowledge(item, now)
        elif update_type == REMOVE_KNOWLEDGE:
            self.remove_knowledge(item, now)
        elif update_type == ADD_GOAL:
            self.add_goal(item)
        elif update_type == REMOVE_GOAL:
            self.remove_goal(item)
        elif update_type == ADD_METRIC:
            self.metric = item
            self._put("metric", METRIC_RID, item)
        elif update_type == REMOVE_METRIC:
            self.metric = KnowledgeItem()
            self._delete("metric", METRIC_RID)

    def add_knowledge(self, item: KnowledgeItem, now: int) -> None:
        if item.initial_time > now:
            rid = self._rid()
            self.timed[rid] = item
            self._put("timed", rid, item)
            if self.next_due is None or item.initial_time < self.next_due:
                self.next_due = item.initial_time
            return
        if item.initial_time == 0:
            item.initial_time = now
        kind = item.knowledge_type
        if kind == FACT:
            self._add_fact(item)
        elif kind == FUNCTION:
            self._add_function(item)
        elif kind == INSTANCE:
            self._add_instance(item)

    def _add_instance(self, item: KnowledgeItem) -> None:
        if item.instance_name in self.constant_names:
            return  # a domain constant exists already; as an instance too it would be declared twice
        for type_name in type_members(item.instance_type):
            names = self.instances.setdefault(type_name, {})
            if item.instance_name not in names:
                rid = self._rid()
                names[item.instance_name] = rid
                self._count_instance(item.instance_name, 1)
                self._put("instance", rid, (type_name, item.instance_name))

    def _count_instance(self, name: str, change: int) -> None:
        lowered = name.lower()
        count = self.instance_types.get(lowered, 0) + change
        if count > 0:
            self.instance_types[lowered] = count
        else:
            self.instance_types.pop(lowered, None)

    def declares(self, name: str) -> bool:
        """Whether ``name`` is an instance (of any type) or a domain constant, ignoring case."""
        lowered = name.lower()
        return lowered in self.instance_types or lowered in self.constant_names

    def stores_new(self, update_type: int, item: KnowledgeItem, now: int) -> bool:
        """Whether this ADD_KNOWLEDGE or ADD_GOAL stores the item itself, rather than changing or
        keeping a stored item it matches (which a wildcard may do) or being ignored."""
        if update_type == ADD_GOAL:
            return not any(matches(item, goal) for goal in self.goals.values())
        if update_type != ADD_KNOWLEDGE:
            return False
        if item.initial_time > now:
            return True  # timed knowledge is kept as given
        if item.knowledge_type == FACT:
            return self._first_fact(item, item.is_negative) is None and (
                self._first_fact(item, not item.is_negative) is None
            )
        if item.knowledge_type == FUNCTION:
            return item.assign_op == AP_ASSIGN and self._first_function(item) is None
        return item.knowledge_type == INSTANCE

    def stored_function(self, item: KnowledgeItem) -> KnowledgeItem | None:
        """The stored function an ADD_KNOWLEDGE of ``item`` changes, if any."""
        entry = self._first_function(item)
        return entry.item if entry is not None else None

    def _add_fact(self, item: KnowledgeItem) -> None:
        key = ground_key(item)
        if key is not None:  # the common case, one look-up: exists, flip, or new
            entry = self.facts.get(key)
            if entry is None:
                self._store(self.facts, self.fact_index, key, _Entry(self._rid(), item), "fact")
            elif entry.item.is_negative != item.is_negative:
                entry.item.is_negative = item.is_negative
                self._put("fact", entry.rid, entry.item)
            return
        if self._first_fact(item, item.is_negative) is not None:
            return
        flipped = self._first_fact(item, not item.is_negative)
        if flipped is not None:
            flipped.item.is_negative = not flipped.item.is_negative
            self._put("fact", flipped.rid, flipped.item)
            return
        self._store(self.facts, self.fact_index, item_key(item), _Entry(self._rid(), item), "fact")

    def _add_function(self, item: KnowledgeItem) -> None:
        entry = self._first_function(item)
        if entry is None:
            if item.assign_op == AP_ASSIGN:
                key = (*item_key(item), item.is_negative)
                self._store(self.functions, self.function_index, key, _Entry(self._rid(), item), "function")
            return
        stored = entry.item
        op = item.assign_op
        # ROSPlan treats scale-up/down as increase/decrease: reproduced on purpose, clients rely on it.
        if op == AP_ASSIGN:
            stored.function_value = item.function_value
        elif op in (AP_INCREASE, AP_SCALE_UP):
            stored.function_value += item.function_value
        elif op in (AP_DECREASE, AP_SCALE_DOWN):
            stored.function_value -= item.function_value
        else:
            return  # AP_ASSIGN_CTS: ROSPlan warns and changes nothing
        self._put("function", entry.rid, stored)

    def _store(self, table: dict, index: dict, key: tuple, entry: _Entry, collection: str) -> None:
        table[key] = entry
        bucket = index.get(key[0])
        if bucket is None:
            bucket = index[key[0]] = {}
        bucket[key] = entry
        self._put(collection, entry.rid, entry.item)

    def remove_knowledge(self, item: KnowledgeItem, now: int) -> None:
        if item.initial_time > now:
            for rid, pending in self.timed.items():
                if pending.initial_time == item.initial_time and matches(item, pending):
                    del self.timed[rid]
                    self._delete("timed", rid)
                    self._refresh_due()
                    return
        kind = item.knowledge_type
        if kind == FACT:
            self._remove_matching(self.facts, self.fact_index, self._fact_candidates(item), item, "fact")
        elif kind == FUNCTION:
            self._remove_matching(
                self.functions, self.function_index, self._function_candidates(item), item, "function"
            )
        elif kind == INSTANCE:
            self._remove_instance(item)

    def _remove_instance(self, item: KnowledgeItem) -> None:
        removed: list[str] = []
        for type_name in type_members(item.instance_type):
            names = self.instances.get(type_name, {})
            gone = [n for n in names if not item.instance_name or n == item.instance_name]
            for name in gone:
                self._delete("instance", names.pop(name))
                self._count_instance(name, -1)
            removed += gone
        if not removed:
            return
        for table, index, collection in (
            (self.facts, self.fact_index, "fact"),
            (self.functions, self.function_index, "function"),
        ):
            doomed = [
                key
                for key, entry in table.items()
                if any(contains_instance(entry.item, name) for name in removed)
            ]
            for key in doomed:
                self._unstore(table, index, key, collection)

    def _remove_matching(
        self,
        table: dict[tuple, _Entry],
        index: dict[str, dict[tuple, _Entry]],
        candidates: list[tuple[tuple, _Entry]],
        item: KnowledgeItem,
        collection: str,
    ) -> None:
        doomed = [key for key, entry in candidates if matches(item, entry.item)]
        for key in doomed:
            self._unstore(table, index, key, collection)

    def _unstore(self, table: dict, index: dict, key: tuple, collection: str) -> None:
        entry = table.pop(key)
        del index[key[0]][key]
        self._delete(collection, entry.rid)

    def add_goal(self, item: KnowledgeItem) -> None:
        if any(matches(item, goal) for goal in self.goals.values()):
            return
        rid = self._rid()
        self.goals[rid] = item
        self._put("goal", rid, item)

    def remove_goal(self, item: KnowledgeItem) -> None:
        for rid in [rid for rid, goal in self.goals.items() if matches(item, goal)]:
            del self.goals[rid]
            self._delete("goal", rid)

    def clear(self) -> None:
        """ROSPlan's ``clear``: keeps domain constants, one-of constraints and sensed flags."""
        self.timed.clear()
        self.instances.clear()
        self.instance_types.clear()
        self.facts.clear()
        self.fact_index.clear()
        self.functions.clear()
        self.function_index.clear()
        self.goals.clear()
        self.metric = KnowledgeItem()
        self.next_due = None
        if self.journal is not None:
            for collection in ("timed", "instance", "fact", "function", "goal", "metric"):
                self.journal.clear(collection)

    def fire_due(self, now: int) -> int:
        """Apply every timed item whose time has come (a negative one deletes); returns how many."""
        if self.next_due is None or self.next_due > now:
            return 0
        due = [(rid, item) for rid, item in self.timed.items() if item.initial_time <= now]
        for rid, item in due:
            del self.timed[rid]
            self._delete("timed", rid)
            if item.is_negative:
                item.is_negative = False
                self.remove_knowledge(item, now)
            else:
                self.add_knowledge(item, now)
        self._refresh_due()
        return len(due)

    # ------------------------------------------------------------ one-of constraints, sensed flags

    def add_oneof(self, items: list[KnowledgeItem]) -> int:
        """Store a one-of constraint; returns how many of its items hold now (ROSPlan logs > 1)."""
        rid = self._rid()
        self.oneof[rid] = items
        self._put("oneof", rid, items)
        return sum(1 for item in items if self.holds(item))

    def set_sensed(self, name: str, value: bool) -> None:
        rid = self.sensed[name][0] if name in self.sensed else self._rid()
        self.sensed[name] = (rid, value)
        self._put("sensed", rid, (name, value))

    def is_sensed(self, name: str) -> bool:
        """ROSPlan registers a predicate as "not sensed" the first time its details are asked."""
        if name not in self.sensed:
            self.set_sensed(name, False)
        return self.sensed[name][1]

    # ------------------------------------------------------------ queries

    def holds(self, item: KnowledgeItem) -> bool:
        kind = item.knowledge_type
        if kind == FACT:
            if item.attribute_name == "=" and len(item.values) == 2:
                # Object equality, which operator details list as a condition named "=".
                same = item.values[0][1].lower() == item.values[1][1].lower()
                return same != item.is_negative
            return self._first_fact(item, item.is_negative) is not None
        if kind == FUNCTION:
            return self._first_function(item) is not None
        if kind == INSTANCE:
            return any(
                item.instance_name in self.instances.get(t, ())
                or item.instance_name in self.constants.get(t, ())
                for t in type_members(item.instance_type)
            )
        if kind == INEQUALITY:
            # is_negative is ignored, as in ROSPlan.  Evaluation is correct prefix order (ROSPlan
            # computes (- a b) as b - a); a malformed or undefined expression does not hold.
            try:
                lhs = evaluate(item.ineq.lhs, self.function_value)
                rhs = evaluate(item.ineq.rhs, self.function_value)
                return compare(item.ineq.comparison_type, lhs, rhs)
            except ExpressionError:
                return False
        return False

    def function_value(self, ref: FormulaRef) -> float:
        """First stored function with this exact name and matching values; 0 if none (ROSPlan)."""
        name = ref.name
        values = [value.lower() for _, value in ref.typed_parameters]
        bucket = self.function_index.get(name.lower())
        if not bucket:
            return 0.0
        if all(values):
            key = (name.lower(), tuple(values))
            found = [
                e
                for e in (bucket.get((*key, False)), bucket.get((*key, True)))
                if e is not None and e.item.attribute_name == name
            ]
            return min(found, key=lambda e: e.rid).item.function_value if found else 0.0
        for entry in bucket.values():
            stored = entry.item
            if (
                stored.attribute_name == name
                and len(stored.values) == len(values)
                and all(not v or v == s.lower() for v, (_, s) in zip(values, stored.values))
            ):
                return stored.function_value
        return 0.0

    def _first_fact(self, item: KnowledgeItem, negative: bool) -> _Entry | None:
        key = ground_key(item)
        if key is not None:
            entry = self.facts.get(key)
            return entry if entry is not None and entry.item.is_negative == negative else None
        if item.is_negative != negative:
            probe = KnowledgeItem(
                FACT, item.initial_time, negative, attribute_name=item.attribute_name, values=item.values
            )
        else:
            probe = item
        return next((entry for _, entry in self._fact_candidates(probe) if matches(probe, entry.item)), None)

    def _first_function(self, item: KnowledgeItem) -> _Entry | None:
        key = ground_key(item)
        if key is not None:
            return self.functions.get((*key, item.is_negative))
        return next(
            (entry for _, entry in self._function_candidates(item) if matches(item, entry.item)), None
        )

    def _fact_candidates(self, item: KnowledgeItem) -> list[tuple[tuple, _Entry]]:
        key = ground_key(item)
        if key is not None:
            entry = self.facts.get(key)
            return [(key, entry)] if entry is not None else []
        if not item.attribute_name:
            return list(self.facts.items())
        return list(self.fact_index.get(item.attribute_name.lower(), {}).items())

    def _function_candidates(self, item: KnowledgeItem) -> list[tuple[tuple, _Entry]]:
        key = ground_key(item)
        if key is not None:
            full = (*key, item.is_negative)
            entry = self.functions.get(full)
            return [(full, entry)] if entry is not None else []
        if not item.attribute_name:
            return list(self.functions.items())
        return list(self.function_index.get(item.attribute_name.lower(), {}).items())

    # ------------------------------------------------------------ listings (state/* services)

    def propositions(self, name: str) -> list[KnowledgeItem]:
        """Stored facts named exactly ``name`` (all if empty), insertion order, either polarity."""
        return self._listing(self.facts, self.fact_index, name)

    def function_items(self, name: str) -> list[KnowledgeItem]:
        return self._listing(self.functions, self.function_index, name)

    @staticmethod
    def _listing(table: dict, index: dict, name: str) -> list[KnowledgeItem]:
        if not name:
            return [entry.item for entry in table.values()]
        return [
            entry.item for entry in index.get(name.lower(), {}).values() if entry.item.attribute_name == name
        ]

    def timed_knowledge(self, name: str) -> list[KnowledgeItem]:
        return [item for item in self.timed.values() if not name or item.attribute_name == name]

    def goal_items(self) -> list[KnowledgeItem]:
        return list(self.goals.values())

    def instance_names(self, type_name: str, include_constants: bool, include_subtypes: bool) -> list[str]:
        """``state/instances``; subtypes are all descendants, each once."""
        if not type_name:
            names = [n for t in sorted(self.instances) for n in self.instances[t]]
            if include_constants:
                names += [n for t in sorted(self.constants) for n in self.constants[t]]
            return names
        types: list[str] = []
        for member in type_members(type_name):
            types += (self.descendants(member) if include_subtypes else []) + [member]
        found: list[str] = []
        for t in types:
            found += self.instances.get(t, {})
            if include_constants:
                found += self.constants.get(t, [])
        return list(dict.fromkeys(found))

    def descendants(self, type_name: str) -> list[str]:
        if self.domain is None:
            return []
        parent = {t.name: t.type for t in self.domain.types}
        out = []
        for t in self.domain.types:
            ancestor, seen = parent.get(t.name), {t.name}
            while ancestor is not None and ancestor not in seen:
                if ancestor == type_name:
                    out.append(t.name)
                    break
                seen.add(ancestor)
                ancestor = parent.get(ancestor)
        return out

    # ------------------------------------------------------------ restoring from the store

    def restore(self, collection: str, rid: int, payload: Any) -> None:
        """Put back one record exactly as journaled (no update semantics)."""
        if collection == "instance":
            type_name, name = payload
            names = self.instances.setdefault(type_name, {})
            if name not in names:
                self._count_instance(name, 1)
            names[name] = rid
        elif collection == "fact":
            self._restore_entry(self.facts, self.fact_index, item_key(payload), rid, payload)
        elif collection == "function":
            key = (*item_key(payload), payload.is_negative)
            self._restore_entry(self.functions, self.function_index, key, rid, payload)
        elif collection == "goal":
            self.goals[rid] = payload
        elif collection == "timed":
            self.timed[rid] = payload
            if self.next_due is None or payload.initial_time < self.next_due:
                self.next_due = payload.initial_time
        elif collection == "metric":
            self.metric = payload
        elif collection == "oneof":
            self.oneof[rid] = payload
        elif collection == "sensed":
            self.sensed[payload[0]] = (rid, payload[1])
        else:
            raise ValueError(f"unknown collection {collection!r}")
        self._next_rid = max(self._next_rid, rid + 1)

    @staticmethod
    def _restore_entry(table: dict, index: dict, key: tuple, rid: int, item: KnowledgeItem) -> None:
        entry = _Entry(rid, item)
        table[key] = entry
        index.setdefault(key[0], {})[key] = entry

    def counts(self) -> dict[str, int]:
        return {
            "instances": sum(len(v) for v in self.instances.values()),
            "facts": len(self.facts),
            "functions": len(self.functions),
            "goals": len(self.goals),
            "timed": len(self.timed),
        }
