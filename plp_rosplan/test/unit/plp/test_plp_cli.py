"""`plp validate`: output format and exit status."""

import os
import re
import subprocess
import sys
from pathlib import Path

from plp_rosplan import cli
from plp_rosplan.cli import run

LINE = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+): (?P<severity>error|warning): .+$")
REPOSITORY = Path(__file__).resolve().parents[3]


def test_validate_reference_examples_exits_0_and_prints_located_warnings(reference, capsys):
    assert run(["validate", str(reference / "plp-examples")]) == 0
    *lines, summary = capsys.readouterr().out.splitlines()
    assert len(lines) == 6
    assert all(LINE.match(line) and LINE.match(line)["severity"] == "warning" for line in lines)
    assert any(":66: warning: 'begin_Aspeed'" in line for line in lines)
    assert summary == f"{reference / 'plp-examples'}: 2 PLPs, 2 glue files, 0 errors, 6 warnings"


def test_strict_makes_the_reference_examples_fail(reference, capsys):
    assert run(["validate", "--strict", str(reference / "plp-examples")]) == 1
    *lines, summary = capsys.readouterr().out.splitlines()
    assert len(lines) == 6 and all(": error: " in line for line in lines)
    assert summary.endswith(": 2 PLPs, 2 glue files, 6 errors, 0 warnings")


def test_an_error_exits_1(fixtures, capsys):
    path = fixtures / "broken" / "probability_range.xml"
    assert run(["validate", str(path)]) == 1
    out = capsys.readouterr().out
    assert f"{path}:8: error: probability 1.5 is outside [0, 1]" in out.splitlines()


def test_good_files_print_only_the_summary(fixtures, capsys):
    assert run(["validate", str(fixtures / "good")]) == 0
    assert capsys.readouterr().out == f"{fixtures / 'good'}: 5 PLPs, 5 glue files, 0 errors, 0 warnings\n"


def test_the_plp_script_runs_validate(fixtures):
    env = dict(os.environ, PYTHONPATH=str(REPOSITORY / "src"))
    done = subprocess.run(
        [
            sys.executable,
            str(REPOSITORY / "scripts" / "plp"),
            "validate",
            str(fixtures / "broken" / "bad_frequency.xml"),
        ],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert done.returncode == 1
    assert ":8: error: progress_measure frequency 0 must be positive" in done.stdout


def _modules_loaded_after(code: str) -> set[str]:
    env = dict(os.environ, PYTHONPATH=str(REPOSITORY / "src"))
    done = subprocess.run(
        [sys.executable, "-c", code + "\nimport sys\nprint(' '.join(sys.modules))"],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    )
    return set(done.stdout.splitlines()[-1].split())


# scipy costs a second or more to import here, and the parser is built by every `plp` command
# (`plp compile` of 1,000 PLPs has 2 s in all); `plp calibrate` loads it when it runs.
def test_building_the_plp_command_does_not_load_scipy():
    loaded = _modules_loaded_after("import plp_rosplan.cli as cli\ncli.build_parser()")
    assert (
        "plp_rosplan.compiler.compile_command" in loaded and "plp_rosplan.monitor.calibrate_command" in loaded
    )
    assert "scipy" not in loaded


def test_each_command_is_named_by_its_module():
    every = cli.build_parser()._subparsers._group_actions[0].choices
    assert sorted(every) == sorted(cli.COMMAND_MODULES)
    for name in cli.COMMAND_MODULES:
        alone = cli.build_parser(name)._subparsers._group_actions[0].choices
        assert list(alone) == [name]
        assert alone[name].format_help() == every[name].format_help()
