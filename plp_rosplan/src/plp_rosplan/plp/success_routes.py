"""Whether a run of an achieve PLP can ever succeed, by the dispatcher's own rules, told at validate time.

The dispatcher (:mod:`plp_rosplan.runs.termination`, with the channels of
:mod:`plp_rosplan.runs.wiring`) ends an achieve run with success in three ways only:

- the module answers that it succeeded: a trigger on a service or an action (a topic answers nothing);
- the glue's ``<done_when_sent>``: the published command succeeds after its settle time;
- the achievement goal, or all the success termination conditions together, are decided true.  A
  condition is three-valued and an undecided part keeps it from being true: a predicate the action
  itself writes (its goal, its side effects) is undecided, because the knowledge base knows it from
  the dispatcher, not from the module; a formula is undecided when every name it reads has no value
  during the run (an output parameter the dispatcher does not read, a non-observable parameter, a
  variable the glue does not bind).

A PLP with none of these times out on every run, which :func:`check_success_routes` warns about.
"""

from __future__ import annotations

from collections.abc import Iterator

from plp_rosplan.plp.conditions import (
    AndCondition,
    Condition,
    ConditionalEffect,
    Effect,
    ExistsCondition,
    ForallCondition,
    ForallEffect,
    FormulaCondition,
    NotCondition,
    NotEffect,
    OrCondition,
    PredicateCondition,
    PredicateEffect,
    RangeCondition,
    condition_names,
)
from plp_rosplan.plp.diagnostics import DiagnosticSink
from plp_rosplan.plp.glue import ANSWERING_KINDS, ChannelKind, Glue, MessagePart
from plp_rosplan.plp.plp_model import PLP, AchievePLP, ParameterGroup

_SENT_PARTS = frozenset({MessagePart.REQUEST, MessagePart.GOAL})


def _own_atoms(plp: AchievePLP) -> frozenset[tuple[str, tuple[str, ...]]]:
    """The predicates the action writes: its goal's atoms and its side effects'."""

    def of_effect(effect: Effect) -> Iterator[tuple[str, tuple[str, ...]]]:
        match effect:
            case PredicateEffect(name=name, args=args):
                yield name, args
            case NotEffect(predicate=predicate):
                yield predicate.name, predicate.args
            case ForallEffect(body=body) | ConditionalEffect(effect=body):
                yield from of_effect(body)

    def of_goal(condition: Condition) -> Iterator[tuple[str, tuple[str, ...]]]:
        match condition:
            case PredicateCondition(name=name, args=args):
                yield name, args
            case NotCondition(operand=operand):
                yield from of_goal(operand)
            case ForallCondition(body=body) | ExistsCondition(body=body):
                yield from of_goal(body)
            case AndCondition(operands=operands) | OrCondition(operands=operands):
                for operand in operands:
                    yield from of_goal(operand)

    atoms = [atom for effect in plp.side_effects for atom in of_effect(effect)]
    if plp.achievement_goal is not None:
        atoms += of_goal(plp.achievement_goal)
    return frozenset(atoms)


def _valued_names(plp: PLP, glue: Glue) -> frozenset[str]:
    """Names that have a value while the module runs, as the dispatcher's wiring reads them."""
    triggers = set(glue.trigger_channels(plp))
    names = {b.variable for b in glue.variable_bindings}
    for parameter in plp.parameters:
        if parameter.group in (ParameterGroup.EXECUTION, ParameterGroup.INPUT):
            names.add(parameter.name)  # sent at start, or read from the message store or a channel
            continue
        location = glue.location(parameter.ref)
        if parameter.group is ParameterGroup.NON_OBSERVABLE or location is None:
            continue
        part = location.part(parameter.group)
        if location.channel.kind is ChannelKind.TOPIC or (
            location.channel in triggers and part not in _SENT_PARTS
        ):
            names.add(parameter.name)
    return frozenset(names)


def _can_hold(
    condition: Condition,
    own: frozenset[tuple[str, tuple[str, ...]]],
    valued: frozenset[str],
    declared: frozenset[str],
) -> bool:
    """Whether ``condition`` can ever be decided true during a run."""
    match condition:
        case PredicateCondition(name=name, args=args):
            return (name, args) not in own
        case FormulaCondition() | RangeCondition():
            names = [use.name for use in condition_names(condition)]
            return not names or any(
                n in valued or (n not in declared and not any(n == atom[0] for atom in own)) for n in names
            )
        case NotCondition(operand=operand):
            return _can_hold(operand, own, valued, declared)
        case ForallCondition(body=body) | ExistsCondition(body=body):
            return _can_hold(body, own, valued, declared)
        case AndCondition(operands=operands):
            return all(_can_hold(o, own, valued, declared) for o in operands)
        case OrCondition(operands=operands):
            return any(_can_hold(o, own, valued, declared) for o in operands)
    return True


def success_routes(plp: AchievePLP, glue: Glue) -> tuple[str, ...]:
    """How a run of ``plp`` driven through ``glue`` can succeed, in words (empty: never)."""
    routes = []
    if glue.done_when_sent is not None:
        routes.append(f"done_when_sent (line {glue.done_when_sent.line})")
    routes += [
        f"the answer of {c.kind.value} {c.name}"
        for c in glue.trigger_channels(plp)
        if c.kind in ANSWERING_KINDS
    ]
    own, valued, declared = _own_atoms(plp), _valued_names(plp, glue), plp.declared_names
    if plp.achievement_goal is not None and _can_hold(plp.achievement_goal, own, valued, declared):
        routes.append("the achievement goal")
    terminations = plp.success_termination_conditions
    if terminations and all(_can_hold(c, own, valued, declared) for c in terminations):
        routes.append("the success termination conditions")
    return tuple(routes)


def check_success_routes(glue: Glue, plp: PLP, sink: DiagnosticSink) -> None:
    """Warns, at the glue's root, about an achieve PLP every run of which would time out."""
    if not isinstance(plp, AchievePLP) or not glue.trigger_channels(plp) or success_routes(plp, glue):
        return
    goal = plp.achievement_goal
    where = f" (line {goal.line})" if goal is not None and goal.line else ""
    sink.warning(
        glue.line,
        f"{plp.name} can never succeed, so every run of it would time out: it is started on a topic, "
        f"which answers nothing, and neither its achievement goal{where} nor its "
        "success_termination_conditions can be seen to hold (a predicate the action writes itself is "
        'known from the dispatcher, not from the module); add <done_when_sent settle_time="1"/> to '
        "this glue if the command is done once published, or a success_termination_condition on a "
        "value the module publishes",
    )
