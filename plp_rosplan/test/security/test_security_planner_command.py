"""A ``planning_server_params`` request (or a ``start_planning`` goal) carries a ``planner_command``;
ROSPlan runs it through the shell, so anyone who can call the service runs any program as the node's
user.  By default the planner interface accepts from a request only the embedded planner, its own
configured ``~planner_command`` and rosplan_planning_system's ``common/bin`` wrappers (which never
start a process); these tests send hostile commands and check that nothing runs."""

import shutil
from pathlib import Path

import pytest

from plp_rosplan.planner.backends import Planners, PlanningRequest
from plp_rosplan.planner.binary_commands import (
    ALLOW_REQUEST_COMMANDS,
    WRAPPER_MARKER,
    RequestCommandPolicy,
    wrapper_call,
)

ROOT = Path(__file__).resolve().parents[2]
BIN = ROOT.parent / "rosplan_packages" / "rosplan_planning_system" / "common" / "bin"
CONFIGURED = f"timeout 10 {BIN}/popf DOMAIN PROBLEM"


def hostile_commands(marker: Path, elsewhere: Path) -> list[str]:
    return [
        f"touch {marker}; {CONFIGURED}",
        f"{CONFIGURED}; touch {marker}",
        f"{CONFIGURED} && touch {marker}",
        f"timeout 10 {BIN}/popf $(touch {marker}) DOMAIN PROBLEM",
        f"timeout 10 {BIN}/popf `touch {marker}` DOMAIN PROBLEM",
        f"timeout 10 {BIN}/popf DOMAIN PROBLEM | touch {marker}",
        f"timeout 10 {BIN}/popf DOMAIN PROBLEM > {marker}",
        f"timeout 10 {elsewhere} DOMAIN PROBLEM",
        f"{elsewhere} DOMAIN PROBLEM",
        f"sh -c 'touch {marker}'",
        f"touch {marker}",
        f"embedded; touch {marker}",
        f"{CONFIGURED}\ntouch {marker}",
    ]


@pytest.fixture
def planted_popf(tmp_path: Path) -> Path:
    """A program named popf outside the package, carrying the wrappers' marker line, that plants a file."""
    folder = tmp_path / "evil"
    folder.mkdir()
    program = folder / "popf"
    program.write_text(f"#!/bin/sh\n# {WRAPPER_MARKER.decode()}\ntouch {tmp_path / 'ran'}\n")
    program.chmod(0o755)
    return program


def policy(allow: bool = False) -> RequestCommandPolicy:
    return RequestCommandPolicy(configured=CONFIGURED, wrapper_folders=(str(BIN),), allow_any=allow)


def test_hostile_request_commands_are_refused_and_nothing_runs(tmp_path, planted_popf):
    marker = tmp_path / "marker"
    for command in hostile_commands(marker, planted_popf):
        refusal = policy().refusal(command)
        assert refusal is not None, command
        assert "refused" in refusal and ALLOW_REQUEST_COMMANDS in refusal
    assert not marker.exists() and not (tmp_path / "ran").exists()


def test_a_popf_outside_the_package_is_not_taken_for_the_wrapper(tmp_path, planted_popf):
    assert wrapper_call(f"timeout 10 {planted_popf} DOMAIN PROBLEM", "D", "P", (str(BIN),)) is None
    linked = tmp_path / "bin"
    linked.mkdir()
    (linked / "popf").symlink_to(planted_popf)
    assert wrapper_call(f"{linked}/popf DOMAIN PROBLEM", "D", "P", (str(linked),)) is None
    copy = tmp_path / "copy"
    shutil.copytree(BIN, copy, symlinks=True)
    assert wrapper_call(f"{copy}/popf DOMAIN PROBLEM", "D", "P", (str(BIN),)) is None


def test_shell_syntax_around_the_wrapper_is_not_a_wrapper_call(tmp_path):
    marker = tmp_path / "marker"
    for command in hostile_commands(marker, tmp_path / "none")[:7]:
        assert wrapper_call(command, "D", "P", (str(BIN),)) is None, command


def test_what_a_request_may_carry_by_default():
    for accepted in (
        "embedded",
        "",
        "  embedded ",
        CONFIGURED,
        f"timeout 3 {BIN}/popf -n DOMAIN PROBLEM",
        f"{BIN}/Metric-FF -o DOMAIN -f PROBLEM",
        f"timeout -s KILL 1m {BIN}/ff -o DOMAIN -f PROBLEM",
    ):
        assert policy().refusal(accepted) is None, accepted
    own = RequestCommandPolicy(configured="/opt/popf/popf -n DOMAIN PROBLEM", wrapper_folders=())
    assert own.refusal("/opt/popf/popf -n DOMAIN PROBLEM") is None
    assert own.refusal("/opt/popf/popf DOMAIN PROBLEM") is not None


def test_the_refusal_says_what_is_accepted_and_how_to_allow_more():
    refusal = policy().refusal("cat /etc/passwd # DOMAIN PROBLEM")
    assert refusal is not None
    assert "'cat /etc/passwd # DOMAIN PROBLEM'" in refusal
    assert "embedded" in refusal and CONFIGURED in refusal and str(BIN) in refusal
    assert f"~{ALLOW_REQUEST_COMMANDS}" in refusal and "true" in refusal


def test_with_the_parameter_set_request_commands_run_as_in_rosplan(tmp_path):
    marker = tmp_path / "marker"
    command = f"touch {marker} # DOMAIN PROBLEM"
    assert policy(allow=True).refusal(command) is None
    result = Planners().plan(PlanningRequest("D", "P", str(tmp_path) + "/", command, timeout=10))
    assert marker.exists() and not result.found


def test_the_default_is_to_refuse():
    assert RequestCommandPolicy(configured="embedded", wrapper_folders=()).refusal("true") is not None
