"""PO mode: a user's problem (world facts) as a knowledge-level problem plus its assumptions.

The user writes the problem as in NFO mode: objects, the facts known true in ``:init``, ``(not p)``
for facts known false, and the goal over world facts.  Every other ground fact of a world predicate
(over the objects and domain constants whose type fits, ``itertools.product``) is *unknown*; what
the planner assumes about it follows this policy:

* a fact some sensing PLP senses and no action changes (WEAKNC): assumed to have the value the
  domain's conditions and the goal need (true when used positively, both ways or not at all, false
  when only negated), not known: the plan must sense it before relying on it, and the dispatcher
  revises the assumption when an observation contradicts it;
* a fact some PLP senses and some action changes (WEAK): assumed false (the closed world), not
  known: sensing or an action makes it known.  Assuming such facts true would let the planner
  "find" what it should make (the cup already delivered, to be looked at);
* any other fact (STRONG): the closed world, false and known false: nothing could ever make it
  known otherwise, and assuming it true would invent facts (connections, obstacles) the user did
  not state;
* ``--assume p=true|false`` sets the value for predicate ``p`` whatever the rule says (e.g.
  ``cup_at=true`` to let the plan look for a cup wherever it is cheapest).

Matching of a ground fact to an action's effect or sensed literal is typed unification: a variable
matches an object of its type (or any, for ``object``), a constant only itself.  The ``:init``
gets ``p`` and ``know_p`` for a fact known true, ``know_not_p`` for one known false, and for an
assumed fact ``p`` when assumed true plus ``know_p``/``know_not_p`` when STRONG.  The goal becomes
a K-goal (:func:`.knowledge.lift_goal`).  The user's file is never overwritten.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from itertools import product

from plp_rosplan.compiler import naming
from plp_rosplan.compiler.actions import ActionSchema
from plp_rosplan.compiler.assumption_file import Assumption, AssumptionSet, PredicatePolicy, Strength
from plp_rosplan.compiler.knowledge import is_world_predicate, lift_goal
from plp_rosplan.pddl.model import (
    And,
    Atom,
    Constant,
    Domain,
    Effect,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    Imply,
    InitFact,
    Not,
    Or,
    Problem,
    Signature,
    Timed,
    TypedName,
    When,
    as_literal,
    literal_atom,
)

MAX_GROUND_FACTS = 200_000


class ProblemError(ValueError):
    """A user problem the PO translation cannot use."""


@dataclass(frozen=True)
class Pattern:
    """A literal an action changes or senses, with the types of its variables."""

    action: str
    atom: Atom
    types: tuple[tuple[str, str], ...]

    def matches(self, args: tuple[str, ...], object_types: Mapping[str, str]) -> bool:
        types, bound = dict(self.types), dict[str, str]()
        for term, obj in zip(self.atom.args, args):
            if isinstance(term, Constant):
                if term.name != obj:
                    return False
                continue
            wanted = types.get(term.name, "object")
            if wanted != "object" and object_types.get(obj) != wanted:
                return False
            if bound.setdefault(term.name, obj) != obj:
                return False
        return True


def _effect_atoms(effect: Effect, types: dict[str, str]) -> Iterator[tuple[Atom, dict[str, str]]]:
    match effect:
        case Atom():
            yield effect, types
        case Not(operand=Atom() as atom):
            yield atom, types
        case And(operands=operands):
            for operand in operands:
                yield from _effect_atoms(operand, types)
        case When(effect=inner) | Timed(formula=inner):
            yield from _effect_atoms(inner, types)
        case ForallEffect(variables=variables, effect=inner):
            yield from _effect_atoms(inner, {**types, **{v.name: v.type for v in variables}})


PatternsByPredicate = dict[str, list[Pattern]]


def _patterns(schemas: Iterable[ActionSchema]) -> tuple[PatternsByPredicate, PatternsByPredicate]:
    """World literals each action changes, and those it senses, by predicate."""
    changes: PatternsByPredicate = {}
    senses: PatternsByPredicate = {}
    for schema in schemas:
        types = {p.variable.name: p.variable.type for p in schema.parameters}
        for effect in (*schema.start_effects, *schema.end_effects):
            for atom, scope in _effect_atoms(effect, types):
                if is_world_predicate(atom.predicate):
                    changes.setdefault(atom.predicate, []).append(
                        Pattern(schema.name, atom, tuple(sorted(scope.items())))
                    )
        sensed = schema.sensed
        for part in sensed.operands if isinstance(sensed, And) else (sensed,) if sensed else ():
            literal = as_literal(part)
            if literal is not None:
                atom = literal_atom(literal)
                senses.setdefault(atom.predicate, []).append(
                    Pattern(schema.name, atom, tuple(sorted(types.items())))
                )
    return changes, senses


def _signs(formula: Formula, positive: bool, found: dict[str, set[bool]]) -> None:
    match formula:
        case Atom(predicate=predicate):
            found.setdefault(predicate, set()).add(positive)
        case Not(operand=inner):
            _signs(inner, not positive, found)
        case And(operands=operands) | Or(operands=operands):
            for operand in operands:
                _signs(operand, positive, found)
        case Imply(antecedent=antecedent, consequent=consequent):
            _signs(antecedent, not positive, found)
            _signs(consequent, positive, found)
        case Forall(body=inner) | Exists(body=inner) | Timed(formula=inner):
            _signs(inner, positive, found)


def _when_conditions(effect: Effect) -> Iterator[Formula]:
    match effect:
        case When(condition=condition):
            yield condition
        case And(operands=operands):
            for operand in operands:
                yield from _when_conditions(operand)
        case ForallEffect(effect=inner) | Timed(formula=inner):
            yield from _when_conditions(inner)


def needed_signs(schemas: Iterable[ActionSchema], goal: Formula | None) -> dict[str, set[bool]]:
    """For each predicate, the signs in which conditions (and the goal) use it."""
    found: dict[str, set[bool]] = {}
    for schema in schemas:
        conditions = [*schema.start_conditions, *schema.invariants]
        conditions += [schema.maintained] if schema.maintained is not None else []
        conditions += [c for e in (*schema.start_effects, *schema.end_effects) for c in _when_conditions(e)]
        for condition in conditions:
            _signs(condition, True, found)
    if goal is not None:
        _signs(goal, True, found)
    return found


def needed_values(schemas: Iterable[ActionSchema], goal: Formula | None) -> dict[str, bool]:
    """For each predicate, the value conditions need: False only when every use is negated."""
    return {name: signs != {False} for name, signs in needed_signs(schemas, goal).items()}


def predicate_policies(
    world: list[Signature],
    schemas: list[ActionSchema],
    needed_value: Mapping[str, bool],
    overrides: Mapping[str, bool],
) -> list[PredicatePolicy]:
    changes, senses = _patterns(schemas)
    unknown = sorted(set(overrides) - {p.name for p in world})
    if unknown:
        raise ProblemError(f"--assume names no world predicate of the domain: {', '.join(unknown)}")
    policies = []
    for signature in world:
        name = signature.name
        changed = tuple(dict.fromkeys(p.action for p in changes.get(name, ())))
        sensed = tuple(dict.fromkeys(p.action for p in senses.get(name, ())))
        strength = _strength(bool(sensed), bool(changed))
        needed = needed_value.get(name, True)
        value = assumed_value(strength, needed, overrides.get(name))
        reason = (
            "set by --assume"
            if name in overrides
            else _REASONS[strength].format("true" if needed else "false")
        )
        policies.append(PredicatePolicy(name, value, strength, reason, changed, sensed))
    return policies


_REASONS = {
    Strength.WEAKNC: "sensed and never changed: assumed as the actions need it ({})",
    Strength.WEAK: "sensed and changed by actions: false until sensed or changed",
    Strength.STRONG: "no module senses it: closed world, known false",
}


def _strength(sensed: bool, changed: bool) -> Strength:
    if not sensed:
        return Strength.STRONG
    return Strength.WEAK if changed else Strength.WEAKNC


def assumed_value(strength: Strength, needed: bool, override: bool | None) -> bool:
    if override is not None:
        return override
    return needed if strength is Strength.WEAKNC else False


def _objects_by_type(domain: Domain, problem: Problem) -> dict[str, str]:
    objects = {c.name: c.type for c in domain.constants}
    objects.update({o.name: o.type for o in problem.objects})
    return objects


def _groundings(signature: Signature, object_types: Mapping[str, str]) -> Iterator[tuple[str, ...]]:
    columns = [
        [o for o, t in object_types.items() if p.type == "object" or t == p.type] for p in signature.params
    ]
    return product(*columns)


def _ground_assumptions(
    world: list[Signature],
    needed_value: Mapping[str, bool],
    schemas: list[ActionSchema],
    stated: set[tuple[str, tuple[str, ...]]],
    object_types: Mapping[str, str],
    overrides: Mapping[str, bool],
) -> list[Assumption]:
    changes, senses = _patterns(schemas)
    total = 1
    assumed: list[Assumption] = []
    for signature in world:
        for args in _groundings(signature, object_types):
            total += 1
            if total > MAX_GROUND_FACTS:
                raise ProblemError(
                    f"more than {MAX_GROUND_FACTS} ground facts to assume; state "
                    "more facts or use fewer objects"
                )
            if (signature.name, args) in stated:
                continue
            strength = _strength(
                any(p.matches(args, object_types) for p in senses.get(signature.name, ())),
                any(p.matches(args, object_types) for p in changes.get(signature.name, ())),
            )
            value = assumed_value(
                strength, needed_value.get(signature.name, True), overrides.get(signature.name)
            )
            assumed.append(Assumption(signature.name, args, value, strength))
    return assumed


def po_problem(
    domain: Domain, schemas: list[ActionSchema], problem: Problem, overrides: Mapping[str, bool] = {}
) -> tuple[Problem, AssumptionSet]:
    """The knowledge-level problem for ``problem`` and what it assumes."""
    if problem.domain_name != domain.name:
        raise ProblemError(
            f"{problem.source or 'the problem'} is for domain '{problem.domain_name}', not '{domain.name}'"
        )
    world = [p for p in domain.predicates if is_world_predicate(p.name)]
    needed_value = needed_values(schemas, problem.goal)
    policies = predicate_policies(world, schemas, needed_value, overrides)
    object_types = _objects_by_type(domain, problem)
    stated = {(f.atom.predicate, tuple(a.name for a in f.atom.args)) for f in problem.facts}
    assumed = _ground_assumptions(world, needed_value, schemas, stated, object_types, overrides)
    facts: list[InitFact] = []
    for fact in problem.facts:
        if not is_world_predicate(fact.atom.predicate):
            if not fact.negative:
                facts.append(InitFact(fact.atom))
            continue
        known = naming.know_false if fact.negative else naming.know_true
        if not fact.negative:
            facts.append(InitFact(fact.atom))
        facts.append(InitFact(Atom(known(fact.atom.predicate), fact.atom.args)))
    for assumption in assumed:
        atom = Atom(assumption.predicate, tuple(Constant(a) for a in assumption.args))
        if assumption.value:
            facts.append(InitFact(atom))
        if assumption.strength is Strength.STRONG:
            known = naming.know_true if assumption.value else naming.know_false
            facts.append(InitFact(Atom(known(assumption.predicate), atom.args)))
    knowledge_problem = Problem(
        name=problem.name,
        domain_name=problem.domain_name,
        objects=[TypedName(o.name, o.type) for o in problem.objects],
        facts=facts,
        functions=list(problem.functions),
        timed=list(problem.timed),
        goal=lift_goal(problem.goal) or And(()),
        metric=problem.metric,
    )
    return knowledge_problem, AssumptionSet(domain.name, problem.name, tuple(policies), tuple(assumed))
