"""One execution: the dispatcher's termination rules seen through the tracker, and the warnings only
the monitor gives (late, concurrency), plus progress and maintained-condition warnings."""

import pytest

from plp_rosplan.monitor.tracker import Alert, Ending, ExecutionTracker, Outcome, TrackerSettings, WarningKind
from plp_rosplan.runs.termination import TimeoutPolicy
from plp_rosplan.runs.truth import NoFacts
from plp_rosplan.runs.values import ParameterValues


def start(library, name, settings=TrackerSettings(), at=100.0, **values):
    plp = library.plps[name]
    glue = library.glue_for(name)
    known = ParameterValues(plp, glue.variable_bindings if glue else ())
    known.start_run({plp.parameter(n): v for n, v in values.items()})
    return ExecutionTracker(plp, known, NoFacts(), at, settings), known, plp


def set_value(tracker, known, plp, name, value, now):
    known.set(plp.parameter(name), value)
    return tracker.changed(now)


def kinds(events):
    return [e.kind if isinstance(e, Alert) else e.outcome for e in events]


def test_a_late_warning_for_each_quantile_passed_once(library):
    tracker, _, _ = start(
        library, "toy_fetch", TrackerSettings(warn_quantiles=(0.5, 0.9)), target="cup", load=0.3
    )
    assert tracker.tick(100.9) == []
    first = tracker.tick(101.2)
    assert kinds(first) == [WarningKind.LATE]
    assert "past the 50% quantile (1.00 s) of its runtime given success (normal(1, 0.25))" in first[0].message
    assert first[0].elapsed == pytest.approx(1.2)
    assert kinds(tracker.tick(101.7)) == [WarningKind.LATE]  # the 90% quantile is 1.64 s
    assert tracker.tick(101.8) == []


def test_the_goal_ends_the_run_with_success(library):
    tracker, known, plp = start(library, "toy_fetch", target="cup", load=0.3)
    events = set_value(tracker, known, plp, "result", "done", 100.8)
    assert events == [Ending(Outcome.SUCCESS, pytest.approx(0.8), None, events[0].reason)]
    assert "result_done" in events[0].reason
    assert set_value(tracker, known, plp, "result", "dropped", 101.0) == []  # already over


def test_a_failure_mode_condition_names_the_mode(library):
    tracker, known, plp = start(library, "toy_fetch", target="cup")
    [ending] = set_value(tracker, known, plp, "result", "dropped", 102.0)
    assert (ending.outcome, ending.failure_mode) == (Outcome.FAILURE, "dropped")


def test_a_failure_termination_condition_without_a_recognised_mode(library):
    tracker, known, plp = start(library, "toy_fetch", target="cup")
    [ending] = set_value(tracker, known, plp, "result", "failed", 102.0)
    assert (ending.outcome, ending.failure_mode) == (Outcome.FAILURE, None)
    assert "result_failed" in ending.reason


def test_a_concurrency_condition_is_warned_about_once_per_violation(library):
    tracker, known, plp = start(library, "toy_fetch", target="cup", load=0.3)
    warned = set_value(tracker, known, plp, "load", 6.0, 100.1)
    assert kinds(warned) == [WarningKind.CONCURRENCY]
    assert "load_bearable of toy_fetch is violated" in warned[0].message
    assert set_value(tracker, known, plp, "load", 7.0, 100.2) == []
    assert set_value(tracker, known, plp, "load", 1.0, 100.3) == []
    assert kinds(set_value(tracker, known, plp, "load", 8.0, 100.4)) == [WarningKind.CONCURRENCY]


def test_a_run_without_an_end_times_out_at_the_quantile(library):
    tracker, known, plp = start(
        library, "toy_fetch", TrackerSettings(timeouts=TimeoutPolicy(quantile=0.99)), target="cup", load=0.3
    )
    # The budget is the quantile of the longer runtime: failures take uniform(0, 10), so 9.9 s.
    assert "0.99 quantile of runtime_given_failure (uniform(0, 10)) is 9.9 s" in tracker.budget
    assert all(isinstance(e, Alert) for e in tracker.tick(102.0))
    late = tracker.tick(102.2)  # 1 + 0.5 * 2.326 = 2.16 s: past the 99% of runtime_given_success
    assert kinds(late) == [WarningKind.LATE]
    assert tracker.tick(109.8) == []
    assert kinds(tracker.tick(110.0)) == [Outcome.TIMEOUT]
    assert set_value(tracker, known, plp, "result", "done", 110.1) == []


def test_a_failed_progress_measure_is_warned_and_ends_the_run(library):
    tracker, _known, _plp = start(library, "toy_guard", distance=0.5, speed=0.0)
    assert tracker.tick(100.4) == []  # first check one period (0.5 s) after the trigger
    events = tracker.tick(100.6)
    assert kinds(events) == [WarningKind.PROGRESS, Outcome.FAILURE]
    assert "progress measure" in events[0].message


def test_a_maintain_run_succeeds_when_its_time_exception_passes(library):
    tracker, _known, _plp = start(library, "toy_guard", distance=0.5, speed=1.0)
    for now in (100.5, 101.0, 102.0, 103.0, 104.0, 104.9):
        assert tracker.tick(now) == []
    [ending] = tracker.tick(105.1)
    assert ending.outcome is Outcome.SUCCESS and ending.runtime == pytest.approx(5.1)


def test_losing_the_maintained_condition_is_warned_and_ends_the_run(library):
    tracker, known, plp = start(library, "toy_guard", distance=0.5, speed=1.0)
    events = set_value(tracker, known, plp, "distance", 2.0, 101.0)
    assert kinds(events) == [WarningKind.MAINTAINED, Outcome.FAILURE]
    assert "near" in events[0].message


def test_a_module_that_reports_failure_gets_the_mode_that_holds(library):
    tracker, known, plp = start(library, "toy_fetch", target="cup")
    known.set(plp.parameter("result"), "slipped")
    [ending] = tracker.module_end(False, "the action failed (status 4)", 101.0)
    assert (ending.outcome, ending.failure_mode) == (Outcome.FAILURE, "slipped")


def test_an_end_seen_elsewhere_keeps_only_failure_modes_of_the_plp(library):
    tracker, _, _ = start(library, "toy_fetch", target="cup")
    ending = tracker.finish(Outcome.FAILURE, 103.0, "dispatcher action 4 failed", "timeout")
    assert ending == Ending(Outcome.FAILURE, 3.0, None, "dispatcher action 4 failed")
    assert tracker.finish(Outcome.SUCCESS, 104.0, "later") is ending


def test_the_estimate_is_taken_at_the_trigger(library):
    tracker, known, plp = start(library, "toy_fetch", target="cup", load=2.0)
    set_value(tracker, known, plp, "load", 0.3, 100.5)
    assert tracker.estimate.success.point == 0.6
