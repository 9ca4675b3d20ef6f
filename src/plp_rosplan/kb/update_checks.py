"""Checks an update against the domain before anything changes (a deliberate deviation from ROSPlan).

ROSPlan's KB stores whatever it is sent; a typo in a predicate name then silently makes goals
unreachable.  Here an update naming an unknown predicate or function, with the wrong number of
values, an instance of an unknown type, a malformed expression or an unknown type code is refused
with a reason naming the field.  ROSPlan's wildcards stay valid: an empty ``attribute_name`` or an
empty value (matching anything) and an empty ``instance_name`` in a REMOVE.
"""

from __future__ import annotations

from collections.abc import Sequence

from plp_rosplan.kb.items import (
    ADD_GOAL,
    ADD_KNOWLEDGE,
    ADD_METRIC,
    AP_ASSIGN_CTS,
    EXPRESSION,
    FACT,
    INEQUALITY,
    INSTANCE,
    KNOWLEDGE_TYPES,
    REMOVE_GOAL,
    REMOVE_KNOWLEDGE,
    REMOVE_METRIC,
    UPDATE_TYPES,
    KnowledgeItem,
)
from plp_rosplan.pddl.model import Domain, type_members
from plp_rosplan.pddl.rosplan_formulas import (
    COMPARISON_SYMBOLS,
    ExpressionError,
    ExprToken,
    token_expression,
)
from plp_rosplan.pddl.rosplan_formulas import FUNCTION as TOKEN_FUNCTION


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
        if not item.instance_name and not removing:
            return "instance_name is empty"
        return None

    def check_attribute(self, item: KnowledgeItem) -> str | None:
        if not item.attribute_name or self.domain is None:
            return None  # ROSPlan's wildcard
        fact = item.knowledge_type == FACT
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
        if not fact and not 0 <= item.assign_op <= AP_ASSIGN_CTS:
            return f"unknown assign_op {item.assign_op} (expected 0..5)"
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
