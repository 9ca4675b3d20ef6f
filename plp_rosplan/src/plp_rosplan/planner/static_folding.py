"""Static numeric functions folded into the model before the engines are chosen.

ROSPlan users' problems give a static function (one no action changes) for some argument tuples only:
roadmap tools write ``(= (distance a b) ...)`` for connected waypoints.  POPF plans them, as an action
that needs an undefined value cannot apply; every PyPI engine refuses the whole problem.  And a static
comparison inside an ``or`` stops Fast Downward's translator, while its value is known before any
search.  ``fold_statics`` rewrites the parsed model so that every engine reads it and it keeps its
meaning:

- a function no action, goal or metric reads is dropped, with its initial values;
- a comparison of static values in a condition becomes a static predicate over its variables, true
  for the argument tuples where it holds (an undefined value makes it false);
- an action that reads a partly given static function gets the precondition ``(defined_<f> args)``,
  true where the problem gives the value, so that it cannot apply elsewhere, as in POPF; where the
  function is still read (a duration, a cost) its missing values are then filled with one it has,
  which no action can read.

Enumerating argument tuples is bounded by ``MAX_TUPLES`` per function or comparison; beyond it, and
for a partly given function read under a quantifier (no precondition can guard it), the construct is
left as written and a note says so.  Every rewrite is named in ``Folded.notes``, for the log line.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace

from plp_rosplan.pddl.model import (
    Action,
    And,
    Atom,
    BinaryOp,
    Comparison,
    Constant,
    Domain,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    FunctionTerm,
    InitFact,
    InitFunction,
    Number,
    NumericExpr,
    Problem,
    Signature,
    Special,
    Term,
    Timed,
    TypedName,
    UnaryMinus,
    Variable,
    fresh_name,
    type_members,
)
from plp_rosplan.pddl.walk import Node, children, nodes, with_children
from plp_rosplan.pddl.writer import formula as formula_text
from plp_rosplan.planner.sequential_form import changed_functions

MAX_TUPLES = 100_000  # argument tuples one function or comparison may enumerate

_Key = tuple[str, tuple[str, ...]]  # a ground function: name and argument names


@dataclass(frozen=True)
class Folded:
    domain: Domain
    problem: Problem
    notes: tuple[str, ...]  # what was rewritten; empty when the model is unchanged


class _Objects:
    """The objects and constants an argument of a type accepts (subtypes, ``either`` members)."""

    def __init__(self, domain: Domain, problem: Problem):
        parent = {t.name: t.type for t in domain.types}
        self._named = [*domain.constants, *problem.objects]
        self._ancestors: dict[str, set[str]] = {}
        for name in {o.type for o in self._named}:
            chain, up = {name}, parent.get(name)
            while up is not None and up not in chain:
                chain.add(up)
                up = parent.get(up)
            self._ancestors[name] = chain
        self._cache: dict[str, list[str]] = {}

    def of_type(self, type_name: str) -> list[str]:
        if type_name not in self._cache:
            wanted = set(type_members(type_name))
            self._cache[type_name] = list(
                dict.fromkeys(
                    o.name
                    for o in self._named
                    if "object" in wanted or wanted & self._ancestors.get(o.type, {o.type})
                )
            )
        return self._cache[type_name]

    def tuples(self, types: Iterable[str]) -> Iterator[tuple[str, ...]] | None:
        """Every argument tuple of these types; None when there are more than ``MAX_TUPLES``."""
        columns = [self.of_type(t) for t in types]
        if math.prod(len(c) for c in columns) > MAX_TUPLES:
            return None
        return itertools.product(*columns)


def fold_statics(domain: Domain, problem: Problem) -> Folded:
    """The domain and problem with static functions folded in, and what was done (never raises for
    a model the reader accepted)."""
    objects = _Objects(domain, problem)
    notes: list[str] = []
    values: dict[_Key, float] = {(f.term.name, _names(f.term.args)): f.value for f in problem.functions}
    changing = changed_functions(domain) | {
        t.item.term.name for t in problem.timed if isinstance(t.item, InitFunction)
    }
    static = {f.name for f in domain.functions} - changing
    partial, unguarded = _partial_functions(domain, objects, values, static, notes)
    taken = {p.name for p in domain.predicates} | {f.name for f in domain.functions}
    new_predicates: list[Signature] = []
    new_facts: list[InitFact] = []

    guards: dict[str, tuple[Atom, ...]] = {}
    for name in sorted(partial):
        signature = domain.function(name)
        assert signature is not None
        predicate = fresh_name(f"defined_{name}", taken)
        new_predicates.append(Signature(predicate, signature.params))
        new_facts.extend(
            InitFact(Atom(predicate, tuple(Constant(a) for a in args)))
            for (function, args) in values
            if function == name
        )
        users = []
        for action in domain.actions:
            terms = _guarded_terms(action, name)
            if terms:
                users.append(action.name)
                guards[action.name] = guards.get(action.name, ()) + tuple(
                    Atom(predicate, term.args) for term in terms
                )
        notes.append(
            f"{name} is given for some argument tuples only: {', '.join(users)} cannot apply where it is "
            f"undefined ({predicate})"
        )

    foldable = static - unguarded
    folder = _ComparisonFolder(objects, values, foldable, taken)
    actions = []
    for action in domain.actions:
        folder.owner = action.name
        scope = {p.name: p.type for p in action.params}
        condition = folder.fold(action.condition, scope) if action.condition is not None else None
        effect = folder.fold(action.effect, scope) if action.effect is not None else None
        action = replace(action, condition=_with_guards(condition, guards.get(action.name, ()), action))
        actions.append(replace(action, effect=effect))
    folder.owner = "goal"
    goal = folder.fold(problem.goal, {}) if problem.goal is not None else None
    new_predicates.extend(folder.predicates)
    new_facts.extend(folder.facts)
    if folder.folded:
        notes.append(f"static comparisons folded into static predicates: {'; '.join(folder.folded)}")
    notes.extend(folder.skipped)

    read = _read_functions(actions, goal, problem)
    dropped = [f.name for f in domain.functions if f.name not in read]
    if dropped:
        notes.append(f"dropped functions no action, goal or metric uses: {', '.join(dropped)}")
    filled = _filled_values(domain, objects, values, partial & read)
    if not notes:
        return Folded(domain, problem, ())
    new_domain = replace(
        domain,
        predicates=[*domain.predicates, *new_predicates],
        functions=[f for f in domain.functions if f.name in read],
        actions=actions,
    )
    new_problem = replace(
        problem,
        facts=[*problem.facts, *new_facts],
        functions=[f for f in problem.functions if f.term.name in read] + filled,
        timed=[t for t in problem.timed if not _drops(t.item, read)],
        goal=goal,
    )
    return Folded(new_domain, new_problem, tuple(notes))


def _names(args: tuple[Term, ...]) -> tuple[str, ...]:
    return tuple(a.name for a in args)


def _action_nodes(action: Action) -> Iterator[Node]:
    for part in (action.condition, action.duration, action.effect):
        yield from nodes(part)


def _partial_functions(
    domain: Domain, objects: _Objects, values: dict[_Key, float], static: set[str], notes: list[str]
) -> tuple[set[str], set[str]]:
    """The static functions actions read that the problem gives for some argument tuples only, and
    those of them that cannot be guarded (read under a quantifier, or too many tuples)."""
    read = {n.name for a in domain.actions for n in _action_nodes(a) if isinstance(n, FunctionTerm)}
    partial: set[str] = set()
    unguarded: set[str] = set()
    for signature in domain.functions:
        if signature.name not in static or signature.name not in read:
            continue
        tuples = objects.tuples(p.type for p in signature.params)
        if tuples is None:
            notes.append(f"{signature.name}: more than {MAX_TUPLES} argument tuples; left as written")
            unguarded.add(signature.name)
            continue
        if all((signature.name, args) in values for args in tuples):
            continue
        quantified = [a.name for a in domain.actions if _guarded_terms(a, signature.name) is None]
        if quantified:
            notes.append(
                f"{signature.name} is given for some argument tuples only and read under a quantifier "
                f"in {', '.join(quantified)}; left as written"
            )
            unguarded.add(signature.name)
            continue
        partial.add(signature.name)
    return partial, unguarded


def _guarded_terms(action: Action, function: str) -> tuple[FunctionTerm, ...] | None:
    """The distinct uses of ``function`` in ``action``; None when one has a quantified variable."""
    parameters = {p.name for p in action.params}
    terms = tuple(
        dict.fromkeys(n for n in _action_nodes(action) if isinstance(n, FunctionTerm) and n.name == function)
    )
    for term in terms:
        if any(isinstance(a, Variable) and a.name not in parameters for a in term.args):
            return None
    return terms


def _with_guards(condition, guards: tuple[Atom, ...], action: Action):
    if not guards:
        return condition
    added = tuple(Timed("start", g) for g in guards) if action.durative else guards
    existing = (
        () if condition is None else (condition.operands if isinstance(condition, And) else (condition,))
    )
    return And((*existing, *added))


class _ComparisonFolder:
    """Replaces comparisons of static values by static predicates, collecting their declarations
    and true facts."""

    def __init__(self, objects: _Objects, values: dict[_Key, float], static: set[str], taken: set[str]):
        self.objects, self.values, self.static, self.taken = objects, values, static, taken
        self.owner = ""
        self.predicates: list[Signature] = []
        self.facts: list[InitFact] = []
        self.folded: list[str] = []
        self.skipped: list[str] = []
        self._made: dict[tuple[Comparison, tuple[str, ...]], str] = {}

    def fold(self, node, scope: dict[str, str]):
        if isinstance(node, Comparison) and self._static(node):
            return self._predicate_atom(node, scope) or node
        if isinstance(node, Forall | Exists | ForallEffect):
            scope = {**scope, **{v.name: v.type for v in node.variables}}
        if isinstance(node, FunctionTerm | Number | Special | BinaryOp | UnaryMinus | Atom):
            return node
        return with_children(node, tuple(self.fold(child, scope) for child in children(node)))

    def _static(self, comparison: Comparison) -> bool:
        return not any(isinstance(n, Special) for n in nodes(comparison)) and all(
            n.name in self.static for n in nodes(comparison) if isinstance(n, FunctionTerm)
        )

    def _predicate_atom(self, comparison: Comparison, scope: dict[str, str]) -> Atom | None:
        variables = list(
            dict.fromkeys(
                a.name
                for n in nodes(comparison)
                if isinstance(n, FunctionTerm)
                for a in n.args
                if isinstance(a, Variable)
            )
        )
        if any(v not in scope for v in variables):
            return None
        types = tuple(scope[v] for v in variables)
        key = (comparison, types)
        if key not in self._made:
            tuples = self.objects.tuples(types)
            if tuples is None:
                self.skipped.append(
                    f"{formula_text(comparison)} in {self.owner}: more than {MAX_TUPLES} argument tuples; "
                    "left as written"
                )
                return None
            name = fresh_name(f"{self.owner}_static", self.taken)
            self._made[key] = name
            self.predicates.append(Signature(name, tuple(TypedName(v, t) for v, t in zip(variables, types))))
            for args in tuples:
                if _holds(comparison, dict(zip(variables, args)), self.values):
                    self.facts.append(InitFact(Atom(name, tuple(Constant(a) for a in args))))
            self.folded.append(f"{name} {formula_text(comparison)}")
        return Atom(self._made[key], tuple(Variable(v) for v in variables))


def _holds(comparison: Comparison, bindings: dict[str, str], values: dict[_Key, float]) -> bool:
    lhs, rhs = _value(comparison.lhs, bindings, values), _value(comparison.rhs, bindings, values)
    if lhs is None or rhs is None:
        return False
    return {
        ">": lhs > rhs,
        ">=": lhs >= rhs,
        "<": lhs < rhs,
        "<=": lhs <= rhs,
        "=": lhs == rhs,
    }[comparison.op]


def _value(expression: NumericExpr, bindings: dict[str, str], values: dict[_Key, float]) -> float | None:
    """The expression's value; None where it reads an undefined value or divides by zero."""
    if isinstance(expression, Number):
        return expression.value
    if isinstance(expression, FunctionTerm):
        args = tuple(bindings[a.name] if isinstance(a, Variable) else a.name for a in expression.args)
        return values.get((expression.name, args))
    if isinstance(expression, UnaryMinus):
        operand = _value(expression.operand, bindings, values)
        return None if operand is None else -operand
    if isinstance(expression, BinaryOp):
        lhs, rhs = _value(expression.lhs, bindings, values), _value(expression.rhs, bindings, values)
        if lhs is None or rhs is None or (expression.op == "/" and rhs == 0):
            return None
        return {"+": lhs + rhs, "-": lhs - rhs, "*": lhs * rhs, "/": lhs / rhs if rhs else 0.0}[expression.op]
    return None


def _read_functions(actions: list[Action], goal: Formula | None, problem: Problem) -> set[str]:
    """The functions actions, the goal and the metric use (read, or change)."""
    used = {n.name for a in actions for n in _action_nodes(a) if isinstance(n, FunctionTerm)}
    used |= {n.name for n in nodes(goal) if isinstance(n, FunctionTerm)}
    if problem.metric is not None:
        used |= {n.name for n in nodes(problem.metric.expr) if isinstance(n, FunctionTerm)}
    return used


def _filled_values(
    domain: Domain, objects: _Objects, values: dict[_Key, float], functions: set[str]
) -> list[InitFunction]:
    """A value for every argument tuple the problem leaves undefined: one the function has (its
    guard keeps any action from reading it)."""
    filled: list[InitFunction] = []
    for name in sorted(functions):
        signature = domain.function(name)
        assert signature is not None
        given = [value for (function, _), value in values.items() if function == name]
        fill = min(given) if given else 0.0
        tuples = objects.tuples(p.type for p in signature.params) or ()
        filled.extend(
            InitFunction(FunctionTerm(name, tuple(Constant(a) for a in args)), fill)
            for args in tuples
            if (name, args) not in values
        )
    return filled


def _drops(item: InitFact | InitFunction, read: set[str]) -> bool:
    return isinstance(item, InitFunction) and item.term.name not in read
