"""The PLP's estimate for one run: conditional tables read row by row, unknown conditions kept as a
range, complements for observe PLPs and general failure, runtimes and their quantiles."""

import pytest

from plp_rosplan.plp.library_loader import load_plp
from plp_rosplan.runs.distributions import RuntimeDistribution
from plp_rosplan.runs.run_estimate import RunEstimate, estimate_run, failure_mode_names, unknown_conditions
from plp_rosplan.runs.truth import NoFacts
from plp_rosplan.runs.values import ParameterValues

ROAD = """<?xml version="1.0" encoding="utf-8"?>
<plps:achieve_plp name="road" xmlns:plps="PLP-schemas">
  <parameters>
    <input_parameters><param name="surface" /></input_parameters>
    <non_observable><param name="wind" /></non_observable>
  </parameters>
  <success_probability>
    <conditional_probability>
      <formula_condition key_description="dry">
        <expression value="surface" /><operator type="=" /><expression value="'dry'" />
      </formula_condition>
      <probability value="0.9" />
    </conditional_probability>
    <conditional_probability>
      <formula_condition key_description="wet">
        <expression value="surface" /><operator type="=" /><expression value="'wet'" />
      </formula_condition>
      <probability value="0.5" />
    </conditional_probability>
  </success_probability>
  <runtime_given_success>
    <conditional_distribution>
      <formula_condition key_description="calm">
        <expression value="wind" /><operator type="less" /><expression value="5" />
      </formula_condition>
      <distribution><uniform><lower_bound value="0" /><upper_bound value="1" /></uniform></distribution>
    </conditional_distribution>
    <conditional_distribution>
      <formula_condition key_description="windy">
        <expression value="wind" /><operator type="greater_equal" /><expression value="5" />
      </formula_condition>
      <distribution><uniform><lower_bound value="1" /><upper_bound value="2" /></uniform></distribution>
    </conditional_distribution>
  </runtime_given_success>
  <general_failure_probability><probability value="0.2" /></general_failure_probability>
</plps:achieve_plp>
"""


@pytest.fixture
def road(tmp_path):
    path = tmp_path / "road.xml"
    path.write_text(ROAD, encoding="utf-8")
    return load_plp(path)


def estimate(plp, library=None, **values) -> RunEstimate:
    """The estimate with ``values`` for the parameters, and the glue's variable bindings when the
    PLP comes from ``library``."""
    glue = library.glue_for(plp.name) if library is not None else None
    known = ParameterValues(plp, glue.variable_bindings if glue else ())
    for name, value in values.items():
        known.set(plp.parameter(name), value)
    return estimate_run(plp, known.environment(), NoFacts())


def test_the_row_whose_condition_holds_applies_exactly(library):
    light = estimate(library.plps["toy_fetch"], library, load=0.3)  # glue: heavy := load >= 1
    assert (light.success.point, light.success.exact, light.success.rows) == (0.9, True, (0,))
    heavy = estimate(library.plps["toy_fetch"], library, load=2.0)
    assert (heavy.success.low, heavy.success.high, heavy.success.rows) == (0.6, 0.6, (1,))
    assert {n: p.point for n, p in heavy.failure_modes.items()} == {"dropped": 0.3, "slipped": 0.1}


def test_undecided_conditions_give_the_range_and_mean_of_the_rows_that_may_apply(library):
    unknown = estimate(library.plps["toy_fetch"], library).success  # no load received yet
    assert (unknown.low, unknown.high) == (0.6, 0.9)
    assert unknown.point == pytest.approx(0.75)
    assert not unknown.exact and unknown.rows == (0, 1)
    assert unknown.unknown == ("heavy = FALSE: 'heavy' has no value", "heavy = TRUE: 'heavy' has no value")


def test_a_table_that_covers_nothing_keeps_all_rows_and_says_so(road):
    icy = estimate(road, surface="icy").success
    assert (icy.low, icy.high, icy.exact) == (0.5, 0.9, False)
    assert "no row's condition holds" in icy.notes[0]


def test_observe_success_is_the_complement_of_failing_to_observe(library):
    look = estimate(library.plps["toy_look"])
    assert (look.success.low, look.success.high) == pytest.approx((0.3, 0.9))
    assert look.success.point == pytest.approx(0.6)
    assert look.correct_observation.point == 0.95
    assert "'cup_visible' has no value" in unknown_conditions(look)[0]


def test_unconditional_numbers_and_named_failure_modes(library):
    place = estimate(library.plps["toy_place"])
    assert (place.success.point, place.success.exact) == (0.8, True)
    assert list(place.failure_modes) == ["slipped"] == list(failure_mode_names(library.plps["toy_place"]))
    runtime = place.runtime_given_success
    assert runtime.distribution.components == (RuntimeDistribution("gamma", (4.0, 0.5)),)
    assert runtime.mean() == pytest.approx(2.0)
    median, q90, q95, q99 = runtime.quantiles()
    assert median < q90 < q95 < q99
    assert runtime.distribution.components[0].cdf(q95) == pytest.approx(0.95)
    assert place.runtime_given_failure.describe() == "exponential(1)"


def test_success_from_a_general_failure_probability(library):
    guard = estimate(library.plps["toy_guard"])
    assert guard.success.point == 0.7  # the success probability is given; general failure is 0.3
    assert estimate(library.plps["toy_guard"]).runtime_given_success.describe() == "uniform(5, 5.5)"


def test_a_conditional_runtime_is_the_mixture_of_the_rows_that_may_apply(road):
    unknown = estimate(road, surface="dry").runtime_given_success
    assert unknown.rows == (0, 1)  # wind is not observable
    assert unknown.mean() == pytest.approx(1.0)
    assert unknown.quantiles((0.25,))[0] == pytest.approx(0.5, abs=1e-6)
    calm = estimate(road, surface="dry", wind=2).runtime_given_success
    assert calm.describe() == "uniform(0, 1)" and calm.rows == (0,)


def test_a_runtime_that_cannot_be_computed_is_reported_with_why(tmp_path):
    path = tmp_path / "far.xml"
    path.write_text(
        """<plps:achieve_plp name="far" xmlns:plps="PLP-schemas">
      <parameters><input_parameters><param name="distance" /></input_parameters></parameters>
      <runtime_given_success><distribution><normal><mean value="distance" />
        <variance value="1" /></normal></distribution></runtime_given_success>
    </plps:achieve_plp>""",
        encoding="utf-8",
    )
    runtime = estimate(load_plp(path)).runtime_given_success
    assert runtime.distribution is None
    assert "normal mean: 'distance' has no value" in runtime.notes[0]
    assert runtime.describe() == "unknown"
    assert all(q != q for q in runtime.quantiles())  # NaN


def test_estimates_round_trip_through_json(library):
    original = estimate(library.plps["toy_fetch"])
    assert RunEstimate.from_json(original.to_json()) == original
