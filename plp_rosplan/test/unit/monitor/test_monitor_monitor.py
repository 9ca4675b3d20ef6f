"""Several modules: mutex and exclusive-resource warnings, preemption, the log record of each run,
and the fields of the published report."""

import math

import pytest

from plp_rosplan.monitor.execution_report import ReportEvent, report_fields
from plp_rosplan.monitor.log import ExecutionLog, read_log
from plp_rosplan.monitor.monitor import Monitor, mutex, shared_exclusive_resources
from plp_rosplan.monitor.tracker import Outcome, WarningKind
from plp_rosplan.runs.truth import NoFacts


@pytest.fixture
def logged():
    return []


@pytest.fixture
def monitor(library, logged):
    return Monitor(library, NoFacts(), logged.append)


def start(monitor, name, now, **values):
    plp = monitor.plp(name)
    return monitor.trigger(name, {plp.parameter(k): v for k, v in values.items()}, now, "test")


def test_mutex_is_read_from_either_plp(library):
    fetch, look, place = (library.plps[n] for n in ("toy_fetch", "toy_look", "toy_place"))
    assert mutex(fetch, look) and mutex(look, fetch)
    assert not mutex(fetch, place)
    assert shared_exclusive_resources(place, fetch) == ["arm"]
    assert shared_exclusive_resources(look, place) == []


def test_a_module_started_beside_its_mutex_partner_is_warned(monitor):
    start(monitor, "toy_fetch", 1.0, target="cup")
    reports = start(monitor, "toy_look", 2.0, area="kitchen")
    assert [r.event for r in reports] == [ReportEvent.TRIGGERED, ReportEvent.WARNING]
    assert reports[1].alert.kind is WarningKind.MUTEX
    assert reports[1].alert.message == (
        "toy_look started while toy_fetch#1, which it is mutex with, is running"
    )


def test_a_module_that_needs_a_held_exclusive_resource_is_warned(monitor):
    start(monitor, "toy_fetch", 1.0, target="cup")
    reports = start(monitor, "toy_place", 2.0, spot="table")
    assert [(r.alert.kind, r.alert.message) for r in reports if r.alert] == [
        (WarningKind.RESOURCE, "toy_place started while toy_fetch#1 holds the exclusive resource arm")
    ]


def test_independent_modules_run_together_without_warnings(monitor):
    start(monitor, "toy_look", 1.0, area="kitchen")
    assert [r.event for r in start(monitor, "toy_place", 1.5, spot="table")] == [ReportEvent.TRIGGERED]


def test_each_ended_run_is_logged_with_its_estimate_and_warnings(monitor, logged):
    fetch = monitor.plp("toy_fetch")
    monitor.update("toy_fetch", fetch.parameter("load"), 0.3, 0.5)  # before the trigger
    start(monitor, "toy_fetch", 1.0, target="cup")
    monitor.tick(2.8)  # 1.8 s: past the 90% quantile (1.64 s), not the timeout (2.16 s)
    reports = monitor.update("toy_fetch", fetch.parameter("result"), "done", 3.0)
    assert [r.event for r in reports] == [ReportEvent.ENDED]
    [record] = logged
    assert (record.plp, record.execution, record.outcome, record.runtime) == (
        "toy_fetch",
        "toy_fetch#1",
        Outcome.SUCCESS,
        pytest.approx(2.0),
    )
    assert record.parameters == {"target": "cup"}
    assert record.estimate.success.point == 0.9  # the load received before the trigger counted
    assert [w.kind for w in record.warnings] == [WarningKind.LATE]
    assert record.plp_file.endswith("toy_fetch.xml") and len(record.plp_sha256) == 64
    assert "toy_fetch" not in monitor.running


def test_a_new_trigger_preempts_the_running_execution(monitor, logged):
    start(monitor, "toy_place", 1.0, spot="table")
    reports = start(monitor, "toy_place", 2.0, spot="shelf")
    assert [r.event for r in reports] == [ReportEvent.ENDED, ReportEvent.TRIGGERED]
    assert reports[1].execution == "toy_place#2"
    assert (logged[0].outcome, logged[0].reason) == (Outcome.PREEMPTED, "triggered again (test)")


def test_stopping_the_monitor_logs_the_running_executions(monitor, logged):
    start(monitor, "toy_place", 1.0, spot="table")
    start(monitor, "toy_look", 1.0, area="kitchen")
    monitor.stop(4.0)
    assert sorted((r.plp, r.outcome, r.reason) for r in logged) == [
        ("toy_look", Outcome.PREEMPTED, "the monitor stopped"),
        ("toy_place", Outcome.PREEMPTED, "the monitor stopped"),
    ]


def test_an_end_told_by_the_dispatcher_closes_the_run(monitor, logged):
    start(monitor, "toy_fetch", 1.0, target="cup")
    [report] = monitor.end("toy_fetch", Outcome.FAILURE, 4.0, "dispatcher action 3 failed", "dropped")
    assert (report.ending.failure_mode, logged[0].failure_mode) == ("dropped", "dropped")
    assert monitor.end("toy_fetch", Outcome.SUCCESS, 5.0, "late news") == []


def test_report_fields_at_the_trigger(monitor):
    fetch = monitor.plp("toy_fetch")
    monitor.update("toy_fetch", fetch.parameter("load"), 2.0, 0.0)
    [report] = start(monitor, "toy_fetch", 1.0, target="cup")
    fields = report_fields(report, (0.5, 0.9))
    assert fields["event"] == "triggered" and fields["execution_id"] == "toy_fetch#1"
    assert fields["parameters"] == [("target", "cup")]
    assert (
        fields["success_probability"],
        fields["success_probability_low"],
        fields["success_probability_high"],
        fields["success_probability_exact"],
    ) == (0.6, 0.6, 0.6, True)
    assert fields["failure_modes"] == ["dropped", "slipped"]
    assert fields["failure_mode_probabilities"] == [0.3, 0.1]
    assert fields["runtime_distribution"] == "normal(1, 0.25)"
    assert fields["expected_runtime"] == pytest.approx(1.0)
    assert fields["runtime_quantile_levels"] == [0.5, 0.9]
    assert fields["runtime_quantiles"] == pytest.approx([1.0, 1.0 + 0.5 * 1.2815516])
    assert fields["timeout"] == (
        "9.9 s (the 0.99 quantile of runtime_given_failure (uniform(0, 10)) is 9.9 s)"
    )
    assert fields["message"] == (
        "toy_fetch#1 triggered (test): success probability 0.60, expected runtime 1.00 s (normal(1, 0.25))"
    )
    assert fields["outcome"] == fields["warning_kind"] == ""


def test_report_fields_of_a_range_a_warning_and_an_end(monitor):
    [report] = start(monitor, "toy_look", 1.0, area="kitchen")
    fields = report_fields(report)
    assert (fields["success_probability_low"], fields["success_probability_high"]) == pytest.approx(
        (0.3, 0.9)
    )
    assert not fields["success_probability_exact"]
    assert len(fields["unknown_conditions"]) == 2
    assert "between 0.30 and 0.90" in fields["message"]
    [warning] = start(monitor, "toy_fetch", 1.5, target="cup")[1:]
    fields = report_fields(warning)
    assert (fields["event"], fields["warning_kind"]) == ("warning", "mutex")
    assert math.isnan(fields["success_probability"])
    [ended] = monitor.end("toy_look", Outcome.TIMEOUT, 9.0, "no end")
    fields = report_fields(ended)
    assert (fields["outcome"], fields["elapsed"], fields["failure_mode"]) == ("timeout", 8.0, "")
    assert fields["message"] == "toy_look#1 ended: timeout after 8.00 s: no end"


def test_a_resumed_monitor_numbers_executions_after_the_last_logged(library, logged, tmp_path):
    log = ExecutionLog(tmp_path / "runs.jsonl")
    first = Monitor(library, NoFacts(), log.append)
    for now in (1.0, 3.0):
        start(first, "toy_place", now, spot="table")
        first.end("toy_place", Outcome.SUCCESS, now + 1.0, "done")
    respawned = Monitor(library, NoFacts(), log.append)
    respawned.resume(ExecutionLog(log.path).resume())
    reports = start(respawned, "toy_place", 10.0, spot="table")
    assert reports[0].execution == "toy_place#3"
    respawned.end("toy_place", Outcome.FAILURE, 11.0, "dropped")
    assert [r.execution for r in read_log(log.path)] == ["toy_place#1", "toy_place#2", "toy_place#3"]
    assert start(respawned, "toy_look", 12.0, area="kitchen")[0].execution == "toy_look#1"
