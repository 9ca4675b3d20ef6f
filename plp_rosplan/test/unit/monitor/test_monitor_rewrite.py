"""Calibrated PLPs go to a new folder: flagged numbers replaced (and only the value attributes
changed), everything else copied, the input never touched, and the output still valid."""

import pytest

from plp_rosplan.monitor.calibrate import Settings, calibrate_module
from plp_rosplan.monitor.log import read_log
from plp_rosplan.monitor.rewrite import RewriteError, prepare_output, rewrite_library
from plp_rosplan.monitor.tracker import Outcome
from plp_rosplan.plp.evaluation import constant_number
from plp_rosplan.plp.library_loader import load_plp
from plp_rosplan.plp.validate_command import validate_paths
from plp_rosplan.runs.run_estimate import failure_mode_names


def calibrations(library, log):
    records = list(read_log(log))
    return [
        calibrate_module(name, [r for r in records if r.plp == name], failure_mode_names(library.plps[name]))
        for name in sorted({r.plp for r in records})
    ]


def snapshot(folder):
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_flagged_plp_is_rewritten_into_a_new_valid_folder(library, simulation, plp_dir, tmp_path):
    before = snapshot(plp_dir)
    log = simulation.place(simulation.worse)
    records = list(read_log(log))
    out = tmp_path / "calibrated"
    result = rewrite_library(library, calibrations(library, log), plp_dir, out, Settings(), log.name)
    assert snapshot(plp_dir) == before  # the input is never written
    assert result.written == (out / "toy_place.xml",) and result.problems == ()
    assert validate_paths([out]) == []

    rate = sum(r.outcome is Outcome.SUCCESS for r in records) / len(records)
    place = load_plp(out / "toy_place.xml")
    assert constant_number(place.success_probability.unconditional.value) == pytest.approx(rate, abs=5e-4)
    assert constant_number(place.failure_modes[0].probability.unconditional.value) == pytest.approx(
        1 - rate, abs=5e-4
    )
    shape, scale = (
        constant_number(e)
        for e in (
            place.runtime_given_success.unconditional.shape,
            place.runtime_given_success.unconditional.scale,
        )
    )
    assert shape * scale == pytest.approx(4.0, rel=0.25)  # the true mean of gamma(4, 1)
    assert place.runtime_given_failure == library.plps["toy_place"].runtime_given_failure

    old = (plp_dir / "toy_place.xml").read_text().splitlines()
    new = (out / "toy_place.xml").read_text().splitlines()
    comments = [line.strip() for line in new if "plp calibrate:" in line]
    assert comments[0] == (
        "<!-- plp calibrate: success probability was 0.8; 60 ended runs in place.jsonl -->"
    )
    assert len(new) == len(old) + 3  # one comment line per edited element, nothing else added
    unchanged = [line for line in new if "plp calibrate:" not in line]
    assert sum(a != b for a, b in zip(old, unchanged)) == 4  # success, 2 gamma values, the mode
    for name in before:
        if name.name != "toy_place.xml":
            assert (out / name).read_bytes() == before[name]


def test_an_unflagged_library_is_copied_unchanged(library, simulation, plp_dir, tmp_path):
    log = simulation.place(simulation.as_declared)
    result = rewrite_library(
        library, calibrations(library, log), plp_dir, tmp_path / "out", Settings(), log.name
    )
    assert result.written == () and result.changes == ()
    assert snapshot(tmp_path / "out") == snapshot(plp_dir)


def test_conditional_rows_get_the_rate_of_the_runs_decided_under_them(library, simulation, plp_dir, tmp_path):
    log = simulation.fetch(light_success=0.4)
    records = [r for r in read_log(log) if r.outcome is not Outcome.PREEMPTED]
    result = rewrite_library(
        library, calibrations(library, log), plp_dir, tmp_path / "out", Settings(), log.name
    )
    assert result.problems == ()
    fetch = load_plp(tmp_path / "out" / "toy_fetch.xml")
    for row in (0, 1):
        under = [r for r in records if r.estimate.success.rows == (row,)]
        rate = sum(r.outcome is Outcome.SUCCESS for r in under) / len(under)
        written = fetch.success_probability.conditional[row].probability.value
        assert constant_number(written) == pytest.approx(rate, abs=5e-4)
        dropped = sum(r.failure_mode == "dropped" for r in under) / len(under)
        mode_row = fetch.failure_modes[0].probability.conditional[row].probability.value
        assert constant_number(mode_row) == pytest.approx(dropped, abs=5e-4)
    assert validate_paths([tmp_path / "out"]) == []


def test_rows_never_decided_are_left_with_a_note(library, plp_dir, tmp_path):
    # toy_look's rows read a non-observable parameter: no run is ever decided under one of them.
    from plp_rosplan.monitor.log import ExecutionRecord
    from plp_rosplan.runs.run_estimate import ProbabilityEstimate, RunEstimate

    declared = RunEstimate(success=ProbabilityEstimate(0.3, 0.9, 0.6, False, (0, 1)))
    records = [
        ExecutionRecord("toy_look", f"toy_look#{i}", float(i), Outcome.FAILURE, 1.0, declared)
        for i in range(30)
    ]
    calibration = calibrate_module("toy_look", records, ())
    assert calibration.flags == ("success probability",)
    result = rewrite_library(library, [calibration], plp_dir, tmp_path / "out", Settings(), "log")
    assert result.written == ()
    assert any("row 1" in n and "0 runs decided under it" in n for n in result.notes)


@pytest.mark.parametrize(
    "where, message",
    [
        (lambda source, tmp: source, "the output folder is the input folder"),
        (lambda source, tmp: source / "calibrated", "is inside"),
    ],
)
def test_the_output_folder_must_be_outside_the_input(tmp_path, plp_dir, where, message):
    source = tmp_path / "plps"
    source.mkdir()
    (source / "a.xml").write_text("<x/>")
    with pytest.raises(RewriteError, match=message):
        prepare_output(source, where(source, tmp_path))
    assert sorted(p.name for p in source.iterdir()) == ["a.xml"]


def test_an_existing_non_empty_output_folder_is_refused(tmp_path, plp_dir):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    with pytest.raises(RewriteError, match="exists and is not an empty folder"):
        prepare_output(plp_dir, out)
    assert (out / "keep.txt").read_text() == "mine"
