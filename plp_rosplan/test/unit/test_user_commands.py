"""Every shipped program answers to the command a user types for it: ``rosrun PKG NAME`` finds
exactly one program (``roslaunch PKG FILE`` is held to the same in test_shipped_launch_files.py).

rosrun searches a package's whole folder, so a program name used twice anywhere in it makes it stop
to ask which one.  The commands run as users run them, in the built workspace's environment
(``source env.sh``); no master is needed.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2]
REPOSITORY = PACKAGE.parent
ROSPLAN_PACKAGES = REPOSITORY / "rosplan_packages"

if shutil.which("rosrun") is None:
    pytest.skip("rosrun is not on PATH (source env.sh)", allow_module_level=True)
if not os.environ.get("PLP_ROSPLAN_WS"):
    pytest.skip("the built workspace is not sourced (source env.sh)", allow_module_level=True)


def shipped_programs() -> list[tuple[str, str]]:
    """(package, name) of every program a user may start with rosrun: plp_rosplan's scripts, the
    ROSPlan-named packages' scripts and common/bin programs, and the relays their builds write."""
    found = [
        ("plp_rosplan", p.name) for p in sorted((PACKAGE / "scripts").iterdir()) if os.access(p, os.X_OK)
    ]
    for package in sorted(p for p in ROSPLAN_PACKAGES.iterdir() if (p / "package.xml").is_file()):
        for folder in (package / "scripts", package / "common" / "bin"):
            if folder.is_dir():
                found += [(package.name, p.name) for p in sorted(folder.iterdir()) if os.access(p, os.X_OK)]
        relays = Path(os.environ["PLP_ROSPLAN_WS"]) / "devel" / "lib" / package.name
        if relays.is_dir():
            found += [(package.name, p.name) for p in sorted(relays.iterdir()) if os.access(p, os.X_OK)]
    return found


def run(command: list[str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(command, capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=120)


def test_the_programs_are_all_found():
    programs = set(shipped_programs())
    assert {("plp_rosplan", "plp"), ("rosplan_planning_system", "popf")} <= programs
    assert ("rosplan_planning_system", "pddl_esterel_plan_dispatcher") in programs
    assert {("plp_rosplan", "dashboard"), ("rosplan_rqt", "esterel_plan_viewer.py")} <= programs


def test_rosrun_package_name_finds_exactly_one_program():
    cases = shipped_programs()
    with ThreadPoolExecutor(8) as pool:
        answers = list(pool.map(lambda case: run(["rosrun", "--prefix", "echo", *case]), cases))
    wrong = [
        f"rosrun {package} {name}: {answer.stdout.strip() or answer.stderr.strip()}"
        for (package, name), answer in zip(cases, answers)
        if answer.returncode != 0
        or len(answer.stdout.split()) != 1
        or Path(answer.stdout.strip()).name != name
    ]
    assert wrong == []


@pytest.mark.parametrize(
    ("package", "name", "usage"),
    [
        ("plp_rosplan", "dashboard", "usage: dashboard [-h] [--port PORT] [--bind ADDRESS]"),
        # the name ROSPlan launch files start the Esterel plan viewer by
        ("rosplan_rqt", "esterel_plan_viewer.py", "usage: esterel_plan_viewer.py [-h] [--port PORT]"),
    ],
)
def test_the_dashboard_programs_answer_help_as_typed(package, name, usage):
    answer = run(["rosrun", package, name, "--help"])
    assert answer.returncode == 0, answer.stderr
    assert answer.stdout.startswith(usage)
    assert "127.0.0.1" in answer.stdout
