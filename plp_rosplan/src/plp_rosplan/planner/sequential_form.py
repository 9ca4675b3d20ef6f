"""The classical route for a temporal domain: its actions made instantaneous, and the plan scheduled.

Temporal engines search in time and slow down sharply with the size of the problem; a classical
engine plans the same problem, made instantaneous, in a fraction of a second.  ``sequential_domain``
makes each durative action one ``:action`` of the same name and parameters: its precondition is
every condition (at start, over all, at end) not made true by its own at-start effects, its effect
every effect, an at-end effect winning over an at-start one on the same fact.  ``plan_steps`` then
says what each step of the plan touches at its start and end, and for how long it runs, for
``schedule`` to give the actions their time back.

Not every temporal domain keeps its meaning this way: ``RouteUnavailable`` says why when a duration is
not fixed by the problem (it reads functions that actions change, or is given as bounds), when an action
reads a number after changing it at start, or when the problem has timed facts.  A duration read from
changing functions is kept when a numeric planner plans the sequential form (``changing_durations``):
``plan_steps`` then reads it in the state the steps before leave, and the step's start reads those
functions, so the schedule keeps it after what changes them.  Facts an action adds at start and deletes
at end (an *envelope*, as a maintain module's condition) are kept: the sequential form adds them, every
other action that reads one uses it up (so each use needs its own run of the holder, as it does in
time), and the schedule keeps that use inside the holder's run.  When no schedule exists (the uses take
longer than the holder runs) the problem goes on to the temporal engines.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, replace
from typing import cast

from plp_rosplan.pddl.model import (
    Action,
    And,
    Assign,
    Atom,
    BinaryOp,
    Comparison,
    Constant,
    Domain,
    Effect,
    ForallEffect,
    Formula,
    FunctionTerm,
    Not,
    Number,
    NumericExpr,
    Problem,
    Special,
    Term,
    Timed,
    UnaryMinus,
    Variable,
    When,
    literal_atom,
)
from plp_rosplan.pddl.walk import effect_parts, nodes
from plp_rosplan.planner.schedule import FactKey, Point, Step

# The requirements Fast Downward's translator accepts; it refuses a domain naming any other.
_CLASSICAL_REQUIREMENTS = frozenset(
    [
        ":strips",
        ":adl",
        ":typing",
        ":negation",
        ":equality",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":existential-preconditions",
        ":universal-preconditions",
        ":quantified-preconditions",
        ":conditional-effects",
        ":derived-predicates",
        ":action-costs",
    ]
)


class RouteUnavailable(Exception):
    """The temporal problem cannot be planned classically without changing its meaning."""


@dataclass
class SequentialDomain:
    domain: Domain  # the instantaneous form
    original: Domain
    envelopes: dict[str, frozenset[str]]  # action -> predicates it holds only while it runs


def condition_conjuncts(formula: Formula | None) -> Iterator[Formula]:
    if formula is None:
        return
    if isinstance(formula, And):
        for operand in formula.operands:
            yield from condition_conjuncts(operand)
    else:
        yield formula


def effect_conjuncts(effect: Effect | None) -> Iterator[Effect]:
    if effect is None:
        return
    if isinstance(effect, And):
        for operand in effect.operands:
            yield from effect_conjuncts(operand)
    else:
        yield effect


def timed_conditions(action: Action) -> Iterator[tuple[str, Formula]]:
    """(``start``/``all``/``end``, condition) for each conjunct of a durative action's condition."""
    for item in condition_conjuncts(action.condition):
        if not isinstance(item, Timed):
            raise RouteUnavailable(f"'{action.name}' has a condition without a time")
        for inner in condition_conjuncts(item.formula):
            yield item.when, inner


def timed_effects(action: Action, effect: Effect | None = None) -> Iterator[tuple[str, Effect]]:
    """(``start``/``end``, effect) for each conjunct of a durative action's effect."""
    for item in effect_conjuncts(action.effect if effect is None else effect):
        if isinstance(item, ForallEffect) and not isinstance(item.effect, ForallEffect):
            # (forall (?v) (at start e)): the time inside the quantifier
            for when, inner in timed_effects(action, item.effect):
                yield when, ForallEffect(item.variables, inner)
            continue
        if not isinstance(item, Timed):
            raise RouteUnavailable(f"'{action.name}' has an effect without a time")
        for inner in effect_conjuncts(item.formula):
            yield item.when, inner


def changed_functions(domain: Domain) -> set[str]:
    return {
        target.name
        for action in domain.actions
        for target in _effect_nodes(action.effect)
        if isinstance(target, FunctionTerm)
    }


def sequential_domain(domain: Domain, problem: Problem, changing_durations: bool = False) -> SequentialDomain:
    """The domain with every durative action made instantaneous (``RouteUnavailable`` if that
    would change what the problem means).  ``changing_durations``: durations may read functions that
    actions change (``plan_steps`` then evaluates each in the state where its action starts)."""
    if problem.timed:
        raise RouteUnavailable("the problem has timed initial facts")
    changing = set() if changing_durations else changed_functions(domain) - {"total-cost"}
    envelopes = {a.name: _envelope(a) for a in domain.actions if a.durative}
    every_envelope = frozenset().union(*envelopes.values()) if envelopes else frozenset()
    actions = []
    for action in domain.actions:
        if not action.durative:
            actions.append(action)
            continue
        _check_duration(action, changing)
        actions.append(
            _instantaneous(action, envelopes[action.name], every_envelope - envelopes[action.name])
        )
    return SequentialDomain(
        classical_requirements(replace(domain, actions=actions)),
        domain,
        {name: held for name, held in envelopes.items() if held},
    )


def classical_requirements(domain: Domain) -> Domain:
    """``domain`` naming only requirements a classical planner knows (``:fluents`` becomes
    ``:action-costs`` where the only function is the plan's cost)."""
    requirements = [r for r in domain.requirements if r in _CLASSICAL_REQUIREMENTS]
    if domain.functions and ":action-costs" not in requirements:
        requirements.append(":action-costs")
    return replace(domain, requirements=tuple(requirements))


def _envelope(action: Action) -> frozenset[str]:
    """Predicates of facts set true at start and false at end, unconditionally, by ``action``."""
    added = {e for when, e in timed_effects(action) if when == "start" and isinstance(e, Atom)}
    deleted = {e.operand for when, e in timed_effects(action) if when == "end" and isinstance(e, Not)}
    return frozenset(atom.predicate for atom in added & deleted)


def _check_duration(action: Action, changing: set[str]) -> None:
    duration = action.duration
    if not (
        isinstance(duration, Comparison)
        and duration.op == "="
        and isinstance(duration.lhs, Special)
        and duration.lhs.name == "?duration"
    ):
        raise RouteUnavailable(f"the duration of '{action.name}' is not one value")
    read = {node.name for node in nodes(duration.rhs) if isinstance(node, FunctionTerm)}
    if read & changing:
        raise RouteUnavailable(
            f"the duration of '{action.name}' reads {', '.join(sorted(read & changing))}, "
            "which actions change"
        )


def _instantaneous(action: Action, own_envelope: frozenset[str], used_up: frozenset[str]) -> Action:
    """``action`` as one instantaneous step; a condition on another action's envelope uses it up."""
    start_effects = [e for when, e in timed_effects(action) if when == "start"]
    end_effects = [e for when, e in timed_effects(action) if when == "end"]
    made_at_start = {e for e in start_effects if isinstance(e, Atom)}
    changed_at_start = {
        n.name for e in start_effects for n in _effect_nodes(e) if isinstance(n, FunctionTerm)
    }
    read_later = {
        n.name
        for when, condition in timed_conditions(action)
        if when != "start"
        for n in _formula_nodes(condition)
        if isinstance(n, FunctionTerm)
    }
    if changed_at_start & read_later:
        names = ", ".join(sorted(changed_at_start & read_later))
        raise RouteUnavailable(f"'{action.name}' reads {names} after changing it at start")
    conditions: list[Formula] = []
    consumed: list[Atom] = []
    for _, condition in timed_conditions(action):
        if condition in made_at_start:
            continue
        conditions.append(condition)
        if _predicates(condition) & used_up:
            if not isinstance(condition, Atom):
                raise RouteUnavailable(
                    f"'{action.name}' reads what another action holds while it runs, in a compound condition"
                )
            consumed.append(condition)
    ended = {
        target
        for e in end_effects
        if (target := _target(e)) is not None
        and not (isinstance(target, Atom) and target.predicate in own_envelope)
    }
    effects: list[Effect] = [e for e in start_effects if _target(e) is None or _target(e) not in ended]
    for effect in end_effects:
        if (
            isinstance(effect, Not)
            and isinstance(effect.operand, Atom)
            and effect.operand.predicate in own_envelope
        ):
            continue  # the envelope's fact stays made: its users are scheduled inside the run
        effects.append(effect)
    written = {_target(e) for e in effects}
    effects.extend(Not(atom) for atom in consumed if atom not in written)
    return Action(action.name, action.params, And(tuple(conditions)), And(tuple(effects)), None, action.line)


def _target(effect: Effect) -> Atom | FunctionTerm | None:
    """The fact a plain add, delete or assignment changes (None for increases and compound effects,
    which never override each other)."""
    if isinstance(effect, Atom):
        return effect
    if isinstance(effect, Not) and isinstance(effect.operand, Atom):
        return effect.operand
    if isinstance(effect, Assign) and effect.op == "assign":
        return effect.target
    return None


# ---------------------------------------------------------------- what a step touches


def _formula_nodes(formula: Formula | None) -> Iterator[Atom | FunctionTerm]:
    """The facts and functions a condition reads."""
    return (node for node in nodes(formula) if isinstance(node, Atom | FunctionTerm))


def _effect_nodes(effect: Effect | None) -> Iterator[Atom | FunctionTerm]:
    """The facts and functions an effect writes."""
    for part in effect_parts(effect):
        if isinstance(part, Assign):
            yield part.target
        else:
            yield literal_atom(part)


def _effect_reads(effect: Effect) -> Iterator[Atom | FunctionTerm]:
    """What an effect reads: conditions of ``when``, values of assignments."""
    for node in nodes(effect):
        if isinstance(node, Assign):
            yield from (n for n in nodes(node.value) if isinstance(n, FunctionTerm))
        elif isinstance(node, When):
            yield from _formula_nodes(node.condition)


def _predicates(formula: Formula) -> set[str]:
    return {node.predicate for node in _formula_nodes(formula) if isinstance(node, Atom)}


# A fact an action schema touches: its name and, per argument, the index of the action parameter
# that fills it, a constant's name, or None (a quantified variable: any grounding).
_Template = tuple[str, tuple[int | str | None, ...]]


def _template(node: Atom | FunctionTerm, index: dict[str, int]) -> _Template:
    arguments: list[int | str | None] = []
    for argument in node.args:
        if isinstance(argument, Constant):
            arguments.append(argument.name)
        else:
            arguments.append(index.get(argument.name))
    name = node.predicate if isinstance(node, Atom) else node.name
    return name, tuple(arguments)


def _ground(templates: Iterable[_Template], values: Sequence[str]) -> frozenset[FactKey]:
    keys: set[FactKey] = set()
    for name, arguments in templates:
        ground = tuple(values[a] if isinstance(a, int) else a for a in arguments)
        keys.add((name, None) if None in ground else (name, cast(tuple[str, ...], ground)))
    return frozenset(keys)


@dataclass(frozen=True)
class _PointTemplate:
    reads: frozenset[_Template]
    writes: frozenset[_Template]
    increases: frozenset[_Template]

    def ground(self, values: Sequence[str]) -> Point:
        return Point(
            _ground(self.reads, values), _ground(self.writes, values), _ground(self.increases, values)
        )


def _point_template(
    conditions: list[Formula], effects: list[Effect], index: dict[str, int]
) -> _PointTemplate:
    reads = {_template(n, index) for c in conditions for n in _formula_nodes(c)}
    reads |= {_template(n, index) for e in effects for n in _effect_reads(e)}
    writes: set[_Template] = set()
    increases: set[_Template] = set()
    for effect in effects:
        commutes = isinstance(effect, Assign) and effect.op in ("increase", "decrease")
        for node in _effect_nodes(effect):
            (increases if commutes else writes).add(_template(node, index))
    return _PointTemplate(frozenset(reads), frozenset(writes), frozenset(increases))


@dataclass(frozen=True)
class _StepTemplate:
    start: _PointTemplate
    end: _PointTemplate
    invariant: frozenset[_Template]
    envelope: frozenset[_Template]
    parameters: tuple[str, ...]


def _step_template(action: Action, envelope: frozenset[str]) -> _StepTemplate:
    index = {p.name: i for i, p in enumerate(action.params)}
    names = tuple(p.name for p in action.params)
    if not action.durative:
        point = _point_template(
            list(condition_conjuncts(action.condition)), list(effect_conjuncts(action.effect)), index
        )
        empty = _PointTemplate(frozenset(), frozenset(), frozenset())
        return _StepTemplate(point, empty, frozenset(), frozenset(), names)
    conditions: dict[str, list] = {"start": [], "all": [], "end": []}
    for when, condition in timed_conditions(action):
        conditions[when].append(condition)
    effects: dict[str, list] = {"start": [], "end": []}
    for when, effect in timed_effects(action):
        effects[when].append(effect)
    start = _point_template(conditions["start"], effects["start"], index)
    duration_reads = frozenset(_template(n, index) for n in _formula_nodes(action.duration))
    start = replace(start, reads=start.reads | duration_reads)
    end = _point_template(conditions["end"], effects["end"], index)
    invariant = frozenset(_template(n, index) for c in conditions["all"] for n in _formula_nodes(c))
    held = frozenset(t for t in start.writes & end.writes if t[0] in envelope)
    return _StepTemplate(start, end, invariant, held, names)


def _value(expression: NumericExpr, bindings: dict[str, str], functions: dict) -> float:
    if isinstance(expression, Number):
        return expression.value
    if isinstance(expression, FunctionTerm):
        key = (expression.name, tuple(_bound(a, bindings) for a in expression.args))
        if key not in functions:
            raise RouteUnavailable(f"the problem gives no value to ({' '.join((key[0], *key[1]))})")
        return functions[key]
    if isinstance(expression, UnaryMinus):
        return -_value(expression.operand, bindings, functions)
    if isinstance(expression, BinaryOp):
        lhs, rhs = _value(expression.lhs, bindings, functions), _value(expression.rhs, bindings, functions)
        if expression.op == "/":
            return lhs / rhs if rhs else 0.0
        return {"+": lhs + rhs, "-": lhs - rhs, "*": lhs * rhs}[expression.op]
    raise RouteUnavailable(f"a duration reads {expression}")


def _bound(term: Term, bindings: dict[str, str]) -> str:
    return bindings.get(term.name, term.name) if isinstance(term, Variable) else term.name


def plan_steps(
    form: SequentialDomain, problem: Problem, plan: Sequence[tuple[str, tuple[str, ...]]]
) -> list[Step]:
    """What each step of the sequential plan (``(action, arguments)``) touches, and how long it runs:
    its duration read in the state the steps before it leave."""
    functions = {(f.term.name, tuple(a.name for a in f.term.args)): f.value for f in problem.functions}
    read_by_durations = {
        node.name
        for action in form.original.actions
        for node in nodes(action.duration)
        if isinstance(node, FunctionTerm)
    } & changed_functions(form.original)
    templates: dict[str, _StepTemplate] = {}
    steps: list[Step] = []
    for name, arguments in plan:
        action = form.original.action(name)
        if action is None:
            raise RouteUnavailable(f"the plan names an unknown action '{name}'")
        template = templates.get(name)
        if template is None:
            template = templates[name] = _step_template(action, form.envelopes.get(name, frozenset()))
        duration = 0.0
        bindings = dict(zip(template.parameters, arguments))
        if isinstance(action.duration, Comparison):
            duration = _value(action.duration.rhs, bindings, functions)
        if read_by_durations:
            _apply_assignments(action, bindings, functions, read_by_durations)
        steps.append(
            Step(
                duration,
                template.start.ground(arguments),
                template.end.ground(arguments),
                _ground(template.invariant, arguments),
                _ground(template.envelope, arguments),
            )
        )
    return steps


def _apply_assignments(action: Action, bindings: dict[str, str], functions: dict, tracked: set[str]) -> None:
    """The values of the ``tracked`` functions after the step: its start effects, then its end ones,
    each point's read in the state before it."""
    points = [[e for when, e in timed_effects(action) if when == w] for w in ("start", "end")]
    if not action.durative:
        points = [list(effect_conjuncts(action.effect))]
    for effects in points:
        changes = {}
        for effect in effects:
            if not isinstance(effect, Assign):
                if any(isinstance(p, Assign) and p.target.name in tracked for p in effect_parts(effect)):
                    raise RouteUnavailable(f"'{action.name}' changes a duration's value under a condition")
                continue
            if effect.target.name not in tracked:
                continue
            key = (effect.target.name, tuple(_bound(a, bindings) for a in effect.target.args))
            amount = _value(effect.value, bindings, functions)
            if effect.op == "assign":
                changes[key] = amount
                continue
            old = _value(effect.target, bindings, functions)
            changes[key] = {
                "increase": old + amount,
                "decrease": old - amount,
                "scale-up": old * amount,
                "scale-down": old / amount if amount else 0.0,
            }[effect.op]
        functions.update(changes)
