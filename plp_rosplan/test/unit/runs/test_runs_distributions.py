"""Distribution math: every kind against its closed forms, parameters from expressions, mixtures,
fitting, and the errors for impossible parameters."""

import math
import subprocess
import sys

import numpy as np
import pytest

from plp_rosplan.plp.evaluation import Environment
from plp_rosplan.plp.expressions import parse_expression
from plp_rosplan.plp.plp_model import Exponential, Gamma, Normal, OtherDistribution, Uniform
from plp_rosplan.runs.distributions import (
    DistributionError,
    Mixture,
    RuntimeDistribution,
    concrete,
    fit,
    parameter_expressions,
)


def test_uniform_mean_quantiles_and_cdf():
    d = RuntimeDistribution("uniform", (2.0, 5.0))
    assert d.mean() == pytest.approx(3.5)
    assert d.quantile(0.9) == pytest.approx(4.7)
    assert d.cdf(2.75) == pytest.approx(0.25)


def test_normal_takes_a_variance_not_a_standard_deviation():
    d = RuntimeDistribution("normal", (8.0, 5.0))
    assert d.mean() == pytest.approx(8.0)
    assert d.quantile(0.975) == pytest.approx(8.0 + 1.959964 * math.sqrt(5.0), rel=1e-6)
    assert d.scipy.var() == pytest.approx(5.0)


def test_gamma_is_shape_and_scale():
    d = RuntimeDistribution("gamma", (4.0, 0.5))
    assert d.mean() == pytest.approx(2.0)
    assert d.scipy.var() == pytest.approx(1.0)
    assert d.cdf(d.quantile(0.3)) == pytest.approx(0.3)


def test_exponential_is_a_rate():
    d = RuntimeDistribution("exponential", (2.0,))
    assert d.mean() == pytest.approx(0.5)
    assert d.quantile(0.5) == pytest.approx(math.log(2) / 2)


@pytest.mark.parametrize(
    "kind, parameters, message",
    [
        ("uniform", (5.0, 2.0), "upper bound must be greater"),
        ("normal", (1.0, 0.0), "variance must be positive"),
        ("gamma", (0.0, 1.0), "shape and scale must be positive"),
        ("exponential", (-1.0,), "rate must be positive"),
        ("normal", (1.0,), "normal takes 2 parameter(s)"),
        ("beta", (1.0, 1.0), "unknown distribution kind 'beta'"),
        ("uniform", (0.0, math.inf), "must be finite"),
    ],
)
def test_impossible_parameters_are_refused_with_the_reason(kind, parameters, message):
    with pytest.raises(DistributionError, match=message.replace("(", r"\(").replace(")", r"\)")):
        RuntimeDistribution(kind, parameters)


def test_parameters_are_expressions_evaluated_in_the_run_environment():
    plp_uniform = Uniform(
        parse_expression("distance / speed"), parse_expression("(distance + 1) / speed"), line=12
    )
    d = concrete(plp_uniform, Environment({"distance": 4.0, "speed": 2.0}))
    assert d == RuntimeDistribution("uniform", (2.0, 2.5))


def test_an_unevaluable_parameter_names_the_line_and_the_name():
    with pytest.raises(DistributionError, match=r"line 7: normal mean: 'distance' has no value"):
        concrete(Normal(parse_expression("distance"), parse_expression("1"), line=7), Environment())


def test_other_dist_has_no_numbers():
    with pytest.raises(DistributionError, match="other_dist \\(bimodal\\) has no numbers"):
        concrete(OtherDistribution("bimodal", line=3), Environment())


def test_parameter_expressions_follow_the_parameter_names():
    kind, exprs = parameter_expressions(Gamma(parse_expression("4"), parse_expression("0.5")))
    assert kind == "gamma" and [e.value for e in exprs] == [4, 0.5]
    assert parameter_expressions(Exponential(parse_expression("3")))[0] == "exponential"


def test_a_mixture_averages_its_components():
    mixture = Mixture(
        (RuntimeDistribution("uniform", (0.0, 1.0)), RuntimeDistribution("uniform", (1.0, 2.0)))
    )
    assert mixture.mean() == pytest.approx(1.0)
    assert mixture.cdf(0.5) == pytest.approx(0.25)
    assert mixture.quantile(0.25) == pytest.approx(0.5, abs=1e-6)
    assert mixture.quantile(0.75) == pytest.approx(1.5, abs=1e-6)
    assert mixture.describe() == "mixture of uniform(0, 1), uniform(1, 2)"


def test_distributions_round_trip_through_json():
    mixture = Mixture((RuntimeDistribution("gamma", (4.0, 0.5)),))
    assert Mixture.from_json(mixture.to_json()) == mixture
    with pytest.raises(DistributionError, match="needs 'kind' and a list 'parameters'"):
        RuntimeDistribution.from_json({"kind": "normal"})


@pytest.mark.parametrize(
    "kind, truth",
    [("uniform", (2.0, 6.0)), ("normal", (5.0, 4.0)), ("gamma", (3.0, 2.0)), ("exponential", (0.25,))],
)
def test_fitting_recovers_the_parameters_of_seeded_samples(kind, truth):
    samples = RuntimeDistribution(kind, truth).scipy.rvs(size=4000, random_state=np.random.default_rng(3))
    fitted = fit(kind, samples)
    assert fitted.kind == kind
    assert fitted.parameters == pytest.approx(truth, rel=0.08)


def test_fitting_needs_samples_it_can_use():
    with pytest.raises(DistributionError, match="at least 2 samples"):
        fit("normal", [1.0])
    with pytest.raises(DistributionError, match="positive samples"):
        fit("gamma", [0.0, 1.0, 2.0])


@pytest.mark.parametrize(
    "kind, parameters",
    [
        ("uniform", (1.0, 3.0)),
        ("uniform", (0.1, 0.7)),
        ("uniform", (-2.5, 1e9)),
        ("uniform", (3, 8)),
        ("normal", (8.0, 5.0)),
        ("normal", (-0.0, 1.0)),
        ("normal", (1e-7, 1e-9)),
        ("gamma", (4.0, 0.5)),
        ("gamma", (0.3, 7.1)),
        ("gamma", (3, 2)),
        ("exponential", (2.0,)),
        ("exponential", (0.3,)),
        ("exponential", (7,)),
    ],
)
def test_mean_without_scipy_is_exactly_scipys(kind, parameters):
    d = RuntimeDistribution(kind, parameters)
    mean, by_scipy = d.mean(), float(d.scipy.mean())
    assert type(mean) is float
    assert (mean, math.copysign(1.0, mean)) == (by_scipy, math.copysign(1.0, by_scipy))


_UNIFORMS = [(2.0, 5.0), (0.1, 0.7), (-2.5, 1e9), (3, 8), (-0.0, 1e-300), (-1e308, 1e308)]
_LEVELS = [0.0, 1e-300, 0.1, 0.5, 0.9, 0.95, 0.99, 1.0 - 1e-16, 1.0, -0.1, 1.5, math.nan]


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or (a, math.copysign(1.0, a)) == (b, math.copysign(1.0, b))


@pytest.mark.parametrize("parameters", _UNIFORMS)
def test_uniform_quantile_and_cdf_without_scipy_are_exactly_scipys(parameters):
    d = RuntimeDistribution("uniform", parameters)
    frozen = d.scipy
    # scipy's own arithmetic overflows on the widest ranges (its answer is still the reference)
    with np.errstate(all="ignore"):
        for level in _LEVELS:
            assert _same(d.quantile(level), float(frozen.ppf(level))), level
        values = [parameters[0], parameters[1], -math.inf, math.inf, math.nan, 0.0, -0.0, 2.75, 4.999, 1e9]
        values += [parameters[0] + (parameters[1] - parameters[0]) * f for f in (0.3, 0.7, 0.999)]
        for value in values:
            assert _same(d.cdf(value), float(frozen.cdf(value))), value


def test_a_uniform_runtime_is_computed_without_loading_scipy():
    code = (
        "import sys\n"
        "from plp_rosplan.runs.distributions import Mixture, RuntimeDistribution\n"
        "d = Mixture((RuntimeDistribution('uniform', (2.0, 7.0)),))\n"
        "print(d.quantile(0.99), d.cdf(3.0), 'scipy' in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["6.95", "0.2", "False"]
