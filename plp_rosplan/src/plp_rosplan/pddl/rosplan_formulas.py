"""ROSPlan's flat view of PDDL formulas and numeric expressions, without ROS.

These dataclasses mirror ``DomainFormula``, ``ExprBase``, ``DomainInequality`` and ``DomainAssignment``
of rosplan_knowledge_msgs field by field (the integer constants carry the same values), so the
knowledge base core, the operator-details split and the dispatchers share one representation and the
node converts it to messages one to one.  Expressions are token lists in prefix (Polish) order, as in
``ExprComposite``.

``evaluate`` is the one evaluator of such token lists.  It evaluates prefix order correctly; ROSPlan's
C++ evaluator is only right for a single token or one binary operation (it computes ``(- a b)`` as
``b - a``), a deliberate, documented difference.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from plp_rosplan.pddl.input_limits import MAX_NESTING_DEPTH
from plp_rosplan.pddl.model import (
    BinaryOp,
    Comparison,
    Constant,
    FunctionTerm,
    Number,
    NumericExpr,
    Special,
    Term,
    UnaryMinus,
)

# ExprBase.expr_type
CONSTANT, FUNCTION, OPERATOR, SPECIAL = 0, 1, 2, 3
# ExprBase.op
ADD, SUB, MUL, DIV, UMINUS = 0, 1, 2, 3, 4
# ExprBase.special_type
HASHT, TOTAL_TIME, DURATION = 0, 1, 2
# DomainInequality.comparison_type
GREATER, GREATEREQ, LESS, LESSEQ, EQUALS = 0, 1, 2, 3, 4
# DomainAssignment.assign_type (KnowledgeItem.assign_op uses the same values)
ASSIGN, INCREASE, DECREASE, SCALE_UP, SCALE_DOWN, ASSIGN_CTS = 0, 1, 2, 3, 4, 5

OPERATOR_CODES = {"+": ADD, "-": SUB, "*": MUL, "/": DIV}
OPERATOR_SYMBOLS = {code: sym for sym, code in OPERATOR_CODES.items()}
SPECIAL_CODES = {"#t": HASHT, "total-time": TOTAL_TIME, "?duration": DURATION}
SPECIAL_NAMES = {code: name for name, code in SPECIAL_CODES.items()}
COMPARISON_CODES = {">": GREATER, ">=": GREATEREQ, "<": LESS, "<=": LESSEQ, "=": EQUALS}
COMPARISON_SYMBOLS = {code: sym for sym, code in COMPARISON_CODES.items()}
ASSIGN_CODES = {
    "assign": ASSIGN,
    "increase": INCREASE,
    "decrease": DECREASE,
    "scale-up": SCALE_UP,
    "scale-down": SCALE_DOWN,
}
ASSIGN_NAMES = {code: name for name, code in ASSIGN_CODES.items()}


@dataclass(frozen=True)
class FormulaRef:
    """A ``DomainFormula``: a name and ``(key, value)`` pairs.

    In domain descriptions the value is a type; in operator conditions and effects the key is the
    argument as written (variable without ``?``, or the constant's name); once grounded, or in KB
    items, the value is an object name.  ``terms`` keeps the model terms behind the keys (variable or
    constant) so that grounding never confuses a constant with a parameter of the same name; it takes
    no part in equality.
    """

    name: str
    typed_parameters: tuple[tuple[str, str], ...] = ()
    terms: tuple[Term, ...] = field(default=(), compare=False, repr=False)


@dataclass(frozen=True)
class ExprToken:
    """One ``ExprBase``."""

    expr_type: int
    constant: float = 0.0
    function: FormulaRef = FormulaRef("")
    op: int = 0
    special_type: int = 0


Tokens = tuple[ExprToken, ...]


@dataclass(frozen=True)
class Inequality:
    """A ``DomainInequality``: ``lhs <comparison_type> rhs``."""

    comparison_type: int = 0
    lhs: Tokens = ()
    rhs: Tokens = ()
    grounded: bool = False


@dataclass(frozen=True)
class Assignment:
    """A ``DomainAssignment``: numeric effect ``assign_type lhs rhs``."""

    assign_type: int
    lhs: FormulaRef
    rhs: Tokens
    grounded: bool = False


@dataclass(frozen=True)
class ProbabilisticOutcome:
    """A ``ProbabilisticEffect``: one outcome of a PPDDL ``probabilistic`` effect and its probability."""

    probability: Tokens
    add_effects: tuple[FormulaRef, ...] = ()
    del_effects: tuple[FormulaRef, ...] = ()
    assign_effects: tuple[Assignment, ...] = ()


class ExpressionError(ValueError):
    """A token list that is not exactly one well-formed prefix expression, or cannot be evaluated."""


# ---------------------------------------------------------------- model -> tokens


def expression_tokens(
    expr: NumericExpr, function_ref: Callable[[FunctionTerm], FormulaRef], uminus_as_sub_zero: bool = False
) -> Tokens:
    """Prefix tokens of a model expression.

    ``function_ref`` turns a function term into the ``FormulaRef`` of its token (operator details
    and problem items label arguments differently).  ROSPlan writes ``(- x)`` as a lone ``UMINUS``
    token in operator details but as ``SUB, 0, x`` in problem expressions: ``uminus_as_sub_zero``
    selects the latter.
    """
    out: list[ExprToken] = []

    def emit(e: NumericExpr) -> None:
        if isinstance(e, Number):
            out.append(ExprToken(CONSTANT, constant=float(e.value)))
        elif isinstance(e, FunctionTerm):
            out.append(ExprToken(FUNCTION, function=function_ref(e)))
        elif isinstance(e, BinaryOp):
            out.append(ExprToken(OPERATOR, op=OPERATOR_CODES[e.op]))
            emit(e.lhs)
            emit(e.rhs)
        elif isinstance(e, UnaryMinus):
            if uminus_as_sub_zero:
                out.append(ExprToken(OPERATOR, op=SUB))
                out.append(ExprToken(CONSTANT, constant=0.0))
            else:
                out.append(ExprToken(OPERATOR, op=UMINUS))
            emit(e.operand)
        elif isinstance(e, Special):
            out.append(ExprToken(SPECIAL, special_type=SPECIAL_CODES[e.name]))
        else:
            raise TypeError(f"not a numeric expression: {e!r}")

    emit(expr)
    return tuple(out)


def comparison_inequality(
    comparison: Comparison,
    function_ref: Callable[[FunctionTerm], FormulaRef],
    uminus_as_sub_zero: bool = False,
) -> Inequality:
    return Inequality(
        COMPARISON_CODES[comparison.op],
        expression_tokens(comparison.lhs, function_ref, uminus_as_sub_zero),
        expression_tokens(comparison.rhs, function_ref, uminus_as_sub_zero),
    )


# ---------------------------------------------------------------- tokens -> model


def token_expression(tokens: Sequence[ExprToken]) -> NumericExpr:
    """The model expression of a prefix token list; ``ExpressionError`` says what is malformed.

    Function arguments become constants named by the token's values, so the result of an item's
    expression can be printed or compared; in operator details the values are types, which is not
    what this is for.
    """
    if not tokens:
        raise ExpressionError("empty expression")
    expr, end = _parse(tokens, 0, 0)
    if end != len(tokens):
        raise ExpressionError(
            f"{len(tokens) - end} token(s) left over after a complete expression (token {end})"
        )
    return expr


def _too_deep(i: int) -> ExpressionError:
    return ExpressionError(f"token {i}: operators nested more than {MAX_NESTING_DEPTH} deep")


def _parse(tokens: Sequence[ExprToken], i: int, depth: int) -> tuple[NumericExpr, int]:
    if i >= len(tokens):
        raise ExpressionError(f"expression ends after {len(tokens)} token(s); an operand is missing")
    tok = tokens[i]
    kind = tok.expr_type
    if kind == CONSTANT:
        return Number(tok.constant), i + 1
    if kind == FUNCTION:
        if not tok.function.name:
            raise ExpressionError(f"token {i}: FUNCTION token without a function name")
        args = tuple(Constant(value) for _, value in tok.function.typed_parameters)
        return FunctionTerm(tok.function.name, args), i + 1
    if kind == SPECIAL:
        if tok.special_type not in SPECIAL_NAMES:
            raise ExpressionError(f"token {i}: unknown special_type {tok.special_type}")
        return Special(SPECIAL_NAMES[tok.special_type]), i + 1
    if kind == OPERATOR:
        if depth >= MAX_NESTING_DEPTH:
            raise _too_deep(i)
        if tok.op == UMINUS:
            operand, j = _parse(tokens, i + 1, depth + 1)
            return UnaryMinus(operand), j
        if tok.op not in OPERATOR_SYMBOLS:
            raise ExpressionError(f"token {i}: unknown operator code {tok.op}")
        lhs, j = _parse(tokens, i + 1, depth + 1)
        rhs, k = _parse(tokens, j, depth + 1)
        return BinaryOp(OPERATOR_SYMBOLS[tok.op], lhs, rhs), k
    raise ExpressionError(f"token {i}: unknown expr_type {kind}")


# ---------------------------------------------------------------- evaluation


def evaluate(tokens: Sequence[ExprToken], function_value: Callable[[FormulaRef], float]) -> float:
    """Value of a prefix token list; SPECIAL tokens are 0 (as in ROSPlan's KB)."""
    value, end = _evaluate(tokens, 0, function_value, 0)
    if end != len(tokens):
        raise ExpressionError(f"{len(tokens) - end} token(s) left over after a complete expression")
    return value


def _evaluate(
    tokens: Sequence[ExprToken], i: int, function_value: Callable[[FormulaRef], float], depth: int
) -> tuple[float, int]:
    if i >= len(tokens):
        raise ExpressionError("expression ends early; an operand is missing")
    tok = tokens[i]
    kind = tok.expr_type
    if kind == CONSTANT:
        return tok.constant, i + 1
    if kind == FUNCTION:
        return function_value(tok.function), i + 1
    if kind == SPECIAL:
        return 0.0, i + 1
    if kind != OPERATOR:
        raise ExpressionError(f"token {i}: unknown expr_type {kind}")
    if depth >= MAX_NESTING_DEPTH:
        raise _too_deep(i)
    if tok.op == UMINUS:
        value, j = _evaluate(tokens, i + 1, function_value, depth + 1)
        return -value, j
    lhs, j = _evaluate(tokens, i + 1, function_value, depth + 1)
    rhs, k = _evaluate(tokens, j, function_value, depth + 1)
    if tok.op == ADD:
        return lhs + rhs, k
    if tok.op == SUB:
        return lhs - rhs, k
    if tok.op == MUL:
        return lhs * rhs, k
    if tok.op == DIV:
        if rhs == 0:
            raise ExpressionError("division by zero")
        return lhs / rhs, k
    raise ExpressionError(f"token {i}: unknown operator code {tok.op}")


def compare(comparison_type: int, lhs: float, rhs: float) -> bool:
    if comparison_type == GREATER:
        return lhs > rhs
    if comparison_type == GREATEREQ:
        return lhs >= rhs
    if comparison_type == LESS:
        return lhs < rhs
    if comparison_type == LESSEQ:
        return lhs <= rhs
    if comparison_type == EQUALS:
        return lhs == rhs
    raise ExpressionError(f"unknown comparison_type {comparison_type}")


def substitute_ref(
    ref: FormulaRef, bindings: dict[str, str], parameters: frozenset[str] = frozenset()
) -> FormulaRef:
    """Ground an operator-side reference: each argument's value becomes its object name.

    A variable takes ``bindings[key]`` (``""`` when unbound, as in ROSPlan); a constant stays its own
    name.  Which keys are constants comes from ``ref.terms``, or, for a reference received over ROS
    (no terms), from ``parameters``: a key that is not an operator parameter is a constant.  ROSPlan
    instead turns constants into ``""`` wildcards when it grounds operators, which is not reproduced.
    """
    if ref.terms:
        constants = [isinstance(t, Constant) for t in ref.terms]
    else:
        constants = [key not in parameters for key, _ in ref.typed_parameters]
    params = tuple(
        (key, key if constant else bindings.get(key, ""))
        for (key, _), constant in zip(ref.typed_parameters, constants)
    )
    return FormulaRef(ref.name, params, ref.terms)


def substitute_tokens(
    tokens: Tokens, bindings: dict[str, str], parameters: frozenset[str] = frozenset()
) -> Tokens:
    return tuple(
        ExprToken(FUNCTION, function=substitute_ref(t.function, bindings, parameters))
        if t.expr_type == FUNCTION
        else t
        for t in tokens
    )
