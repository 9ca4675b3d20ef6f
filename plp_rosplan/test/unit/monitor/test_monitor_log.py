"""The execution log: records written as JSON lines are read back equal; bad lines are refused with
the file and line."""

import json

import pytest

from plp_rosplan.monitor.log import FORMAT, ExecutionLog, ExecutionRecord, LogError, LoggedWarning, read_log
from plp_rosplan.monitor.tracker import Outcome, WarningKind
from plp_rosplan.runs.run_estimate import ProbabilityEstimate, RunEstimate


def record(number: int, outcome: Outcome = Outcome.SUCCESS) -> ExecutionRecord:
    return ExecutionRecord(
        plp="toy_place",
        execution=f"toy_place#{number}",
        triggered_at=10.0 * number,
        outcome=outcome,
        runtime=1.25,
        estimate=RunEstimate(success=ProbabilityEstimate(0.8, 0.8, 0.8, True)),
        parameters={"spot": "table"},
        warnings=(LoggedWarning(WarningKind.LATE, 1.2, "late"),),
        failure_mode="slipped" if outcome is Outcome.FAILURE else None,
        reason="why",
        source="topic /toy_place/cmd",
        plp_file="/plps/toy_place.xml",
        plp_sha256="ab" * 32,
    )


def test_records_are_appended_one_line_each_and_read_back_equal(tmp_path):
    log = ExecutionLog(tmp_path / "sub" / "runs.jsonl")  # the folder is created
    written = [record(1), record(2, Outcome.FAILURE)]
    for item in written:
        log.append(item)
    lines = log.path.read_text(encoding="utf-8").splitlines()
    assert len(lines) == 2
    first = json.loads(lines[0])
    assert list(first)[:3] == ["format", "plp", "execution"] and first["format"] == FORMAT
    assert first["outcome"] == "success" and first["warnings"][0]["kind"] == "late"
    assert list(read_log(log.path)) == written


def test_blank_lines_are_skipped(tmp_path):
    path = tmp_path / "runs.jsonl"
    path.write_text("\n" + json.dumps(record(1).to_json()) + "\n\n", encoding="utf-8")
    assert [r.execution for r in read_log(path)] == ["toy_place#1"]


@pytest.mark.parametrize(
    "line, message",
    [
        ("{not json", r"runs\.jsonl:2: not JSON"),
        (
            '{"format": "something/else"}',
            r"runs\.jsonl:2: not an execution record .*format is "
            r"'something/else'",
        ),
        (
            '{"format": "plp_rosplan.monitor/1", "plp": "x"}',
            r"runs\.jsonl:2: .*missing execution, "
            r"triggered_at, outcome, runtime, estimate",
        ),
    ],
)
def test_a_bad_line_is_refused_with_its_line(tmp_path, line, message):
    path = tmp_path / "runs.jsonl"
    path.write_text(json.dumps(record(1).to_json()) + "\n" + line + "\n", encoding="utf-8")
    with pytest.raises(LogError, match=message):
        list(read_log(path))


def test_a_bad_outcome_or_runtime_is_refused(tmp_path):
    path = tmp_path / "runs.jsonl"
    data = record(1).to_json()
    path.write_text(json.dumps({**data, "outcome": "maybe"}) + "\n", encoding="utf-8")
    with pytest.raises(LogError, match=r":1: .*'maybe' is not a valid Outcome"):
        list(read_log(path))
    path.write_text(json.dumps({**data, "runtime": -1}) + "\n", encoding="utf-8")
    with pytest.raises(LogError, match=r"runtime -1\.0 is not a duration"):
        list(read_log(path))


def test_a_missing_log_is_named(tmp_path):
    with pytest.raises(LogError, match="cannot read the execution log"):
        list(read_log(tmp_path / "nothing.jsonl"))


def test_a_resumed_log_gives_each_module_its_last_execution_and_outcome_counts(tmp_path):
    log = ExecutionLog(tmp_path / "runs.jsonl")
    for item in (record(1), record(2, Outcome.FAILURE), record(3)):
        log.append(item)
    summary = ExecutionLog(log.path).resume()
    assert summary.last_execution == {"toy_place": 3}
    assert summary.outcomes == {"toy_place": {Outcome.SUCCESS: 2, Outcome.FAILURE: 1}}
    assert summary.problems == ()
    assert summary.describe() == "toy_place: 1 failure, 2 success"


def test_a_last_line_cut_short_by_a_kill_is_removed_and_the_next_record_has_its_own_line(tmp_path):
    log = ExecutionLog(tmp_path / "runs.jsonl")
    log.append(record(1))
    whole = log.path.read_bytes()
    with log.path.open("ab") as stream:
        stream.write(json.dumps(record(2).to_json()).encode()[:40])  # killed mid-write
    resumed = ExecutionLog(log.path)
    summary = resumed.resume()
    assert summary.last_execution == {"toy_place": 1}
    [problem] = summary.problems
    assert problem.startswith(f"{log.path}: the last line was cut short (40 bytes")
    assert log.path.read_bytes() == whole
    resumed.append(record(2))
    assert list(read_log(log.path)) == [record(1), record(2)]


def test_a_bad_line_inside_the_log_is_reported_and_kept(tmp_path):
    log = ExecutionLog(tmp_path / "runs.jsonl")
    log.append(record(1))
    with log.path.open("a") as stream:
        stream.write("not json\n")
    log.append(record(4))
    summary = ExecutionLog(log.path).resume()
    assert summary.last_execution == {"toy_place": 4}
    [problem] = summary.problems
    assert problem.startswith(f"{log.path}:2: not JSON") and problem.endswith("; skipped")
    assert "not json" in log.path.read_text()


def test_a_missing_log_resumes_empty(tmp_path):
    summary = ExecutionLog(tmp_path / "none.jsonl").resume()
    assert (dict(summary.last_execution), summary.problems, summary.describe()) == (
        {},
        (),
        "no executions logged yet",
    )
