"""Runtime distributions of PLPs as numbers: mean, quantiles, cdf, pdf, fitting, for every kind.

This is the one place in the code base that turns a PLP distribution into scipy.stats: the monitor's
estimates and warnings, the calibration and the dispatcher's timeouts all use it.  Parameters are the
PLP's own: uniform (lower, upper bound), normal (mean, **variance**), gamma (shape k, scale theta) and
exponential (rate lambda); scipy wants a standard deviation and a scale of 1/rate, converted here.

When a conditional runtime table leaves several rows possible (a condition that cannot be decided),
the runtime is the equal-weight :class:`Mixture` of those rows' distributions.

The closed-form means and the limits of each family's parameters are the PLP model's own
(:data:`plp_rosplan.plp.plp_model.NUMERIC_DISTRIBUTIONS`), so the compiler, which only needs means,
computes them without this module.  numpy and scipy are imported by the methods that need them:
a dispatcher imports this module at start-up, and loading scipy would cost it a second or more
before it is ready (the first quantile of a run loads it, and the run's clock starts after that).
A uniform distribution's quantile and cdf need no scipy at all.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from plp_rosplan.plp.evaluation import Environment, EvaluationError, evaluate
from plp_rosplan.plp.expression_tree import Expr
from plp_rosplan.plp.plp_model import NUMERIC_DISTRIBUTIONS, Distribution, OtherDistribution

if TYPE_CHECKING:
    import numpy as np

FAMILIES = {d.family: d for d in NUMERIC_DISTRIBUTIONS}
KINDS = tuple(FAMILIES)
PARAMETER_NAMES = {kind: d.parameter_names for kind, d in FAMILIES.items()}
XML_ELEMENTS = {"uniform": "uniform", "normal": "normal", "gamma": "gamma", "exponential": "exp"}
"""The element of each kind inside a PLP ``<distribution>``."""


class DistributionError(ValueError):
    """A distribution that cannot be made numeric (unknown kind, bad or unevaluable parameters)."""


@dataclass(frozen=True)
class RuntimeDistribution:
    """One concrete distribution; ``parameters`` in the order of :data:`PARAMETER_NAMES`."""

    kind: str
    parameters: tuple[float, ...]

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise DistributionError(f"unknown distribution kind '{self.kind}'; use one of {', '.join(KINDS)}")
        names = PARAMETER_NAMES[self.kind]
        if len(self.parameters) != len(names):
            raise DistributionError(
                f"{self.kind} takes {len(names)} parameter(s) "
                f"({', '.join(names)}), got {len(self.parameters)}"
            )
        if not all(math.isfinite(p) for p in self.parameters):
            raise DistributionError(f"{self.describe()}: parameters must be finite numbers")
        problem = self._invalid()
        if problem:
            raise DistributionError(f"{self.describe()}: {problem}")

    def _invalid(self) -> str | None:
        return FAMILIES[self.kind].impossible(self.parameters)

    def _family(self) -> tuple[Any, dict[str, float]]:
        # scipy's generic distribution and its arguments: freezing one costs milliseconds (it
        # builds its docstring), too much for a monitor that makes one per run.
        from scipy import stats

        p = self.parameters
        if self.kind == "uniform":
            return stats.uniform, {"loc": p[0], "scale": p[1] - p[0]}
        if self.kind == "normal":
            return stats.norm, {"loc": p[0], "scale": math.sqrt(p[1])}
        if self.kind == "gamma":
            return stats.gamma, {"a": p[0], "scale": p[1]}
        return stats.expon, {"scale": 1.0 / p[0]}

    @property
    def scipy(self) -> Any:
        """The frozen scipy.stats distribution."""
        family, arguments = self._family()
        return family(**arguments)

    def mean(self) -> float:
        return FAMILIES[self.kind].mean_of(self.parameters)

    def quantile(self, level: float) -> float:
        if self.kind == "uniform":
            return _uniform_quantile(self.parameters, level)
        family, arguments = self._family()
        return float(family.ppf(level, **arguments))

    def cdf(self, value: float) -> float:
        if self.kind == "uniform":
            return _uniform_cdf(self.parameters, value)
        family, arguments = self._family()
        return float(family.cdf(value, **arguments))

    def pdf(self, values: np.ndarray) -> np.ndarray:
        family, arguments = self._family()
        return family.pdf(values, **arguments)

    def describe(self) -> str:
        return f"{self.kind}({', '.join(f'{p:g}' for p in self.parameters)})"

    def to_json(self) -> dict[str, Any]:
        return {"kind": self.kind, "parameters": list(self.parameters)}

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> RuntimeDistribution:
        try:
            return cls(str(data["kind"]), tuple(float(p) for p in data["parameters"]))
        except (KeyError, TypeError, ValueError) as error:
            if isinstance(error, DistributionError):
                raise
            raise DistributionError(
                f"not a distribution record: {dict(data)!r} (needs 'kind' and a list 'parameters')"
            ) from None


# A uniform distribution's quantile and cdf are arithmetic, written as scipy computes them (on the
# standard distribution, then scaled; NaN outside its domain) so that both give the same float:
# the first run of a dispatcher or a monitor would otherwise wait for scipy to load, a second or
# more of CPU, for a timeout or a warning time.


def _uniform_quantile(parameters: tuple[float, ...], level: float) -> float:
    loc, scale = parameters[0], parameters[1] - parameters[0]
    if not (scale > 0 and 0.0 <= level <= 1.0):
        return math.nan
    return float(level * scale + loc)


def _uniform_cdf(parameters: tuple[float, ...], value: float) -> float:
    loc, scale = parameters[0], parameters[1] - parameters[0]
    if not scale > 0:
        return math.nan
    standard = (value - loc) / scale
    if math.isnan(standard):
        return math.nan
    if standard >= 1.0:
        return 1.0
    return float(standard) if standard > 0.0 else 0.0


@dataclass(frozen=True)
class Mixture:
    """Equal-weight mixture of the distributions that may apply; a single one is just that one."""

    components: tuple[RuntimeDistribution, ...]

    def __post_init__(self) -> None:
        if not self.components:
            raise DistributionError("a mixture needs at least one distribution")

    def mean(self) -> float:
        import numpy as np

        return float(np.mean([c.mean() for c in self.components]))

    def cdf(self, value: float) -> float:
        import numpy as np

        return float(np.mean([c.cdf(value) for c in self.components]))

    def pdf(self, values: np.ndarray) -> np.ndarray:
        import numpy as np

        return np.mean([c.pdf(values) for c in self.components], axis=0)

    def quantile(self, level: float) -> float:
        if len(self.components) == 1:
            return self.components[0].quantile(level)
        # The mixture's quantile lies between its components' quantiles at the same level.
        low = min(c.quantile(level) for c in self.components)
        high = max(c.quantile(level) for c in self.components)
        if high - low < 1e-12 or not 0.0 < level < 1.0:
            return low if level <= 0.0 else high
        from scipy import optimize

        return float(optimize.brentq(lambda t: self.cdf(t) - level, low, high, xtol=1e-9))

    def describe(self) -> str:
        if len(self.components) == 1:
            return self.components[0].describe()
        return "mixture of " + ", ".join(c.describe() for c in self.components)

    def to_json(self) -> list[dict[str, Any]]:
        return [c.to_json() for c in self.components]

    @classmethod
    def from_json(cls, data: Sequence[Mapping[str, Any]]) -> Mixture:
        if not isinstance(data, Sequence) or isinstance(data, (str, bytes)):
            raise DistributionError(f"a runtime must be a list of distributions, got {data!r}")
        return cls(tuple(RuntimeDistribution.from_json(d) for d in data))


def _number(expr: Any, what: str, env: Environment) -> float:
    try:
        value = evaluate(expr, env)
    except EvaluationError as error:
        raise DistributionError(f"{what}: {error}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DistributionError(f"{what} is not a number ({value!r})")
    return float(value)


def parameter_expressions(distribution: Distribution) -> tuple[str, tuple[Expr, ...]]:
    """The kind of a PLP distribution and its parameter expressions, in :data:`PARAMETER_NAMES`
    order; :class:`DistributionError` for ``other_dist``, which has no numbers."""
    if isinstance(distribution, OtherDistribution):
        raise DistributionError(distribution.unusable)
    return distribution.family, distribution.parameters


def concrete(distribution: Distribution, env: Environment) -> RuntimeDistribution:
    """The PLP distribution with its parameter expressions evaluated in ``env``."""
    kind, exprs = parameter_expressions(distribution)
    where = f"line {distribution.line}" if distribution.line else "distribution"
    names = PARAMETER_NAMES[kind]
    values = tuple(_number(e, f"{where}: {kind} {n}", env) for e, n in zip(exprs, names))
    try:
        return RuntimeDistribution(kind, values)
    except DistributionError as error:
        raise DistributionError(f"{where}: {error}") from None


def fit(kind: str, samples: Iterable[float]) -> RuntimeDistribution:
    """The maximum-likelihood distribution of ``kind`` for the samples (uniform: their min and max;
    normal: mean and unbiased variance; gamma: shape and scale with location 0; exponential: 1/mean)."""
    import numpy as np
    from scipy import stats

    data = np.asarray(list(samples), dtype=float)
    if data.size < 2:
        raise DistributionError(f"fitting a {kind} distribution needs at least 2 samples")
    if kind == "uniform":
        return RuntimeDistribution(kind, (float(data.min()), float(data.max())))
    if kind == "normal":
        return RuntimeDistribution(kind, (float(data.mean()), float(data.var(ddof=1))))
    if kind in ("gamma", "exponential") and data.min() <= 0:
        raise DistributionError(f"a {kind} distribution needs positive samples")
    if kind == "gamma":
        shape, _, scale = stats.gamma.fit(data, floc=0)
        return RuntimeDistribution(kind, (float(shape), float(scale)))
    if kind == "exponential":
        return RuntimeDistribution(kind, (1.0 / float(data.mean()),))
    raise DistributionError(f"unknown distribution kind '{kind}'; use one of {', '.join(KINDS)}")
