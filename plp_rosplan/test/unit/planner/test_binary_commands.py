import os
from pathlib import Path

import pytest

from plp_rosplan.planner.binary_commands import CommandLineError, split_files, wrapper_call

ROOT = Path(__file__).resolve().parents[3]
BIN = ROOT.parent / "rosplan_packages" / "rosplan_planning_system" / "common" / "bin"
FOLDERS = (str(BIN),)


def test_popf_with_timeout_is_recognised_with_its_limit_and_files():
    call = wrapper_call(
        f"timeout 3 {BIN}/popf -n DOMAIN PROBLEM", "/d/domain.pddl", "/d/problem.pddl", FOLDERS
    )
    assert call is not None
    assert (call.program, call.domain_path, call.problem_path, call.time_limit) == (
        "popf",
        "/d/domain.pddl",
        "/d/problem.pddl",
        3.0,
    )
    assert "in-process" in call.note() and "3 s" in call.note()


def test_ff_command_lines_and_literal_paths():
    call = wrapper_call(
        f"timeout -s KILL 1m {BIN}/Metric-FF -o my_domain.pddl -f PROBLEM -s 0", "D", "P", FOLDERS
    )
    assert call is not None
    assert (call.program, call.domain_path, call.problem_path, call.time_limit) == (
        "Metric-FF",
        "my_domain.pddl",
        "P",
        60.0,
    )
    assert wrapper_call(f"{BIN}/ff -o DOMAIN -f PROBLEM", "D", "P", FOLDERS).time_limit is None


def test_other_programs_and_unparsable_commands_are_left_alone(tmp_path):
    real_popf = tmp_path / "popf"
    real_popf.write_bytes(b"\x7fELF binary")
    os.chmod(real_popf, 0o755)
    assert wrapper_call(f"timeout 10 {real_popf} DOMAIN PROBLEM", "D", "P", FOLDERS) is None
    assert wrapper_call("embedded", "D", "P", FOLDERS) is None
    assert wrapper_call(f"{BIN}/popf 'unclosed", "D", "P", FOLDERS) is None
    assert (
        wrapper_call(f"{BIN}/popf -n DOMAIN", "D", "P", FOLDERS) is None
    )  # a file is missing: run it, see its error


def test_usage_errors_say_the_usage():
    with pytest.raises(CommandLineError, match=r"usage: popf \[-n\]"):
        split_files("popf", ["-n", "domain.pddl"])
    with pytest.raises(CommandLineError, match="usage: ff -o DOMAIN -f PROBLEM"):
        split_files("ff", ["domain.pddl", "problem.pddl"])
