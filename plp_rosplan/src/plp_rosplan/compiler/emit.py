"""Action schemas as PDDL actions, and the domain and problem template around them.

Temporal (the default): a ``:durative-action`` with ``(= ?duration d)``; preconditions,
``kv_`` needs, the module's and resources' locks at start; concurrency conditions (and a
maintained condition) over all; the module's own effects at end, except a maintained condition,
which holds from the start (and, when the module made it, is undone at end), and forgotten observed
values, forgotten at start; locks taken at start and given back at end; ``(increase (total-cost)
c)`` at end.  Classical (``--classical``): one ``:action`` whose precondition is every condition
and whose effect is every effect; no locks (a sequential plan runs one action at a time).

The problem template declares no objects, holds in ``:init`` every lock free and
``(= (total-cost) 0)``, has the empty goal ``(and)`` for the user to fill in, and the metric
``(:metric minimize (total-cost))``.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from plp_rosplan.compiler import naming
from plp_rosplan.compiler.actions import ActionSchema
from plp_rosplan.compiler.formulas import conjunction
from plp_rosplan.pddl.model import (
    Action,
    And,
    Assign,
    Atom,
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
    Metric,
    Not,
    Number,
    Or,
    Problem,
    Signature,
    Special,
    Timed,
    TypedName,
    When,
)

TOTAL_COST = FunctionTerm(naming.TOTAL_COST)

_REQUIREMENT_ORDER = (
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":disjunctive-preconditions",
    ":existential-preconditions",
    ":universal-preconditions",
    ":conditional-effects",
    ":numeric-fluents",
    ":durative-actions",
    ":action-costs",
)


def _timed(when: str, effect: Effect) -> Effect:
    """``effect`` at ``when``, with the time inside quantifiers and on both sides of ``when``, as
    PDDL 2.1 writes durative effects."""
    if isinstance(effect, ForallEffect):
        return ForallEffect(effect.variables, _timed(when, effect.effect))
    if isinstance(effect, When):
        return When(Timed(when, effect.condition), Timed(when, effect.effect))
    return Timed(when, effect)


def _cost(schema: ActionSchema) -> Assign:
    return Assign("increase", TOTAL_COST, Number(float(schema.cost)))


def durative_action(schema: ActionSchema) -> Action:
    locks = [Atom(schema.lock)] if schema.lock else []
    taken = locks + [Atom(r) for r in schema.resources]
    needed = taken + [Atom(m) for m in schema.mutex_locks if m != schema.lock]
    conditions = [Timed("start", c) for c in dict.fromkeys([*schema.start_conditions, *needed])]
    invariants = [*schema.invariants, *([schema.maintained] if schema.maintained else [])]
    conditions += [Timed("all", c) for c in dict.fromkeys(invariants)]
    effects = [_timed("start", e) for e in [*(Not(a) for a in taken), *schema.start_effects]]
    effects += [_timed("end", e) for e in [*taken, *schema.released, *schema.end_effects, _cost(schema)]]
    duration = Comparison("=", Special(naming.DURATION_VARIABLE), Number(float(schema.duration)))
    return Action(
        schema.name,
        tuple(p.variable for p in schema.parameters),
        conjunction(conditions),
        And(tuple(dict.fromkeys(effects))),
        duration,
    )


def classical_action(schema: ActionSchema) -> Action:
    condition = conjunction([*schema.start_conditions, *schema.invariants])
    effects = [*schema.start_effects, *schema.end_effects, _cost(schema)]
    return Action(
        schema.name,
        tuple(p.variable for p in schema.parameters),
        condition,
        And(tuple(dict.fromkeys(effects))),
    )


# ---------------------------------------------------------------- requirements


def _condition_requirements(formula: Formula) -> Iterator[str]:
    match formula:
        case Not(operand=operand):
            yield ":negative-preconditions" if isinstance(operand, Atom) else ":disjunctive-preconditions"
            yield from _condition_requirements(operand)
        case Or(operands=operands) | And(operands=operands):
            if isinstance(formula, Or):
                yield ":disjunctive-preconditions"
            for operand in operands:
                yield from _condition_requirements(operand)
        case Imply(antecedent=antecedent, consequent=consequent):
            yield ":disjunctive-preconditions"
            yield from _condition_requirements(antecedent)
            yield from _condition_requirements(consequent)
        case Exists(body=body) | Forall(body=body):
            yield ":existential-preconditions" if isinstance(formula, Exists) else ":universal-preconditions"
            yield from _condition_requirements(body)
        case Comparison():
            yield ":numeric-fluents"
        case Timed(formula=inner):
            yield from _condition_requirements(inner)


def _effect_requirements(effect: Effect) -> Iterator[str]:
    match effect:
        case And(operands=operands):
            for operand in operands:
                yield from _effect_requirements(operand)
        case When(condition=condition, effect=inner):
            yield ":conditional-effects"
            yield from _condition_requirements(condition)
            yield from _effect_requirements(inner)
        case ForallEffect(effect=inner):
            yield ":conditional-effects"
            yield from _effect_requirements(inner)
        case Assign(target=target):
            yield ":action-costs" if target == TOTAL_COST else ":numeric-fluents"
        case Timed(formula=inner):
            yield from _effect_requirements(inner)


def requirements(actions: Iterable[Action], typed: bool) -> tuple[str, ...]:
    """The requirements the actions use, in a fixed order."""
    used = {":strips"} | ({":typing"} if typed else set())
    for action in actions:
        if action.durative:
            used.add(":durative-actions")
        if action.condition is not None:
            used.update(_condition_requirements(action.condition))
        if action.effect is not None:
            used.update(_effect_requirements(action.effect))
    return tuple(r for r in _REQUIREMENT_ORDER if r in used)


# ---------------------------------------------------------------- domain and template


def domain(
    name: str,
    actions: list[Action],
    types: Iterable[str],
    constants: dict[str, str],
    predicates: list[Signature],
    functions: list[Signature],
) -> Domain:
    type_names = sorted(types)
    return Domain(
        name=name,
        requirements=requirements(actions, bool(type_names)),
        types=[TypedName(t, "object") for t in type_names],
        constants=[TypedName(c, constants[c]) for c in sorted(constants)],
        predicates=predicates,
        functions=[Signature(naming.TOTAL_COST), *functions],
        actions=actions,
    )


def problem_template(domain_model: Domain, locks: Iterable[str]) -> Problem:
    return Problem(
        name=f"{domain_model.name}_problem",
        domain_name=domain_model.name,
        facts=[InitFact(Atom(lock)) for lock in sorted(set(locks))],
        functions=[InitFunction(TOTAL_COST, 0.0)],
        goal=And(()),
        metric=Metric("minimize", TOTAL_COST),
    )
