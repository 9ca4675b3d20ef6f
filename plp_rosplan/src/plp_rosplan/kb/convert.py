"""Conversions between rosplan_knowledge_msgs messages and the plain core types (no rospy).

Outgoing messages are built with ``__new__`` and slot assignment instead of the generated keyword
constructor, and items without an expression share one empty ``ExprComposite``/``DomainInequality``:
a ``state/propositions`` answer of 10,000 facts is built several times faster that way.  The shared
parts are only read (by genpy's serializer) and never handed to user code for mutation.

Also the message-store codec: any genpy message to ``(type, md5sum, bytes)`` and back.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields, replace
from io import BytesIO
from typing import Any

import genpy
import roslib.message
from diagnostic_msgs.msg import KeyValue
from rosplan_knowledge_msgs.msg import (
    DomainAssignment,
    DomainFormula,
    DomainInequality,
    DomainOperator,
    ExprBase,
    ExprComposite,
    KnowledgeItem,
    ProbabilisticEffect,
)

from plp_rosplan.kb.items import KnowledgeItem as Item
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.pddl.model import Constant, Variable
from plp_rosplan.pddl.rosplan_formulas import (
    FUNCTION,
    Assignment,
    ExprToken,
    FormulaRef,
    Inequality,
    ProbabilisticOutcome,
)

_NS = 1_000_000_000
_ZERO_TIME = genpy.Time(0, 0)
_EMPTY_EXPR = ExprComposite()
_EMPTY_INEQ = DomainInequality()
_DEFAULT_INEQUALITY = Inequality()

# ---------------------------------------------------------------- incoming


def item_from_msg(msg: KnowledgeItem) -> Item:
    stamp = msg.initial_time
    tokens = msg.expr.tokens
    return Item(
        msg.knowledge_type,
        stamp.secs * _NS + stamp.nsecs,
        msg.is_negative,
        msg.instance_type,
        msg.instance_name,
        msg.attribute_name,
        tuple([(kv.key, kv.value) for kv in msg.values]),
        msg.function_value,
        msg.assign_op,
        msg.optimization,
        tokens_from_msg(tokens) if tokens else (),
        inequality_from_msg(msg.ineq),
    )


def formula_from_msg(msg: DomainFormula) -> FormulaRef:
    return FormulaRef(msg.name, tuple((kv.key, kv.value) for kv in msg.typed_parameters))


def tokens_from_msg(tokens: Sequence[ExprBase]) -> tuple[ExprToken, ...]:
    return tuple(
        ExprToken(t.expr_type, t.constant, formula_from_msg(t.function), t.op, t.special_type) for t in tokens
    )


def assignment_from_msg(msg: DomainAssignment) -> Assignment:
    return Assignment(
        msg.assign_type, formula_from_msg(msg.LHS), tokens_from_msg(msg.RHS.tokens), msg.grounded
    )


def operator_details_from_msg(msg: DomainOperator) -> OperatorDetails:
    """The ROSPlan lists of a ``DomainOperator`` (the extra model parts do not travel over ROS).

    A DomainFormula does not say whether an argument key is a parameter or a constant; a key that
    is not one of the operator's parameters is a constant.  Knowing it, grounding writes the constant
    instead of ROSPlan's ``""`` wildcard into precondition queries and effects.
    """
    lists: dict[str, Any] = {}  # each field's tuple has its own element type
    for name in DomainOperator.__slots__:
        if name == "formula":
            continue
        values = getattr(msg, name)
        if name == "probabilistic_effects":
            lists[name] = tuple(
                ProbabilisticOutcome(
                    tokens_from_msg(p.probability.tokens),
                    tuple(formula_from_msg(f) for f in p.add_effects),
                    tuple(formula_from_msg(f) for f in p.del_effects),
                    tuple(assignment_from_msg(a) for a in p.assign_effects),
                )
                for p in values
            )
        elif name.endswith("assign_effects"):
            lists[name] = tuple(assignment_from_msg(a) for a in values)
        elif name.endswith("comparison"):
            lists[name] = tuple(inequality_from_msg(i) for i in values)
        else:
            lists[name] = tuple(formula_from_msg(f) for f in values)
    return _with_constants(OperatorDetails(formula=formula_from_msg(msg.formula), **lists))


def _with_constants(details: OperatorDetails) -> OperatorDetails:
    parameters = {key for key, _ in details.formula.typed_parameters}

    def with_terms(ref: FormulaRef) -> FormulaRef:
        if ref.terms:
            return ref
        terms = tuple(
            Variable("?" + key) if key in parameters else Constant(key) for key, _ in ref.typed_parameters
        )
        return replace(ref, terms=terms)

    def tokens(items: Sequence[ExprToken]) -> tuple[ExprToken, ...]:
        return tuple(
            replace(t, function=with_terms(t.function)) if t.expr_type == FUNCTION else t for t in items
        )

    changes: dict[str, Any] = {}
    for field in fields(OperatorDetails):
        value = getattr(details, field.name)
        if field.name.endswith("assign_effects"):
            changes[field.name] = tuple(replace(a, lhs=with_terms(a.lhs), rhs=tokens(a.rhs)) for a in value)
        elif field.name == "probabilistic_effects":
            changes[field.name] = tuple(
                replace(
                    p,
                    add_effects=tuple(with_terms(ref) for ref in p.add_effects),
                    del_effects=tuple(with_terms(ref) for ref in p.del_effects),
                    assign_effects=tuple(
                        replace(a, lhs=with_terms(a.lhs), rhs=tokens(a.rhs)) for a in p.assign_effects
                    ),
                )
                for p in value
            )
        elif field.name.endswith(("_effects", "_condition")):
            changes[field.name] = tuple(with_terms(ref) for ref in value)
        elif field.name.endswith("_comparison"):
            changes[field.name] = tuple(replace(i, lhs=tokens(i.lhs), rhs=tokens(i.rhs)) for i in value)
    return replace(details, **changes)


def inequality_from_msg(msg: DomainInequality) -> Inequality:
    if not (msg.LHS.tokens or msg.RHS.tokens or msg.comparison_type or msg.grounded):
        return _DEFAULT_INEQUALITY  # the common case: a FACT, whose ineq is all defaults
    return Inequality(
        msg.comparison_type, tokens_from_msg(msg.LHS.tokens), tokens_from_msg(msg.RHS.tokens), msg.grounded
    )


# ---------------------------------------------------------------- outgoing


def _key_value(key: str, value: str) -> KeyValue:
    kv = KeyValue.__new__(KeyValue)
    kv.key = key
    kv.value = value
    return kv


def item_to_msg(item: Item) -> KnowledgeItem:
    msg = KnowledgeItem.__new__(KnowledgeItem)
    msg.knowledge_type = item.knowledge_type
    stamp = item.initial_time
    msg.initial_time = genpy.Time(stamp // _NS, stamp % _NS) if stamp else _ZERO_TIME
    msg.is_negative = item.is_negative
    msg.instance_type = item.instance_type
    msg.instance_name = item.instance_name
    msg.attribute_name = item.attribute_name
    msg.values = [_key_value(k, v) for k, v in item.values]
    msg.function_value = item.function_value
    msg.assign_op = item.assign_op
    msg.optimization = item.optimization
    msg.expr = ExprComposite(tokens_to_msg(item.expr)) if item.expr else _EMPTY_EXPR
    msg.ineq = _EMPTY_INEQ if item.ineq == _DEFAULT_INEQUALITY else inequality_to_msg(item.ineq)
    return msg


def formula_to_msg(ref: FormulaRef) -> DomainFormula:
    return DomainFormula(ref.name, [_key_value(k, v) for k, v in ref.typed_parameters])


def tokens_to_msg(tokens: Sequence[ExprToken]) -> list[ExprBase]:
    return [
        ExprBase(t.expr_type, t.constant, formula_to_msg(t.function), t.op, t.special_type) for t in tokens
    ]


def inequality_to_msg(ineq: Inequality) -> DomainInequality:
    return DomainInequality(
        ineq.comparison_type,
        ExprComposite(tokens_to_msg(ineq.lhs)),
        ExprComposite(tokens_to_msg(ineq.rhs)),
        ineq.grounded,
    )


def assignment_to_msg(assignment: Assignment) -> DomainAssignment:
    return DomainAssignment(
        assignment.assign_type,
        formula_to_msg(assignment.lhs),
        ExprComposite(tokens_to_msg(assignment.rhs)),
        assignment.grounded,
    )


def details_to_msg(details: OperatorDetails) -> DomainOperator:
    msg = DomainOperator()
    msg.formula = formula_to_msg(details.formula)
    for name in DomainOperator.__slots__:
        if name == "formula":
            continue
        values = getattr(details, name)
        if name == "probabilistic_effects":
            msg.probabilistic_effects = [
                ProbabilisticEffect(
                    ExprComposite(tokens_to_msg(p.probability)),
                    [formula_to_msg(f) for f in p.add_effects],
                    [formula_to_msg(f) for f in p.del_effects],
                    [assignment_to_msg(a) for a in p.assign_effects],
                )
                for p in values
            ]
        elif name.endswith("assign_effects"):
            setattr(msg, name, [assignment_to_msg(a) for a in values])
        elif name.endswith("comparison"):
            setattr(msg, name, [inequality_to_msg(i) for i in values])
        else:
            setattr(msg, name, [formula_to_msg(f) for f in values])
    return msg


# ---------------------------------------------------------------- message store codec


def serialize_message(msg: genpy.Message) -> tuple[str, str, bytes]:
    """``(type, md5sum, bytes)`` of any generated message, for ``message_store/put``."""
    buffer = BytesIO()
    msg.serialize(buffer)
    return msg._type, msg._md5sum, buffer.getvalue()


def deserialize_message(type_name: str, md5sum: str, data: bytes) -> genpy.Message:
    """The message back from ``message_store/get``; ``ValueError`` says why it cannot be rebuilt."""
    cls = roslib.message.get_message_class(type_name)
    if cls is None:
        raise ValueError(f"unknown message type '{type_name}': is its package built and sourced?")
    if cls._md5sum != md5sum:
        raise ValueError(
            f"'{type_name}' was stored with md5 {md5sum}, but the local definition has "
            f"{cls._md5sum}: the message definition changed"
        )
    msg = cls()
    try:
        msg.deserialize(bytes(data))
    except genpy.DeserializationError as exc:
        raise ValueError(f"stored bytes are not a valid '{type_name}': {exc}") from exc
    return msg
