"""The one definition of what a condition, effect or numeric expression node is made of.

``children`` gives a node's direct sub-nodes (conditions, effects and numeric expressions; the
terms of an atom or a function are its own fields, not nodes), ``with_children`` builds the node
again from changed ones, and ``nodes`` walks a whole tree.  Code that does the same thing at every
level (find the atoms a condition reads, substitute variables) walks with these; code that does
something different per kind of node (print it, sort it into ROSPlan's lists) dispatches on the
node itself, and only descends through these.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace
from typing import Any, TypeAlias, TypeVar, cast

from plp_rosplan.pddl.model import (
    And,
    Assign,
    Atom,
    BinaryOp,
    Comparison,
    Effect,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    FunctionTerm,
    Imply,
    Literal,
    Not,
    Number,
    NumericExpr,
    Or,
    Probabilistic,
    Special,
    Timed,
    UnaryMinus,
    When,
)

Node: TypeAlias = Formula | Effect | NumericExpr
Rebuilt = TypeVar("Rebuilt", bound=Node)

# Per node type, the fields holding its sub-nodes, in the order they are written; ``operands`` and
# ``outcomes`` hold a tuple of them, every other field one.
CHILD_FIELDS: dict[type, tuple[str, ...]] = {
    Number: (),
    Special: (),
    FunctionTerm: (),
    BinaryOp: ("lhs", "rhs"),
    UnaryMinus: ("operand",),
    Atom: (),
    Not: ("operand",),
    And: ("operands",),
    Or: ("operands",),
    Imply: ("antecedent", "consequent"),
    Forall: ("body",),
    Exists: ("body",),
    Comparison: ("lhs", "rhs"),
    Timed: ("formula",),
    Assign: ("target", "value"),
    When: ("condition", "effect"),
    ForallEffect: ("effect",),
    Probabilistic: ("outcomes",),
}
# Fields holding a tuple of sub-nodes; a node has at most one, and then no other.
_SEQUENCE_FIELDS = frozenset({"operands", "outcomes"})


def _fields(node: object) -> tuple[str, ...]:
    try:
        return CHILD_FIELDS[type(node)]
    except KeyError:
        raise TypeError(f"not a condition, effect or numeric expression: {node!r}") from None


def children(node: Node) -> tuple[Node, ...]:
    """The node's direct sub-nodes, in written order."""
    return tuple(
        child
        for name in _fields(node)
        for child in (getattr(node, name) if name in _SEQUENCE_FIELDS else (getattr(node, name),))
    )


def with_children(node: Rebuilt, new_children: tuple[Node, ...]) -> Rebuilt:
    """``node`` with its sub-nodes replaced, in the order ``children`` gives them."""
    names = _fields(node)
    if not names:
        return node
    changes: dict[str, Any]
    if len(names) == 1 and names[0] in _SEQUENCE_FIELDS:
        changes = {names[0]: new_children}
    elif len(new_children) == len(names):
        changes = {name: new_children[index] for index, name in enumerate(names)}
    else:
        raise ValueError(f"{type(node).__name__} has {len(names)} sub-node(s), not {len(new_children)}")
    rebuilt: Rebuilt = replace(cast(Any, node), **changes)
    return rebuilt


def nodes(node: Node | None) -> Iterator[Node]:
    """``node`` and every node below it, each before its sub-nodes (nothing for None)."""
    if node is None:
        return
    yield node
    for child in children(node):
        yield from nodes(child)


def effect_parts(effect: Effect | None) -> Iterator[Literal | Assign]:
    """The adds, deletes and assignments an effect makes, whatever conjunctions, times, conditions,
    quantifiers and probabilistic outcomes they sit under (a ``when``'s condition is read, not made,
    so is not among them)."""
    if effect is None:
        return
    if isinstance(effect, And):
        for operand in effect.operands:
            yield from effect_parts(operand)
    elif isinstance(effect, Timed):
        yield from effect_parts(effect.formula)
    elif isinstance(effect, When | ForallEffect):
        yield from effect_parts(effect.effect)
    elif isinstance(effect, Probabilistic):
        for outcome in effect.outcomes:
            yield from effect_parts(outcome)
    else:
        yield effect
