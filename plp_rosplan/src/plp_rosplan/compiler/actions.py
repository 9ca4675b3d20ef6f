"""One PLP as one action schema: what must hold, what changes, when, and at what cost.

Action parameters are the execution parameters, in order, typed by their ``type`` (else
``object``), except those that are values rather than objects: an indexed one, or one some other
module observes (the dispatcher fills those from the message store; the action requires their
``kv_`` fact).

The schema is independent of the output form; :mod:`.emit` writes it as a durative or classical
action, :mod:`.knowledge` rewrites it for PO mode.  Per kind:

* **achieve**: conditions = preconditions (+ the ``kv_`` facts of the values it consumes), kept
  over the run = concurrency conditions; at end = achievement goal + side effects.
* **observe a parameter** P(f): as achieve, with ``(kv_p ?f)`` at end instead of a goal.
* **observe a condition / detect**: a sensing action.  It does not make its condition true: at end
  the value of its result parameter R is known, ``(kv_r ...)`` (R indexed by its declared fields,
  or by the execution parameters the condition reads; a detect PLP without R uses its own name).
  The sensed condition is kept for PO mode and for the dispatcher (:mod:`.mapping`).
* **maintain**: the maintained condition is an effect at start and must hold over the whole run
  (so actions that need it run while the module maintains it, and nothing may undo it meanwhile).
  ``initially_true`` also requires it at start, and it stays as it is after the run;
  ``initially_false`` (the module makes it hold) undoes its facts at end: once the module stops,
  nothing keeps them, so the planner must use them while it runs.  Side effects at end.  A
  classical action just has the maintained condition as an effect.

Side effects happen at end, except forgetting an observed value (``X := NULL``, deleting its
``kv_`` fact), which happens at start: the module uses up the observation whether it succeeds or
fails, so a replan after a failure must observe again.

Every action of a temporal domain takes the module's ``(idle_<plp>)`` at start and gives it back at
end (a module runs one action at a time; this is also what keeps a *repeat* module from being
started twice), takes and gives back ``(free_<r>)`` for each exclusive resource, and needs
``(idle_<m>)`` of each module it is mutex with (``concurrent_modules`` mutex, either side, or
``complete_mutex``: with every other module).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from plp_rosplan.compiler import naming
from plp_rosplan.compiler.effect_translation import goal_effects, translate_effects
from plp_rosplan.compiler.estimates import action_cost, duration_estimate, success_probability, whole_seconds
from plp_rosplan.compiler.findings import Report
from plp_rosplan.compiler.formulas import (
    declared_atom,
    known_value_atom,
    translate_condition,
    translate_conditions,
)
from plp_rosplan.compiler.options import CompileOptions
from plp_rosplan.compiler.robot_resources import hold_per_robot, lock_per_robot, robot_term
from plp_rosplan.compiler.scope import Declarations, Scope
from plp_rosplan.compiler.vocabulary import Vocabulary, produced_value
from plp_rosplan.pddl.model import Atom, Effect, ForallEffect, Formula, Not, TypedName, When
from plp_rosplan.plp.kinds import profile
from plp_rosplan.plp.plp_model import (
    PLP,
    Parameter,
    ResourceUse,
)


@dataclass(frozen=True)
class ActionParameter:
    """An action parameter: the PDDL variable (``?areaa``), its type, and the PLP parameter."""

    plp_name: str
    variable: TypedName

    @property
    def name(self) -> str:
        """As ROSPlan's ``action_dispatch`` parameters name it: without the ``?``."""
        return self.variable.name[1:]


@dataclass(frozen=True)
class KnownValue:
    """A ``kv_`` fact for PLP value ``value`` indexed by PLP fields ``fields``."""

    value: str
    fields: tuple[str, ...]
    atom: Atom


@dataclass
class ActionSchema:
    plp: PLP
    name: str
    parameters: tuple[ActionParameter, ...]
    start_conditions: list[Formula] = field(default_factory=list)
    invariants: list[Formula] = field(default_factory=list)
    start_effects: list[Effect] = field(default_factory=list)
    end_effects: list[Effect] = field(default_factory=list)
    produces: KnownValue | None = None
    requires: list[KnownValue] = field(default_factory=list)
    sensed: Formula | None = None
    maintained: Formula | None = None  # holds over the run (temporal only: it is also a start effect)
    released: list[Effect] = field(default_factory=list)  # temporal only: undone at end
    resources: list[str] = field(default_factory=list)  # free_ predicates taken while running
    lock: str = ""  # the module's idle_ predicate
    mutex_locks: list[str] = field(default_factory=list)  # idle_ predicates needed at start
    probability: float = 1.0
    cost: int = 0
    duration: int = 1


def _is_value(parameter: Parameter, plp: PLP, vocabulary: Vocabulary) -> bool:
    """An execution parameter that is a value, not an object: indexed, or observed by a module."""
    observed = vocabulary.observed.get(parameter.name)
    return bool(parameter.fields) or (observed is not None and observed.producers != (plp.name,))


def _parameters(
    plp: PLP, vocabulary: Vocabulary, options: CompileOptions, declarations: Declarations, report: Report
) -> tuple[ActionParameter, ...]:
    taken: dict[str, str] = {}
    parameters = []
    for parameter in plp.execution_parameters:
        if _is_value(parameter, plp, vocabulary):
            observed = vocabulary.observed.get(parameter.name)
            source = (
                f"observed by {', '.join(observed.producers)}"
                if observed
                else "indexed, a value rather than an object"
            )
            report.warning(
                plp,
                parameter.line,
                f"execution parameter '{parameter.ref}' is {source}: "
                "not an action parameter; the dispatcher fills it "
                "from the message store or the glue",
            )
            continue
        variable = naming.variable(parameter.name)
        if options.temporal and variable == naming.DURATION_VARIABLE:
            variable += "_"
            report.warning(
                plp,
                parameter.line,
                "parameter 'duration' is '?duration_' in PDDL, because '?duration' is the action's duration",
            )
        if variable in taken:
            report.error(
                plp,
                parameter.line,
                f"parameters '{taken[variable]}' and '{parameter.name}'"
                f" are both '{variable}' in PDDL (which ignores case); "
                "rename one",
            )
            continue
        if naming.changed_beyond_case(parameter.name):
            report.warning(plp, parameter.line, f"parameter '{parameter.name}' is '{variable}' in PDDL")
        taken[variable] = parameter.name
        parameters.append(
            ActionParameter(parameter.name, TypedName(variable, declarations.object_type(parameter.type)))
        )
    return tuple(parameters)


def _consumed(plp: PLP, scope: Scope) -> list[KnownValue]:
    """The ``kv_`` facts of the observed values ``plp`` reads, indexed by its own fields."""
    produced = produced_value(plp)
    needed: list[KnownValue] = []
    consumers: list[Parameter] = [*plp.execution_parameters, *plp.input_parameters]
    for parameter in consumers:
        observed = scope.vocabulary.observed.get(parameter.name)
        if observed is None or (produced is not None and produced.name == parameter.name):
            continue
        if len(parameter.fields) != observed.arity:
            scope.report.warning(
                plp,
                parameter.line,
                f"'{parameter.ref}' has {len(parameter.fields)} index field(s) but "
                f"{', '.join(observed.producers)} observe(s) it with "
                f"{observed.arity}; knowing it is not required",
            )
            continue
        atom = known_value_atom(parameter.name, parameter.fields, scope, parameter.line)
        if atom is not None and all(k.atom != atom for k in needed):
            needed.append(KnownValue(parameter.name, parameter.fields, atom))
    return needed


def _produced(plp: PLP, scope: Scope) -> KnownValue | None:
    produced = produced_value(plp)
    if produced is None:
        return None
    atom = known_value_atom(produced.name, produced.fields, scope, produced.line or plp.line)
    return None if atom is None else KnownValue(produced.name, produced.fields, atom)


def _undo(effect: Effect) -> Effect | None:
    """The effect that undoes a literal (or a forall of literals); None for numeric assignments."""
    if isinstance(effect, Atom):
        return Not(effect)
    if isinstance(effect, Not):
        return effect.operand
    if isinstance(effect, ForallEffect):
        inner = _undo(effect.effect)
        return None if inner is None else ForallEffect(effect.variables, inner)
    return None


def _forgets(effect: Effect) -> bool:
    """Whether ``effect`` deletes ``kv_`` facts (a PLP ``X := NULL``)."""
    if isinstance(effect, Not) and isinstance(effect.operand, Atom):
        return effect.operand.predicate.startswith(naming.KNOWN_VALUE_PREFIX)
    if isinstance(effect, (ForallEffect, When)):
        return _forgets(effect.effect)
    return False


def _kind_parts(plp: PLP, schema: ActionSchema, scope: Scope) -> None:
    """What the PLP's kind makes of the action: a goal made true at the end, a condition held
    over the action (given back at its end), or a condition sensed."""
    report, kind = scope.report, profile(plp)
    if kind.holds_while_running:
        condition = kind.held_condition(plp)
        if condition is None:
            report.warning(plp, plp.line, "no maintained_condition: the action has only its side effects")
            return
        initially_true = kind.initially_true(plp)
        formula = translate_condition(condition, scope)
        if formula is not None and initially_true:
            schema.start_conditions.append(formula)
        schema.maintained = formula
        schema.start_effects += goal_effects(condition, scope)
        if not initially_true:
            schema.released = [u for u in map(_undo, schema.start_effects) if u is not None]
    elif kind.senses:
        if produced_value(plp) is None:
            report.warning(plp, plp.line, "nothing to observe is given: the action has only its side effects")
        condition = kind.sensed_condition(plp)
        if condition is not None:
            schema.sensed = translate_condition(condition, scope)
    else:
        goal = kind.made_true(plp)
        if goal is None:
            report.warning(plp, plp.line, "no achievement_goal: the action has only its side effects")
        else:
            schema.end_effects += goal_effects(goal, scope)


def _locks(
    plp: PLP, schema: ActionSchema, mutex_partners: tuple[str, ...], scope: Scope, options: CompileOptions
) -> None:
    repeat = profile(plp).repeat(plp)
    if repeat is not None:
        scope.report.warning(
            plp,
            repeat.line,
            f"repeat module (period {repeat.period:g} s): "
            "planned as one run; the dispatcher keeps it "
            "running until the plan cancels it",
        )
    if not options.temporal:
        return
    robot = robot_term(plp, scope)
    for resource in plp.required_resources:
        if resource.status is not ResourceUse.EXCLUSIVE:
            scope.report.warning(
                plp,
                resource.line,
                f"resource '{resource.name}' is used by frequency, which the planner does not model",
            )
            continue
        if resource.quantity is not None:
            scope.report.warning(
                plp,
                resource.line,
                f"the quantity of resource '{resource.name}' "
                "is not planned: it is held whole while the "
                "module runs",
            )
        predicate = naming.free_resource(resource.name)
        if robot is not None:
            hold_per_robot(schema, predicate, robot, scope, resource.line)
            continue
        if predicate not in schema.resources:
            declared_atom(predicate, (), scope, resource.line)
            schema.resources.append(predicate)
    if robot is not None:
        lock_per_robot(schema, mutex_partners, robot, scope)
        return
    schema.lock = naming.idle_module(plp.name)
    declared_atom(schema.lock, (), scope, plp.line)
    schema.mutex_locks = [naming.idle_module(p) for p in mutex_partners]


def _estimates(plp: PLP, schema: ActionSchema, report: Report, options: CompileOptions) -> None:
    schema.probability, notes = success_probability(plp)
    schema.cost = action_cost(schema.probability)
    for note in notes:
        report.warning(plp, note.line, f"cost: {note.note}")
    if options.temporal:
        duration = duration_estimate(plp)
        schema.duration = whole_seconds(duration.value)
        if duration.note:
            report.warning(plp, duration.line, f"duration: {duration.note}")


def build_schema(
    plp: PLP,
    vocabulary: Vocabulary,
    declarations: Declarations,
    report: Report,
    options: CompileOptions,
    mutex_partners: tuple[str, ...] = (),
) -> ActionSchema:
    """The action schema of ``plp``; everything it cannot represent goes to ``report``."""
    name = naming.pddl_name(plp.name)
    if naming.changed_beyond_case(plp.name):
        report.warning(plp, plp.line, f"PLP '{plp.name}' is the action '{name}' in PDDL")
    parameters = _parameters(plp, vocabulary, options, declarations, report)
    scope = Scope(
        plp, vocabulary, declarations, report, {p.plp_name: p.variable for p in parameters}, options.numeric
    )
    schema = ActionSchema(plp, name, parameters)
    schema.requires = _consumed(plp, scope)
    schema.start_conditions = translate_conditions(plp.preconditions, scope)
    schema.start_conditions += [k.atom for k in schema.requires]
    schema.invariants = translate_conditions(plp.concurrency_conditions, scope)
    schema.produces = _produced(plp, scope)
    if schema.produces is not None:
        schema.end_effects.append(schema.produces.atom)
    _kind_parts(plp, schema, scope)
    for effect in translate_effects(plp.side_effects, scope):
        (schema.start_effects if _forgets(effect) else schema.end_effects).append(effect)
    _estimates(plp, schema, report, options)
    _locks(plp, schema, mutex_partners, scope, options)
    return schema
