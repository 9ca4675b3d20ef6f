"""The walker: every node type of the model has its sub-nodes defined, and walks reach them all."""

import dataclasses
import typing

import pytest

from plp_rosplan.pddl import model
from plp_rosplan.pddl.details import substitute
from plp_rosplan.pddl.model import (
    And,
    Assign,
    Atom,
    BinaryOp,
    Comparison,
    Constant,
    Exists,
    Forall,
    ForallEffect,
    FunctionTerm,
    Imply,
    Not,
    Number,
    Or,
    Probabilistic,
    Special,
    Timed,
    TypedName,
    UnaryMinus,
    Variable,
    When,
)
from plp_rosplan.pddl.walk import CHILD_FIELDS, children, effect_parts, nodes, with_children

# The model's dataclasses that are not conditions, effects or numeric expressions.
NOT_NODES = {
    model.Variable,
    model.Constant,
    model.TypedName,
    model.Signature,
    model.Action,
    model.Domain,
    model.InitFact,
    model.InitFunction,
    model.TimedLiteral,
    model.Metric,
    model.Problem,
    model.PDDLError,
    model.PDDLLimitError,
}
# Annotation names that mark a field holding sub-nodes.
NODE_ANNOTATIONS = ("Formula", "Effect", "NumericExpr", "Operand", "FunctionTerm")

R, G = Variable("?r"), Variable("?g")
AT = Atom("at", (R, Constant("hall")))
FREE = Atom("free", (G,))
ENERGY = FunctionTerm("energy", (R,))
CONDITION = And(
    (
        Timed("start", AT),
        Timed("all", Not(Atom("busy", (R,)))),
        Or((AT, Imply(FREE, Exists((TypedName("?g", "gripper"),), FREE)))),
        Forall((TypedName("?g", "gripper"),), FREE),
        Comparison(">=", ENERGY, BinaryOp("*", UnaryMinus(Number(2)), Special("?duration"))),
    )
)
EFFECT = And(
    (
        Timed("start", Not(AT)),
        Timed("end", Assign("decrease", ENERGY, BinaryOp("-", Number(1), FunctionTerm("load", (R,))))),
        When(Atom("charged", (R,)), Atom("ready", (R,))),
        ForallEffect((TypedName("?g", "gripper"),), Not(FREE)),
        Probabilistic((0.8,), (Atom("ready", (R,)),)),
    )
)


def model_dataclasses() -> set[type]:
    return {
        value
        for value in vars(model).values()
        if isinstance(value, type) and dataclasses.is_dataclass(value) and value.__module__ == model.__name__
    }


def union_members(alias) -> set[type]:
    return {typing.get_origin(member) or member for member in typing.get_args(alias)}


def test_every_dataclass_of_the_model_is_a_node_the_walker_knows_or_declared_not_one():
    # A new condition, effect or expression class in model.py fails here until the walker has it.
    assert model_dataclasses() - NOT_NODES == set(CHILD_FIELDS)


def test_the_condition_effect_and_expression_types_are_all_walker_nodes():
    members = union_members(model.Formula) | union_members(model.Effect) | union_members(model.NumericExpr)
    assert members == set(CHILD_FIELDS)


@pytest.mark.parametrize(
    "node_type", sorted(CHILD_FIELDS, key=lambda t: t.__name__), ids=lambda t: t.__name__
)
def test_the_child_fields_of_a_node_type_are_exactly_its_fields_holding_nodes(node_type):
    # A sub-formula field added to a node class without the walker knowing it fails here.
    holding_nodes = {
        f.name for f in dataclasses.fields(node_type) if any(name in str(f.type) for name in NODE_ANNOTATIONS)
    }
    assert set(CHILD_FIELDS[node_type]) == holding_nodes


def test_a_walk_visits_every_node_type_of_the_model():
    assert {type(n) for n in [*nodes(CONDITION), *nodes(EFFECT)]} == set(CHILD_FIELDS)


def test_a_walk_visits_each_node_before_its_sub_nodes_in_written_order():
    formula = Imply(Not(AT), Comparison("<", ENERGY, UnaryMinus(Number(3))))
    assert list(nodes(formula)) == [
        formula,
        Not(AT),
        AT,
        formula.consequent,
        ENERGY,
        UnaryMinus(Number(3)),
        Number(3),
    ]
    assert list(nodes(None)) == []


@pytest.mark.parametrize(
    "node, expected",
    [
        (AT, ()),
        (ENERGY, ()),
        (Number(1), ()),
        (Special("#t"), ()),
        (Not(AT), (AT,)),
        (And((AT, FREE)), (AT, FREE)),
        (Or((FREE, AT)), (FREE, AT)),
        (Imply(AT, FREE), (AT, FREE)),
        (Forall((TypedName("?g"),), FREE), (FREE,)),
        (Exists((TypedName("?g"),), FREE), (FREE,)),
        (Comparison("=", ENERGY, Number(1)), (ENERGY, Number(1))),
        (BinaryOp("/", ENERGY, Number(2)), (ENERGY, Number(2))),
        (UnaryMinus(ENERGY), (ENERGY,)),
        (Timed("end", AT), (AT,)),
        (Assign("assign", ENERGY, Number(4)), (ENERGY, Number(4))),
        (When(FREE, AT), (FREE, AT)),
        (ForallEffect((TypedName("?g"),), FREE), (FREE,)),
    ],
    ids=lambda value: type(value).__name__ if not isinstance(value, tuple) else "",
)
def test_the_children_of_each_node_type(node, expected):
    assert children(node) == expected
    assert with_children(node, expected) == node


def test_with_children_rebuilds_a_node_with_new_sub_nodes():
    assert with_children(When(FREE, AT), (AT, FREE)) == When(AT, FREE)
    assert with_children(And((AT,)), (FREE, AT, FREE)) == And((FREE, AT, FREE))
    assert with_children(Timed("all", AT), (FREE,)) == Timed("all", FREE)
    with pytest.raises(ValueError, match="Imply has 2 sub-node"):
        with_children(Imply(AT, FREE), (AT,))


def test_something_else_than_a_node_is_a_type_error_naming_it():
    with pytest.raises(TypeError, match="not a condition, effect or numeric expression: Variable"):
        children(R)


def test_effect_parts_are_the_adds_deletes_and_assignments_not_what_a_when_reads():
    assert list(effect_parts(EFFECT)) == [
        Not(AT),
        Assign("decrease", ENERGY, BinaryOp("-", Number(1), FunctionTerm("load", (R,)))),
        Atom("ready", (R,)),
        Not(FREE),
        Atom("ready", (R,)),  # the probabilistic outcome
    ]
    assert list(effect_parts(None)) == []


def test_substitution_binds_every_atom_and_function_below_any_node_but_quantified_variables():
    bound = substitute(CONDITION, {"r": "kenny", "g": "left"})
    kenny = Constant("kenny")
    assert [n.args for n in nodes(bound) if isinstance(n, Atom | FunctionTerm)] == [
        (kenny, Constant("hall")),
        (kenny,),
        (kenny, Constant("hall")),
        (Constant("left"),),  # the implication's antecedent is outside the quantifier
        (G,),
        (G,),
        (kenny,),
    ]
    assert substitute(None, {"r": "kenny"}) is None
