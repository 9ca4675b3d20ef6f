"""Builds the PLP model from a schema-valid XML document (one function per element kind).

The schema has already checked the structure, so this module only converts; what it can still find
wrong (an expression that does not parse, an operator with no type) goes into the diagnostic sink.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TypedDict, TypeVar

from lxml import etree

from plp_rosplan.plp.conditions import (
    AndCondition,
    AssignmentEffect,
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
    ParameterRef,
    PredicateCondition,
    PredicateEffect,
    QuantifiedVariable,
    Range,
    RangeCondition,
)
from plp_rosplan.plp.diagnostics import DiagnosticSink
from plp_rosplan.plp.expressions import (
    Comparison,
    Expr,
    ParseError,
    Unparsed,
    bare_words_as_strings,
    parse_expression,
)
from plp_rosplan.plp.plp_model import (
    PLP,
    PLP_CLASSES,
    AchievePLP,
    Concurrency,
    ConcurrentModule,
    ConditionalDistribution,
    ConditionalProbability,
    ConditionObservation,
    ConfidenceInterval,
    Constant,
    CorrectParameterObservation,
    DetectPLP,
    Distribution,
    Exponential,
    FailureMode,
    Gamma,
    MaintainPLP,
    Normal,
    ObservePLP,
    OtherDistribution,
    Parameter,
    ParameterGroup,
    ParameterObservation,
    Probability,
    ProbabilityTable,
    ProgressMeasure,
    Repeat,
    Resource,
    ResourceUse,
    RuntimeTable,
    Termination,
    TimeException,
    Uniform,
    ValueType,
    Variable,
)
from plp_rosplan.plp.xmlio import Document, attribute, child, children, line_of, required_child

CONDITION_TAGS = frozenset(
    {
        "predicate_condition",
        "formula_condition",
        "not_condition",
        "forall_condition",
        "exists_condition",
        "AND",
        "OR",
    }
)
T = TypeVar("T")


def _float(element: etree._Element, attribute: str) -> float | None:
    text = element.get(attribute)
    return None if text is None else float(text)


def _bool(element: etree._Element, attribute: str) -> bool:
    return element.get(attribute, "false").strip() in ("true", "1")


class CommonSections(TypedDict):
    """The root attributes and sections every PLP kind has, as keyword arguments of its class."""

    name: str
    version: float | None
    glue_file_location: str | None
    source: Path
    line: int
    execution_parameters: tuple[Parameter, ...]
    input_parameters: tuple[Parameter, ...]
    output_parameters: tuple[Parameter, ...]
    non_observable: tuple[Parameter, ...]
    variables: tuple[Variable, ...]
    constants: tuple[Constant, ...]
    required_resources: tuple[Resource, ...]
    preconditions: tuple[Condition, ...]
    concurrency_conditions: tuple[Condition, ...]
    concurrent_modules: tuple[ConcurrentModule, ...]
    complete_mutex: bool
    side_effects: tuple[Effect, ...]
    progress_measures: tuple[ProgressMeasure, ...]


class ExpressionReader:
    """Parses expression attributes, applying the bare-word rule against the declared names.

    With ``declared=None`` (glue files, where strings are quoted) bare words always stay names.
    """

    def __init__(self, sink: DiagnosticSink, declared: frozenset[str] | None):
        self.sink = sink
        self.declared = declared
        self.bound: frozenset[str] = frozenset()

    def expression(
        self, element: etree._Element, attribute: str = "value", *, is_value: bool = False
    ) -> Expr:
        text = element.get(attribute, "")
        try:
            expr = parse_expression(text)
        except ParseError as error:
            self.sink.warning(
                line_of(element),
                f'<{element.tag} {attribute}="{text}"> is not an expression: '
                f"{error.detail}; what uses it is unusable",
            )
            return Unparsed(text, error.detail)
        if self.declared is None:
            return expr
        names = self.declared | self.bound if self.bound else self.declared
        return bare_words_as_strings(expr, names, is_value=is_value)

    def scoped(self, variables: tuple[QuantifiedVariable, ...], read: Callable[[], T]) -> T:
        outer = self.bound
        self.bound = outer | {v.name for v in variables}
        try:
            return read()
        finally:
            self.bound = outer


class PLPReader(ExpressionReader):
    """Reads one PLP document into its model class."""

    def __init__(self, document: Document, sink: DiagnosticSink):
        self.document = document
        # The first child of each tag, as child(root, tag) finds it, indexed once: a PLP's reader
        # looks up some thirty sections.
        self.sections: dict[str, etree._Element] = {}
        for element in children(document.root):
            self.sections.setdefault(element.tag, element)
        parameters = self.section("parameters")
        declared = {attribute(p, "name") for group in children(parameters) for p in children(group, "param")}
        for section, tag in (("variables", "var"), ("constants", "constant")):
            declared |= {attribute(e, "name") for e in children(self.section(section), tag)}
        super().__init__(sink, frozenset(declared))

    def section(self, tag: str) -> etree._Element | None:
        return self.sections.get(tag)

    # ------------------------------------------------------------ conditions and effects

    def quantified(self, element: etree._Element) -> tuple[QuantifiedVariable, ...]:
        return tuple(
            QuantifiedVariable(attribute(p, "name"), p.get("type"), line_of(p))
            for p in children(element, "param")
        )

    def condition(self, element: etree._Element) -> Condition:
        line, tag = line_of(element), element.tag
        if tag == "predicate_condition":
            return PredicateCondition(attribute(element, "name"), self.fields(element), line)
        if tag == "formula_condition":
            return self.formula(element)
        if tag == "not_condition":
            return NotCondition(self.only_condition(element), line)
        if tag in ("forall_condition", "exists_condition"):
            variables = self.quantified(element)
            body = self.scoped(variables, lambda: self.only_condition(element))
            kind = ForallCondition if tag == "forall_condition" else ExistsCondition
            return kind(variables, body, line)
        operands = tuple(self.condition(c) for c in children(element))
        return (AndCondition if tag == "AND" else OrCondition)(operands, line)

    def only_condition(self, element: etree._Element) -> Condition:
        return self.condition(next(c for c in children(element) if c.tag in CONDITION_TAGS))

    def conditions(self, element: etree._Element | None) -> tuple[Condition, ...]:
        return tuple(self.condition(c) for c in children(element) if c.tag in CONDITION_TAGS)

    def formula(self, element: etree._Element) -> FormulaCondition | RangeCondition:
        key, line = attribute(element, "key_description"), line_of(element)
        # One pass over the children: a library has tens of thousands of formulas.
        expressions: list[etree._Element] = []
        inside = operator_element = None
        for part in children(element):
            if part.tag == "expression":
                expressions.append(part)
            elif part.tag == "inside_range" and inside is None:
                inside = part
            elif part.tag == "operator" and operator_element is None:
                operator_element = part
        if inside is not None:
            return RangeCondition(
                key, self.expression(expressions[0]), self.range(required_child(inside, "range")), line
            )
        if operator_element is None:
            operator_element = required_child(element, "operator")
        operator_text = operator_element.get("type")
        if operator_text is None:
            self.sink.warning(
                line_of(operator_element), f"formula '{key}' has an <operator> without type; read as '='"
            )
        operator = Comparison.from_text(operator_text or "=")
        is_value = operator in (Comparison.EQ, Comparison.NE)
        return FormulaCondition(
            key,
            self.expression(expressions[0]),
            operator,
            self.expression(expressions[1], is_value=is_value),
            line,
        )

    def range(self, element: etree._Element) -> Range:
        return Range(
            self.expression(element, "min_value"),
            _bool(element, "min_inclusive"),
            self.expression(element, "max_value"),
            _bool(element, "max_inclusive"),
            line_of(element),
        )

    @staticmethod
    def fields(element: etree._Element) -> tuple[str, ...]:
        return tuple(attribute(f, "value").strip() for f in children(element, "field"))

    def parameter_ref(self, element: etree._Element) -> ParameterRef:
        return ParameterRef(attribute(element, "name"), self.fields(element), line_of(element))

    # The schema nests effects in three levels: a conditional effect holds any but another
    # conditional effect, a forall effect only the simple ones, a not effect only a predicate.

    def predicate_effect(self, element: etree._Element) -> PredicateEffect:
        return PredicateEffect(attribute(element, "name"), self.fields(element), line_of(element))

    def simple_effect(self, element: etree._Element) -> PredicateEffect | NotEffect | AssignmentEffect:
        line, tag = line_of(element), element.tag
        if tag == "not_effect":
            return NotEffect(self.predicate_effect(required_child(element, "predicate_effect")), line)
        if tag == "assignment_effect":
            return AssignmentEffect(
                attribute(element, "key_description"),
                self.parameter_ref(required_child(element, "param")),
                self.expression(required_child(element, "expression"), is_value=True),
                line,
            )
        return self.predicate_effect(element)

    def unconditional_effect(
        self, element: etree._Element
    ) -> PredicateEffect | NotEffect | AssignmentEffect | ForallEffect:
        if element.tag != "forall_effect":
            return self.simple_effect(element)
        variables = self.quantified(element)
        body = self.scoped(
            variables, lambda: self.simple_effect(next(c for c in children(element) if c.tag != "param"))
        )
        return ForallEffect(variables, body, line_of(element))

    def effect(self, element: etree._Element) -> Effect:
        if element.tag != "conditional_effect":
            return self.unconditional_effect(element)
        parts = children(element)
        return ConditionalEffect(
            self.condition(parts[0]), self.unconditional_effect(parts[1]), line_of(element)
        )

    # ------------------------------------------------------------ probabilities and runtimes

    def probability(self, element: etree._Element) -> Probability:
        return Probability(self.expression(element), line_of(element))

    def conditional_probability(self, element: etree._Element) -> ConditionalProbability:
        return ConditionalProbability(
            self.only_condition(element),
            self.probability(required_child(element, "probability")),
            line_of(element),
        )

    def probability_table(self, element: etree._Element | None) -> ProbabilityTable | None:
        return None if element is None else self.probabilities(element)

    def probabilities(self, element: etree._Element) -> ProbabilityTable:
        plain = child(element, "probability")
        return ProbabilityTable(
            self.probability(plain) if plain is not None else None,
            tuple(self.conditional_probability(c) for c in children(element, "conditional_probability")),
            line_of(element),
        )

    def failure_modes(self, element: etree._Element | None) -> tuple[FailureMode, ...]:
        modes = []
        for mode in children(element, "failure_mode"):
            recognised = next((c for c in children(mode) if c.tag in CONDITION_TAGS), None)
            description = child(mode, "description")
            modes.append(
                FailureMode(
                    self.condition(recognised) if recognised is not None else None,
                    description.get("value") if description is not None else None,
                    self.probabilities(mode),
                    line_of(mode),
                )
            )
        return tuple(modes)

    def distribution(self, element: etree._Element) -> Distribution:
        shape = children(element)[0]
        line, values = line_of(shape), children(shape)
        if shape.tag == "uniform":
            return Uniform(self.expression(values[0]), self.expression(values[1]), line)
        if shape.tag == "normal":
            return Normal(self.expression(values[0]), self.expression(values[1]), line)
        if shape.tag == "gamma":
            return Gamma(self.expression(values[0]), self.expression(values[1]), line)
        if shape.tag == "exp":
            return Exponential(self.expression(values[0]), line)
        return OtherDistribution(shape.get("description"), line)

    def runtime(self, element: etree._Element | None) -> RuntimeTable | None:
        if element is None:
            return None
        plain = child(element, "distribution")
        return RuntimeTable(
            self.distribution(plain) if plain is not None else None,
            tuple(
                ConditionalDistribution(
                    self.only_condition(c), self.distribution(required_child(c, "distribution")), line_of(c)
                )
                for c in children(element, "conditional_distribution")
            ),
            line_of(element),
        )

    # ------------------------------------------------------------ common sections

    def common(self) -> CommonSections:
        root = self.document.root
        parameters = self.section("parameters")
        groups = {group: self.parameters(child(parameters, group.value), group) for group in ParameterGroup}
        modules = self.section("concurrent_modules")
        version = root.get("version")
        return {
            "name": attribute(root, "name"),
            "version": float(version) if version else None,
            "glue_file_location": root.get("glue_file_location"),
            "source": self.document.path,
            "line": line_of(root),
            "execution_parameters": groups[ParameterGroup.EXECUTION],
            "input_parameters": groups[ParameterGroup.INPUT],
            "output_parameters": groups[ParameterGroup.OUTPUT],
            "non_observable": groups[ParameterGroup.NON_OBSERVABLE],
            "variables": tuple(self.variable(v) for v in children(self.section("variables"), "var")),
            "constants": tuple(self.constant(c) for c in children(self.section("constants"), "constant")),
            "required_resources": tuple(
                self.resource(r) for r in children(self.section("required_resources"), "resource")
            ),
            "preconditions": self.conditions(self.section("preconditions")),
            "concurrency_conditions": self.conditions(self.section("concurrency_conditions")),
            "concurrent_modules": tuple(
                ConcurrentModule(
                    attribute(m, "name"), Concurrency(attribute(m, "concurrency_type")), line_of(m)
                )
                for m in children(modules, "module")
            ),
            "complete_mutex": child(modules, "complete_mutex") is not None,
            "side_effects": tuple(self.effect(e) for e in children(self.section("side_effects"))),
            "progress_measures": tuple(
                ProgressMeasure(self.only_condition(m), float(attribute(m, "frequency")), line_of(m))
                for m in children(self.section("progress_measures"), "progress_measure")
            ),
        }

    def parameters(self, element: etree._Element | None, group: ParameterGroup) -> tuple[Parameter, ...]:
        return tuple(
            Parameter(
                attribute(p, "name"),
                group,
                self.fields(p),
                _float(p, "read_frequency"),
                p.get("error_param"),
                p.get("type"),
                line_of(p),
            )
            for p in children(element, "param")
        )

    def variable(self, element: etree._Element) -> Variable:
        kind = element.get("type")
        return Variable(
            attribute(element, "name"),
            ValueType(kind) if kind else None,
            tuple(self.range(r) for r in children(element, "possible_range")),
            tuple(self.expression(v, is_value=True) for v in children(element, "possible_value")),
            line_of(element),
        )

    def constant(self, element: etree._Element) -> Constant:
        kind = element.get("type")
        value = self.expression(element, is_value=True) if element.get("value") is not None else None
        return Constant(
            attribute(element, "name"), ValueType(kind) if kind else None, value, line_of(element)
        )

    @staticmethod
    def resource(element: etree._Element) -> Resource:
        status = required_child(element, "status")
        return Resource(
            attribute(element, "name"),
            ResourceUse(attribute(status, "type")),
            _float(element, "quantity"),
            _float(status, "frequency"),
            _float(status, "duration"),
            line_of(element),
        )

    # ------------------------------------------------------------ the kinds

    def repeat(self) -> Repeat | None:
        element = self.section("repeat")
        return None if element is None else Repeat(float(attribute(element, "period")), line_of(element))

    def goal(self, tag: str) -> Condition | None:
        element = self.section(tag)
        return None if element is None else self.only_condition(element)

    def read(self) -> PLP:
        kind = PLP_CLASSES[self.document.kind]
        common = self.common()
        if kind is AchievePLP:
            return AchievePLP(
                **common,
                repeat=self.repeat(),
                achievement_goal=self.goal("achievement_goal"),
                success_termination_conditions=self.conditions(self.section("success_termination_condition")),
                success_probability=self.probability_table(self.section("success_probability")),
                runtime_given_success=self.runtime(self.section("runtime_given_success")),
                failure_modes=self.failure_modes(self.section("failure_modes")),
                general_failure_probability=self.probability_table(
                    self.section("general_failure_probability")
                ),
                failure_termination_conditions=self.conditions(self.section("failure_termination_condition")),
                runtime_given_failure=self.runtime(self.section("runtime_given_failure")),
            )
        if kind is ObservePLP:
            return self.observe(common)
        if kind is MaintainPLP:
            return self.maintain(common)
        goal = self.section("detection_goal")
        return DetectPLP(
            **common,
            detection_goal=self.goal("detection_goal"),
            result_parameter_name=goal.get("result_parameter_name") if goal is not None else None,
            success_prob_given_condition=self.probability_table(self.section("success_prob_given_condition")),
            failure_termination_conditions=self.conditions(self.section("failure_termination_condition")),
        )

    def observe(self, common: CommonSections) -> ObservePLP:
        by_condition = self.section("observation_goal_condition")
        by_parameter = self.section("observation_goal_parameter")
        goal: ConditionObservation | ParameterObservation | None = None
        if by_condition is not None:
            goal = ConditionObservation(
                self.only_condition(by_condition),
                attribute(by_condition, "result_parameter_name"),
                line_of(by_condition),
            )
        elif by_parameter is not None:
            goal = ParameterObservation(
                self.parameter_ref(required_child(by_parameter, "param")), line_of(by_parameter)
            )
        return ObservePLP(
            **common,
            repeat=self.repeat(),
            observation_goal=goal,
            failure_to_observe_probability=self.probability_table(
                self.section("failure_to_observe_probability")
            ),
            failure_termination_conditions=self.conditions(self.section("failure_termination_condition")),
            correct_condition_observation_probability=self.probability_table(
                self.section("correct_condition_observation_probability")
            ),
            correct_param_observation_probability=self.correct_parameter_observation(
                self.section("correct_param_observation_probability")
            ),
            runtime_given_success=self.runtime(self.section("runtime_given_success")),
            runtime_given_failure=self.runtime(self.section("runtime_given_failure")),
        )

    def correct_parameter_observation(
        self, element: etree._Element | None
    ) -> CorrectParameterObservation | None:
        if element is None:
            return None
        interval, level = child(element, "confidence_interval"), child(element, "confidence_level")
        bounds = children(interval)
        return CorrectParameterObservation(
            self.probability_table(child(element, "probability_given_observed_value")),
            ConfidenceInterval(
                float(attribute(bounds[0], "value")),
                _bool(bounds[0], "inclusive"),
                float(attribute(bounds[1], "value")),
                _bool(bounds[1], "inclusive"),
                line_of(interval),
            )
            if interval is not None
            else None,
            _float(level, "value") if level is not None else None,
            line_of(element),
        )

    def termination(self, element: etree._Element) -> Termination:
        if element.tag == "time_exception":
            return TimeException(self.expression(element), line_of(element))
        return self.condition(element)

    def maintain(self, common: CommonSections) -> MaintainPLP:
        maintained = self.section("maintained_condition")
        success = self.section("success_termination_condition")
        return MaintainPLP(
            **common,
            maintained_condition=self.only_condition(maintained) if maintained is not None else None,
            initially_true=child(maintained, "initially_true") is not None
            if maintained is not None
            else None,
            time_until_true=self.runtime(child(maintained, "time_until_true")),
            success_termination_condition=self.termination(children(success)[0])
            if success is not None
            else None,
            failure_termination_conditions=tuple(
                self.termination(c) for c in children(self.section("failure_termination_conditions"))
            ),
            success_probability=self.probability_table(self.section("success_probability")),
            runtime_given_success=self.runtime(self.section("runtime_given_success")),
            failure_modes=self.failure_modes(self.section("failure_modes")),
            general_failure_probability=self.probability_table(self.section("general_failure_probability")),
            runtime_given_failure=self.runtime(self.section("runtime_given_failure")),
        )


def read_plp(document: Document, sink: DiagnosticSink) -> PLP:
    """The model of a schema-valid PLP document; expression problems go to ``sink``."""
    return PLPReader(document, sink).read()
