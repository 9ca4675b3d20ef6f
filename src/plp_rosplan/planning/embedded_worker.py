"""The embedded planner's worker process: unified-planning loaded once, one forked child per request.

Importing unified-planning and its engines takes seconds, and its engines cannot be interrupted from
inside the process.  So this worker imports everything once and then, per request, forks a child that
parses, solves and reports; the worker kills the child's whole process group when the time is up.
A request costs a fork instead of an interpreter start, and a timeout really stops the search.

A problem with a metric that aries takes gets the cheapest plan aries finds (``cost_search``: it
stops once no cheaper plan came within ``quiet_window`` seconds); any other gets the engine's first.

Protocol (one JSON object per line): the worker prints ``{"ready": true}`` once loaded; each request
``{"domain": path, "problem": path, "timeout": seconds, "quiet_window": seconds}`` on stdin gets one
reply on stdout ``{"outcome": ..., "plan": popf_text, "message": text, "engine": name,
"warnings": [text], "quality": text}`` (``quality``: the cost search's cost, improvements and why it
stopped), outcome being one of the ``plp_rosplan.planning.planners.Outcome`` values.
"""

from __future__ import annotations

import contextlib
import json
import os
import select
import signal
import sys
import time
import traceback
import warnings
from dataclasses import dataclass, field

from unified_planning.engines import CompilationKind
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.io import PDDLReader
from unified_planning.plans import SequentialPlan, TimeTriggeredPlan
from unified_planning.shortcuts import Compiler, OneshotPlanner, get_environment

from plp_rosplan.planning.cost_search import cheapest_plan
from plp_rosplan.planning.plan_text import format_plan_line

# A sequential plan is printed like POPF prints classical plans: one action per millisecond.
SEQUENTIAL_STEP = 0.001
_SOLVED = {Status.SOLVED_SATISFICING, Status.SOLVED_OPTIMALLY}
_UNSOLVABLE = {Status.UNSOLVABLE_PROVEN, Status.UNSOLVABLE_INCOMPLETELY}
_REPLY_MARGIN = 1.0  # seconds the cost-optimising search leaves to the reply (aries overruns a little)
# tamer first: it answers "unsolvable" quickly where aries searches until the timeout; aries for
# metrics and action costs, which tamer rejects.
_PLAIN_ORDER = ("tamer", "aries")
_METRIC_ORDER = ("aries", "tamer")
# What unified-planning's own compilers remove, in the order they are applied (removing a forall
# effect may leave conditional effects behind).  aries and tamer reject all of these, which
# PLP-compiled domains use.
_COMPILATIONS = (
    (
        CompilationKind.QUANTIFIERS_REMOVING,
        "quantifiers",
        frozenset({"FORALL_EFFECTS", "EXISTENTIAL_CONDITIONS", "UNIVERSAL_CONDITIONS"}),
    ),
    (CompilationKind.CONDITIONAL_EFFECTS_REMOVING, "conditional effects", frozenset({"CONDITIONAL_EFFECTS"})),
)


class UnsupportedProblem(Exception):
    """No installed engine can solve the problem, even after compiling away what can be."""


@dataclass
class EngineChoice:
    engine: str
    problem: object  # what the engine is given
    compilations: list = field(default_factory=list)  # CompilerResults, in the order applied
    removed: list[str] = field(default_factory=list)  # what they removed, for the log
    warnings: list[str] = field(default_factory=list)

    @property
    def label(self) -> str:
        """The engine, and what was compiled away for it."""
        if not self.removed:
            return self.engine
        return f"{self.engine} (after compiling away {' and '.join(self.removed)})"

    def original_plan(self, plan):
        """The plan in the domain's own actions: compiled actions mapped back, last compilation first."""
        for result in reversed(self.compilations):
            plan = plan.replace_action_instances(result.map_back_action_instance)
        return plan


def _configure_environment() -> None:
    environment = get_environment()
    environment.credits_stream = None
    # ROSPlan domains reuse type names as object names (amazon: "driver - driver").
    environment.error_used_name = False
    warnings.filterwarnings("ignore", category=UserWarning, module="unified_planning")


def _supporting_engine(problem) -> str:
    """The first installed engine that supports the problem, or ""."""
    factory = get_environment().factory
    kind = problem.kind
    for name in _METRIC_ORDER if kind.has_quality_metrics() else _PLAIN_ORDER:
        if name in factory.engines and factory.engine(name).supports(kind):
            return name
    return ""


def choose_engine(problem) -> EngineChoice:
    """An engine for the problem as read; else for the problem with quantifiers and conditional
    effects compiled away; else, the last resort, without its metric (a warning says so)."""
    name = _supporting_engine(problem)
    if name:
        return EngineChoice(name, problem)
    choice = EngineChoice("", problem)
    for compilation_kind, removed, features in _COMPILATIONS:
        if features & set(choice.problem.kind.features):
            with Compiler(problem_kind=choice.problem.kind, compilation_kind=compilation_kind) as compiler:
                result = compiler.compile(choice.problem, compilation_kind)
            choice.problem = result.problem
            choice.compilations.append(result)
            choice.removed.append(removed)
    choice.engine = _supporting_engine(choice.problem) if choice.compilations else ""
    if not choice.engine and choice.problem.kind.has_quality_metrics():
        without_metric = choice.problem.clone()
        without_metric.clear_quality_metrics()
        engine = _supporting_engine(without_metric)
        if engine:
            choice.problem, choice.engine = without_metric, engine
            choice.warnings.append(
                f"metric ignored: no installed engine supports it with this problem; "
                f"{engine} plans without it"
            )
    if not choice.engine:
        compiled = f" after compiling away {' and '.join(choice.removed)}" if choice.removed else ""
        raise UnsupportedProblem(
            f"no installed unified-planning engine ({', '.join(_PLAIN_ORDER)}) supports this problem"
            f"{compiled} "
            f"(features: {', '.join(sorted(choice.problem.kind.features))})"
        )
    return choice


def plan_text(plan) -> str:
    if plan is None:
        return ""
    if isinstance(plan, TimeTriggeredPlan):
        return "".join(
            format_plan_line(
                float(start),
                action.action.name,
                [str(p) for p in action.actual_parameters],
                SEQUENTIAL_STEP if duration is None else float(duration),
            )
            for start, action, duration in plan.timed_actions
        )
    if isinstance(plan, SequentialPlan):
        return "".join(
            format_plan_line(
                index * SEQUENTIAL_STEP,
                action.action.name,
                [str(p) for p in action.actual_parameters],
                SEQUENTIAL_STEP,
            )
            for index, action in enumerate(plan.actions)
        )
    raise RuntimeError(f"the engine returned a {type(plan).__name__}, which has no POPF text form")


def solve(domain_path: str, problem_path: str, timeout: float, quiet_window: float) -> dict:
    """Runs in the forked child: everything that can go wrong is turned into a reply."""
    started = time.monotonic()
    try:
        problem = PDDLReader().parse_problem(domain_path, problem_path)
    except Exception as error:  # the reader raises many types for bad PDDL; all mean "fix the input"
        return {"outcome": "invalid_input", "message": f"{problem_path}: {error}".strip()}
    try:
        choice = choose_engine(problem)
    except UnsupportedProblem as error:
        return {"outcome": "invalid_input", "message": f"{problem_path}: {error}"}
    except Exception:
        return {
            "outcome": "crashed",
            "message": "compiling the problem for the engines failed: "
            + traceback.format_exc(limit=3).strip(),
        }
    # aries writes a log file per run into /tmp unless it is given a stream (tamer warns if given one)
    with open(os.devnull, "w") as engine_output:
        try:
            if choice.engine == "aries" and choice.problem.kind.has_quality_metrics():
                # the child must answer before the worker kills it at the timeout
                deadline = started + timeout - min(_REPLY_MARGIN, timeout / 4)
                return _cheapest(choice, quiet_window, deadline, timeout, engine_output)
            return _first(choice, engine_output)
        except Exception:
            return {
                "outcome": "crashed",
                "engine": choice.label,
                "message": traceback.format_exc(limit=3).strip(),
            }


def _first(choice: EngineChoice, engine_output) -> dict:
    """The engine's first plan."""
    with OneshotPlanner(name=choice.engine) as planner:
        result = planner.solve(
            choice.problem, output_stream=engine_output if choice.engine == "aries" else None
        )
    plan = choice.original_plan(result.plan) if result.status in _SOLVED else None
    logs = [str(m.message) for m in result.log_messages or ()]
    reply = {"engine": choice.label, "warnings": choice.warnings, "message": "; ".join(logs)}
    if plan is not None:
        return {**reply, "outcome": "plan_found", "plan": plan_text(plan)}
    if result.status in _UNSOLVABLE:
        return {**reply, "outcome": "no_plan", "message": f"{choice.engine} reports {result.status.name}"}
    if result.status == Status.TIMEOUT:
        return {**reply, "outcome": "timeout"}
    return {**reply, "outcome": "crashed", "message": f"{choice.engine} ended with {result.status.name}"}


def _cheapest(
    choice: EngineChoice, quiet_window: float, deadline: float, timeout: float, engine_output
) -> dict:
    """The cheapest plan aries finds (``cost_search``)."""
    search = cheapest_plan(choice.problem, quiet_window, deadline, engine_output)
    warnings = list(choice.warnings)
    if search.failures:
        warnings.append(f"aries died searching {'; '.join(search.failures)}; other depths were searched")
    reply = {"engine": choice.label, "warnings": warnings}
    if search.plan is None and search.gave_up:
        warnings.append("the cost search gave up; aries was asked for any plan instead")
        return {**_first(choice, engine_output), "warnings": warnings}
    if search.plan is not None:
        return {
            **reply,
            "outcome": "plan_found",
            "plan": plan_text(choice.original_plan(search.plan)),
            "quality": search.describe(),
        }
    if search.proven_unsolvable:
        return {**reply, "outcome": "no_plan", "message": f"aries reports {search.status.name}"}
    if search.ran_out_of_time:
        return {
            **reply,
            "outcome": "timeout",
            "message": f"no plan within {timeout:g} s ({search.describe()})",
        }
    return {**reply, "outcome": "crashed", "message": f"aries ended with {search.status.name}"}


def _run_child(write_fd: int, request: dict) -> None:
    os.setpgid(0, 0)  # engines may start helper processes (aries does): kill them with the child
    # stdout is the reply channel of the worker: engine chatter must not reach it.
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        reply = solve(
            request["domain"], request["problem"], float(request["timeout"]), float(request["quiet_window"])
        )
    except BaseException:
        reply = {"outcome": "crashed", "message": traceback.format_exc(limit=3).strip()}
    with os.fdopen(write_fd, "w") as pipe:
        json.dump(reply, pipe)
    os._exit(0)


def _wait_for_child(pid: int, read_fd: int, timeout: float) -> dict:
    deadline = time.monotonic() + timeout
    chunks: list[bytes] = []
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            _kill_group(pid)
            os.waitpid(pid, 0)
            return {"outcome": "timeout", "message": f"no plan within {timeout:g} s; search stopped"}
        readable, _, _ = select.select([read_fd], [], [], remaining)
        if not readable:
            continue
        chunk = os.read(read_fd, 65536)
        if not chunk:
            break
        chunks.append(chunk)
    _, status = os.waitpid(pid, 0)
    _kill_group(pid)  # what the engine left running (a search cut short by the quiet window)
    if chunks:
        try:
            return json.loads(b"".join(chunks))
        except json.JSONDecodeError:
            pass
    if os.WIFSIGNALED(status):
        return {
            "outcome": "crashed",
            "message": f"planner process killed by signal {signal.Signals(os.WTERMSIG(status)).name}",
        }
    return {"outcome": "crashed", "message": f"planner process exited with status {os.WEXITSTATUS(status)}"}


def _kill_group(pid: int) -> None:
    """Kills the process group of the child ``pid``; while the child is unreaped, or any process of
    its group lives, the group id cannot be reused."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(pid, signal.SIGKILL)


def serve(requests, replies) -> None:
    for line in requests:
        if not line.strip():
            continue
        request = json.loads(line)
        read_fd, write_fd = os.pipe()
        pid = os.fork()
        if pid == 0:
            os.close(read_fd)
            _run_child(write_fd, request)
        os.close(write_fd)
        try:
            reply = _wait_for_child(pid, read_fd, float(request["timeout"]))
        finally:
            os.close(read_fd)
        replies.write(json.dumps(reply) + "\n")
        replies.flush()


def main() -> None:
    # Ctrl-C and roslaunch's SIGINT go to the whole process group: the node closes our stdin instead.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _configure_environment()
    # Loading the engines here, once, is what makes every forked request cheap.
    factory = get_environment().factory
    for name in _PLAIN_ORDER:
        if name in factory.engines:
            factory.engine(name)
    sys.stdout.write(json.dumps({"ready": True}) + "\n")
    sys.stdout.flush()
    serve(iter(sys.stdin.readline, ""), sys.stdout)


if __name__ == "__main__":
    main()
