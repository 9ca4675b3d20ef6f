"""Prefix expression tokens: conversion from the model, validation, correct evaluation."""

import pytest

from plp_rosplan.pddl.model import BinaryOp, Constant, FunctionTerm, Number, Special, UnaryMinus
from plp_rosplan.pddl.rosplan_formulas import (
    ADD,
    CONSTANT,
    DIV,
    FUNCTION,
    OPERATOR,
    SPECIAL,
    SUB,
    TOTAL_TIME,
    UMINUS,
    ExpressionError,
    ExprToken,
    FormulaRef,
    evaluate,
    expression_tokens,
    token_expression,
)


def ref(term):
    return FormulaRef(term.name, tuple(("", a.name) for a in term.args))


def c(value):
    return ExprToken(CONSTANT, constant=value)


def op(code):
    return ExprToken(OPERATOR, op=code)


def test_prefix_order_and_unary_minus_variants():
    expr = BinaryOp("-", UnaryMinus(FunctionTerm("f", (Constant("a"),))), Special("total-time"))
    f = ExprToken(FUNCTION, function=FormulaRef("f", (("", "a"),)))
    assert expression_tokens(expr, ref) == (
        op(SUB),
        op(UMINUS),
        f,
        ExprToken(SPECIAL, special_type=TOTAL_TIME),
    )
    assert expression_tokens(expr, ref, uminus_as_sub_zero=True) == (
        op(SUB),
        op(SUB),
        c(0.0),
        f,
        ExprToken(SPECIAL, special_type=TOTAL_TIME),
    )


@pytest.mark.parametrize(
    "tokens, value",
    [
        ((c(7.0),), 7.0),
        ((op(SUB), c(10.0), c(4.0)), 6.0),  # ROSPlan's C++ gives -6 (operands reversed)
        ((op(DIV), c(10.0), c(4.0)), 2.5),
        ((op(ADD), op(SUB), c(10.0), c(4.0), op(DIV), c(9.0), c(3.0)), 9.0),
        ((op(UMINUS), op(ADD), c(1.0), c(2.0)), -3.0),
    ],
)
def test_evaluation_is_correct_prefix(tokens, value):
    assert evaluate(tokens, lambda r: 0.0) == value


def test_function_tokens_use_the_lookup():
    tokens = (op(ADD), ExprToken(FUNCTION, function=FormulaRef("f", (("x", "a"),))), c(1.0))
    assert evaluate(tokens, lambda r: {"f": 41.0}[r.name]) == 42.0


@pytest.mark.parametrize(
    "tokens, words",
    [
        ((), "empty expression"),
        ((op(ADD), c(1.0)), "operand is missing"),
        ((c(1.0), c(2.0)), "left over"),
        ((ExprToken(9),), "unknown expr_type 9"),
        ((op(8), c(1.0), c(2.0)), "unknown operator code 8"),
        ((ExprToken(FUNCTION),), "without a function name"),
    ],
)
def test_malformed_token_lists(tokens, words):
    with pytest.raises(ExpressionError, match=words):
        token_expression(tokens)


def test_token_expression_inverts_expression_tokens():
    expr = BinaryOp(
        "*", Number(2.0), BinaryOp("+", FunctionTerm("f", (Constant("a"),)), UnaryMinus(Number(1.0)))
    )
    assert token_expression(expression_tokens(expr, ref)) == expr


def test_division_by_zero_is_an_expression_error():
    with pytest.raises(ExpressionError, match="division by zero"):
        evaluate((op(DIV), c(1.0), c(0.0)), lambda r: 0.0)
