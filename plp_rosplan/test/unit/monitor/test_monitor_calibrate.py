"""Calibration statistics: Wilson intervals, flags for a simulated module that behaves otherwise
than its PLP (and none for one that behaves as declared), declared ranges, per-run runtimes."""

import pytest

from plp_rosplan.monitor.calibrate import Settings, calibrate_module, format_table, wilson_interval
from plp_rosplan.monitor.log import ExecutionRecord, read_log
from plp_rosplan.monitor.tracker import Outcome
from plp_rosplan.runs.distributions import Mixture, RuntimeDistribution
from plp_rosplan.runs.run_estimate import (
    ProbabilityEstimate,
    RunEstimate,
    RuntimeEstimate,
    failure_mode_names,
)


def calibrate(library, log, name):
    records = [r for r in read_log(log) if r.plp == name]
    return calibrate_module(name, records, failure_mode_names(library.plps[name]))


def test_wilson_interval_matches_published_values():
    assert wilson_interval(8, 10) == pytest.approx((0.4902, 0.9433), abs=1e-4)
    assert wilson_interval(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert wilson_interval(10, 10)[0] == pytest.approx(0.7225, abs=1e-4)
    assert wilson_interval(8, 10, confidence=0.99)[0] < 0.4902


def test_a_module_that_behaves_as_declared_is_not_flagged(library, simulation):
    calibration = calibrate(library, simulation.place(simulation.as_declared), "toy_place")
    assert calibration.flags == ()
    success = calibration.check("success probability")
    assert success.trials == 60 and success.declared_point == pytest.approx(0.8)
    assert success.interval[0] < 0.8 < success.interval[1]
    runtime = calibration.check("runtime given success")
    assert runtime.p_value > 0.05 and runtime.declared == "gamma(4, 0.5)"


def test_a_module_that_behaves_otherwise_is_flagged(library, simulation):
    calibration = calibrate(library, simulation.place(simulation.worse), "toy_place")
    assert calibration.flags == ("success probability", "failure mode slipped", "runtime given success")
    success = calibration.check("success probability")
    assert success.interval[1] < 0.8
    runtime = calibration.check("runtime given success")
    assert runtime.p_value < 0.05 and runtime.observed_mean > 3.0  # gamma(4, 1) has mean 4
    assert not calibration.check("runtime given failure").flagged


def test_conditional_tables_are_compared_run_by_run(library, simulation):
    good = calibrate(library, simulation.fetch(light_success=0.9), "toy_fetch")
    assert good.flags == ()
    light_runs = [r for r in good.ended if r.estimate.success.rows == (0,)]
    assert 0 < len(light_runs) < len(good.ended)  # both rows were used
    expected = sum(r.estimate.success.point for r in good.ended) / len(good.ended)
    assert good.check("success probability").declared_point == pytest.approx(expected)
    bad = calibrate(library, simulation.fetch(light_success=0.4, name="bad.jsonl"), "toy_fetch")
    assert "success probability" in bad.flags and "failure mode dropped" in bad.flags


def test_few_runs_are_shown_but_never_flagged(library, simulation):
    calibration = calibrate(library, simulation.place(simulation.worse, runs=4), "toy_place")
    assert calibration.flags == ()
    assert calibration.check("runtime given success").note.startswith("fewer than 5 runs")
    assert "few runs" in format_table(calibration, "toy_place.xml", Settings())


def run(outcome, estimate, runtime=1.0, mode=None):
    return ExecutionRecord("look", "look#1", 0.0, outcome, runtime, estimate, failure_mode=mode)


def test_a_declared_range_is_flagged_only_when_the_interval_misses_all_of_it():
    declared = RunEstimate(success=ProbabilityEstimate(0.3, 0.9, 0.6, False, (0, 1)))
    mixed = [run(Outcome.SUCCESS if i % 2 else Outcome.FAILURE, declared) for i in range(40)]
    assert calibrate_module("look", mixed, ()).flags == ()
    never = [run(Outcome.FAILURE, declared) for _ in range(40)]
    assert calibrate_module("look", never, ()).flags == ("success probability",)


def test_runtimes_are_tested_against_each_run_own_distribution():
    def estimate(upper):
        return RunEstimate(
            runtime_given_success=RuntimeEstimate(Mixture((RuntimeDistribution("uniform", (0.0, upper)),)))
        )

    # Run i may take up to i + 1 seconds; spread over its own range, as declared.
    consistent = [
        run(Outcome.SUCCESS, estimate(i + 1.0), runtime=(i + 1.0) * ((i * 0.37) % 1)) for i in range(50)
    ]
    check = calibrate_module("look", consistent, ()).check("runtime given success")
    assert not check.flagged and check.declared == "50 distributions"
    late = [run(Outcome.SUCCESS, estimate(i + 1.0), runtime=(i + 1.0) * 0.99) for i in range(50)]
    assert calibrate_module("look", late, ()).check("runtime given success").flagged


def test_timeouts_count_as_failures_but_not_as_failure_runtimes(library, simulation):
    records = list(read_log(simulation.place(simulation.as_declared, runs=20)))
    records[0] = ExecutionRecord(**{**records[0].__dict__, "outcome": Outcome.TIMEOUT, "failure_mode": None})
    calibration = calibrate_module("toy_place", records, ("slipped",))
    failures = sum(1 for r in records if r.outcome is not Outcome.SUCCESS)
    assert calibration.check("success probability").trials == 20
    assert len(calibration.check("runtime given failure").runtimes) == failures - 1
    assert calibration.unrecognised_failures == 1


def test_the_table_has_one_line_per_quantity(library, simulation):
    calibration = calibrate(library, simulation.place(simulation.worse), "toy_place")
    table = format_table(calibration, "plps/toy_place.xml", Settings()).splitlines()
    assert table[0] == "toy_place: 60 ended run(s), 0 preempted (plps/toy_place.xml)"
    assert table[1].split() == ["quantity", "declared", "observed", "verdict"]
    names = [line.split("  ")[1].strip() for line in table[2:6]]
    assert names == [
        "success probability",
        "failure mode slipped",
        "runtime given success",
        "runtime given failure",
    ]
    assert [line.split()[-1] for line in table[2:6]] == ["OFF", "OFF", "OFF", "ok"]
    assert "KS D=" in table[4] and "gamma(4, 0.5)" in table[4]
