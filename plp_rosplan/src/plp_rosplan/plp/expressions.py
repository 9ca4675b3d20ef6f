"""The PLP expression language's grammar: text to the tree of :mod:`plp_rosplan.plp.expression_tree`.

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
upper-case; they and the operator words are reserved (not names).  ``NAME(args)`` is a function call
when NAME is one of ``FUNCTION_NAMES`` and an indexed parameter otherwise
(``gateway_location(gateway)``).  ``x@pre`` is the value ``x`` had when the module started.

A library of similar PLPs repeats the same few texts thousands of times, so each distinct text is
parsed once per process and its tree shared: the nodes are immutable, and a text's tree depends on
nothing but the text.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache, lru_cache
from typing import TYPE_CHECKING

from plp_rosplan.plp.expression_tree import (
    FUNCTION_NAMES,
    TEXTS_KEPT,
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
    ParseError,
    Pi,
    Previous,
    String,
)
from plp_rosplan.plp.grammar_cache import cached_parser

if TYPE_CHECKING:
    from lark import Lark, Token, Transformer, Tree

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


@lru_cache(maxsize=TEXTS_KEPT)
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


@lru_cache(maxsize=TEXTS_KEPT)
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
