"""PLP expressions as PDDL numeric expressions over the library's numeric fluents.

Numbers, ``PI``, numeric PLP constants, ``+ - * /`` and unary minus translate directly; a fluent
``energy`` or ``level(tank)`` becomes ``(energy)`` / ``(level ?tank)``.  Everything else (``|x|``,
function calls, message fields, ``x@pre``, strings) has no PDDL form: :class:`Unplanned` says why.
"""

from __future__ import annotations

import math

from plp_rosplan.compiler import naming
from plp_rosplan.compiler.scope import Scope
from plp_rosplan.pddl.model import BinaryOp, FunctionTerm, Number, NumericExpr, UnaryMinus
from plp_rosplan.plp.evaluation import constant_number
from plp_rosplan.plp.expression_tree import (
    Arithmetic,
    Expr,
    Indexed,
    Name,
    Negate,
    Pi,
    Previous,
    format_expression,
)
from plp_rosplan.plp.expression_tree import Number as PLPNumber


class Unplanned(Exception):
    """A PLP element the planner cannot see; the message says why (the caller adds where)."""


def fluent_term(name: str, fields: tuple[str, ...], scope: Scope, line: int) -> FunctionTerm:
    """``name(fields)`` as a fluent term, declaring the function."""
    if not scope.numeric:
        raise Unplanned(f"'{name}' is a numeric fluent, and numeric fluents are switched off")
    resolved = scope.terms(fields, line)
    if resolved is None:
        raise Unplanned(f"an index of '{name}' names no PDDL object")
    args, types = resolved
    function = naming.pddl_name(name)
    if not scope.declarations.functions.use(function, args, types, scope.plp, line, scope.report):
        raise Unplanned(f"'{name}' is used with another number of indices elsewhere")
    return FunctionTerm(function, args)


def index_names(name: str, args: tuple[Expr, ...]) -> tuple[str, ...]:
    names = [a.name for a in args if isinstance(a, Name)]
    if len(names) < len(args):
        raise Unplanned(f"an index of '{name}' is an expression, not a name")
    return tuple(names)


def numeric_expression(expr: Expr, scope: Scope, line: int) -> NumericExpr:
    match expr:
        case PLPNumber(value=value):
            return Number(float(value))
        case Pi():
            return Number(math.pi)
        case Negate(operand=operand):
            return UnaryMinus(numeric_expression(operand, scope, line))
        case Arithmetic(operator=operator, left=left, right=right):
            return BinaryOp(
                operator.value, numeric_expression(left, scope, line), numeric_expression(right, scope, line)
            )
        case Name(name=name) if name in scope.vocabulary.fluents:
            return fluent_term(name, (), scope, line)
        case Name(name=name) if scope.plp.constant(name) is not None:
            declared = scope.plp.constant(name)
            given = declared.value if declared is not None else None
            number = constant_number(given) if given is not None else None
            if number is None:
                raise Unplanned(f"constant '{name}' has no numeric value")
            return Number(float(number))
        case Name(name=name) | Indexed(name=name):
            if isinstance(expr, Indexed) and name in scope.vocabulary.fluents:
                return fluent_term(name, index_names(name, expr.args), scope, line)
            raise Unplanned(f"'{name}' is not a numeric fluent (no PLP effect assigns it a number)")
        case Previous():
            raise Unplanned(
                f"'{format_expression(expr)}' reads the value at module start, which PDDL cannot name"
            )
    raise Unplanned(f"'{format_expression(expr)}' has no PDDL numeric form")
