"""ROSPlan's operator-details split of an action (the content of ``domain/operator_details``).

Conditions and effects are sorted into ROSPlan's lists by time tag and polarity.  A durative action
files each literal under its ``at start`` / ``over all`` / ``at end`` tag; a classical ``:action`` has
all its conditions and effects at start (ROSPlan's recommended behaviour, without its stateful time
tag).  Atom arguments are keyed by the argument as written (variable without ``?``, or the
constant's name), so they link to ``formula.typed_parameters`` keys.

Object equality is listed as ROSPlan lists it: ``(= ?a ?b)`` as a simple condition named ``=``
with both arguments, ``(not (= ?a ?b))`` as a negative one (the KB's ``query_state`` evaluates such
a fact as equality of its two values).  Effects are listed in file order.

The lists cannot hold disjunctions, implications, quantifiers, negated compound conditions,
conditional or universal effects, or continuous effects; ROSPlan drops those.  They are
kept here in ``unlisted_conditions`` / ``unlisted_effects``, and the whole condition and effect in
``condition`` / ``effect``, for a dispatcher that wants to check them.

A PPDDL ``probabilistic`` effect becomes ``probabilistic_effects``: one entry per outcome, with its
probability as a constant expression and the outcome's adds, deletes and assignments, as ROSPlan's
PPDDL knowledge base lists them; its outcomes are in none of the timed lists, since none of them is
certain to happen.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any, TypeVar, cast

from plp_rosplan.pddl.model import (
    Action,
    And,
    Assign,
    Atom,
    Comparison,
    Constant,
    Domain,
    Effect,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    FunctionTerm,
    Not,
    Number,
    Probabilistic,
    Signature,
    Term,
    Timed,
    Variable,
    When,
)
from plp_rosplan.pddl.rosplan_formulas import (
    ASSIGN_CODES,
    Assignment,
    FormulaRef,
    Inequality,
    ProbabilisticOutcome,
    comparison_inequality,
    expression_tokens,
    substitute_ref,
    substitute_tokens,
)
from plp_rosplan.pddl.walk import Node as WalkedNode
from plp_rosplan.pddl.walk import children, with_children

__all__ = [
    "FormulaRef",
    "OperatorDetails",
    "action_ref",
    "grounded",
    "operator_details",
    "signature_ref",
    "substitute",
]

_TAGS = {"start": "at_start", "all": "over_all", "end": "at_end"}
Node = TypeVar("Node")
Refs = tuple[FormulaRef, ...]


@dataclass(frozen=True)
class OperatorDetails:
    """A ``DomainOperator``; ``probabilistic_effects`` holds the outcomes of a PPDDL action."""

    formula: FormulaRef
    at_start_add_effects: Refs = ()
    at_start_del_effects: Refs = ()
    at_end_add_effects: Refs = ()
    at_end_del_effects: Refs = ()
    at_start_assign_effects: tuple[Assignment, ...] = ()
    at_end_assign_effects: tuple[Assignment, ...] = ()
    at_start_simple_condition: Refs = ()
    over_all_simple_condition: Refs = ()
    at_end_simple_condition: Refs = ()
    at_start_neg_condition: Refs = ()
    over_all_neg_condition: Refs = ()
    at_end_neg_condition: Refs = ()
    at_start_comparison: tuple[Inequality, ...] = ()
    at_end_comparison: tuple[Inequality, ...] = ()
    over_all_comparison: tuple[Inequality, ...] = ()
    probabilistic_effects: tuple[ProbabilisticOutcome, ...] = ()
    # Beyond ROSPlan's lists:
    durative: bool = False
    condition: Formula | None = None
    effect: Effect | None = None
    unlisted_conditions: tuple[Formula, ...] = ()
    unlisted_effects: tuple[Effect, ...] = ()


def type_label(type_name: str) -> str:
    """A parameter's type as ROSPlan's KB reports it: VAL gives an ``(either a b)`` parameter no single
    type, and ROSPlan labels it ``object``."""
    return "object" if type_name.startswith("(either ") else type_name


def signature_ref(sig: Signature) -> FormulaRef:
    """``domain/predicates`` / ``domain/functions`` entry: parameter names without ``?`` and types."""
    return FormulaRef(sig.name, tuple((p.name.lstrip("?"), type_label(p.type)) for p in sig.params))


def action_ref(action: Action) -> FormulaRef:
    return FormulaRef(action.name, tuple((p.name.lstrip("?"), type_label(p.type)) for p in action.params))


def operator_details(domain: Domain, name: str) -> OperatorDetails | None:
    """Details of the action named exactly ``name`` (ROSPlan's lookup is case-sensitive)."""
    action = domain.action(name)
    return None if action is None else _Splitter(domain, action).details()


class _Splitter:
    def __init__(self, domain: Domain, action: Action):
        self.action = action
        self.constant_types = {c.name: c.type for c in domain.constants}
        self.scope = {p.name: p.type for p in action.params}
        self.lists: dict[str, list] = {
            f.name: []
            for f in fields(OperatorDetails)
            if f.name.startswith(("at_", "over_", "probabilistic"))
        }
        self.unlisted_conditions: list[Formula] = []
        self.unlisted_effects: list[Effect] = []

    def details(self) -> OperatorDetails:
        default_tag = None if self.action.durative else "start"
        if self.action.condition is not None:
            self.condition(self.action.condition, default_tag, False)
        if self.action.effect is not None:
            self.effect_part(self.action.effect, default_tag)
        return OperatorDetails(
            formula=action_ref(self.action),
            durative=self.action.durative,
            condition=self.action.condition,
            effect=self.action.effect,
            unlisted_conditions=tuple(self.unlisted_conditions),
            unlisted_effects=tuple(self.unlisted_effects),
            **{k: tuple(v) for k, v in self.lists.items()},
        )

    def ref(self, name: str, args: tuple[Term, ...]) -> FormulaRef:
        params = []
        for arg in args:
            if isinstance(arg, Variable):
                params.append((arg.name[1:], type_label(self.scope.get(arg.name, "object"))))
            else:
                params.append((arg.name, type_label(self.constant_types.get(arg.name, "object"))))
        return FormulaRef(name, tuple(params), args)

    def function_ref(self, term: FunctionTerm) -> FormulaRef:
        return self.ref(term.name, term.args)

    def condition(self, f: Formula, tag: str | None, negated: bool) -> None:
        if isinstance(f, Timed):
            self.condition(f.formula, f.when, negated)
        elif isinstance(f, And) and not negated:
            for part in f.operands:
                self.condition(part, tag, negated)
        elif isinstance(f, Not) and isinstance(f.operand, (Atom, Not, Timed)):
            self.condition(f.operand, tag, not negated)
        elif isinstance(f, Atom) and tag is not None:
            kind = "neg" if negated else "simple"
            self.lists[f"{_TAGS[tag]}_{kind}_condition"].append(self.ref(f.predicate, f.args))
        elif isinstance(f, Comparison) and not negated and tag is not None:
            self.lists[f"{_TAGS[tag]}_comparison"].append(comparison_inequality(f, self.function_ref))
        else:
            unlisted = Not(f) if negated else f
            self.unlisted_conditions.append(
                Timed(tag, unlisted) if tag and self.action.durative else unlisted
            )

    def effect_part(self, e: Effect, tag: str | None) -> None:
        if isinstance(e, Timed):
            self.effect_part(e.formula, e.when)
        elif isinstance(e, And):
            for part in e.operands:
                self.effect_part(part, tag)
        elif isinstance(e, Probabilistic) and tag is not None:
            for probability, outcome in zip(e.probabilities, e.outcomes):
                self.lists["probabilistic_effects"].append(self.outcome(probability, outcome, e))
        elif tag is None or isinstance(e, (When, ForallEffect, Probabilistic)):
            # Continuous (untagged numeric) effects of durative actions, conditional and universal
            # effects: ROSPlan's lists have no place for them.
            self.unlisted_effects.append(Timed(tag, e) if tag and self.action.durative else e)
        elif isinstance(e, Atom):
            self.lists[f"{_TAGS[tag]}_add_effects"].append(self.ref(e.predicate, e.args))
        elif isinstance(e, Not):
            self.lists[f"{_TAGS[tag]}_del_effects"].append(self.ref(e.operand.predicate, e.operand.args))
        elif isinstance(e, Assign):
            self.lists[f"{_TAGS[tag]}_assign_effects"].append(
                Assignment(
                    ASSIGN_CODES[e.op],
                    self.function_ref(e.target),
                    expression_tokens(e.value, self.function_ref),
                )
            )

    def outcome(self, probability: float, effect: Effect, whole: Probabilistic) -> ProbabilisticOutcome:
        """One outcome's adds, deletes and assignments; an outcome with a part the lists cannot hold
        (a conditional, universal or nested probabilistic effect) puts the whole effect in
        ``unlisted_effects`` too, as ROSPlan's lists drop such parts."""
        adds: list[FormulaRef] = []
        deletes: list[FormulaRef] = []
        assigns: list[Assignment] = []
        parts = [effect]
        while parts:
            part = parts.pop(0)
            if isinstance(part, And):
                parts[:0] = part.operands
            elif isinstance(part, Atom):
                adds.append(self.ref(part.predicate, part.args))
            elif isinstance(part, Not):
                deletes.append(self.ref(part.operand.predicate, part.operand.args))
            elif isinstance(part, Assign):
                assigns.append(
                    Assignment(
                        ASSIGN_CODES[part.op],
                        self.function_ref(part.target),
                        expression_tokens(part.value, self.function_ref),
                    )
                )
            elif whole not in self.unlisted_effects:
                self.unlisted_effects.append(whole)
        return ProbabilisticOutcome(
            expression_tokens(Number(probability), self.function_ref),
            tuple(adds),
            tuple(deletes),
            tuple(assigns),
        )


# ---------------------------------------------------------------- grounding


def grounded(details: OperatorDetails, bindings: dict[str, str]) -> OperatorDetails:
    """The details with every argument bound: ``typed_parameters`` values become object names.

    ``bindings`` maps parameter names without ``?`` (the keys of ``formula``, as in an
    ``ActionDispatch``) to objects; constants stay themselves, unbound parameters become ``""``.
    Inequalities and assignments get ``grounded=True``.  ``condition``, ``effect`` and the unlisted
    parts are substituted too (quantified variables stay variables).
    """
    parameters = frozenset(key for key, _ in details.formula.typed_parameters)
    changes: dict[str, Any] = {}  # field name -> its grounded value (each field has its own type)
    for f in fields(OperatorDetails):
        value = getattr(details, f.name)
        if f.name == "formula":
            changes[f.name] = FormulaRef(
                value.name, tuple((key, bindings.get(key, "")) for key, _ in value.typed_parameters)
            )
        elif f.name in ("condition", "effect"):
            changes[f.name] = substitute(value, bindings)
        elif f.name.startswith("unlisted"):
            changes[f.name] = tuple(substitute(x, bindings) for x in value)
        elif isinstance(value, tuple):
            changes[f.name] = tuple(_ground_item(item, bindings, parameters) for item in value)
    return replace(details, **changes)


def _ground_item(
    item: FormulaRef | Inequality | Assignment | ProbabilisticOutcome,
    bindings: dict[str, str],
    parameters: frozenset[str],
) -> FormulaRef | Inequality | Assignment | ProbabilisticOutcome:
    if isinstance(item, ProbabilisticOutcome):
        return ProbabilisticOutcome(
            item.probability,
            tuple(substitute_ref(ref, bindings, parameters) for ref in item.add_effects),
            tuple(substitute_ref(ref, bindings, parameters) for ref in item.del_effects),
            tuple(cast(Assignment, _ground_item(a, bindings, parameters)) for a in item.assign_effects),
        )
    if isinstance(item, FormulaRef):
        return substitute_ref(item, bindings, parameters)
    if isinstance(item, Inequality):
        return Inequality(
            item.comparison_type,
            substitute_tokens(item.lhs, bindings, parameters),
            substitute_tokens(item.rhs, bindings, parameters),
            grounded=True,
        )
    return Assignment(
        item.assign_type,
        substitute_ref(item.lhs, bindings, parameters),
        substitute_tokens(item.rhs, bindings, parameters),
        grounded=True,
    )


def substitute(node: Node, bindings: dict[str, str]) -> Node:
    """A model formula/effect with bound variables (``?x`` for key ``x``) replaced by constants."""
    if node is None:
        return node
    return cast(Node, _substitute(cast(WalkedNode, node), bindings))


def _substitute(node: WalkedNode, bindings: dict[str, str]) -> WalkedNode:
    if isinstance(node, Atom | FunctionTerm):
        return replace(node, args=tuple(_bound(arg, bindings) for arg in node.args))
    if isinstance(node, Forall | Exists | ForallEffect):
        shadowed = {v.name[1:] for v in node.variables}
        bindings = {k: v for k, v in bindings.items() if k not in shadowed}
    return with_children(node, tuple(_substitute(child, bindings) for child in children(node)))


def _bound(term: Term, bindings: dict[str, str]) -> Term:
    value = bindings.get(term.name[1:]) if isinstance(term, Variable) else None
    return term if value is None else Constant(value)
