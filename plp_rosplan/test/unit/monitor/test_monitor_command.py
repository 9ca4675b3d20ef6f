"""``plp calibrate LOG PLP_DIR [-o NEW_DIR] [--plot FILE.png]`` end to end on simulated logs."""

import pytest

from plp_rosplan.cli import run
from plp_rosplan.plp.validate_command import validate_paths


def test_tables_flags_plot_and_calibrated_copy(simulation, plp_dir, tmp_path, capsys):
    log = simulation.place(simulation.worse)
    with log.open("a") as stream, simulation.fetch().open() as fetched:
        stream.write(fetched.read())
    plot, out = tmp_path / "calibration.png", tmp_path / "calibrated"
    assert run(["calibrate", str(log), str(plp_dir), "--plot", str(plot), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert printed.index("toy_fetch: 80 ended run(s)") < printed.index("toy_place: 60 ended run(s)")
    assert "no runs logged for: toy_guard, toy_look, toy_press" in printed
    assert (
        "flagged: toy_place (success probability, failure mode slipped, runtime given success)"
    ) in printed
    assert f"plot: {plot}" in printed
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"calibrated PLPs: {out} (1 file(s) changed, the rest copied)" in printed
    assert validate_paths([out]) == []


def test_nothing_flagged_says_so(simulation, plp_dir, capsys):
    log = simulation.place(simulation.as_declared)
    assert run(["calibrate", str(log), str(plp_dir)]) == 0
    assert "no PLP flagged (1 checked, confidence 0.95, alpha 0.05)" in capsys.readouterr().out


def test_runs_of_plps_not_in_the_folder_are_named(simulation, plp_dir, capsys):
    log = simulation.place(simulation.as_declared)
    text = log.read_text().replace('"plp": "toy_place"', '"plp": "elsewhere"', 1)
    log.write_text(text)
    assert run(["calibrate", str(log), str(plp_dir)]) == 0
    assert "runs of PLPs not in the folder (ignored): elsewhere (1)" in capsys.readouterr().out


def test_a_bad_log_line_is_an_error_with_its_line(tmp_path, plp_dir, capsys):
    log = tmp_path / "runs.jsonl"
    log.write_text("{}\n")
    assert run(["calibrate", str(log), str(plp_dir)]) == 2
    assert f"error: {log}:1: not an execution record" in capsys.readouterr().out


def test_the_input_folder_is_never_the_output(simulation, plp_dir, capsys):
    log = simulation.place(simulation.worse)
    assert run(["calibrate", str(log), str(plp_dir), "-o", str(plp_dir)]) == 2
    assert "the output folder is the input folder" in capsys.readouterr().out


def test_plps_that_do_not_load_are_reported(simulation, tmp_path, capsys):
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "x.xml").write_text('<plps:achieve_plp xmlns:plps="PLP-schemas"/>')
    assert run(["calibrate", str(simulation.place(simulation.worse)), str(broken)]) == 2
    printed = capsys.readouterr().out
    assert "x.xml:1: error:" in printed and "do not load" in printed


@pytest.mark.parametrize("option", [["--confidence", "1.5"], ["--min-runs", "0"]])
def test_options_out_of_range_are_refused(simulation, plp_dir, option, capsys):
    with pytest.raises(SystemExit):
        run(["calibrate", str(simulation.place(simulation.worse)), str(plp_dir), *option])
    assert "error: argument" in capsys.readouterr().err
