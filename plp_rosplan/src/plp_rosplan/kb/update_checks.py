"""Checks an update against the domain before anything changes (a deliberate deviation from ROSPlan).

ROSPlan's KB stores whatever it is sent; a typo in a predicate name then silently makes goals
unreachable, and an instance named ``a (b)`` or a fact on an object never declared makes every
problem generated afterwards invalid, so no plan is found again.  Here an update naming an unknown
predicate or function, with the wrong number of values, an instance of an unknown type, a malformed
expression or an unknown type code is refused with a reason naming the field; so is one that would
store an instance whose name is not a PDDL name, a fact, function or goal on an object that is
neither an instance nor a domain constant, or a number that is not finite.  ROSPlan's wildcards
stay valid where they match stored items: an empty ``attribute_name`` or an empty value in a query,
a REMOVE, or an ADD that changes the stored item it matches (an ADD that would store the wildcard
itself is refused), and an empty ``instance_name`` in a REMOVE.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence

from plp_rosplan.kb.items import (
    ADD_GOAL,
    ADD_KNOWLEDGE,
    ADD_METRIC,
    AP_ASSIGN_CTS,
    AP_DECREASE,
    AP_INCREASE,
    AP_SCALE_DOWN,
    AP_SCALE_UP,
    EXPRESSION,
    FACT,
    FUNCTION,
    INEQUALITY,
    INSTANCE,
    KNOWLEDGE_TYPES,
    REMOVE_GOAL,
    REMOVE_KNOWLEDGE,
    REMOVE_METRIC,
    UPDATE_TYPES,
    KnowledgeItem,
)
from plp_rosplan.kb.state import KnowledgeState
from plp_rosplan.pddl.model import Domain, type_members
from plp_rosplan.pddl.rosplan_formulas import (
    COMPARISON_SYMBOLS,
    CONSTANT,
    ExpressionError,
    ExprToken,
    token_expression,
)
from plp_rosplan.pddl.rosplan_formulas import FUNCTION as TOKEN_FUNCTION

# A PDDL name (after lower-casing, which ROSPlan does to every name it reads): the names the
# problem generator may print as objects.
PDDL_NAME = re.compile(r"[a-z][a-z0-9_-]*")


class Validator:
    def __init__(self, domain: Domain | None):
        self.domain = domain
        self.predicates = {p.name: len(p.params) for p in domain.predicates} if domain else {}
        self.functions = {f.name: len(f.params) for f in domain.functions} if domain else {}
        self.types = ({t.name for t in domain.types} | {"object"}) if domain else set()

    def check_update(self, update_type: int, item: KnowledgeItem) -> str | None:
        """None if the update may be applied, else why not."""
        if update_type not in UPDATE_TYPES:
            return f"unknown update_type {update_type} (expected 0..5: {', '.join(UPDATE_TYPES.values())})"
        if update_type == REMOVE_METRIC:
            return None
        kind = item.knowledge_type
        if kind not in KNOWLEDGE_TYPES:
            return f"unknown knowledge_type {kind} (expected 0..4: {', '.join(KNOWLEDGE_TYPES.values())})"
        if update_type == ADD_METRIC:
            if kind != EXPRESSION:
                return f"ADD_METRIC needs an EXPRESSION item, got {KNOWLEDGE_TYPES[kind]}"
            return self.check_metric(item)
        if update_type in (ADD_GOAL, REMOVE_GOAL):
            if kind not in (FACT, INEQUALITY):
                return f"goals are FACT or INEQUALITY items, got {KNOWLEDGE_TYPES[kind]}"
        elif kind in (EXPRESSION, INEQUALITY):
            verb = "ADD_KNOWLEDGE" if update_type == ADD_KNOWLEDGE else "REMOVE_KNOWLEDGE"
            return (
                f"{verb} of an {KNOWLEDGE_TYPES[kind]} item has no effect; use "
                f"{'ADD_METRIC' if kind == EXPRESSION else 'ADD_GOAL'}"
            )
        if kind == INSTANCE:
            return self.check_instance(item, removing=update_type == REMOVE_KNOWLEDGE)
        if kind == INEQUALITY:
            return self.check_inequality(item)
        return self.check_attribute(item)

    def check_instance(self, item: KnowledgeItem, removing: bool) -> str | None:
        if self.domain is not None and any(t not in self.types for t in type_members(item.instance_type)):
            return (
                f"instance_type '{item.instance_type}' is not a type of domain "
                f"'{self.domain.name}' (types: {', '.join(sorted(self.types))})"
            )
        if removing:
            return None
        if not item.instance_name:
            return "instance_name is empty"
        if not PDDL_NAME.fullmatch(item.instance_name.lower()):
            return (
                f"instance_name {item.instance_name!r} is not a PDDL name "
                "(a letter, then letters, digits, '-' or '_')"
            )
        return None

    def check_attribute(self, item: KnowledgeItem) -> str | None:
        fact = item.knowledge_type == FACT
        if not fact and not 0 <= item.assign_op <= AP_ASSIGN_CTS:
            return f"unknown assign_op {item.assign_op} (expected 0..5)"
        if not fact and not math.isfinite(item.function_value):
            return f"function_value {item.function_value} is not a finite number"
        if not item.attribute_name or self.domain is None:
            return None  # ROSPlan's wildcard
        table = self.predicates if fact else self.functions
        what = "predicate" if fact else "function"
        arity = table.get(item.attribute_name.lower())
        if arity is None:
            known = ", ".join(table) or "none"
            return (
                f"attribute_name '{item.attribute_name}' is not a {what} of domain "
                f"'{self.domain.name}' ({what}s: {known})"
            )
        if len(item.values) != arity:
            return f"{what} '{item.attribute_name}' takes {arity} value(s), {len(item.values)} given"
        return None

    def check_inequality(self, item: KnowledgeItem) -> str | None:
        ineq = item.ineq
        if ineq.comparison_type not in COMPARISON_SYMBOLS:
            return f"unknown ineq.comparison_type {ineq.comparison_type} (expected 0..4)"
        return self.check_tokens(ineq.lhs, "ineq.LHS") or self.check_tokens(ineq.rhs, "ineq.RHS")

    def check_metric(self, item: KnowledgeItem) -> str | None:
        if item.optimization not in ("minimize", "maximize"):
            return f"optimization must be 'minimize' or 'maximize', got '{item.optimization}'"
        return self.check_tokens(item.expr, "expr")

    def check_tokens(self, tokens: Sequence[ExprToken], field: str) -> str | None:
        try:
            token_expression(tokens)
        except ExpressionError as exc:
            return f"{field}: malformed expression: {exc}"
        if self.domain is None:
            return None
        for i, tok in enumerate(tokens):
            if tok.expr_type == CONSTANT and not math.isfinite(tok.constant):
                return f"{field} token {i}: constant {tok.constant} is not a finite number"
            if tok.expr_type != TOKEN_FUNCTION:
                continue
            name = tok.function.name
            arity = self.functions.get(name.lower())
            if arity is None:
                return f"{field} token {i}: '{name}' is not a function of domain '{self.domain.name}'"
            if len(tok.function.typed_parameters) != arity:
                return (
                    f"{field} token {i}: function '{name}' takes {arity} value(s), "
                    f"{len(tok.function.typed_parameters)} given"
                )
        return None

    def check_against_state(
        self,
        update_type: int,
        item: KnowledgeItem,
        state: KnowledgeState,
        now: int,
        declared: Callable[[str], bool] | None = None,
    ) -> str | None:
        """None if an update that passed ``check_update`` leaves every problem generated from
        ``state`` valid, else why not.  ``declared``: which object names exist (default: the
        state's instances and constants)."""
        declared = declared or state.declares
        kind = item.knowledge_type
        if update_type == ADD_METRIC:
            return self.check_token_objects(item.expr, "expr", declared)
        if update_type == ADD_GOAL and kind == INEQUALITY:
            return self.check_token_objects(item.ineq.lhs, "ineq.LHS", declared) or (
                self.check_token_objects(item.ineq.rhs, "ineq.RHS", declared)
            )
        if update_type not in (ADD_KNOWLEDGE, ADD_GOAL) or kind not in (FACT, FUNCTION):
            return None
        if state.stores_new(update_type, item, now):
            if not item.attribute_name:
                return "attribute_name is empty: a wildcard matches stored items, it is not stored itself"
            reason = self.check_values(item.values, declared)
            if reason is not None:
                return reason
        elif kind == FUNCTION and item.initial_time <= now:
            return self.check_result(item, state.stored_function(item))
        return None

    @staticmethod
    def check_values(values: Sequence[tuple[str, str]], declared: Callable[[str], bool]) -> str | None:
        for i, (_, value) in enumerate(values):
            if not value:
                return f"value {i} is empty: a wildcard matches stored items, it is not stored itself"
            if not declared(value):
                return f"value {i} '{value}' is not an instance or a domain constant; add the instance first"
        return None

    def check_token_objects(
        self, tokens: Sequence[ExprToken], field: str, declared: Callable[[str], bool]
    ) -> str | None:
        for i, tok in enumerate(tokens):
            if tok.expr_type == TOKEN_FUNCTION:
                reason = self.check_values(tok.function.typed_parameters, declared)
                if reason is not None:
                    return f"{field} token {i} ({tok.function.name}): {reason}"
        return None

    @staticmethod
    def check_result(item: KnowledgeItem, stored: KnowledgeItem | None) -> str | None:
        """An increase or decrease that would take the stored value beyond a float is refused."""
        if stored is None or item.assign_op not in (AP_INCREASE, AP_DECREASE, AP_SCALE_UP, AP_SCALE_DOWN):
            return None
        sign = 1 if item.assign_op in (AP_INCREASE, AP_SCALE_UP) else -1
        result = stored.function_value + sign * item.function_value
        if math.isfinite(result):
            return None
        return (
            f"{stored.describe()} changed by {item.function_value:g} would be {result}, not a finite number"
        )
