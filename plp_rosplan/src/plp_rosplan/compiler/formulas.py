"""PLP conditions as PDDL formulas.

| PLP | PDDL |
|---|---|
| ``predicate_condition p(a, b)`` | ``(p ?a ?b)`` (arguments per :mod:`.scope`) |
| ``X = TRUE`` / ``X = FALSE`` (``!=`` flips), ``X(f)`` indexed | ``(x ?f)`` / ``(not (x ?f))`` |
| ``X = NULL`` / ``X != NULL``, X an observed value | ``(not (kv_x ?f))`` / ``(kv_x ?f)`` |
| ``a op b`` over numeric fluents and numbers | ``(op a b)``; ``!=`` is ``(not (= a b))`` |
| ``inside_range`` over numeric fluents | ``(and (>= v min) (<= v max))`` (``>``/``<`` if exclusive) |
| ``not_condition``, ``AND``, ``OR``, ``forall``, ``exists`` | the same connective |

``X = TRUE`` is a predicate unless X is a PLP variable or non-observable parameter that no effect
sets: those are computed from sensors at run time (or never seen), so the dispatcher monitors them.
A condition the planner cannot see is reported and left out: dropped from an ``AND`` (the planner
is optimistic, the dispatcher checks it), and it drops the ``OR``, ``not``, ``forall`` or
``exists`` around it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import overload

from plp_rosplan.compiler import naming
from plp_rosplan.compiler.numeric import Unplanned, index_names, numeric_expression
from plp_rosplan.compiler.scope import Scope
from plp_rosplan.pddl.model import And, Atom, Comparison, Exists, Forall, Formula, Literal, Not, Or
from plp_rosplan.plp.conditions import (
    AndCondition,
    Condition,
    ExistsCondition,
    ForallCondition,
    FormulaCondition,
    NotCondition,
    OrCondition,
    PredicateCondition,
    RangeCondition,
    format_condition,
)
from plp_rosplan.plp.expression_tree import Boolean, Expr, Indexed, Name, Null
from plp_rosplan.plp.expression_tree import Comparison as PLPComparison
from plp_rosplan.plp.plp_model import ParameterGroup

_OPERATORS = {
    PLPComparison.EQ: "=",
    PLPComparison.LT: "<",
    PLPComparison.LE: "<=",
    PLPComparison.GT: ">",
    PLPComparison.GE: ">=",
}


def predicate_atom(name: str, args: tuple[str, ...], scope: Scope, line: int) -> Atom | None:
    """``name(args)`` as an atom of a declared predicate, or None (reported)."""
    predicate = naming.pddl_name(name)
    if naming.reserved_prefix(predicate) is not None or predicate in naming.PDDL_KEYWORDS:
        scope.report.error(
            scope.plp,
            line,
            f"predicate name '{name}' is reserved (PDDL keyword or "
            f"a prefix of the compiler's own predicates); rename it",
        )
        return None
    if naming.changed_beyond_case(name):
        scope.report.warning(scope.plp, line, f"predicate '{name}' is written '{predicate}' in PDDL")
    return declared_atom(predicate, args, scope, line)


def declared_atom(predicate: str, args: tuple[str, ...], scope: Scope, line: int) -> Atom | None:
    resolved = scope.terms(args, line)
    if resolved is None:
        return None
    terms, types = resolved
    if not scope.declarations.predicates.use(predicate, terms, types, scope.plp, line, scope.report):
        return None
    return Atom(predicate, terms)


def known_value_atom(name: str, fields: tuple[str, ...], scope: Scope, line: int) -> Atom | None:
    return declared_atom(naming.known_value(name), fields, scope, line)


@overload
def negate(formula: Literal) -> Literal: ...


@overload
def negate(formula: Formula) -> Formula: ...


def negate(formula: Formula) -> Formula:
    return formula.operand if isinstance(formula, Not) else Not(formula)


def conjunction(parts: Sequence[Formula]) -> Formula | None:
    """``(and ...)`` of the distinct parts, the part itself if one, None if none."""
    unique = list(dict.fromkeys(parts))
    if not unique:
        return None
    return unique[0] if len(unique) == 1 else And(tuple(unique))


# ---------------------------------------------------------------- formula conditions


def _named_value(expr: Expr) -> tuple[str, tuple[str, ...]] | None:
    if isinstance(expr, Name):
        return expr.name, ()
    if isinstance(expr, Indexed):
        return expr.name, index_names(expr.name, expr.args)
    return None


def _split(left: Expr, right: Expr) -> tuple[tuple[str, tuple[str, ...]], Boolean | Null] | None:
    """``X op literal`` in either order, when one side is TRUE, FALSE or NULL."""
    for named, other in ((left, right), (right, left)):
        value = _named_value(named)
        if isinstance(other, (Boolean, Null)) and value is not None:
            return value, other
    return None


def _monitored_kind(name: str, scope: Scope) -> str | None:
    """Why a boolean name is not a planned fact, or None if it is one."""
    if name in scope.vocabulary.booleans:
        return None
    if scope.plp.variable(name) is not None:
        return "a PLP variable, computed from sensor data at run time"
    declared = scope.plp.parameter(name)
    if declared is not None and declared.group is ParameterGroup.NON_OBSERVABLE:
        return "a non-observable parameter"
    return None


def boolean_literal(
    name: str, fields: tuple[str, ...], positive: bool, scope: Scope, line: int
) -> Literal | None:
    atom = predicate_atom(name, fields, scope, line)
    if atom is None:
        return None
    return atom if positive else Not(atom)


def _formula(condition: FormulaCondition, scope: Scope) -> Formula | None:
    line = condition.line
    split = _split(condition.left, condition.right)
    if split is not None and condition.operator in (PLPComparison.EQ, PLPComparison.NE):
        (name, fields), literal = split
        equal = condition.operator is PLPComparison.EQ
        if isinstance(literal, Null):
            if name not in scope.vocabulary.observed:
                raise Unplanned(f"'{name}' is not a value any PLP observes, so 'known' has no fact")
            atom = known_value_atom(name, fields, scope, line)
            return None if atom is None else (Not(atom) if equal else atom)
        why = _monitored_kind(name, scope)
        if why is not None:
            raise Unplanned(f"'{name}' is {why}")
        return boolean_literal(name, fields, literal.value == equal, scope, line)
    lhs = numeric_expression(condition.left, scope, line)
    rhs = numeric_expression(condition.right, scope, line)
    if condition.operator is PLPComparison.NE:
        return Not(Comparison("=", lhs, rhs))
    return Comparison(_OPERATORS[condition.operator], lhs, rhs)


def _range(condition: RangeCondition, scope: Scope) -> Formula:
    line, bounds = condition.line, condition.range
    value = numeric_expression(condition.value, scope, line)
    low = numeric_expression(bounds.minimum, scope, line)
    high = numeric_expression(bounds.maximum, scope, line)
    return And(
        (
            Comparison(">=" if bounds.min_inclusive else ">", value, low),
            Comparison("<=" if bounds.max_inclusive else "<", value, high),
        )
    )


# ---------------------------------------------------------------- conditions


def translate_condition(condition: Condition, scope: Scope) -> Formula | None:
    """The PDDL formula, or None when the planner cannot see this condition (reported)."""
    match condition:
        case PredicateCondition(name=name, args=args, line=line):
            return predicate_atom(name, args, scope, line)
        case FormulaCondition() | RangeCondition():
            try:
                if isinstance(condition, RangeCondition):
                    return _range(condition, scope)
                return _formula(condition, scope)
            except Unplanned as reason:
                scope.report.warning(
                    scope.plp,
                    condition.line,
                    f"condition '{format_condition(condition)}' "
                    f"({condition.key_description}) is monitored at run time, not "
                    f"planned: {reason}",
                )
                return None
        case NotCondition(operand=operand):
            inner = translate_condition(operand, scope)
            return None if inner is None else negate(inner)
        case AndCondition(operands=operands):
            return conjunction(
                [f for f in (translate_condition(o, scope) for o in operands) if f is not None]
            )
        case OrCondition(operands=operands, line=line):
            translated = [translate_condition(o, scope) for o in operands]
            parts = [p for p in translated if p is not None]
            if len(parts) < len(translated):
                scope.report.warning(
                    scope.plp,
                    line,
                    "this OR is not planned because one of its parts is not; the dispatcher checks it",
                )
                return None
            return Or(tuple(parts))
        case (
            ForallCondition(variables=variables, body=body) | ExistsCondition(variables=variables, body=body)
        ):
            inner_scope, typed = scope.binding(variables)
            inner = translate_condition(body, inner_scope)
            if inner is None:
                return None
            return (Forall if isinstance(condition, ForallCondition) else Exists)(typed, inner)
    raise TypeError(f"not a condition: {condition!r}")


def translate_conditions(conditions: tuple[Condition, ...], scope: Scope) -> list[Formula]:
    """The conjuncts of a condition list (an implicit AND), nested ANDs flattened."""
    parts: list[Formula] = []
    for condition in conditions:
        formula = translate_condition(condition, scope)
        if isinstance(formula, And):
            parts.extend(formula.operands)
        elif formula is not None:
            parts.append(formula)
    return parts
