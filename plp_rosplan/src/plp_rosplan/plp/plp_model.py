"""Typed model of the four PLP kinds (achieve, maintain, observe, detect) and the repeat wrapper.

Field names follow the XML element names of the PLP schemas (lists in the plural).  Every node is a
frozen dataclass; ``line`` is the 1-based source line of its element (0 when built in code) and
takes no part in equality.  A section that the file leaves out is an empty tuple or None: the original
schemas accept a PLP with no content at all, and so does this model.

Expressions are :mod:`plp_rosplan.plp.expressions` ASTs; conditions and effects are
:mod:`plp_rosplan.plp.conditions` ASTs.  The loader (:mod:`plp_rosplan.plp.library_loader`) builds these.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import ClassVar

from plp_rosplan.plp.conditions import Condition, Effect, ParameterRef, Range
from plp_rosplan.plp.expression_tree import Expr

# ---------------------------------------------------------------- declarations


class ParameterGroup(str, Enum):
    """Where a parameter is declared: ``execution_parameters`` (the module's command arguments),
    ``input_parameters`` (what it reads), ``output_parameters`` (what it publishes) or
    ``non_observable`` (world properties that shape probabilities but cannot be sensed)."""

    EXECUTION = "execution_parameters"
    INPUT = "input_parameters"
    OUTPUT = "output_parameters"
    NON_OBSERVABLE = "non_observable"


@dataclass(frozen=True)
class Parameter:
    """A declared parameter; ``fields`` index it (one value per index), ``type`` is our extension
    giving its PDDL object type."""

    name: str
    group: ParameterGroup
    fields: tuple[str, ...] = ()
    read_frequency: float | None = None
    error_param: str | None = None
    type: str | None = None
    line: int = field(default=0, compare=False)

    @property
    def ref(self) -> ParameterRef:
        return ParameterRef(self.name, self.fields, self.line)


class ValueType(str, Enum):
    """The ``type`` of a variable or constant."""

    BOOLEAN = "boolean"
    REAL = "real"
    INTEGER = "integer"
    STRING = "string"


@dataclass(frozen=True)
class Variable:
    """A value computed from parameters (by glue variable bindings at run time)."""

    name: str
    type: ValueType | None = None
    possible_ranges: tuple[Range, ...] = ()
    possible_values: tuple[Expr, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Constant:
    """A named constant; ``value`` is None when the file gives none (then it names an object)."""

    name: str
    type: ValueType | None = None
    value: Expr | None = None
    line: int = field(default=0, compare=False)


class ResourceUse(str, Enum):
    """How a resource is held: exclusively, or at some frequency."""

    EXCLUSIVE = "exclusive"
    FREQUENCY = "frequency"


@dataclass(frozen=True)
class Resource:
    """A required resource and how it is used (``status``)."""

    name: str
    status: ResourceUse
    quantity: float | None = None
    frequency: float | None = None
    duration: float | None = None
    line: int = field(default=0, compare=False)


class Concurrency(str, Enum):
    """Whether another module may run alongside (``parallel``) or not (``mutex``)."""

    PARALLEL = "parallel"
    MUTEX = "mutex"


@dataclass(frozen=True)
class ConcurrentModule:
    """Another module and whether it may run at the same time as this one."""

    name: str
    concurrency_type: Concurrency
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ProgressMeasure:
    """A condition that must hold, checked ``frequency`` times per second while the module runs."""

    condition: Condition
    frequency: float
    line: int = field(default=0, compare=False)


# ---------------------------------------------------------------- probabilities and runtimes


@dataclass(frozen=True)
class Probability:
    """A probability value (an expression; usually a number in [0, 1])."""

    value: Expr
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ConditionalProbability:
    """P(outcome | condition)."""

    condition: Condition
    probability: Probability
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ProbabilityTable:
    """One outcome's probability: unconditional, or a list of P(outcome | condition_i), or empty."""

    unconditional: Probability | None = None
    conditional: tuple[ConditionalProbability, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class FailureMode:
    """A way to fail: recognised by ``condition`` (or only described), with its probability."""

    condition: Condition | None
    description: str | None
    probability: ProbabilityTable
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Uniform:
    """Uniform distribution between two bounds (expressions)."""

    lower_bound: Expr
    upper_bound: Expr
    line: int = field(default=0, compare=False)

    family: ClassVar[str] = "uniform"
    parameter_names: ClassVar[tuple[str, ...]] = ("lower_bound", "upper_bound")

    @property
    def parameters(self) -> tuple[Expr, ...]:
        return (self.lower_bound, self.upper_bound)

    @staticmethod
    def impossible(values: tuple[float, ...]) -> str | None:
        """Why these parameter values make no distribution (None when they do)."""
        return None if values[1] > values[0] else "the upper bound must be greater than the lower bound"

    @staticmethod
    def mean_of(values: tuple[float, ...]) -> float:
        # Written as scipy computes it (standard mean * scale + loc), so both give the same float.
        return float(0.5 * (values[1] - values[0]) + values[0])


@dataclass(frozen=True)
class Normal:
    """Normal distribution given by its mean and its *variance* (not the standard deviation)."""

    mean: Expr
    variance: Expr
    line: int = field(default=0, compare=False)

    family: ClassVar[str] = "normal"
    parameter_names: ClassVar[tuple[str, ...]] = ("mean", "variance")

    @property
    def parameters(self) -> tuple[Expr, ...]:
        return (self.mean, self.variance)

    @staticmethod
    def impossible(values: tuple[float, ...]) -> str | None:
        return None if values[1] > 0 else "the variance must be positive"

    @staticmethod
    def mean_of(values: tuple[float, ...]) -> float:
        return float(0.0 + values[0])  # as scipy: a mean of -0.0 comes out as 0.0


@dataclass(frozen=True)
class Gamma:
    """Gamma(k, theta).  The second parameter is spelled ``alpha-shape`` in the Achieve schema and
    ``Θ-scale`` in the others; the original loader reads both as the same parameter, so do we."""

    shape: Expr
    scale: Expr
    line: int = field(default=0, compare=False)

    family: ClassVar[str] = "gamma"
    parameter_names: ClassVar[tuple[str, ...]] = ("shape", "scale")

    @property
    def parameters(self) -> tuple[Expr, ...]:
        return (self.shape, self.scale)

    @staticmethod
    def impossible(values: tuple[float, ...]) -> str | None:
        return None if values[0] > 0 and values[1] > 0 else "shape and scale must be positive"

    @staticmethod
    def mean_of(values: tuple[float, ...]) -> float:
        return float(values[0] * values[1])


@dataclass(frozen=True)
class Exponential:
    """Exponential distribution by rate (``lambda-rate`` or ``λ-rate``)."""

    rate: Expr
    line: int = field(default=0, compare=False)

    family: ClassVar[str] = "exponential"
    parameter_names: ClassVar[tuple[str, ...]] = ("rate",)

    @property
    def parameters(self) -> tuple[Expr, ...]:
        return (self.rate,)

    @staticmethod
    def impossible(values: tuple[float, ...]) -> str | None:
        return None if values[0] > 0 else "the rate must be positive"

    @staticmethod
    def mean_of(values: tuple[float, ...]) -> float:
        return float(1.0 * (1.0 / values[0]))


@dataclass(frozen=True)
class OtherDistribution:
    """A distribution known only by its description."""

    description: str | None
    line: int = field(default=0, compare=False)

    @property
    def unusable(self) -> str:
        """Why the distribution cannot be computed with, for messages."""
        where = f"line {self.line}: " if self.line else ""
        return f"{where}other_dist ({self.description or 'no description'}) has no numbers to compute with"


NumericDistribution = Uniform | Normal | Gamma | Exponential
"""The distributions with parameters to compute with (``other_dist`` has none)."""

NUMERIC_DISTRIBUTIONS: tuple[type[NumericDistribution], ...] = (Uniform, Normal, Gamma, Exponential)

Distribution = Uniform | Normal | Gamma | Exponential | OtherDistribution


@dataclass(frozen=True)
class ConditionalDistribution:
    """The runtime distribution when ``condition`` holds."""

    condition: Condition
    distribution: Distribution
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class RuntimeTable:
    """A runtime: one distribution, a list of distributions given conditions, or empty."""

    unconditional: Distribution | None = None
    conditional: tuple[ConditionalDistribution, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class TimeException:
    """A Maintain termination after a time (``time_exception/@value``, an expression)."""

    value: Expr
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Repeat:
    """Our extension: the module keeps running and updating its outputs, once every ``period``
    seconds (a path planner that replans as maps arrive), until it is stopped."""

    period: float
    line: int = field(default=0, compare=False)


# ---------------------------------------------------------------- the PLP kinds


class PLPKind(str, Enum):
    """The four kinds of PLP."""

    ACHIEVE = "achieve"
    MAINTAIN = "maintain"
    OBSERVE = "observe"
    DETECT = "detect"


@dataclass(frozen=True, kw_only=True)
class PLP:
    """What the four kinds share: the root attributes and the nine common sections."""

    kind: ClassVar[PLPKind]
    name: str
    version: float | None = None
    glue_file_location: str | None = None
    source: Path | None = field(default=None, compare=False)
    line: int = field(default=0, compare=False)
    execution_parameters: tuple[Parameter, ...] = ()
    input_parameters: tuple[Parameter, ...] = ()
    output_parameters: tuple[Parameter, ...] = ()
    non_observable: tuple[Parameter, ...] = ()
    variables: tuple[Variable, ...] = ()
    constants: tuple[Constant, ...] = ()
    required_resources: tuple[Resource, ...] = ()
    preconditions: tuple[Condition, ...] = ()
    concurrency_conditions: tuple[Condition, ...] = ()
    concurrent_modules: tuple[ConcurrentModule, ...] = ()
    complete_mutex: bool = False
    side_effects: tuple[Effect, ...] = ()
    progress_measures: tuple[ProgressMeasure, ...] = ()

    @property
    def parameters(self) -> tuple[Parameter, ...]:
        """All parameters, execution first, then input, output and non-observable."""
        return (
            self.execution_parameters + self.input_parameters + self.output_parameters + self.non_observable
        )

    def parameter(self, name: str) -> Parameter | None:
        return next((p for p in self.parameters if p.name == name), None)

    def variable(self, name: str) -> Variable | None:
        return next((v for v in self.variables if v.name == name), None)

    def constant(self, name: str) -> Constant | None:
        return next((c for c in self.constants if c.name == name), None)

    @property
    def declarations(self) -> tuple[Parameter | Variable | Constant, ...]:
        """Every parameter, variable and constant, in that order."""
        return (*self.parameters, *self.variables, *self.constants)

    @property
    def declared_names(self) -> frozenset[str]:
        """Every parameter, variable and constant name."""
        return frozenset(d.name for d in self.declarations)


@dataclass(frozen=True, kw_only=True)
class AchievePLP(PLP):
    """A module that makes ``achievement_goal`` true."""

    kind: ClassVar[PLPKind] = PLPKind.ACHIEVE
    repeat: Repeat | None = None
    achievement_goal: Condition | None = None
    success_termination_conditions: tuple[Condition, ...] = ()
    success_probability: ProbabilityTable | None = None
    runtime_given_success: RuntimeTable | None = None
    failure_modes: tuple[FailureMode, ...] = ()
    general_failure_probability: ProbabilityTable | None = None
    failure_termination_conditions: tuple[Condition, ...] = ()
    runtime_given_failure: RuntimeTable | None = None


@dataclass(frozen=True)
class ConditionObservation:
    """Observe whether ``condition`` holds; the answer is published in ``result_parameter_name``."""

    condition: Condition
    result_parameter_name: str
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ParameterObservation:
    """Observe the value of a parameter."""

    parameter: ParameterRef
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ConfidenceInterval:
    """The interval around the true value an observation falls in."""

    lower_bound: float
    lower_inclusive: bool
    upper_bound: float
    upper_inclusive: bool
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class CorrectParameterObservation:
    """How right an observed value is: a probability table, or a confidence interval and level."""

    probability_given_observed_value: ProbabilityTable | None = None
    confidence_interval: ConfidenceInterval | None = None
    confidence_level: float | None = None
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, kw_only=True)
class ObservePLP(PLP):
    """A module that observes a condition or a parameter value."""

    kind: ClassVar[PLPKind] = PLPKind.OBSERVE
    repeat: Repeat | None = None
    observation_goal: ConditionObservation | ParameterObservation | None = None
    failure_to_observe_probability: ProbabilityTable | None = None
    failure_termination_conditions: tuple[Condition, ...] = ()
    correct_condition_observation_probability: ProbabilityTable | None = None
    correct_param_observation_probability: CorrectParameterObservation | None = None
    runtime_given_success: RuntimeTable | None = None
    runtime_given_failure: RuntimeTable | None = None


Termination = Condition | TimeException


@dataclass(frozen=True, kw_only=True)
class MaintainPLP(PLP):
    """A module that keeps ``maintained_condition`` true; ``initially_true`` is None when the file
    gives no maintained condition."""

    kind: ClassVar[PLPKind] = PLPKind.MAINTAIN
    maintained_condition: Condition | None = None
    initially_true: bool | None = None
    time_until_true: RuntimeTable | None = None
    success_termination_condition: Termination | None = None
    failure_termination_conditions: tuple[Termination, ...] = ()
    success_probability: ProbabilityTable | None = None
    runtime_given_success: RuntimeTable | None = None
    failure_modes: tuple[FailureMode, ...] = ()
    general_failure_probability: ProbabilityTable | None = None
    runtime_given_failure: RuntimeTable | None = None


@dataclass(frozen=True, kw_only=True)
class DetectPLP(PLP):
    """A module that waits until it detects ``detection_goal`` (it senses; it does not cause it)."""

    kind: ClassVar[PLPKind] = PLPKind.DETECT
    detection_goal: Condition | None = None
    result_parameter_name: str | None = None
    success_prob_given_condition: ProbabilityTable | None = None
    failure_termination_conditions: tuple[Condition, ...] = ()


AnyPLP = AchievePLP | ObservePLP | MaintainPLP | DetectPLP

PLP_CLASSES: dict[str, type[PLP]] = {
    "achieve_plp": AchievePLP,
    "observe_plp": ObservePLP,
    "maintain_plp": MaintainPLP,
    "detect_plp": DetectPLP,
}
"""Root element name -> model class."""
