"""ENHSP run on PDDL files, without unified-planning in between.

The jar comes with the ``up-enhsp`` package.  Through unified-planning, a numeric problem costs the
import of unified-planning (1-1.5 s on this size of machine), its PDDL reading and writing, and only
then ENHSP's own 0.3-0.4 s; ROSPlan users give their planner 3 s in all.  So the numeric routes run
the jar on the files plp_rosplan's writer wrote, with the configuration unified-planning's ``enhsp``
engine uses (greedy best-first search on the additive heuristic), and read its plan file.  ENHSP
exits 0 whether it finds a plan or proves there is none: its console output tells them apart.
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path

from plp_rosplan.planner.backends import Outcome, PlanningResult
from plp_rosplan.planner.fast_downward import log_tail
from plp_rosplan.plans.plan_lines import format_plan_line

SEARCH = ("-h", "hadd", "-s", "gbfs")
_SOLVED = "Problem Solved"
_UNSOLVABLE = "unsolvable"  # "Unsolvable Problem" from grounding, "Problem unsolvable" from the search
_SYNTAX = "Syntax Error"
_STEP = 0.001  # as POPF prints classical plans: one action per millisecond


def jar() -> Path | None:
    """ENHSP's jar, or None when ``up-enhsp`` or Java is not installed (found without importing
    ``up_enhsp``, which imports unified-planning)."""
    spec = importlib.util.find_spec("up_enhsp")
    if spec is None or not spec.submodule_search_locations or shutil.which("java") is None:
        return None
    path = Path(next(iter(spec.submodule_search_locations))) / "ENHSP" / "enhsp.jar"
    return path if path.exists() else None


def search(domain: Path, problem: Path, timeout: float, name: str = "enhsp") -> PlanningResult:
    """ENHSP's first plan as POPF lines (a classical plan, one action per millisecond)."""
    path = jar()
    if path is None:
        return PlanningResult(
            Outcome.NOT_INSTALLED, message="up-enhsp (or java) is not installed", planner=name
        )
    with tempfile.TemporaryDirectory(prefix="plp_enhsp_") as work:
        plan_file = Path(work) / "plan"
        command = [
            "java",
            "-XX:+UseSerialGC",  # one search thread: the parallel collector's threads only compete
            "-jar",
            str(path),
            "-o",
            str(domain.resolve()),
            "-f",
            str(problem.resolve()),
            "-sp",
            str(plan_file),
            "-npm",
            *SEARCH,
        ]
        log_file = Path(work) / "log"
        with open(log_file, "w") as log:
            process = subprocess.Popen(
                command, cwd=work, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
            )
            finished = _wait(process, time.monotonic() + timeout)
        output = log_file.read_text(errors="replace")
        if not finished:
            return PlanningResult(Outcome.TIMEOUT, planner=name)
        if _SOLVED in output:
            steps = plan_file.read_text(errors="replace").splitlines() if plan_file.exists() else []
            return PlanningResult(Outcome.PLAN_FOUND, plan=_popf_lines(steps), planner=name)
        if _UNSOLVABLE in output.lower():
            return PlanningResult(
                Outcome.NO_PLAN, message="enhsp reports the problem unsolvable", planner=name
            )
        outcome = Outcome.INVALID_INPUT if _SYNTAX in output else Outcome.CRASHED
        return PlanningResult(outcome, message=f"enhsp: {log_tail(output, 2)}", planner=name)


def _popf_lines(steps: list[str]) -> str:
    lines: list[str] = []
    for step in (s.strip() for s in steps):
        if not step.startswith("("):
            continue
        words = step.strip("()").split()
        lines.append(format_plan_line(len(lines) * _STEP, words[0], words[1:], _STEP))
    return "".join(lines)


def _wait(process: subprocess.Popen, deadline: float) -> bool:
    """True when the process ended by itself before ``deadline``; else it is killed, with its group."""
    try:
        process.wait(timeout=max(deadline - time.monotonic(), 0.0))
        return True
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait()
        return False
