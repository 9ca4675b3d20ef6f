"""The one PDDL writer: domain and problem text from the model.

Output is deterministic (model order, no sets) and indented two spaces per level; reading it back
gives an equal model.  Numbers print as integers when integral and with full precision otherwise, so
the round trip is exact.  Conjunctions at the top of a condition or effect get one conjunct per line;
everything below is written inline.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any

from plp_rosplan.pddl.model import (
    Action,
    And,
    Assign,
    Atom,
    BinaryOp,
    Comparison,
    Domain,
    Effect,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    FunctionTerm,
    Imply,
    InitFact,
    InitFunction,
    Not,
    Number,
    NumericExpr,
    Or,
    Probabilistic,
    Problem,
    Special,
    Term,
    Timed,
    TimedLiteral,
    TypedName,
    UnaryMinus,
    When,
)

_INDENT = "  "
_TIME_TAGS = {"start": "at start", "end": "at end", "all": "over all"}


def write_domain(domain: Domain) -> str:
    lines = [f"(define (domain {domain.name})"]
    if domain.requirements:
        lines += _wrapped(f"{_INDENT}(:requirements", list(domain.requirements), ")")
    if domain.types:
        lines += _section("types", _types_lines(domain))
    if domain.constants:
        lines += _section("constants", _group_lines(domain.constants))
    if domain.predicates:
        lines += _section("predicates", [_signature(p.name, p.params) for p in domain.predicates])
    if domain.functions:
        lines += _section("functions", [_signature(f.name, f.params) for f in domain.functions])
    for action in domain.actions:
        lines += _action(action)
    lines.append(")")
    return "\n".join(lines) + "\n"


def write_problem(problem: Problem) -> str:
    lines = [f"(define (problem {problem.name})", f"{_INDENT}(:domain {problem.domain_name})"]
    if problem.objects:
        lines += _section("objects", _group_lines(problem.objects))
    init = [init_element(f) for f in problem.facts]
    init += [init_element(f) for f in problem.functions]
    init += [init_element(t) for t in problem.timed]
    lines += _section("init", init, keep_empty=True)
    if problem.goal is not None:
        lines += _goal_lines(problem.goal)
    if problem.metric is not None:
        lines.append(f"{_INDENT}(:metric {problem.metric.optimization} {expression(problem.metric.expr)})")
    lines.append(")")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- inline pieces


def number(value: float) -> str:
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))


def term(t: Term) -> str:
    return t.name


def atom(a: Atom) -> str:
    return f"({' '.join([a.predicate, *(term(x) for x in a.args)])})"


def function_term(f: FunctionTerm) -> str:
    return f"({' '.join([f.name, *(term(x) for x in f.args)])})"


def expression(e: NumericExpr) -> str:
    if isinstance(e, Number):
        return number(e.value)
    if isinstance(e, FunctionTerm):
        return function_term(e)
    if isinstance(e, BinaryOp):
        return f"({e.op} {expression(e.lhs)} {expression(e.rhs)})"
    if isinstance(e, UnaryMinus):
        return f"(- {expression(e.operand)})"
    if isinstance(e, Special):
        return "(total-time)" if e.name == "total-time" else e.name
    raise TypeError(f"not a numeric expression: {e!r}")


def typed_names(names: Sequence[TypedName]) -> str:
    """``?a ?b - t ?c - u``; consecutive names of one type are grouped, ``object`` is left implicit."""
    return " ".join(_group_lines(names))


def formula(f: Formula | None) -> str:
    if f is None:
        return "()"
    if isinstance(f, Atom):
        return atom(f)
    if isinstance(f, Not):
        return f"(not {formula(f.operand)})"
    if isinstance(f, And):
        return _nary("and", [formula(x) for x in f.operands])
    if isinstance(f, Or):
        return _nary("or", [formula(x) for x in f.operands])
    if isinstance(f, Imply):
        return f"(imply {formula(f.antecedent)} {formula(f.consequent)})"
    if isinstance(f, (Forall, Exists)):
        kind = "forall" if isinstance(f, Forall) else "exists"
        return f"({kind} ({typed_names(f.variables)}) {formula(f.body)})"
    if isinstance(f, Comparison):
        return f"({f.op} {expression(f.lhs)} {expression(f.rhs)})"
    if isinstance(f, Timed):
        return f"({_TIME_TAGS[f.when]} {formula(f.formula)})"
    raise TypeError(f"not a condition: {f!r}")


def effect(e: Effect | None) -> str:
    if e is None:
        return "()"
    if isinstance(e, Atom):
        return atom(e)
    if isinstance(e, Not):
        return f"(not {effect(e.operand)})"
    if isinstance(e, And):
        return _nary("and", [effect(x) for x in e.operands])
    if isinstance(e, Assign):
        return f"({e.op} {function_term(e.target)} {expression(e.value)})"
    if isinstance(e, When):
        return f"(when {formula(e.condition)} {effect(e.effect)})"
    if isinstance(e, ForallEffect):
        return f"(forall ({typed_names(e.variables)}) {effect(e.effect)})"
    if isinstance(e, Probabilistic):
        branches = " ".join(f"{number(p)} {effect(o)}" for p, o in zip(e.probabilities, e.outcomes))
        return f"(probabilistic {branches})"
    if isinstance(e, Timed):
        return f"({_TIME_TAGS[e.when]} {effect(e.formula)})"
    raise TypeError(f"not an effect: {e!r}")


def init_element(item: InitFact | InitFunction | TimedLiteral) -> str:
    if isinstance(item, InitFact):
        return f"(not {atom(item.atom)})" if item.negative else atom(item.atom)
    if isinstance(item, InitFunction):
        return f"(= {function_term(item.term)} {number(item.value)})"
    return f"(at {number(item.time)} {init_element(item.item)})"


# ---------------------------------------------------------------- layout


def _wrapped(head: str, words: list[str], tail: str, width: int = 100) -> list[str]:
    lines = [head]
    for word in words:
        if len(lines[-1]) + 1 + len(word) > width and lines[-1].strip() != head.strip():
            lines.append(" " * (len(head) + 1) + word)
        else:
            lines[-1] += " " + word
    lines[-1] += tail
    return lines


def _nary(head: str, parts: list[str]) -> str:
    return f"({' '.join([head, *parts])})"


def _section(keyword: str, body: Iterable[str], keep_empty: bool = False) -> list[str]:
    body = list(body)
    if not body and not keep_empty:
        return []
    return [f"{_INDENT}(:{keyword}", *(f"{_INDENT * 2}{line}" for line in body), f"{_INDENT})"]


def _signature(name: str, params: Sequence[TypedName]) -> str:
    return f"({name} {typed_names(params)})" if params else f"({name})"


def _group_lines(names: Sequence[TypedName]) -> list[str]:
    """Runs of names sharing a type, each as ``a b - t``.

    Only a final run of ``object`` names may leave its type unwritten: earlier untyped names would
    take the type of the next run when read back.
    """
    runs: list[tuple[str, list[str]]] = []
    for n in names:
        if runs and runs[-1][0] == n.type:
            runs[-1][1].append(n.name)
        else:
            runs.append((n.type, [n.name]))
    return [
        " ".join(members)
        if (type_name == "object" and k == len(runs) - 1)
        else f"{' '.join(members)} - {type_name}"
        for k, (type_name, members) in enumerate(runs)
    ]


def _types_lines(domain: Domain) -> list[str]:
    """Types keep ROSPlan's distinction between ``t`` (no super type) and ``t - object``.

    Types without a super type can only be written last, where no ``- parent`` follows them.
    """
    bare = set(domain.untyped_types)
    lines = _group_lines([t for t in domain.types if t.name not in bare])
    if lines and lines[-1].count(" - ") == 0:  # a final "object" run must stay explicit here
        lines[-1] += " - object"
    bare_names = [t.name for t in domain.types if t.name in bare]
    return lines + ([" ".join(bare_names)] if bare_names else [])


def _goal_lines(goal: Formula) -> list[str]:
    if isinstance(goal, And) and goal.operands:
        return [
            f"{_INDENT}(:goal (and",
            *(f"{_INDENT * 2}{formula(x)}" for x in goal.operands),
            f"{_INDENT}))",
        ]
    return [f"{_INDENT}(:goal {formula(goal)})"]


def _action_part(keyword: str, body: Formula | Effect | None, inline: Callable[[Any], str]) -> list[str]:
    pad = _INDENT * 2
    if isinstance(body, And) and body.operands:
        return [f"{pad}{keyword} (and", *(f"{pad}{_INDENT}{inline(x)}" for x in body.operands), f"{pad})"]
    return [f"{pad}{keyword} {inline(body)}"]


def _action(action: Action) -> list[str]:
    pad = _INDENT * 2
    kind = ":durative-action" if action.durative else ":action"
    lines = [f"{_INDENT}({kind} {action.name}", f"{pad}:parameters ({typed_names(action.params)})"]
    if action.durative:
        lines.append(f"{pad}:duration {formula(action.duration)}")
        lines += _action_part(":condition", action.condition, formula)
    else:
        lines += _action_part(":precondition", action.condition, formula)
    lines += _action_part(":effect", action.effect, effect)
    lines.append(f"{_INDENT})")
    return lines
