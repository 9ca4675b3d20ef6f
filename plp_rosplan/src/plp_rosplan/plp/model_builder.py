"""Builds the PLP model from a schema-valid XML document (one function per element kind).

The schema has already checked the structure, so this module only converts; what it can still find
wrong (an expression that does not parse, an operator with no type) goes into the diagnostic sink.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from pathlib import Path
from typing import TypedDict, TypeVar, cast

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
from plp_rosplan.plp.diagnostics import Diagnostic, DiagnosticSink, Severity
from plp_rosplan.plp.expression_tree import Comparison, Expr, ParseError, Unparsed, bare_words_as_strings
from plp_rosplan.plp.expressions import parse_expression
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

# What an element was built into, by what was built, the element's XML and the source line of each
# of its elements, the declared names and the names bound around it: its value and the diagnostics
# building it reported.  The sections of a library's PLPs and its glue files repeat (copied from one
# module to the next, or read again by the dispatchers of one process), and the nodes are immutable.
_BuiltKey = tuple[Hashable, bytes, tuple[object, ...], frozenset[str] | None, frozenset[str]]
_built: dict[_BuiltKey, tuple[object, tuple[tuple[int, Severity, str], ...]]] = {}
# Few enough that a long-running node reading new files does not grow without bound.
_BUILT_KEPT = 8_192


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

    def built(self, what: Hashable, element: etree._Element, build: Callable[[etree._Element], T]) -> T:
        """``build(element)``, or what it gave for an element of the same XML at the same lines, with
        the same names in scope (``what`` names the build); its diagnostics are reported again."""
        lines = tuple(e.sourceline for e in element.iter())
        key = (what, etree.tostring(element, with_tail=False), lines, self.declared, self.bound)
        found = _built.get(key)
        diagnostics = self.sink.diagnostics
        if found is not None:
            value, reported = found
            file = self.sink.file
            diagnostics += [Diagnostic(file, line, severity, message) for line, severity, message in reported]
            return cast(T, value)
        first = len(diagnostics)
        made = build(element)
        if len(_built) >= _BUILT_KEPT:
            _built.clear()
        _built[key] = (made, tuple((d.line, d.severity, d.message) for d in diagnostics[first:]))
        return made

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

    def from_section(self, tag: str, build: Callable[[etree._Element | None], T]) -> T:
        """``build`` of the section ``tag`` (None when the PLP has none); one build per tag and kind."""
        element = self.sections.get(tag)
        if element is None:
            return build(None)
        return self.built((self.document.kind, tag), element, build)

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
        groups = self.from_section("parameters", self.parameter_groups)
        modules, complete_mutex = self.from_section("concurrent_modules", self.concurrent_modules)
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
            "variables": self.from_section(
                "variables", lambda e: tuple(self.variable(v) for v in children(e, "var"))
            ),
            "constants": self.from_section(
                "constants", lambda e: tuple(self.constant(c) for c in children(e, "constant"))
            ),
            "required_resources": self.from_section(
                "required_resources", lambda e: tuple(self.resource(r) for r in children(e, "resource"))
            ),
            "preconditions": self.from_section("preconditions", self.conditions),
            "concurrency_conditions": self.from_section("concurrency_conditions", self.conditions),
            "concurrent_modules": modules,
            "complete_mutex": complete_mutex,
            "side_effects": self.from_section(
                "side_effects", lambda e: tuple(self.effect(c) for c in children(e))
            ),
            "progress_measures": self.from_section(
                "progress_measures",
                lambda e: tuple(
                    ProgressMeasure(self.only_condition(m), float(attribute(m, "frequency")), line_of(m))
                    for m in children(e, "progress_measure")
                ),
            ),
        }

    def parameter_groups(self, element: etree._Element | None) -> dict[ParameterGroup, tuple[Parameter, ...]]:
        return {group: self.parameters(child(element, group.value), group) for group in ParameterGroup}

    @staticmethod
    def concurrent_modules(element: etree._Element | None) -> tuple[tuple[ConcurrentModule, ...], bool]:
        modules = tuple(
            ConcurrentModule(attribute(m, "name"), Concurrency(attribute(m, "concurrency_type")), line_of(m))
            for m in children(element, "module")
        )
        return modules, child(element, "complete_mutex") is not None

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
        return self.from_section(tag, lambda e: None if e is None else self.only_condition(e))

    def table(self, tag: str) -> ProbabilityTable | None:
        return self.from_section(tag, self.probability_table)

    def runtime_of(self, tag: str) -> RuntimeTable | None:
        return self.from_section(tag, self.runtime)

    def conditions_of(self, tag: str) -> tuple[Condition, ...]:
        return self.from_section(tag, self.conditions)

    def read(self) -> PLP:
        kind = PLP_CLASSES[self.document.kind]
        common = self.common()
        if kind is AchievePLP:
            return AchievePLP(
                **common,
                repeat=self.repeat(),
                achievement_goal=self.goal("achievement_goal"),
                success_termination_conditions=self.conditions_of("success_termination_condition"),
                success_probability=self.table("success_probability"),
                runtime_given_success=self.runtime_of("runtime_given_success"),
                failure_modes=self.from_section("failure_modes", self.failure_modes),
                general_failure_probability=self.table("general_failure_probability"),
                failure_termination_conditions=self.conditions_of("failure_termination_condition"),
                runtime_given_failure=self.runtime_of("runtime_given_failure"),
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
            success_prob_given_condition=self.table("success_prob_given_condition"),
            failure_termination_conditions=self.conditions_of("failure_termination_condition"),
        )

    def observe(self, common: CommonSections) -> ObservePLP:
        goal: ConditionObservation | ParameterObservation | None = self.from_section(
            "observation_goal_condition", self.condition_observation
        )
        if goal is None:
            goal = self.from_section("observation_goal_parameter", self.parameter_observation)
        return ObservePLP(
            **common,
            repeat=self.repeat(),
            observation_goal=goal,
            failure_to_observe_probability=self.table("failure_to_observe_probability"),
            failure_termination_conditions=self.conditions_of("failure_termination_condition"),
            correct_condition_observation_probability=self.table("correct_condition_observation_probability"),
            correct_param_observation_probability=self.from_section(
                "correct_param_observation_probability", self.correct_parameter_observation
            ),
            runtime_given_success=self.runtime_of("runtime_given_success"),
            runtime_given_failure=self.runtime_of("runtime_given_failure"),
        )

    def condition_observation(self, element: etree._Element | None) -> ConditionObservation | None:
        if element is None:
            return None
        return ConditionObservation(
            self.only_condition(element), attribute(element, "result_parameter_name"), line_of(element)
        )

    def parameter_observation(self, element: etree._Element | None) -> ParameterObservation | None:
        if element is None:
            return None
        return ParameterObservation(self.parameter_ref(required_child(element, "param")), line_of(element))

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

    def maintained(
        self, element: etree._Element | None
    ) -> tuple[Condition | None, bool | None, RuntimeTable | None]:
        if element is None:
            return None, None, self.runtime(None)
        return (
            self.only_condition(element),
            child(element, "initially_true") is not None,
            self.runtime(child(element, "time_until_true")),
        )

    def maintain(self, common: CommonSections) -> MaintainPLP:
        maintained_condition, initially_true, time_until_true = self.from_section(
            "maintained_condition", self.maintained
        )
        return MaintainPLP(
            **common,
            maintained_condition=maintained_condition,
            initially_true=initially_true,
            time_until_true=time_until_true,
            success_termination_condition=self.from_section(
                "success_termination_condition",
                lambda e: self.termination(children(e)[0]) if e is not None else None,
            ),
            failure_termination_conditions=self.from_section(
                "failure_termination_conditions", lambda e: tuple(self.termination(c) for c in children(e))
            ),
            success_probability=self.table("success_probability"),
            runtime_given_success=self.runtime_of("runtime_given_success"),
            failure_modes=self.from_section("failure_modes", self.failure_modes),
            general_failure_probability=self.table("general_failure_probability"),
            runtime_given_failure=self.runtime_of("runtime_given_failure"),
        )


def read_plp(document: Document, sink: DiagnosticSink) -> PLP:
    """The model of a schema-valid PLP document; expression problems go to ``sink``."""
    return PLPReader(document, sink).read()
