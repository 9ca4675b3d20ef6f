"""The PLP expression language's tree: its nodes, its printer, and the names an expression uses.

Every node is a frozen dataclass, and ``parse_expression(format_expression(e)) == e`` for every
``e`` that :func:`plp_rosplan.plp.expressions.parse_expression` returns, so a tree can be shared by
every PLP that writes the same text.  Whether a bare word is a name or a string literal
(``result = success``) depends on the PLP's declarations; :func:`bare_words_as_strings` makes that
decision once, at load time.  The interpreter is :mod:`plp_rosplan.plp.evaluation`.
"""

from __future__ import annotations

from collections.abc import Container, Iterator
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    pass

# Distinct texts kept parsed, and expressions whose names are kept listed: far more than a library of
# PLPs and glue files holds, few enough that a long-running node reading new texts does not grow
# without bound.
TEXTS_KEPT = 16_384

# Functions an expression may call; the interpreter implements exactly these.
FUNCTION_NAMES = frozenset(
    {"abs", "min", "max", "sum", "len", "sqrt", "hypot", "atan2", "sin", "cos", "floor", "ceil"}
)


class ParseError(ValueError):
    """An expression or field path that does not follow the grammar; ``detail`` says where and why."""

    def __init__(self, detail: str, text: str | None = None):
        super().__init__(detail if text is None else f"{detail} in '{text}'")
        self.detail = detail


class Comparison(Enum):
    """A comparison operator; ``symbol`` is how it is printed."""

    EQ = "="
    NE = "!="
    LT = "<"
    LE = "<="
    GT = ">"
    GE = ">="

    @property
    def symbol(self) -> str:
        return self.value

    @classmethod
    def from_text(cls, text: str) -> Comparison:
        """Reads a symbol or one of the PLP operator words (``less_equal`` is ``<=``)."""
        try:
            return _COMPARISON_TEXT[text.strip()]
        except KeyError:
            raise ParseError(
                f"unknown comparison operator '{text}'; use one of {', '.join(_COMPARISON_TEXT)}"
            ) from None


_COMPARISON_TEXT = {
    "=": Comparison.EQ,
    "!=": Comparison.NE,
    "<": Comparison.LT,
    "<=": Comparison.LE,
    ">": Comparison.GT,
    ">=": Comparison.GE,
    "less": Comparison.LT,
    "less_equal": Comparison.LE,
    "greater": Comparison.GT,
    "greater_equal": Comparison.GE,
}


class ArithmeticOperator(Enum):
    """An arithmetic operator; the value is its symbol."""

    ADD = "+"
    SUB = "-"
    MUL = "*"
    DIV = "/"


class LogicalOperator(Enum):
    """A boolean connective; the value is how it is printed."""

    AND = "and"
    OR = "or"


# ---------------------------------------------------------------- AST


@dataclass(frozen=True)
class Number:
    """A number literal: ``int`` when written without a point or exponent."""

    value: int | float


@dataclass(frozen=True)
class String:
    """A string literal (quoted, or a bare word the loader read as a value)."""

    value: str


@dataclass(frozen=True)
class Boolean:
    """``TRUE`` or ``FALSE``."""

    value: bool


@dataclass(frozen=True)
class Null:
    """``NULL``: no value (an assignment of NULL forgets a parameter's value)."""


@dataclass(frozen=True)
class Pi:
    """The constant ``PI``."""


@dataclass(frozen=True)
class Name:
    """A parameter, variable, constant or quantified variable."""

    name: str


@dataclass(frozen=True)
class Indexed:
    """An indexed parameter, ``gateway_location(gateway)``: one value per index tuple."""

    name: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Call:
    """A call of one of :data:`FUNCTION_NAMES`."""

    function: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Field:
    """``target.name``: a field of a message or record."""

    target: Expr
    name: str


@dataclass(frozen=True)
class Index:
    """``target[index]``: an element of an array field."""

    target: Expr
    index: Expr


@dataclass(frozen=True)
class Previous:
    """``target@pre``: the value when the module started."""

    target: Expr


@dataclass(frozen=True)
class Negate:
    """``-operand``."""

    operand: Expr


@dataclass(frozen=True)
class Not:
    """``not operand``."""

    operand: Expr


@dataclass(frozen=True)
class Absolute:
    """``|operand|``."""

    operand: Expr


@dataclass(frozen=True)
class Arithmetic:
    """``left operator right`` with + - * /."""

    operator: ArithmeticOperator
    left: Expr
    right: Expr


@dataclass(frozen=True)
class Compare:
    """``left operator right`` with a comparison."""

    operator: Comparison
    left: Expr
    right: Expr


@dataclass(frozen=True)
class Logical:
    """``left and right`` or ``left or right``."""

    operator: LogicalOperator
    left: Expr
    right: Expr


@dataclass(frozen=True)
class Unparsed:
    """Text from a PLP file that does not follow the grammar, kept so that the PLP still loads.

    The loader reports it as a warning; evaluating it fails and the tools that need it report the
    element unusable.  :func:`parse_expression` never returns one.
    """

    text: str
    reason: str


Expr = (
    Number
    | String
    | Boolean
    | Null
    | Pi
    | Name
    | Indexed
    | Call
    | Field
    | Index
    | Previous
    | Negate
    | Not
    | Absolute
    | Arithmetic
    | Compare
    | Logical
    | Unparsed
)


@dataclass(frozen=True)
class FieldPath:
    """A path into a ROS message, ``pose.position.x`` or ``ranges[0]``: field names and indices."""

    steps: tuple[str | int, ...]

    def __str__(self) -> str:
        text = ""
        for step in self.steps:
            text += f"[{step}]" if isinstance(step, int) else (f".{step}" if text else step)
        return text


# ---------------------------------------------------------------- printer

_LOGICAL_LEVEL = {LogicalOperator.OR: 1, LogicalOperator.AND: 2}
_ARITHMETIC_LEVEL = {
    ArithmeticOperator.ADD: 5,
    ArithmeticOperator.SUB: 5,
    ArithmeticOperator.MUL: 6,
    ArithmeticOperator.DIV: 6,
}
_NOT_LEVEL, _COMPARE_LEVEL, _NEGATE_LEVEL, _POSTFIX_LEVEL, _ATOM_LEVEL = 3, 4, 7, 8, 9


def _level(expr: Expr) -> int:
    match expr:
        case Logical(operator=operator):
            return _LOGICAL_LEVEL[operator]
        case Not():
            return _NOT_LEVEL
        case Compare():
            return _COMPARE_LEVEL
        case Arithmetic(operator=operator):
            return _ARITHMETIC_LEVEL[operator]
        case Negate():
            return _NEGATE_LEVEL
        case Field() | Index() | Previous():
            return _POSTFIX_LEVEL
        case _:
            return _ATOM_LEVEL


def _at_least(expr: Expr, level: int) -> str:
    text = format_expression(expr)
    return text if _level(expr) >= level else f"({text})"


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def format_expression(expr: Expr) -> str:
    """Prints an expression with the fewest parentheses that parse back to the same AST."""
    match expr:
        case Number(value=value):
            return repr(value) if isinstance(value, float) else str(value)
        case String(value=value):
            return _quote(value)
        case Boolean(value=value):
            return "TRUE" if value else "FALSE"
        case Null():
            return "NULL"
        case Pi():
            return "PI"
        case Unparsed(text=text):
            return text
        case Name(name=name):
            return name
        case Indexed(name=name, args=args) | Call(function=name, args=args):
            return f"{name}({', '.join(format_expression(a) for a in args)})"
        case Field(target=target, name=name):
            return f"{_at_least(target, _POSTFIX_LEVEL)}.{name}"
        case Index(target=target, index=index):
            return f"{_at_least(target, _POSTFIX_LEVEL)}[{format_expression(index)}]"
        case Previous(target=target):
            return f"{_at_least(target, _POSTFIX_LEVEL)}@pre"
        case Negate(operand=operand):
            return f"-{_at_least(operand, _NEGATE_LEVEL)}"
        case Not(operand=operand):
            return f"not {_at_least(operand, _NOT_LEVEL)}"
        case Absolute(operand=operand):
            return f"|{format_expression(operand)}|"
        case Arithmetic(operator=operator, left=left, right=right):
            level = _ARITHMETIC_LEVEL[operator]
            return f"{_at_least(left, level)} {operator.value} {_at_least(right, level + 1)}"
        case Compare(operator=operator, left=left, right=right):
            level = _COMPARE_LEVEL + 1
            return f"{_at_least(left, level)} {operator.symbol} {_at_least(right, level)}"
        case Logical(operator=operator, left=left, right=right):
            level = _LOGICAL_LEVEL[operator]
            return f"{_at_least(left, level)} {operator.value} {_at_least(right, level + 1)}"
    raise TypeError(f"not an expression: {expr!r}")


# ---------------------------------------------------------------- names and bare words


def _children(expr: Expr) -> tuple[Expr, ...]:
    match expr:
        case Indexed(args=args) | Call(args=args):
            return args
        case Field(target=target) | Previous(target=target):
            return (target,)
        case Index(target=target, index=index):
            return (target, index)
        case Negate(operand=operand) | Not(operand=operand) | Absolute(operand=operand):
            return (operand,)
        case (
            Arithmetic(left=left, right=right)
            | Compare(left=left, right=right)
            | Logical(left=left, right=right)
        ):
            return (left, right)
    return ()


def walk(expr: Expr) -> Iterator[Expr]:
    """``expr`` and every expression inside it, outermost first."""
    yield expr
    for child in _children(expr):
        yield from walk(child)


def _iter_names(expr: Expr) -> Iterator[str]:
    if isinstance(expr, (Name, Indexed)):
        yield expr.name
    for child in _children(expr):
        yield from _iter_names(child)


# By identity, holding the expression so that its id is not reused: parsed expressions are shared
# by every PLP with the same text, and the checks and the compiler ask for their names many times.
_names_by_identity: dict[int, tuple[Expr, tuple[str, ...]]] = {}


def names_used(expr: Expr) -> tuple[str, ...]:
    """The parameter, variable and constant names an expression reads, once each, in order.

    Function names and field names are not names: ``min(scan.ranges)`` uses only ``scan``.
    """
    kept = _names_by_identity.get(id(expr))
    if kept is not None:
        return kept[1]
    names = tuple(dict.fromkeys(_iter_names(expr)))
    if len(_names_by_identity) >= TEXTS_KEPT:
        _names_by_identity.clear()
    _names_by_identity[id(expr)] = (expr, names)
    return names


def bare_words_as_strings(expr: Expr, declared: Container[str], *, is_value: bool = False) -> Expr:
    """Reads undeclared bare words in value positions as string literals.

    A value position is the right-hand side of ``=`` or ``!=`` (``result = success``), or the whole
    expression when ``is_value`` (an assigned value, a possible value, a constant's value).  Declared
    names and every other undeclared word stay names, so that they can be reported.
    """
    if is_value and isinstance(expr, Name) and expr.name not in declared:
        return String(expr.name)
    match expr:
        case Compare(operator=operator, left=left, right=right) if operator in (Comparison.EQ, Comparison.NE):
            return Compare(
                operator,
                bare_words_as_strings(left, declared),
                bare_words_as_strings(right, declared, is_value=True),
            )
        case Logical(operator=operator, left=left, right=right):
            return Logical(
                operator, bare_words_as_strings(left, declared), bare_words_as_strings(right, declared)
            )
        case Not(operand=operand):
            return Not(bare_words_as_strings(operand, declared))
    return expr
