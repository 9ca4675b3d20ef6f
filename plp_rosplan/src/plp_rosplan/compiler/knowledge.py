"""PO mode: the knowledge translation of an action schema (K-translation, after Palacios and
Geffner), with the world state kept beside the knowledge.

For each world predicate ``p`` (every PLP predicate; not ``kv_``, ``free_`` or ``idle_``, which are
knowledge or bookkeeping already) the domain declares ``know_p`` (p is known true) and
``know_not_p`` (p is known false), with p's parameters.  K of a formula, in negation normal form:
K(p) = ``know_p``, K(not p) = ``know_not_p``, K distributes over ``and``, ``or``, ``forall`` and
``exists`` (De Morgan under ``not``), and is the formula itself for numeric comparisons and for
``kv_``/lock atoms.

* A condition c becomes c and K(c): preconditions, concurrency conditions and goals must be known.
* An effect ``p`` becomes ``p``, ``know_p``, ``(not know_not_p)`` (and dually for ``(not p)``);
  inside a ``forall`` effect the same happens to the body, so no ``exists`` ever appears in an
  effect.
* A conditional effect ``(when c L)`` becomes the world effect ``(when c L)``, the support rule
  ``(when K(c) K(L))`` and the cancellation rule ``(when (not K(not c)) (not K(not L)))``: if c
  might hold, L's opposite is no longer known.
* A sensing action for a literal l gets ``(when l (and K(l) (not K(not l))))`` and
  ``(when (not l) (and K(not l) (not K(l))))``: the planner's state carries an assumed value of l
  (:mod:`.assumption_file`), and sensing makes it known.  A conjunction of literals can only be planned
  for its positive outcome; anything else is reported and only its ``kv_`` fact is planned.
"""

from __future__ import annotations

from collections.abc import Callable

from plp_rosplan.compiler import naming
from plp_rosplan.compiler.actions import ActionSchema
from plp_rosplan.compiler.findings import Report
from plp_rosplan.compiler.formulas import conjunction, negate
from plp_rosplan.pddl.model import (
    And,
    Assign,
    Atom,
    Effect,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    Imply,
    Literal,
    Not,
    Or,
    Timed,
    When,
    as_literal,
    literal_atom,
)

IsWorld = Callable[[str], bool]


def is_world_predicate(predicate: str) -> bool:
    return naming.reserved_prefix(predicate) is None


def _world_literal(item: Formula | Effect, world: IsWorld) -> Literal | None:
    literal = as_literal(item)
    return literal if literal is not None and world(literal_atom(literal).predicate) else None


def _known_atom(literal: Literal) -> Atom:
    """K(literal) of a world literal: ``know_p`` for p, ``know_not_p`` for (not p)."""
    atom = literal_atom(literal)
    known = naming.know_false if isinstance(literal, Not) else naming.know_true
    return Atom(known(atom.predicate), atom.args)


def know(formula: Formula, world: IsWorld = is_world_predicate) -> Formula:
    """K(formula): the formula holds and is known to hold."""
    literal = _world_literal(formula, world)
    if literal is not None:
        return _known_atom(literal)
    match formula:
        case Not(operand=Not(operand=inner)):
            return know(inner, world)
        case Not(operand=And(operands=operands)):
            return Or(tuple(know(negate(o), world) for o in operands))
        case Not(operand=Or(operands=operands)):
            return And(tuple(know(negate(o), world) for o in operands))
        case Not(operand=Imply(antecedent=a, consequent=c)):
            return And((know(a, world), know(negate(c), world)))
        case Not(operand=Forall(variables=variables, body=body)):
            return Exists(variables, know(negate(body), world))
        case Not(operand=Exists(variables=variables, body=body)):
            return Forall(variables, know(negate(body), world))
        case And(operands=operands):
            return And(tuple(know(o, world) for o in operands))
        case Or(operands=operands):
            return Or(tuple(know(o, world) for o in operands))
        case Imply(antecedent=a, consequent=c):
            return Or((know(negate(a), world), know(c, world)))
        case Forall(variables=variables, body=body):
            return Forall(variables, know(body, world))
        case Exists(variables=variables, body=body):
            return Exists(variables, know(body, world))
        case Timed(when=when, formula=inner):
            return Timed(when, know(inner, world))
    return formula  # comparisons, kv_ and lock atoms, and their negations


def known_conditions(conditions: list[Formula], world: IsWorld = is_world_predicate) -> list[Formula]:
    """Each condition followed by its K-formula (when that differs)."""
    return list(dict.fromkeys(part for c in conditions for part in (c, know(c, world))))


def _literal_knowledge(item: Formula | Effect, world: IsWorld) -> tuple[list[Effect], list[Effect]]:
    """(K(literal) made true, K(not literal) made false) for a world literal, else empty lists."""
    literal = _world_literal(item, world)
    if literal is None:
        return [], []
    return [_known_atom(literal)], [Not(_known_atom(negate(literal)))]


def _effect_literals(effect: Effect) -> list[Effect]:
    return list(effect.operands) if isinstance(effect, And) else [effect]


def _one(effects: list[Effect]) -> Effect:
    return effects[0] if len(effects) == 1 else And(tuple(effects))


def known_effect(effect: Effect, world: IsWorld = is_world_predicate) -> list[Effect]:
    """The world effect and the knowledge it gives."""
    match effect:
        case And(operands=operands):
            return [e for operand in operands for e in known_effect(operand, world)]
        case ForallEffect(variables=variables, effect=inner):
            return [ForallEffect(variables, _one(known_effect(inner, world)))]
        case When(condition=condition, effect=inner):
            supported, cancelled = [], []
            for literal in _effect_literals(inner):
                gained, lost = _literal_knowledge(literal, world)
                supported += gained + lost
                cancelled += lost
            if not supported:
                return [effect]
            known_condition = know(condition, world)
            if known_condition == condition:
                return [When(condition, _one([*_effect_literals(inner), *supported]))]
            return [
                effect,
                When(known_condition, _one(supported)),
                When(Not(know(negate(condition), world)), _one(cancelled)),
            ]
        case Assign():
            return [effect]
    gained, lost = _literal_knowledge(effect, world)
    return [effect, *gained, *lost]


def sensing_effects(
    sensed: Formula, schema: ActionSchema, report: Report, world: IsWorld = is_world_predicate
) -> list[Effect]:
    """What sensing ``sensed`` makes known, as conditional effects."""
    literals = list(sensed.operands) if isinstance(sensed, And) else [sensed]
    knowledge = [_literal_knowledge(literal, world) for literal in literals]
    if not all(gained for gained, _ in knowledge):
        report.warning(
            schema.plp,
            schema.plp.line,
            "the sensed condition is not a literal or a conjunction of literals, so in "
            "PO mode only its kv_ fact is planned",
        )
        return []
    positive = [e for gained, lost in knowledge for e in gained + lost]
    if len(literals) > 1:
        report.warning(
            schema.plp,
            schema.plp.line,
            "the sensed condition is a conjunction: only the outcome 'it holds' gives "
            "knowledge of literals, so only that outcome is planned",
        )
        return [When(sensed, _one(positive))]
    gained, lost = _literal_knowledge(negate(sensed), world)
    return [When(sensed, _one(positive)), When(negate(sensed), _one(gained + lost))]


def know_schema(schema: ActionSchema, report: Report) -> ActionSchema:
    """The PO version of ``schema`` (a new schema; the given one is not changed)."""

    def effects(items: list[Effect]) -> list[Effect]:
        return list(dict.fromkeys(e for item in items for e in known_effect(item)))

    translated = ActionSchema(**vars(schema))
    translated.start_conditions = known_conditions(schema.start_conditions)
    translated.invariants = known_conditions(schema.invariants)
    if schema.maintained is not None:
        translated.maintained = conjunction(known_conditions([schema.maintained]))
    translated.start_effects = effects(schema.start_effects)
    translated.end_effects = effects(schema.end_effects)
    translated.released = effects(schema.released)
    if schema.sensed is not None:
        translated.end_effects += sensing_effects(schema.sensed, schema, report)
    return translated


def lift_goal(goal: Formula | None) -> Formula | None:
    """A goal as a K-goal: every part must hold and be known."""
    if goal is None:
        return None
    parts: list[Formula] = list(goal.operands) if isinstance(goal, And) else [goal]
    return And(tuple(known_conditions(parts)))
