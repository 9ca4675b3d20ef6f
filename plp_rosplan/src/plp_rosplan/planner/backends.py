"""Planners behind ``planning_server``: the embedded planner (``portfolio``), or any external command.

Both give a ``PlanningResult`` whose ``outcome`` tells apart a plan, "no plan exists", a timeout, a
crashed planner and a rejected input, so that the node can say which one happened instead of
returning a silent empty plan.  Both leave the planner's output in ``<data_path>plan.pddl`` as ROSPlan
does.
"""

from __future__ import annotations

import json
import os
import re
import select
import signal
import subprocess
import sys
import threading
import time
from dataclasses import asdict, dataclass, fields, replace
from enum import Enum
from pathlib import Path
from typing import Protocol

import plp_rosplan
from plp_rosplan.plans.plan_lines import read_planner_output

EMBEDDED = "embedded"  # planner_command value (or "") that selects the embedded planner
PLAN_FILE = "plan.pddl"
_PLACEHOLDERS = re.compile(r"DOMAIN|PROBLEM")
_TIMEOUT_EXIT = 124  # exit status of coreutils timeout(1), as in ROSPlan's "timeout 10 popf ..." commands
# A request sent before the worker's ready line waits for its start-up, which is not the request's fault.
_WORKER_START_ALLOWANCE = 60.0
# With a metric, the embedded planner returns its cheapest plan once no cheaper one came for this long
# (Fast Downward improves within tenths of a second; a replan should take about one).
DEFAULT_QUIET_WINDOW = 0.5


class Outcome(str, Enum):
    PLAN_FOUND = "plan_found"
    NO_PLAN = "no_plan"
    TIMEOUT = "timeout"
    CRASHED = "crashed"
    INVALID_INPUT = "invalid_input"
    NOT_INSTALLED = "not_installed"  # the engine asked for, or every engine for the problem, is missing


@dataclass(frozen=True)
class PlanningResult:
    outcome: Outcome
    plan: str = ""  # POPF-style plan lines when a plan was found
    message: str = ""
    planner: str = ""
    seconds: float = 0.0
    warnings: tuple[str, ...] = ()  # e.g. the metric was ignored: worth a warning even with a plan
    quality: str = ""  # with a metric: the plan's cost, the improvements seen and why the search stopped
    notes: tuple[str, ...] = ()  # the engines not used, and why
    route: str = ""  # how a temporal problem was planned: scheduled from a classical plan, or in time

    @property
    def found(self) -> bool:
        return self.outcome is Outcome.PLAN_FOUND

    def describe(self) -> str:
        """One log line: which planner, what happened, in how long, and why no other engine."""
        actions = len(self.plan.splitlines())
        quality = f"; {self.quality}" if self.quality else ""
        what = {
            Outcome.PLAN_FOUND: f"plan found ({actions} actions{quality})",
            Outcome.NO_PLAN: "no plan exists for this problem",
            Outcome.TIMEOUT: "planner timed out",
            Outcome.CRASHED: "planner crashed",
            Outcome.INVALID_INPUT: "planner rejected its input",
            Outcome.NOT_INSTALLED: "planner not installed",
        }[self.outcome]
        detail = f": {self.message}" if self.message and not self.found else ""
        route = f" [{self.route}]" if self.route else ""
        others = f" | {'; '.join(self.notes)}" if self.notes else ""
        return f"{self.planner or 'planner'}{route}: {what} after {self.seconds:.2f} s{detail}{others}"

    def to_json(self) -> dict:
        return {**asdict(self), "outcome": self.outcome.value}

    @classmethod
    def from_json(cls, reply: dict) -> PlanningResult:
        known = {f.name for f in fields(cls)}
        values = {k: v for k, v in reply.items() if k in known}
        values["outcome"] = Outcome(values.get("outcome", Outcome.CRASHED.value))
        for name in ("warnings", "notes"):
            values[name] = tuple(values.get(name, ()))
        return cls(**values)


class Planner(Protocol):
    """What ``Planners`` asks of a planner: a result for a request, and closing down."""

    def plan(self, request: PlanningRequest) -> PlanningResult: ...

    def close(self) -> None: ...


@dataclass(frozen=True)
class PlanningRequest:
    domain_path: str
    problem_path: str
    data_path: str
    planner_command: str = EMBEDDED
    timeout: float = 60.0
    quiet_window: float = DEFAULT_QUIET_WINDOW  # embedded planner, problems with a metric
    engine: str = ""  # embedded planner: one engine of ``engine_registry`` instead of the portfolio

    @property
    def plan_file(self) -> Path:
        return Path(with_trailing_slash(self.data_path) + PLAN_FILE)

    @property
    def embedded(self) -> bool:
        return self.planner_command.strip() in ("", EMBEDDED)


def worker_python() -> str:
    """The project virtualenv's interpreter when active (it has unified-planning), else this one.

    ROS relay scripts run nodes with the system interpreter even when the virtualenv is active.
    """
    venv = os.environ.get("VIRTUAL_ENV")
    candidate = os.path.join(venv, "bin", "python") if venv else ""
    return candidate if candidate and os.access(candidate, os.X_OK) else sys.executable


def with_trailing_slash(path: str) -> str:
    return path if path.endswith("/") else path + "/"


def substitute_placeholders(command: str, domain_path: str, problem_path: str) -> str:
    """Every ``DOMAIN`` and ``PROBLEM`` replaced in one pass, so a path is never substituted again."""
    return _PLACEHOLDERS.sub(lambda m: domain_path if m.group(0) == "DOMAIN" else problem_path, command)


class EmbeddedPlanner:
    """Client of the worker process (``embedded_worker``); the worker is restarted if it dies."""

    def __init__(self, python: str | None = None):
        self._python = python or worker_python()
        self._worker: subprocess.Popen | None = None
        self._ready = False
        self._received = b""
        self._lock = threading.Lock()

    def start(self) -> None:
        """Starts loading the engines now, so the first request does not wait for it."""
        with self._lock:
            self._ensure_worker()

    def close(self) -> None:
        with self._lock:
            if self._worker is not None and self._worker.poll() is None and self._worker.stdin is not None:
                self._worker.stdin.close()
                try:
                    self._worker.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    self._worker.kill()
                    self._worker.wait()
            self._worker = None

    def plan(self, request: PlanningRequest) -> PlanningResult:
        started = time.monotonic()
        with self._lock:
            reply = self._ask(
                {
                    "domain": request.domain_path,
                    "problem": request.problem_path,
                    "timeout": request.timeout,
                    "quiet_window": request.quiet_window,
                    "engine": request.engine,
                },
                request.timeout,
            )
        answer = PlanningResult.from_json(reply)
        planner = f"embedded {answer.planner}" if answer.planner else "embedded planner"
        result = replace(answer, planner=planner, seconds=time.monotonic() - started)
        _write_plan_file(request.plan_file, result)
        return result

    def _ensure_worker(self) -> subprocess.Popen:
        if self._worker is not None and self._worker.poll() is None:
            return self._worker
        package_root = str(Path(plp_rosplan.__file__).resolve().parents[1])
        environment = dict(os.environ)
        environment["PYTHONPATH"] = os.pathsep.join(
            p for p in (package_root, environment.get("PYTHONPATH", "")) if p
        )
        self._worker = subprocess.Popen(
            [self._python, "-m", "plp_rosplan.planner.embedded_worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=environment,
            bufsize=0,
        )
        self._ready = False
        self._received = b""
        return self._worker

    def _ask(self, request: dict, timeout: float) -> dict:
        worker = self._ensure_worker()
        allowance = timeout + 5.0 + (0.0 if self._ready else _WORKER_START_ALLOWANCE)
        deadline = time.monotonic() + allowance
        try:
            if worker.stdin is None or worker.stdout is None:
                raise BrokenPipeError
            worker.stdin.write((json.dumps(request) + "\n").encode())
            while True:
                message = json.loads(self._next_line(worker.stdout.fileno(), deadline))
                if message.get("ready"):
                    self._ready = True
                    continue
                return message
        except (BrokenPipeError, EOFError, json.JSONDecodeError, TimeoutError) as error:
            worker.kill()
            worker.wait()
            self._worker = None
            reason = "did not answer in time" if isinstance(error, TimeoutError) else "exited"
            return {
                "outcome": Outcome.CRASHED.value,
                "message": f"the embedded planner worker {reason} (status {worker.returncode}); "
                "it is restarted for the next request",
            }

    def _next_line(self, fd: int, deadline: float) -> bytes:
        """The next reply line; the worker's pipe is read raw so no line hides in a buffer."""
        while b"\n" not in self._received:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([fd], [], [], remaining)[0]:
                raise TimeoutError
            chunk = os.read(fd, 65536)
            if not chunk:
                raise EOFError
            self._received += chunk
        line, _, self._received = self._received.partition(b"\n")
        return line


def plan_with_command(request: PlanningRequest) -> PlanningResult:
    """ROSPlan's external planner call: ``<command> > <data_path>plan.pddl`` through /bin/sh."""
    command = substitute_placeholders(request.planner_command, request.domain_path, request.problem_path)
    planner = _planner_name(command)
    request.plan_file.parent.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    with open(request.plan_file, "w") as output:
        process = subprocess.Popen(
            ["/bin/sh", "-c", command],
            stdout=output,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        try:
            _, errors = process.communicate(timeout=request.timeout)
            killed = False
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            _, errors = process.communicate()
            killed = True
    seconds = time.monotonic() - started
    text = request.plan_file.read_text(errors="replace")
    parsed = read_planner_output(text)
    tail = _last_lines(errors or text)
    if parsed.solved:
        return PlanningResult(Outcome.PLAN_FOUND, parsed.plan, "", planner, seconds)
    if killed or process.returncode == _TIMEOUT_EXIT:
        limit = f"{request.timeout:g} s" if killed else "the command's own limit"
        return PlanningResult(Outcome.TIMEOUT, "", f"no plan within {limit}", planner, seconds)
    if process.returncode < 0 or process.returncode > 128:
        signal_number = -process.returncode if process.returncode < 0 else process.returncode - 128
        return PlanningResult(
            Outcome.CRASHED, "", f"killed by signal {signal_number}; {tail}", planner, seconds
        )
    if process.returncode == 127:
        return PlanningResult(Outcome.CRASHED, "", f"command not found: {command!r}", planner, seconds)
    return PlanningResult(
        Outcome.NO_PLAN,
        "",
        f"exit status {process.returncode}, no plan in the output; {tail}",
        planner,
        seconds,
    )


def _planner_name(command: str) -> str:
    """The program a command runs, for log lines: ``timeout 10 /opt/popf -n ...`` → ``popf``."""
    words = command.split()
    if words[:1] == ["timeout"]:
        words = words[2:]
    return os.path.basename(words[0]) if words else "planner"


def _last_lines(text: str, count: int = 3) -> str:
    lines = [line.strip() for line in text.strip().splitlines() if line.strip()]
    return " | ".join(lines[-count:]) if lines else "no output"


def _write_plan_file(path: Path, result: PlanningResult) -> None:
    """The embedded planner's output, in a form ``read_planner_output`` reads back."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if result.found:
        path.write_text(f"; Plan found by {result.planner}\n; Time {result.seconds:.2f}\n{result.plan}")
    else:
        path.write_text(f"; {result.describe()}\n")


class CommandPlanner:
    """Any planner run as a shell command (ROSPlan's ``planner_command``)."""

    def plan(self, request: PlanningRequest) -> PlanningResult:
        return plan_with_command(request)

    def close(self) -> None:
        """Each command is its own process: nothing stays running."""


class Planners:
    """The planner for each request: the embedded one, or the request's external command."""

    def __init__(self, embedded: EmbeddedPlanner | None = None):
        self.embedded = embedded or EmbeddedPlanner()
        self.command = CommandPlanner()

    def planner_for(self, request: PlanningRequest) -> Planner:
        return self.embedded if request.embedded else self.command

    def plan(self, request: PlanningRequest) -> PlanningResult:
        return self.planner_for(request).plan(request)

    def close(self) -> None:
        self.embedded.close()
        self.command.close()
