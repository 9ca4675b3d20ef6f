"""The interpreter of the PLP expression language: the one evaluator the dispatchers and monitors use.

It never calls Python ``eval`` and never looks a name up anywhere but in the :class:`Environment`
it is given, so a PLP or glue file from someone else cannot run code on the robot.  Calls are limited
to :data:`FUNCTIONS`; fields of messages and records are read only through :func:`get_field`, which
refuses names starting with ``_`` and anything that is not a declared data field (``__slots__`` of a
ROS message, a dataclass or named-tuple field, a mapping key) or that is callable.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping, MutableMapping, Sequence
from dataclasses import dataclass, field, fields, is_dataclass
from typing import Any

from plp_rosplan.plp.expression_tree import (
    Absolute,
    Arithmetic,
    ArithmeticOperator,
    Boolean,
    Call,
    Compare,
    Comparison,
    Expr,
    Field,
    FieldPath,
    Index,
    Indexed,
    Logical,
    LogicalOperator,
    Name,
    Negate,
    Not,
    Null,
    Number,
    Pi,
    Previous,
    String,
    Unparsed,
    format_expression,
)


class EvaluationError(ValueError):
    """An expression that cannot be evaluated in the given environment."""


class UnboundName(EvaluationError):
    """A name (or an indexed value) the environment has no value for, e.g. not yet received."""

    def __init__(self, name: str, message: str):
        super().__init__(message)
        self.name = name


@dataclass(frozen=True)
class Environment:
    """The values an expression sees.

    ``values`` maps names to values; an indexed parameter maps to a mapping keyed by its index value,
    or by the tuple of index values when it has several (``{"gateway_location": {"door1": pose}}``).
    ``at_start`` holds the values when the module started, read by ``x@pre``.
    """

    values: Mapping[str, Any] = field(default_factory=dict)
    at_start: Environment | None = None

    def lookup(self, name: str) -> Any:
        try:
            return self.values[name]
        except KeyError:
            raise UnboundName(name, f"'{name}' has no value") from None

    def lookup_indexed(self, name: str, index: tuple[Any, ...]) -> Any:
        table = self.lookup(name)
        if not isinstance(table, Mapping):
            raise EvaluationError(f"'{name}' is not an indexed parameter")
        key = index[0] if len(index) == 1 else index
        try:
            return table[key]
        except (KeyError, TypeError):
            shown = ", ".join(str(i) for i in index)
            raise UnboundName(name, f"'{name}({shown})' has no value") from None

    def bind(self, name: str, value: Any) -> Environment:
        """A child environment where ``name`` (a quantified variable) is ``value``, also at start."""
        start = self.at_start.bind(name, value) if self.at_start is not None else None
        return Environment(_WithBinding(name, value, self.values), start)


class _WithBinding(Mapping[str, Any]):
    """``values`` and one more name, without copying them (a quantifier binds a name per object)."""

    def __init__(self, name: str, value: Any, values: Mapping[str, Any]):
        self._name, self._value, self._values = name, value, values

    def __getitem__(self, key: str) -> Any:
        return self._value if key == self._name else self._values[key]

    def __iter__(self) -> Iterator[str]:
        yield self._name
        yield from (key for key in self._values if key != self._name)

    def __len__(self) -> int:
        return len(self._values) + (self._name not in self._values)


# ---------------------------------------------------------------- fields


def _declared_fields(obj: Any) -> frozenset[str]:
    names: set[str] = set()
    for klass in type(obj).__mro__:
        slots = klass.__dict__.get("__slots__", ())
        names.update((slots,) if isinstance(slots, str) else slots)
    if is_dataclass(obj) and not isinstance(obj, type):
        names.update(f.name for f in fields(obj))
    named_fields = getattr(type(obj), "_fields", None)
    if isinstance(obj, tuple) and isinstance(named_fields, tuple):
        names.update(named_fields)
    return frozenset(names)


def get_field(obj: Any, name: str) -> Any:
    """Reads a data field of a message, record or mapping; the only way expressions reach objects."""
    if name.startswith("_"):
        raise EvaluationError(f"field '{name}' is not readable: names starting with '_' are refused")
    if isinstance(obj, Mapping):
        try:
            return obj[name]
        except KeyError:
            raise EvaluationError(f"no field '{name}' in {_describe(obj)}") from None
    if name not in _declared_fields(obj):
        raise EvaluationError(f"no field '{name}' in {_describe(obj)}")
    value = getattr(obj, name)
    if callable(value):
        raise EvaluationError(f"field '{name}' of {_describe(obj)} is callable, not data")
    return value


def set_field(obj: Any, name: str, value: Any) -> None:
    """Writes a data field, with the same rules as :func:`get_field` (used to fill ROS messages)."""
    if name.startswith("_"):
        raise EvaluationError(f"field '{name}' is not writable: names starting with '_' are refused")
    if isinstance(obj, MutableMapping):
        obj[name] = value
        return
    if name not in _declared_fields(obj):
        raise EvaluationError(f"no field '{name}' in {_describe(obj)}")
    setattr(obj, name, value)


def _element(container: Any, index: Any) -> Any:
    if (
        isinstance(container, (Sequence, bytes))
        and not isinstance(container, str)
        and isinstance(index, int)
        and not isinstance(index, bool)
    ):
        try:
            return container[index]
        except IndexError:
            raise EvaluationError(f"index {index} out of range (length {len(container)})") from None
    if isinstance(container, Mapping):
        try:
            return container[index]
        except (KeyError, TypeError):
            raise EvaluationError(f"no key {index!r} in {_describe(container)}") from None
    raise EvaluationError(f"cannot index {_describe(container)} with {index!r}")


def read_path(obj: Any, path: FieldPath) -> Any:
    """The value at a message field path, e.g. ``pose.position.x`` of an Odometry message."""
    for step in path.steps:
        obj = _element(obj, step) if isinstance(step, int) else get_field(obj, step)
    return obj


def write_path(obj: Any, path: FieldPath, value: Any) -> None:
    """Sets the value at a message field path; the path's last step must be a field name."""
    *parents, last = path.steps
    for step in parents:
        obj = _element(obj, step) if isinstance(step, int) else get_field(obj, step)
    if isinstance(last, int):
        if not isinstance(obj, list):
            raise EvaluationError(f"cannot assign element {last} of {_describe(obj)}")
        obj[last] = value
    else:
        set_field(obj, last, value)


def _describe(obj: Any) -> str:
    return f"a value of type {type(obj).__name__}"


# ---------------------------------------------------------------- functions


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _number(value: Any, what: str) -> float:
    if not _is_number(value):
        raise EvaluationError(f"{what} needs a number, got {_describe(value)}")
    return value


def _numbers(args: tuple[Any, ...], function: str) -> list[float]:
    items = args
    if len(args) == 1 and isinstance(args[0], (Sequence, bytes)) and not isinstance(args[0], str):
        items = tuple(args[0])
    return [_number(item, function) for item in items]


def _fixed(count: int, implementation: Callable[..., Any]) -> Callable[[tuple[Any, ...], str], Any]:
    def call(args: tuple[Any, ...], function: str) -> Any:
        if len(args) != count:
            raise EvaluationError(f"{function}() takes {count} argument(s), got {len(args)}")
        return implementation(*(_number(a, function) for a in args))

    return call


def _aggregate(implementation: Callable[[list[float]], Any]) -> Callable[[tuple[Any, ...], str], Any]:
    def call(args: tuple[Any, ...], function: str) -> Any:
        values = _numbers(args, function)
        if not values and implementation is not sum:
            raise EvaluationError(f"{function}() of no values")
        return implementation(values)

    return call


def _length(args: tuple[Any, ...], function: str) -> int:
    if len(args) != 1 or not isinstance(args[0], (Sequence, bytes, Mapping)):
        raise EvaluationError(f"{function}() takes one array or string")
    return len(args[0])


FUNCTIONS: Mapping[str, Callable[[tuple[Any, ...], str], Any]] = {
    "abs": _fixed(1, abs),
    "sqrt": _fixed(1, math.sqrt),
    "sin": _fixed(1, math.sin),
    "cos": _fixed(1, math.cos),
    "floor": _fixed(1, math.floor),
    "ceil": _fixed(1, math.ceil),
    "atan2": _fixed(2, math.atan2),
    "hypot": _aggregate(lambda v: math.hypot(*v)),
    "min": _aggregate(min),
    "max": _aggregate(max),
    "sum": _aggregate(sum),
    "len": _length,
}


# ---------------------------------------------------------------- evaluation


def _compare(operator: Comparison, left: Any, right: Any) -> bool:
    if operator is Comparison.EQ:
        return left == right
    if operator is Comparison.NE:
        return left != right
    comparable = (_is_number(left) and _is_number(right)) or (
        isinstance(left, str) and isinstance(right, str)
    )
    if not comparable:
        raise EvaluationError(f"cannot order {_describe(left)} and {_describe(right)}")
    return {
        Comparison.LT: left < right,
        Comparison.LE: left <= right,
        Comparison.GT: left > right,
        Comparison.GE: left >= right,
    }[operator]


def _truth(value: Any, expr: Expr) -> bool:
    if not isinstance(value, bool):
        raise EvaluationError(f"'{format_expression(expr)}' is not TRUE or FALSE")
    return value


def _arithmetic(operator: ArithmeticOperator, left: Any, right: Any) -> float:
    a, b = _number(left, f"'{operator.value}'"), _number(right, f"'{operator.value}'")
    if operator is ArithmeticOperator.ADD:
        return a + b
    if operator is ArithmeticOperator.SUB:
        return a - b
    if operator is ArithmeticOperator.MUL:
        return a * b
    if b == 0:
        raise EvaluationError("division by zero")
    return a / b


def evaluate(expr: Expr, env: Environment) -> Any:
    """The value of ``expr``; raises :class:`EvaluationError` (or :class:`UnboundName`)."""
    match expr:
        case Number(value=value) | String(value=value) | Boolean(value=value):
            return value
        case Null():
            return None
        case Pi():
            return math.pi
        case Name(name=name):
            return env.lookup(name)
        case Indexed(name=name, args=args):
            return env.lookup_indexed(name, tuple(evaluate(a, env) for a in args))
        case Call(function=function, args=args):
            implementation = FUNCTIONS.get(function)
            if implementation is None:
                raise EvaluationError(f"unknown function '{function}'")
            try:
                return implementation(tuple(evaluate(a, env) for a in args), function)
            except (ValueError, OverflowError) as error:
                if isinstance(error, EvaluationError):
                    raise
                raise EvaluationError(f"{function}(): {error}") from None
        case Field(target=target, name=name):
            return get_field(evaluate(target, env), name)
        case Index(target=target, index=index):
            return _element(evaluate(target, env), evaluate(index, env))
        case Previous(target=target):
            if env.at_start is None:
                raise EvaluationError(f"'{format_expression(expr)}' needs the values at module start")
            return evaluate(target, env.at_start)
        case Negate(operand=operand):
            return -_number(evaluate(operand, env), "'-'")
        case Not(operand=operand):
            return not _truth(evaluate(operand, env), operand)
        case Absolute(operand=operand):
            return abs(_number(evaluate(operand, env), "'|x|'"))
        case Arithmetic(operator=operator, left=left, right=right):
            return _arithmetic(operator, evaluate(left, env), evaluate(right, env))
        case Compare(operator=operator, left=left, right=right):
            return _compare(operator, evaluate(left, env), evaluate(right, env))
        case Logical(operator=operator, left=left, right=right):
            first = _truth(evaluate(left, env), left)
            if first is (operator is LogicalOperator.OR):
                return first
            return _truth(evaluate(right, env), right)
        case Unparsed(text=text, reason=reason):
            raise EvaluationError(f"'{text}' cannot be evaluated: {reason}")
    raise TypeError(f"not an expression: {expr!r}")


def constant_number(expr: Expr) -> float | None:
    """The number an expression stands for without any name (``0.95``, ``PI/2``), else None."""
    try:
        value = evaluate(expr, Environment())
    except EvaluationError:
        return None
    return value if _is_number(value) else None
