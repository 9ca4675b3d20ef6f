"""PLP effects, and conditions a module makes true (goals), as PDDL effects.

| PLP | PDDL |
|---|---|
| ``predicate_effect p(a)`` / ``not_effect`` | ``(p ?a)`` / ``(not (p ?a))`` |
| ``X := TRUE`` / ``X := FALSE`` | ``(x ?f)`` / ``(not (x ?f))`` |
| ``X := NULL``, X an observed value | ``(not (kv_x ?f))``: the value is forgotten |
| ``X := expression`` over numeric fluents | ``(assign (x ?f) expression)`` |
| ``forall_effect`` | ``(forall (?v - t) e)`` |
| ``conditional_effect`` | ``(when c e)``; ``(forall (?v) (when c e))`` around a forall |

A goal read as an effect: a predicate adds it, ``not`` deletes it, ``X = TRUE/FALSE/NULL`` as
above, ``X = expression`` assigns, ``AND`` is every part, ``forall`` a forall effect.  ``OR``,
``exists``, orderings (``<``) and ranges say what holds without saying which value: no effect
makes them true, so they are reported and the action gets no effect for them.
"""

from __future__ import annotations

from plp_rosplan.compiler.formulas import (
    boolean_literal,
    known_value_atom,
    predicate_atom,
    translate_condition,
)
from plp_rosplan.compiler.numeric import Unplanned, fluent_term, index_names, numeric_expression
from plp_rosplan.compiler.scope import Scope
from plp_rosplan.pddl.model import And, Assign, Effect, ForallEffect, Not, When
from plp_rosplan.plp.conditions import (
    AndCondition,
    AssignmentEffect,
    Condition,
    ConditionalEffect,
    ForallCondition,
    FormulaCondition,
    NotCondition,
    NotEffect,
    ParameterRef,
    PredicateCondition,
    PredicateEffect,
    format_condition,
    format_effect,
)
from plp_rosplan.plp.conditions import Effect as PLPEffect
from plp_rosplan.plp.conditions import ForallEffect as PLPForallEffect
from plp_rosplan.plp.expression_tree import Boolean, Comparison, Expr, Indexed, Name, Null, String


def _one(effects: list[Effect]) -> Effect:
    return effects[0] if len(effects) == 1 else And(tuple(effects))


def _assignment(target: ParameterRef, value: Expr, scope: Scope, line: int) -> list[Effect]:
    """``target := value``; raises :class:`Unplanned`."""
    if isinstance(value, Null):
        if target.name not in scope.vocabulary.observed:
            raise Unplanned(
                f"'{target.name}' is not a value any PLP observes, so forgetting it changes no fact"
            )
        atom = known_value_atom(target.name, target.fields, scope, line)
        return [] if atom is None else [Not(atom)]
    if isinstance(value, Boolean):
        literal = boolean_literal(target.name, target.fields, value.value, scope, line)
        return [] if literal is None else [literal]
    if isinstance(value, String):
        raise Unplanned(f"'{target.name}' is given a word, and PDDL fluents hold numbers")
    return [
        Assign(
            "assign",
            fluent_term(target.name, target.fields, scope, line),
            numeric_expression(value, scope, line),
        )
    ]


def translate_effect(effect: PLPEffect, scope: Scope) -> list[Effect]:
    """The PDDL effects (usually one); empty when the planner cannot see it (reported)."""
    match effect:
        case PredicateEffect(name=name, args=args, line=line):
            atom = predicate_atom(name, args, scope, line)
            return [] if atom is None else [atom]
        case NotEffect(predicate=PredicateEffect(name=name, args=args, line=line)):
            atom = predicate_atom(name, args, scope, line)
            return [] if atom is None else [Not(atom)]
        case AssignmentEffect(target=target, value=value, line=line):
            try:
                return _assignment(target, value, scope, line)
            except Unplanned as reason:
                scope.report.warning(
                    scope.plp,
                    line,
                    f"effect '{format_effect(effect)}' ({effect.key_description}) is not planned: {reason}",
                )
                return []
        case PLPForallEffect(variables=variables, body=body):
            inner_scope, typed = scope.binding(variables)
            inner = translate_effect(body, inner_scope)
            return [ForallEffect(typed, _one(inner))] if inner else []
        case ConditionalEffect(condition=condition, effect=inner, line=line):
            formula = translate_condition(condition, scope)
            if formula is None:
                scope.report.warning(
                    scope.plp,
                    line,
                    f"effect '{format_effect(effect)}' is not planned because its condition is not",
                )
                return []
            return [
                ForallEffect(e.variables, When(formula, e.effect))
                if isinstance(e, ForallEffect)
                else When(formula, e)
                for e in translate_effect(inner, scope)
            ]
    raise TypeError(f"not an effect: {effect!r}")


def translate_effects(effects: tuple[PLPEffect, ...], scope: Scope) -> list[Effect]:
    return [e for effect in effects for e in translate_effect(effect, scope)]


def _goal_formula(condition: FormulaCondition, positive: bool, scope: Scope) -> list[Effect]:
    left, operator, right = condition.left, condition.operator, condition.right
    if operator in (Comparison.EQ, Comparison.NE) and isinstance(left, (Name, Indexed)):
        fields = index_names(left.name, left.args) if isinstance(left, Indexed) else ()
        target = ParameterRef(left.name, fields, condition.line)
        if isinstance(right, Boolean):
            keeps_value = (operator is Comparison.EQ) == positive
            return _assignment(target, Boolean(right.value == keeps_value), scope, condition.line)
        if operator is Comparison.EQ and positive:
            return _assignment(target, right, scope, condition.line)
    raise Unplanned("no effect makes an inequality or ordering true without choosing a value")


def goal_effects(condition: Condition, scope: Scope, positive: bool = True) -> list[Effect]:
    """The effects that make ``condition`` hold (``not condition`` when not ``positive``)."""
    match condition:
        case PredicateCondition(name=name, args=args, line=line):
            atom = predicate_atom(name, args, scope, line)
            return [] if atom is None else [atom if positive else Not(atom)]
        case NotCondition(operand=operand):
            return goal_effects(operand, scope, not positive)
        case FormulaCondition(line=line):
            try:
                return _goal_formula(condition, positive, scope)
            except Unplanned as reason:
                scope.report.warning(
                    scope.plp, line, f"'{format_condition(condition)}' cannot be made an effect: {reason}"
                )
                return []
        case AndCondition(operands=operands) if positive:
            return [e for operand in operands for e in goal_effects(operand, scope)]
        case ForallCondition(variables=variables, body=body) if positive:
            inner_scope, typed = scope.binding(variables)
            inner = goal_effects(body, inner_scope)
            return [ForallEffect(typed, _one(inner))] if inner else []
    scope.report.warning(
        scope.plp,
        condition.line,
        f"'{'' if positive else 'not '}{format_condition(condition)}' cannot be "
        "made an effect (it says that something holds without saying which "
        "alternative); the action gets no effect for it",
    )
    return []
