"""The PLP expression language: grammar, AST, printer and name listing.

The original PLP schemas leave every ``expression/@value``, range bound and distribution parameter a
free string; this module gives those strings a grammar (lark, LALR)::

    expression  := or-test
    or-test     := and-test ("or" and-test)*
    and-test    := not-test ("and" not-test)*
    not-test    := "not" not-test | comparison
    comparison  := sum [comparator sum]      comparator: = != < <= > >= less less_equal greater
                                                          greater_equal
    sum         := product (("+" | "-") product)*
    product     := unary (("*" | "/") unary)*
    unary       := "-" unary | postfix
    postfix     := primary ("." NAME | "[" expression "]" | "@pre")*
    primary     := NUMBER | "quoted" | 'quoted' | TRUE | FALSE | NULL | PI | NAME
                 | NAME "(" expression, ... ")" | "(" expression ")" | "|" expression "|"

``TRUE``, ``FALSE``, ``NULL``, ``and``, ``or`` and ``not`` are read in any letter case, ``PI`` only
upper-case; they and the operator words are reserved (not names).  ``NAME(args)`` is a function call when
NAME is one of :data:`FUNCTION_NAMES` and an
indexed parameter otherwise (``gateway_location(gateway)``).  ``x@pre`` is the value ``x`` had when the
module started.  Whether a bare word is a name or a string literal (``result = success``) depends on
the PLP's declarations; :func:`bare_words_as_strings` makes that decision once, at load time.

Every node is a frozen dataclass, and ``parse_expression(format_expression(e)) == e`` for every ``e``
that :func:`parse_expression` returns.  A library of similar PLPs repeats the same few texts
thousands of times, so each distinct text is parsed once per process and its tree shared: the nodes
are immutable, and a text's tree depends on nothing but the text.  The interpreter is
:mod:`plp_rosplan.plp.evaluation`.
"""

from __future__ import annotations

import re
from collections.abc import Container, Iterator
from dataclasses import dataclass
from enum import Enum
from functools import cache, lru_cache
from typing import TYPE_CHECKING

from plp_rosplan.plp.grammar_cache import cached_parser

if TYPE_CHECKING:
    from lark import Lark, Token, Transformer, Tree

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


# ---------------------------------------------------------------- grammar

_NAME_PATTERN = r"[A-Za-z_][A-Za-z0-9_]*"
_NUMBER_PATTERN = r"(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?"
_GRAMMAR = rf"""
?expression: or_test
?or_test: and_test | or_test OR and_test -> logical
?and_test: not_test | and_test AND not_test -> logical
?not_test: NOT not_test -> not_ | comparison
?comparison: sum | sum comparator sum -> compare
!comparator: "=" | "!=" | "<" | "<=" | ">" | ">=" | "less" | "less_equal" | "greater"
           | "greater_equal"
?sum: product | sum ADD_OP product -> arithmetic
?product: unary | product MUL_OP unary -> arithmetic
?unary: "-" unary -> negate | postfix
?postfix: primary
        | postfix "." NAME -> field
        | postfix "[" expression "]" -> index
        | postfix "@pre" -> previous
?primary: NUMBER -> number
        | STRING -> string
        | TRUE -> true | FALSE -> false | NULL -> null | PI -> pi
        | NAME -> name
        | NAME "(" [expression ("," expression)*] ")" -> apply
        | "(" expression ")"
        | "|" expression "|" -> absolute

field_path: NAME (_step)*
_step: "." NAME | "[" INDEX "]"

TRUE: "true"i
FALSE: "false"i
NULL: "null"i
PI: "PI"
AND: "and"i
OR: "or"i
NOT: "not"i
ADD_OP: "+" | "-"
MUL_OP: "*" | "/"
NAME: /{_NAME_PATTERN}/
NUMBER: /{_NUMBER_PATTERN}/
INDEX: /-?\d+/
STRING: /"([^"\\]|\\.)*"/ | /'([^'\\]|\\.)*'/
%ignore /\s+/
"""


def _unquote(text: str) -> str:
    body, out, escaped = text[1:-1], [], False
    for char in body:
        if escaped or char != "\\":
            out.append(char)
            escaped = False
        else:
            escaped = True
    return "".join(out)


def _number(text: str) -> Number:
    return Number(float(text) if any(c in text for c in ".eE") else int(text))


class _Grammar:
    """The lark parser and the transformer of its trees into expression nodes."""

    def __init__(self, parser: Lark, to_ast: Transformer[Token, Expr]):
        self.parser = parser
        self.to_ast = to_ast


@cache
def _grammar() -> _Grammar:
    """Made on first use: importing lark and building the parser cost about a tenth of a second,
    which every dispatcher and monitor would pay at start-up for expressions most never parse (a
    lone number or word is read without it)."""
    from lark import Lark, Token, Transformer, __version__, v_args

    @v_args(inline=True)
    class ToAst(Transformer[Token, Expr]):
        """Turns lark parse trees into expression nodes."""

        def number(self, token: Token) -> Number:
            return _number(str(token))

        def string(self, token: Token) -> String:
            return String(_unquote(str(token)))

        def true(self, _token: Token) -> Boolean:
            return Boolean(True)

        def false(self, _token: Token) -> Boolean:
            return Boolean(False)

        def null(self, _token: Token) -> Null:
            return Null()

        def pi(self, _token: Token) -> Pi:
            return Pi()

        def name(self, token: Token) -> Name:
            return Name(str(token))

        def apply(self, token: Token, *args: Expr | None) -> Expr:
            arguments = tuple(a for a in args if a is not None)
            if str(token) in FUNCTION_NAMES:
                return Call(str(token), arguments)
            return Indexed(str(token), arguments)

        def field(self, target: Expr, token: Token) -> Field:
            return Field(target, str(token))

        def index(self, target: Expr, index: Expr) -> Index:
            return Index(target, index)

        def previous(self, target: Expr) -> Previous:
            return Previous(target)

        def negate(self, operand: Expr) -> Negate:
            return Negate(operand)

        def not_(self, _token: Token, operand: Expr) -> Not:
            return Not(operand)

        def absolute(self, operand: Expr) -> Absolute:
            return Absolute(operand)

        def arithmetic(self, left: Expr, token: Token, right: Expr) -> Arithmetic:
            return Arithmetic(ArithmeticOperator(str(token)), left, right)

        def logical(self, left: Expr, token: Token, right: Expr) -> Logical:
            return Logical(LogicalOperator(str(token).lower()), left, right)

        def comparator(self, token: Token) -> Comparison:
            return Comparison.from_text(str(token))

        def compare(self, left: Expr, operator: Comparison, right: Expr) -> Compare:
            return Compare(operator, left, right)

    def build() -> Lark:
        return Lark(_GRAMMAR, parser="lalr", start=["expression", "field_path"], maybe_placeholders=True)

    return _Grammar(cached_parser(_GRAMMAR, __version__, build), ToAst())


# Distinct texts kept parsed: far more than a library of PLPs and glue files holds, few enough that a
# long-running node reading new texts does not grow without bound.
_TEXTS_KEPT = 16_384


@dataclass(frozen=True)
class _Failure:
    """Why a text does not parse, kept in place of its tree so that a bad text is parsed once too."""

    detail: str


def _grammar_tree(text: str, start: str) -> Tree[Token] | _Failure:
    grammar = _grammar()
    from lark.exceptions import LarkError, UnexpectedInput

    try:
        return grammar.parser.parse(text, start=start)
    except UnexpectedInput as error:
        column = getattr(error, "column", None)
        where = f" at column {column}" if isinstance(column, int) and column > 0 else ""
        found = getattr(error, "token", None) or getattr(error, "char", None)
        what = f"unexpected '{found}'" if found else "unexpected end of text"
        return _Failure(f"{what}{where}{_unbalanced(text)}")
    except (LarkError, RecursionError) as error:
        return _Failure(f"cannot be read ({type(error).__name__})")


def _expression_by_grammar(text: str) -> Expr | _Failure:
    tree = _grammar_tree(text, "expression")
    if isinstance(tree, _Failure):
        return tree
    from lark.exceptions import LarkError

    try:
        expr: Expr = _grammar().to_ast.transform(tree)
        return expr
    except (LarkError, RecursionError) as error:
        return _Failure(f"cannot be read ({type(error).__name__})")


def _unbalanced(text: str) -> str:
    missing = text.count("(") - text.count(")")
    if missing > 0:
        return f" ({missing} '(' never closed)"
    if missing < 0:
        return f" ({-missing} ')' too many)"
    return ""


# Most expressions in PLP files are a lone number or word ("0.9", "battery", "TRUE"); these are
# read without lark (some twenty times faster), into the node the grammar makes.  Words the grammar
# reserves are left to it, except TRUE, FALSE, NULL (in any letter case) and PI.
_LONE_NUMBER = re.compile(rf"\s*({_NUMBER_PATTERN})\s*")
_LONE_WORD = re.compile(rf"\s*({_NAME_PATTERN})\s*")
_LITERAL_WORDS: dict[str, Expr] = {"true": Boolean(True), "false": Boolean(False), "null": Null()}
_GRAMMAR_WORDS = frozenset({"and", "or", "not", "pi", "less", "less_equal", "greater", "greater_equal"})


def _lone_token(text: str) -> Expr | None:
    """The expression of a text that is one number or one word, None for anything else."""
    number = _LONE_NUMBER.fullmatch(text)
    if number:
        return _number(number.group(1))
    word = _LONE_WORD.fullmatch(text)
    if word is None:
        return None
    name = word.group(1)
    folded = name.lower()
    if folded in _LITERAL_WORDS:
        return _LITERAL_WORDS[folded]
    if name == "PI":
        return Pi()
    return None if folded in _GRAMMAR_WORDS else Name(name)


@lru_cache(maxsize=_TEXTS_KEPT)
def _expression(text: str) -> Expr | _Failure:
    lone = _lone_token(text)
    return lone if lone is not None else _expression_by_grammar(text)


def parse_expression(text: str) -> Expr:
    """Parses one expression; raises :class:`ParseError` with the column of the problem."""
    if not text.strip():
        raise ParseError("empty expression")
    parsed = _expression(text)
    if isinstance(parsed, _Failure):
        raise ParseError(parsed.detail, text)
    return parsed


@lru_cache(maxsize=_TEXTS_KEPT)
def _field_path(text: str) -> FieldPath | _Failure:
    tree = _grammar_tree(text, "field_path")
    if isinstance(tree, _Failure):
        return tree
    # The rule keeps only NAME and INDEX tokens (the punctuation between them is anonymous).
    from lark import Token

    return FieldPath(
        tuple(int(t) if t.type == "INDEX" else str(t) for t in tree.children if isinstance(t, Token))
    )


def parse_field_path(text: str) -> FieldPath:
    """Parses a message field path such as ``pose.position.x`` or ``status_list[0].status``."""
    if not text.strip():
        raise ParseError("empty field path")
    parsed = _field_path(text)
    if isinstance(parsed, _Failure):
        raise ParseError(parsed.detail, text)
    return parsed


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
    if len(_names_by_identity) >= _TEXTS_KEPT:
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
