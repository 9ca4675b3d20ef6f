"""Helpers of the compiler tests: fixture paths, and PLPs built in code."""

from __future__ import annotations

from pathlib import Path

from plp_rosplan.compiler.compilation import Compilation, compile_library
from plp_rosplan.compiler.options import CompileOptions
from plp_rosplan.pddl.model import Action
from plp_rosplan.pddl.writer import effect, formula
from plp_rosplan.plp.conditions import (
    AssignmentEffect,
    ConditionalEffect,
    ExistsCondition,
    ForallCondition,
    ForallEffect,
    FormulaCondition,
    NotCondition,
    NotEffect,
    OrCondition,
    ParameterRef,
    PredicateCondition,
    PredicateEffect,
    QuantifiedVariable,
    Range,
    RangeCondition,
)
from plp_rosplan.plp.expression_tree import (
    Arithmetic,
    ArithmeticOperator,
    Boolean,
    Comparison,
    Name,
    Null,
    Number,
)
from plp_rosplan.plp.plp_model import (
    PLP,
    AchievePLP,
    Concurrency,
    ConcurrentModule,
    ConditionObservation,
    DetectPLP,
    MaintainPLP,
    ObservePLP,
    Parameter,
    ParameterGroup,
    ParameterObservation,
    Resource,
    ResourceUse,
)

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"
REFERENCE = FIXTURES / "reference" / "plp-examples"
COFFEE = FIXTURES / "compiler" / "coffee"
ALTERNATIVES = FIXTURES / "compiler" / "alternatives"
GOLDEN = FIXTURES / "compiler" / "golden"


def execution(*names: str, type_name: str | None = None) -> tuple[Parameter, ...]:
    return tuple(Parameter(n, ParameterGroup.EXECUTION, type=type_name) for n in names)


def compile_plps(*plps: PLP, **options) -> Compilation:
    return compile_library({p.name: p for p in plps}, CompileOptions(**options))


def action(compilation: Compilation, name: str) -> Action:
    found = compilation.domain.action(name)
    assert found is not None, f"no action {name} in {[a.name for a in compilation.domain.actions]}"
    return found


def parts(compilation: Compilation, name: str) -> tuple[list[str], list[str]]:
    """The conjuncts of an action's condition and effect, as PDDL text."""
    found = action(compilation, name)
    conditions = (
        found.condition.operands
        if hasattr(found.condition, "operands")
        else ([found.condition] if found.condition is not None else [])
    )
    return [formula(c) for c in conditions], [effect(e) for e in found.effect.operands]


def messages(compilation: Compilation) -> list[str]:
    return [f"{d.severity.value}: {d.message}" for d in compilation.report.diagnostics]


def _fact(name: str, *args: str) -> PredicateCondition:
    return PredicateCondition(name, args)


def every_construct() -> list[PLP]:
    """PLPs that together use every construct the compiler emits: numeric fluents, quantifiers,
    disjunction, negation, conditional and forall effects, constants, sensing, maintain, locks."""
    room = QuantifiedVariable("r", "room")
    in_room = execution("a", type_name="room")
    battery = Name("battery")
    preconditions = (
        _fact("at", "a"),
        NotCondition(_fact("blocked", "b")),
        OrCondition((_fact("lit", "a"), _fact("lit", "b"))),
        ForallCondition((room,), NotCondition(_fact("alarm", "r"))),
        ExistsCondition((room,), _fact("lit", "r")),
        FormulaCondition("charged", battery, Comparison.GT, Number(5)),
        RangeCondition("warm", battery, Range(Number(0), True, Number(99), False)),
    )
    side_effects = (
        NotEffect(PredicateEffect("at", ("a",))),
        AssignmentEffect(
            "drain", ParameterRef("battery"), Arithmetic(ArithmeticOperator.SUB, battery, Number(1))
        ),
        ForallEffect((room,), AssignmentEffect("forget", ParameterRef("map", ("r",)), Null())),
        ConditionalEffect(_fact("lit", "b"), PredicateEffect("seen", ("b",))),
        ConditionalEffect(
            _fact("at", "a"), ForallEffect((room,), NotEffect(PredicateEffect("dirty", ("r",))))
        ),
        AssignmentEffect("set", ParameterRef("ready"), Boolean(False)),
    )
    work = AchievePLP(
        name="work",
        execution_parameters=execution("a", "b", type_name="room"),
        input_parameters=(Parameter("map", ParameterGroup.INPUT, ("a",)),),
        required_resources=(Resource("base", ResourceUse.EXCLUSIVE),),
        preconditions=preconditions,
        concurrency_conditions=(FormulaCondition("ok", Name("ready"), Comparison.EQ, Boolean(True)),),
        concurrent_modules=(ConcurrentModule("look", Concurrency.MUTEX),),
        side_effects=side_effects,
        achievement_goal=_fact("at", "b"),
    )
    mapper = ObservePLP(
        name="map_room",
        execution_parameters=in_room,
        observation_goal=ParameterObservation(ParameterRef("map", ("a",))),
    )
    look = ObservePLP(
        name="look",
        execution_parameters=in_room,
        observation_goal=ConditionObservation(_fact("lit", "a"), "light"),
    )
    spot = DetectPLP(name="spot", execution_parameters=in_room, detection_goal=_fact("alarm", "a"))
    hold = MaintainPLP(
        name="hold",
        execution_parameters=in_room,
        maintained_condition=_fact("lit", "a"),
        initially_true=False,
        side_effects=(AssignmentEffect("ready", ParameterRef("ready"), Boolean(True)),),
    )
    return [work, mapper, look, spot, hold]
