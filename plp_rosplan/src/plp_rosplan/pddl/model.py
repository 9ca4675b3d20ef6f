"""Typed model of the PDDL subset plp_rosplan reads and writes.

Identifiers are stored as written after lower-casing (VAL, and therefore ROSPlan, lower-cases every
identifier).  Variables keep their leading ``?``.  Every node is a frozen dataclass so that formulas can
be compared, hashed and shared.  ``line`` fields hold the 1-based source line (0 when built in code) and
take no part in equality.

Conditions and effects share three connectives, ``Not``, ``And`` and ``Timed``, which are generic in
what they hold: a condition is made of ``Not[Formula]``, ``And[Formula]`` and ``Timed[Formula]``, an
effect of ``Not[Atom]`` (a delete), ``And[Effect]`` and ``Timed[Effect]``.  The two are therefore
distinct types for the type checker (an ``Or`` inside an effect, or a delete of a conjunction, is a
type error) while ``(not (p))`` is one value wherever it is written.  A ``Literal``, an atom or a
negated atom, is both; ``as_literal`` checks whether a condition or an effect is one.

A type is a name, or ``(either a b)`` written with single spaces (``either_type``); ``type_members``
gives the names it stands for.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Generic, TypeVar

Operand = TypeVar("Operand", covariant=True)

# ---------------------------------------------------------------- terms and numeric expressions


@dataclass(frozen=True)
class Variable:
    name: str  # with the leading "?"


@dataclass(frozen=True)
class Constant:
    """An object or domain constant used as an argument."""

    name: str


Term = Variable | Constant


@dataclass(frozen=True)
class Number:
    value: float


@dataclass(frozen=True)
class FunctionTerm:
    """A numeric fluent applied to arguments, e.g. ``(energy ?r)``."""

    name: str
    args: tuple[Term, ...] = ()


@dataclass(frozen=True)
class BinaryOp:
    op: str  # "+", "-", "*", "/"
    lhs: NumericExpr
    rhs: NumericExpr


@dataclass(frozen=True)
class UnaryMinus:
    operand: NumericExpr


@dataclass(frozen=True)
class Special:
    """``?duration``, ``#t`` or ``total-time``."""

    name: str


NumericExpr = Number | FunctionTerm | BinaryOp | UnaryMinus | Special

# ---------------------------------------------------------------- goal descriptions (conditions)


@dataclass(frozen=True)
class Atom:
    predicate: str
    args: tuple[Term, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Not(Generic[Operand]):
    operand: Operand


@dataclass(frozen=True)
class And(Generic[Operand]):
    operands: tuple[Operand, ...]


@dataclass(frozen=True)
class Or:
    operands: tuple[Formula, ...]


@dataclass(frozen=True)
class Imply:
    antecedent: Formula
    consequent: Formula


@dataclass(frozen=True)
class Forall:
    variables: tuple[TypedName, ...]
    body: Formula


@dataclass(frozen=True)
class Exists:
    variables: tuple[TypedName, ...]
    body: Formula


@dataclass(frozen=True)
class Comparison:
    op: str  # ">", ">=", "<", "<=", "="
    lhs: NumericExpr
    rhs: NumericExpr


@dataclass(frozen=True)
class Timed(Generic[Operand]):
    """A temporal annotation inside a durative action: ``at start``, ``over all`` or ``at end``."""

    when: str  # "start", "all", "end"
    formula: Operand


Formula = (
    Atom | Not["Formula"] | And["Formula"] | Or | Imply | Forall | Exists | Comparison | Timed["Formula"]
)

# ---------------------------------------------------------------- effects


@dataclass(frozen=True)
class Assign:
    """Numeric effect. ``op`` is one of assign, increase, decrease, scale-up, scale-down."""

    op: str
    target: FunctionTerm
    value: NumericExpr


@dataclass(frozen=True)
class When:
    condition: Formula
    effect: Effect


@dataclass(frozen=True)
class ForallEffect:
    variables: tuple[TypedName, ...]
    effect: Effect


@dataclass(frozen=True)
class Probabilistic:
    """PPDDL's ``(probabilistic p1 e1 p2 e2 ...)``: outcome ``i`` happens with probability ``p_i``, and
    with what is left of 1 (``1 - sum``) nothing happens."""

    probabilities: tuple[float, ...]
    outcomes: tuple[Effect, ...]

    @property
    def remainder(self) -> float:
        """The probability that no outcome happens."""
        return max(0.0, 1.0 - sum(self.probabilities))


# An effect is a conjunction (And) of: Atom (add), Not(Atom) (delete), Assign, When, ForallEffect,
# Probabilistic, each possibly wrapped in Timed for durative actions.
Effect = Atom | Not[Atom] | And["Effect"] | Assign | When | ForallEffect | Probabilistic | Timed["Effect"]

# An add or a delete as an effect, a fact that holds or does not as a condition.
Literal = Atom | Not[Atom]


def as_literal(item: Formula | Effect) -> Literal | None:
    """The condition or effect as a literal when it is one, else None."""
    match item:
        case Atom():
            return item
        case Not(operand=Atom() as atom):
            return Not(atom)
    return None


def literal_atom(literal: Literal) -> Atom:
    return literal.operand if isinstance(literal, Not) else literal


# ---------------------------------------------------------------- declarations


@dataclass(frozen=True)
class TypedName:
    """A typed variable, parameter or object: ``?v - robot``, ``kenny - robot`` or
    ``?x - (either person plane)`` (``type`` is then ``"(either person plane)"``)."""

    name: str
    type: str = "object"


def either_type(members: tuple[str, ...]) -> str:
    """The type text of ``(either ...)``: one name stays itself, several are written in order."""
    unique = tuple(dict.fromkeys(members))
    return unique[0] if len(unique) == 1 else f"(either {' '.join(unique)})"


def type_members(type_name: str) -> tuple[str, ...]:
    """The type names a type stands for: its members for ``(either a b)``, else itself."""
    if type_name.startswith("(either "):
        return tuple(type_name[len("(either ") : -1].split())
    return (type_name,)


@dataclass(frozen=True)
class Signature:
    """A predicate or function declaration."""

    name: str
    params: tuple[TypedName, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Action:
    """A classical ``:action`` (``duration is None``) or a ``:durative-action``.

    For durative actions ``condition`` and ``effect`` hold ``Timed`` parts; ``duration`` is the
    duration constraint as written (usually ``Comparison("=", Special("?duration"), ...)``).
    """

    name: str
    params: tuple[TypedName, ...]
    condition: Formula | None
    effect: Effect | None
    duration: Formula | None = None
    line: int = field(default=0, compare=False)

    @property
    def durative(self) -> bool:
        return self.duration is not None


@dataclass
class Domain:
    name: str
    requirements: tuple[str, ...] = ()
    types: list[TypedName] = field(default_factory=list)  # name + parent ("object" at the root)
    constants: list[TypedName] = field(default_factory=list)
    predicates: list[Signature] = field(default_factory=list)
    functions: list[Signature] = field(default_factory=list)
    actions: list[Action] = field(default_factory=list)
    source: str = ""  # file name, for messages
    # Types declared without "- parent": their parent is "object" above, but ROSPlan's domain/types
    # reports an empty super type for them (and "object" only for types written "- object").
    untyped_types: tuple[str, ...] = ()
    warnings: list[str] = field(default_factory=list)  # "file:line: warning: ..." (unknown requirements)

    def predicate(self, name: str) -> Signature | None:
        return next((p for p in self.predicates if p.name == name), None)

    def function(self, name: str) -> Signature | None:
        return next((f for f in self.functions if f.name == name), None)

    def action(self, name: str) -> Action | None:
        return next((a for a in self.actions if a.name == name), None)


@dataclass(frozen=True)
class InitFact:
    """A ground literal of ``:init``; ``negative`` for ``(not p)``."""

    atom: Atom
    negative: bool = False


@dataclass(frozen=True)
class InitFunction:
    term: FunctionTerm
    value: float


@dataclass(frozen=True)
class TimedLiteral:
    """``(at T lit)`` in ``:init``: a fact or a function value that becomes true at time T."""

    time: float
    item: InitFact | InitFunction


@dataclass(frozen=True)
class Metric:
    optimization: str  # "minimize" | "maximize"
    expr: NumericExpr


@dataclass
class Problem:
    name: str
    domain_name: str
    objects: list[TypedName] = field(default_factory=list)
    facts: list[InitFact] = field(default_factory=list)
    functions: list[InitFunction] = field(default_factory=list)
    timed: list[TimedLiteral] = field(default_factory=list)
    goal: Formula | None = None
    metric: Metric | None = None
    source: str = ""
    warnings: list[str] = field(default_factory=list)
    oneof: list[tuple[Atom, ...]] = field(default_factory=list)  # contingent (oneof ...) of :init


def fresh_name(name: str, taken: set[str]) -> str:
    """``name``, or ``name_2``, ``name_3``... the first not in ``taken``; it is added to ``taken``."""
    candidate, number = name, 1
    while candidate in taken:
        number += 1
        candidate = f"{name}_{number}"
    taken.add(candidate)
    return candidate


@dataclass
class PDDLError(Exception):
    """A syntax or semantic error in a PDDL text, reported as ``file:line: message``."""

    source: str
    line: int
    message: str

    def __str__(self) -> str:
        return f"{self.source or '<string>'}:{self.line}: {self.message}"


class PDDLLimitError(PDDLError):
    """A PDDL text beyond a bound of ``input_limits`` (too large, nested too deep): no other reader
    is tried on it, since the bound exists to keep such a text from costing time and memory."""
