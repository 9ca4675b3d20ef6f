"""Fast Downward run on PDDL files, without unified-planning in between.

The driver and search binary come with the ``up-fast-downward`` package; calling them directly
spares unified-planning's PDDL reading and writing, which take seconds on a building-sized problem
where the translator and the search take a fraction of one.

Without a metric the first plan of ``lama-first`` is returned.  With one, the anytime
``seq-sat-lama-2011`` search writes ever cheaper plans (``sas_plan.1``, ``sas_plan.2``, ...); the
run is stopped once no cheaper plan came within the quiet window, or at the deadline, and the last
plan is returned.  The window counts the search's processor time, not the clock's, so that a busy
machine does not cut the search short.  Neither search proves its plan cost-optimal (their
heuristics are inadmissible).
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

FIRST_PLAN_ALIAS = "lama-first"
ANYTIME_ALIAS = "seq-sat-lama-2011"
# The driver's exit codes (Fast Downward's documented values).
_TRANSLATE_UNSOLVABLE = 10
_SEARCH_UNSOLVABLE = 11
_INPUT_ERRORS = {31, 33, 36}
_UNSUPPORTED = {34, 37}
_COST = re.compile(r";\s*cost\s*=\s*([0-9.eE+-]+)")
_POLL = 0.02


@dataclass
class SearchResult:
    status: str  # "solved", "unsolvable", "timeout", "unsupported", "input_error", "failed"
    plan: list[tuple[str, tuple[str, ...]]] = field(default_factory=list)
    cost: float | None = None
    first_cost: float | None = None
    improvements: int = 0
    stopped_by_window: bool = False
    message: str = ""


def driver() -> Path | None:
    """The Fast Downward driver script, or None when ``up-fast-downward`` is not installed."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    script = Path(next(iter(spec.submodule_search_locations))) / "downward" / "fast-downward.py"
    return script if script.exists() else None


def read_plan(text: str) -> tuple[list[tuple[str, tuple[str, ...]]], float | None]:
    """The steps of an ``sas_plan`` file and its cost line."""
    steps = []
    cost = None
    for line in text.splitlines():
        line = line.strip()
        if line.startswith("("):
            words = line.strip("()").split()
            steps.append((words[0], tuple(words[1:])))
        elif (match := _COST.match(line)) is not None:
            cost = float(match.group(1))
    return steps, cost


def search(
    domain: Path, problem: Path, metric: bool, timeout: float, quiet_window: float, alias: str = ""
) -> SearchResult:
    """Fast Downward's plan; ``alias`` another of its configurations (anytime ones write numbered
    plans: name them with ``metric``)."""
    script = driver()
    if script is None:
        return SearchResult("unsupported", message="up-fast-downward is not installed")
    with tempfile.TemporaryDirectory(prefix="plp_fd_") as work:
        alias = alias or (ANYTIME_ALIAS if metric else FIRST_PLAN_ALIAS)
        command = [
            sys.executable,
            str(script),
            "--alias",
            alias,
            str(domain.resolve()),
            str(problem.resolve()),
        ]
        with open(Path(work) / "log", "w") as log:
            process = subprocess.Popen(
                command, cwd=work, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
            )
            result = _watch(process, Path(work), metric, time.monotonic() + timeout, quiet_window)
        if result.status == "failed":
            result.message = log_tail((Path(work) / "log").read_text(errors="replace"))
        return result


def _watch(
    process: subprocess.Popen, work: Path, anytime: bool, deadline: float, quiet_window: float
) -> SearchResult:
    result = SearchResult("failed")
    group_cpu = _GroupCpu(process.pid)
    seen = 0
    last_improvement = 0.0  # processor seconds of the search when the last plan came
    while True:
        code = process.poll()
        plans = _plans(work)
        if len(plans) > seen:
            for path in plans[seen:]:
                steps, cost = read_plan(path.read_text())
                if result.first_cost is None:
                    result.first_cost = cost
                elif cost is not None and result.cost is not None and cost < result.cost:
                    result.improvements += 1
                result.plan, result.cost = steps, cost
            seen = len(plans)
            last_improvement = group_cpu.seconds()
        if code is not None:
            break
        now = time.monotonic()
        if seen and anytime and group_cpu.seconds() - last_improvement >= quiet_window:
            result.stopped_by_window = True
            _stop(process)
            break
        if now >= deadline:
            _stop(process)
            return _finish(result, "timeout")
        time.sleep(_POLL)
    code = process.returncode
    if result.plan or seen:
        return _finish(result, "solved")
    if code in (_TRANSLATE_UNSOLVABLE, _SEARCH_UNSOLVABLE):
        return _finish(result, "unsolvable")
    if code in _INPUT_ERRORS:
        return _finish(result, "input_error")
    if code in _UNSUPPORTED:
        return _finish(result, "unsupported")
    result.message = f"exit status {code}"
    return result


def _finish(result: SearchResult, status: str) -> SearchResult:
    result.status = status
    return result


def _plans(work: Path) -> list[Path]:
    """The plans written so far: ``sas_plan``, or an anytime search's ``sas_plan.1``, ``.2``, ..."""
    numbered = sorted(
        (p for p in work.glob("sas_plan.*") if p.suffix[1:].isdigit()), key=lambda p: int(p.suffix[1:])
    )
    plans = [p for p in numbered if _complete(p)]
    single = work / "sas_plan"
    return plans or ([single] if single.exists() and _complete(single) else [])


def _complete(path: Path) -> bool:
    """FD writes the cost line last: a plan without it is still being written."""
    with contextlib.suppress(OSError):
        return "; cost" in path.read_text()
    return False


_TICKS = os.sysconf("SC_CLK_TCK")
# Seconds after which /proc is read whole again for processes that joined the group.
_RESCAN = 0.5


class _GroupCpu:
    """Processor seconds used so far by the living processes of a process group.

    Finding the members reads every process's stat file, a few milliseconds on a machine running a
    hundred processes, which every poll of the quiet window would pay; so the members found are kept
    and only theirs are read, and the whole of /proc again after ``_RESCAN`` seconds.  A process
    that joined in between counts from the next scan on: the window can only come later, never
    sooner (the anytime search runs in one process, which has written the first plan when the
    window starts).
    """

    def __init__(self, group: int) -> None:
        self.group = group
        self._candidates: list[str] = []
        self._scanned: float | None = None

    def seconds(self) -> float:
        now = time.monotonic()
        if self._scanned is None or now - self._scanned >= _RESCAN:
            self._candidates = [entry.name for entry in os.scandir("/proc") if entry.name.isdigit()]
            self._scanned = now
        total = 0
        members = []
        for pid in self._candidates:
            with contextlib.suppress(OSError, IndexError, ValueError):
                with open(f"/proc/{pid}/stat") as stat:
                    fields = stat.read().rsplit(")", 1)[1].split()
                if int(fields[2]) == self.group:  # pgrp; then utime and stime, 14th and 15th of the line
                    total += int(fields[11]) + int(fields[12])
                    members.append(pid)
        self._candidates = members
        return total / _TICKS


def _stop(process: subprocess.Popen) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.killpg(process.pid, signal.SIGKILL)
    process.wait()


def log_tail(text: str, count: int = 3) -> str:
    lines = [line.strip() for line in text.strip().splitlines() if line.strip()]
    return " | ".join(lines[-count:]) if lines else "no output"
