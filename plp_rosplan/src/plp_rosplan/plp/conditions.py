"""Conditions and effects of PLPs: their AST (reusing the expression AST), printing, names, evaluation.

The XML elements map one to one: ``predicate_condition`` -> :class:`PredicateCondition`,
``formula_condition`` with an ``operator`` -> :class:`FormulaCondition`, with ``inside_range`` ->
:class:`RangeCondition`, ``not_condition``/``forall_condition``/``exists_condition``/``AND``/``OR`` ->
:class:`NotCondition`/:class:`ForallCondition`/:class:`ExistsCondition`/:class:`AndCondition`/
:class:`OrCondition`.  Effects likewise (``predicate_effect``, ``not_effect``, ``assignment_effect``,
``forall_effect``, ``conditional_effect``).  ``line`` is the 1-based source line and takes no part in
equality, so two conditions written alike in different places compare equal.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any, Protocol

from plp_rosplan.plp.evaluation import Environment, EvaluationError, evaluate
from plp_rosplan.plp.expression_tree import Compare, Comparison, Expr, format_expression, names_used

# ---------------------------------------------------------------- shared pieces


@dataclass(frozen=True)
class ParameterRef:
    """A parameter as it is referenced: a name and its index fields, ``gateway_location(gateway)``."""

    name: str
    fields: tuple[str, ...] = ()
    line: int = field(default=0, compare=False)

    def __str__(self) -> str:
        return f"{self.name}({', '.join(self.fields)})" if self.fields else self.name


@dataclass(frozen=True)
class QuantifiedVariable:
    """A variable bound by forall/exists; ``type`` (our extension) is its PDDL type, if given."""

    name: str
    type: str | None = None
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Range:
    """``min_value``..``max_value`` (expressions), each end inclusive or not."""

    minimum: Expr
    min_inclusive: bool
    maximum: Expr
    max_inclusive: bool
    line: int = field(default=0, compare=False)


# ---------------------------------------------------------------- conditions


@dataclass(frozen=True)
class PredicateCondition:
    """A symbolic fact, ``at(areaA)``; arguments name parameters, constants or quantified variables."""

    name: str
    args: tuple[str, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class FormulaCondition:
    """``left operator right``; ``key_description`` names the check (used in messages and code)."""

    key_description: str
    left: Expr
    operator: Comparison
    right: Expr
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class RangeCondition:
    """A formula condition with ``inside_range``: ``value`` lies in ``range``."""

    key_description: str
    value: Expr
    range: Range
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class NotCondition:
    """Holds when ``operand`` does not."""

    operand: Condition
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ForallCondition:
    """``body`` holds for every value of the variables."""

    variables: tuple[QuantifiedVariable, ...]
    body: Condition
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ExistsCondition:
    """``body`` holds for some value of the variables."""

    variables: tuple[QuantifiedVariable, ...]
    body: Condition
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class AndCondition:
    """All operands hold."""

    operands: tuple[Condition, ...]
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class OrCondition:
    """At least one operand holds."""

    operands: tuple[Condition, ...]
    line: int = field(default=0, compare=False)


Condition = (
    PredicateCondition
    | FormulaCondition
    | RangeCondition
    | NotCondition
    | ForallCondition
    | ExistsCondition
    | AndCondition
    | OrCondition
)

# ---------------------------------------------------------------- effects


@dataclass(frozen=True)
class PredicateEffect:
    """Makes a fact true."""

    name: str
    args: tuple[str, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class NotEffect:
    """Makes a fact false."""

    predicate: PredicateEffect
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class AssignmentEffect:
    """``target := value``; a value of ``NULL`` forgets the target's value."""

    key_description: str
    target: ParameterRef
    value: Expr
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ForallEffect:
    """``body`` applied for every value of the variables."""

    variables: tuple[QuantifiedVariable, ...]
    body: PredicateEffect | NotEffect | AssignmentEffect
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ConditionalEffect:
    """``when condition: effect``."""

    condition: Condition
    effect: PredicateEffect | NotEffect | AssignmentEffect | ForallEffect
    line: int = field(default=0, compare=False)


Effect = PredicateEffect | NotEffect | AssignmentEffect | ForallEffect | ConditionalEffect

# ---------------------------------------------------------------- printing


def _atom(name: str, args: tuple[str, ...]) -> str:
    return f"{name}({', '.join(args)})" if args else name


def _variables(variables: tuple[QuantifiedVariable, ...]) -> str:
    return ", ".join(v.name if v.type is None else f"{v.name} - {v.type}" for v in variables)


def format_condition(condition: Condition) -> str:
    """A one-line readable form, e.g. ``at(areaA) and not (clear_path = FALSE)``, for messages."""
    match condition:
        case PredicateCondition(name=name, args=args):
            return _atom(name, args)
        case FormulaCondition(left=left, operator=operator, right=right):
            return f"{format_expression(left)} {operator.symbol} {format_expression(right)}"
        case RangeCondition(value=value, range=r):
            low, high = "[" if r.min_inclusive else "(", "]" if r.max_inclusive else ")"
            return (
                f"{format_expression(value)} in {low}{format_expression(r.minimum)}, "
                f"{format_expression(r.maximum)}{high}"
            )
        case NotCondition(operand=operand):
            return f"not ({format_condition(operand)})"
        case ForallCondition(variables=variables, body=body):
            return f"forall {_variables(variables)}: ({format_condition(body)})"
        case ExistsCondition(variables=variables, body=body):
            return f"exists {_variables(variables)}: ({format_condition(body)})"
        case AndCondition(operands=operands):
            return " and ".join(f"({format_condition(o)})" for o in operands)
        case OrCondition(operands=operands):
            return " or ".join(f"({format_condition(o)})" for o in operands)
    raise TypeError(f"not a condition: {condition!r}")


def format_effect(effect: Effect) -> str:
    match effect:
        case PredicateEffect(name=name, args=args):
            return _atom(name, args)
        case NotEffect(predicate=predicate):
            return f"not {format_effect(predicate)}"
        case AssignmentEffect(target=target, value=value):
            return f"{target} := {format_expression(value)}"
        case ForallEffect(variables=variables, body=body):
            return f"forall {_variables(variables)}: {format_effect(body)}"
        case ConditionalEffect(condition=condition, effect=inner):
            return f"when ({format_condition(condition)}): {format_effect(inner)}"
    raise TypeError(f"not an effect: {effect!r}")


# ---------------------------------------------------------------- names


@dataclass(frozen=True)
class NameUse:
    """A name read by a condition or effect, with the line of the element that reads it."""

    name: str
    line: int


def _bound(variables: tuple[QuantifiedVariable, ...], bound: frozenset[str]) -> frozenset[str]:
    return bound | {v.name for v in variables}


def _free(names: Iterable[str], line: int, bound: frozenset[str]) -> Iterator[NameUse]:
    return (NameUse(n, line) for n in names if n not in bound)


def condition_names(condition: Condition, bound: frozenset[str] = frozenset()) -> Iterator[NameUse]:
    """The free names a condition reads (quantified variables excluded), in document order."""
    match condition:
        case PredicateCondition(args=args, line=line):
            yield from _free(args, line, bound)
        case FormulaCondition(left=left, right=right, line=line):
            yield from _free(names_used(left) + names_used(right), line, bound)
        case RangeCondition(value=value, range=r, line=line):
            used = names_used(value) + names_used(r.minimum) + names_used(r.maximum)
            yield from _free(used, line, bound)
        case NotCondition(operand=operand):
            yield from condition_names(operand, bound)
        case (
            ForallCondition(variables=variables, body=body) | ExistsCondition(variables=variables, body=body)
        ):
            yield from condition_names(body, _bound(variables, bound))
        case AndCondition(operands=operands) | OrCondition(operands=operands):
            for operand in operands:
                yield from condition_names(operand, bound)


def effect_names(effect: Effect, bound: frozenset[str] = frozenset()) -> Iterator[NameUse]:
    """The free names an effect reads or assigns, in document order."""
    match effect:
        case PredicateEffect(args=args, line=line):
            yield from _free(args, line, bound)
        case NotEffect(predicate=predicate):
            yield from effect_names(predicate, bound)
        case AssignmentEffect(target=target, value=value, line=line):
            yield from _free((target.name, *target.fields, *names_used(value)), line, bound)
        case ForallEffect(variables=variables, body=body):
            yield from effect_names(body, _bound(variables, bound))
        case ConditionalEffect(condition=condition, effect=inner):
            yield from condition_names(condition, bound)
            yield from effect_names(inner, bound)


# ---------------------------------------------------------------- evaluation


class World(Protocol):
    """What conditions need beyond expression values: facts and the objects quantifiers range over."""

    def holds(self, predicate: str, args: tuple[Any, ...]) -> bool: ...

    def objects(self, variable: QuantifiedVariable) -> Iterable[Any]: ...


def _argument(name: str, env: Environment) -> Any:
    # A predicate argument the environment does not bind is an object named by the PLP (a PLP
    # constant without a value), as in the original toolchain.
    return env.values.get(name, name)


def _in_range(value: Any, r: Range, env: Environment) -> bool:
    low, high = evaluate(r.minimum, env), evaluate(r.maximum, env)
    if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in (value, low, high)):
        raise EvaluationError("inside_range needs numbers for the value and both bounds")
    above = value >= low if r.min_inclusive else value > low
    below = value <= high if r.max_inclusive else value < high
    return above and below


def _all_bindings(
    variables: tuple[QuantifiedVariable, ...], env: Environment, world: World
) -> Iterator[Environment]:
    if not variables:
        yield env
        return
    first, rest = variables[0], variables[1:]
    for value in world.objects(first):
        yield from _all_bindings(rest, env.bind(first.name, value), world)


def evaluate_condition(condition: Condition, env: Environment, world: World) -> bool:
    """Whether the condition holds; raises :class:`EvaluationError` when it cannot be decided."""
    match condition:
        case PredicateCondition(name=name, args=args):
            return world.holds(name, tuple(_argument(a, env) for a in args))
        case FormulaCondition(left=left, operator=operator, right=right):
            return evaluate(Compare(operator, left, right), env)
        case RangeCondition(value=value, range=r):
            return _in_range(evaluate(value, env), r, env)
        case NotCondition(operand=operand):
            return not evaluate_condition(operand, env, world)
        case ForallCondition(variables=variables, body=body):
            return all(evaluate_condition(body, e, world) for e in _all_bindings(variables, env, world))
        case ExistsCondition(variables=variables, body=body):
            return any(evaluate_condition(body, e, world) for e in _all_bindings(variables, env, world))
        case AndCondition(operands=operands):
            return all(evaluate_condition(o, env, world) for o in operands)
        case OrCondition(operands=operands):
            return any(evaluate_condition(o, env, world) for o in operands)
    raise TypeError(f"not a condition: {condition!r}")
