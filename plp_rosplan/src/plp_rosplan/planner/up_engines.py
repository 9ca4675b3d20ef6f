"""unified-planning engines (tamer, aries, enhsp) on a problem read by unified-planning's reader.

An engine that does not support the problem as read gets it with quantifiers and conditional effects
compiled away by unified-planning's own compilers (PLP-compiled domains use both); failing that,
the last resort, without its metric (a warning says so).  A problem with a metric that aries takes
gets the cheapest plan aries finds (``cost_search``); any other gets the engine's first plan.

unified-planning is configured for what ROSPlan users write: a type and an object may share a name
(``driver - driver``), and its credits and warnings stay off the console.
"""

from __future__ import annotations

import os
import time
import traceback
import warnings
from dataclasses import dataclass, field, replace
from typing import Any

from unified_planning.engines import CompilationKind
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.io import PDDLReader
from unified_planning.plans import SequentialPlan, TimeTriggeredPlan
from unified_planning.shortcuts import Compiler, OneshotPlanner, get_environment

from plp_rosplan.planner.backends import Outcome, PlanningResult
from plp_rosplan.planner.cost_search import cheapest_plan
from plp_rosplan.plans.plan_lines import format_plan_line

# A sequential plan is printed like POPF prints classical plans: one action per millisecond.
SEQUENTIAL_STEP = 0.001
_SOLVED = {Status.SOLVED_SATISFICING, Status.SOLVED_OPTIMALLY}
_UNSOLVABLE = {Status.UNSOLVABLE_PROVEN, Status.UNSOLVABLE_INCOMPLETELY}
_REPLY_MARGIN = 1.0  # seconds the cost-optimising search leaves to the reply (aries overruns a little)
# What unified-planning's own compilers remove, in the order they are applied (removing a forall
# effect may leave conditional effects behind).
_COMPILATIONS = (
    (
        CompilationKind.QUANTIFIERS_REMOVING,
        "quantifiers",
        frozenset({"FORALL_EFFECTS", "EXISTENTIAL_CONDITIONS", "UNIVERSAL_CONDITIONS"}),
    ),
    (CompilationKind.CONDITIONAL_EFFECTS_REMOVING, "conditional effects", frozenset({"CONDITIONAL_EFFECTS"})),
)


class UnsupportedProblem(Exception):
    """The engine cannot solve the problem, even after compiling away what can be."""


def configure_environment() -> None:
    environment = get_environment()
    environment.credits_stream = None
    # ROSPlan domains reuse type names as object names (amazon: "driver - driver").
    environment.error_used_name = False
    warnings.filterwarnings("ignore", category=UserWarning, module="unified_planning")


def installed(up_name: str) -> bool:
    return up_name in get_environment().factory.engines


def preload(names) -> None:
    """Loads the engines' modules now, so that a forked request does not pay for it."""
    factory = get_environment().factory
    for name in names:
        if name in factory.engines:
            factory.engine(name)


def read_problem(domain_path: str, problem_path: str):
    return PDDLReader().parse_problem(domain_path, problem_path)


@dataclass
class EngineChoice:
    engine: str
    problem: Any  # the unified-planning Problem the engine is given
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


def _supports(name: str, problem) -> bool:
    factory = get_environment().factory
    return name in factory.engines and factory.engine(name).supports(problem.kind)


def choose_engine(problem, name: str) -> EngineChoice:
    """``name`` for the problem as read; else with quantifiers and conditional effects compiled away;
    else without its metric (a warning says so)."""
    if _supports(name, problem):
        return EngineChoice(name, problem)
    choice = EngineChoice(name, problem)
    for compilation_kind, removed, features in _COMPILATIONS:
        if features & set(choice.problem.kind.features):
            with Compiler(problem_kind=choice.problem.kind, compilation_kind=compilation_kind) as compiler:
                result = compiler.compile(choice.problem, compilation_kind)
            choice.problem = result.problem
            choice.compilations.append(result)
            choice.removed.append(removed)
    if choice.compilations and _supports(name, choice.problem):
        return choice
    if choice.problem.kind.has_quality_metrics():
        without_metric = choice.problem.clone()
        without_metric.clear_quality_metrics()
        if _supports(name, without_metric):
            choice.problem = without_metric
            choice.warnings.append(f"metric ignored: {name} does not support it with this problem")
            return choice
    compiled = f" after compiling away {' and '.join(choice.removed)}" if choice.removed else ""
    raise UnsupportedProblem(
        f"does not support this problem{compiled} "
        f"(features: {', '.join(sorted(choice.problem.kind.features))})"
    )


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


def solve(problem, name: str, timeout: float, quiet_window: float) -> PlanningResult:
    """One engine on a problem read by ``read_problem``; every failure is a result."""
    started = time.monotonic()
    try:
        choice = choose_engine(problem, name)
    except UnsupportedProblem as error:
        return PlanningResult(Outcome.INVALID_INPUT, message=f"{name} {error}", planner=name)
    except Exception:
        return PlanningResult(
            Outcome.CRASHED,
            message="compiling the problem for the engine failed: " + _last_error(),
            planner=name,
        )
    # aries writes a log file per run into /tmp unless it is given a stream (tamer warns if given one)
    with open(os.devnull, "w") as engine_output:
        try:
            if choice.engine == "aries" and choice.problem.kind.has_quality_metrics():
                # the child must answer before the worker kills it at the timeout
                deadline = started + timeout - min(_REPLY_MARGIN, timeout / 4)
                return _cheapest(choice, quiet_window, deadline, timeout, engine_output)
            return _first(choice, engine_output)
        except Exception:
            return PlanningResult(Outcome.CRASHED, message=_last_error(), planner=choice.label)


def _last_error() -> str:
    """The exception's type and text, and where it was raised: one line."""
    lines = traceback.format_exc(limit=-1).strip().splitlines()
    return lines[-1] if lines else "unknown error"


def _first(choice: EngineChoice, engine_output) -> PlanningResult:
    """The engine's first plan."""
    with OneshotPlanner(name=choice.engine) as planner:
        # the worker kills the search at the timeout: the engine is not given one
        result = planner.solve(
            choice.problem, output_stream=engine_output if choice.engine == "aries" else None
        )
    plan = choice.original_plan(result.plan) if result.status in _SOLVED else None
    logs = "; ".join(str(m.message) for m in result.log_messages or ())
    base = PlanningResult(
        Outcome.CRASHED, planner=choice.label, warnings=tuple(choice.warnings), message=logs
    )
    if plan is not None:
        return _with(base, Outcome.PLAN_FOUND, plan=plan_text(plan), message="")
    if result.status in _UNSOLVABLE:
        return _with(base, Outcome.NO_PLAN, message=f"{choice.engine} reports {result.status.name}")
    if result.status == Status.TIMEOUT:
        return _with(base, Outcome.TIMEOUT)
    return _with(base, Outcome.CRASHED, message=f"{choice.engine} ended with {result.status.name}")


def _with(result: PlanningResult, outcome: Outcome, **changes) -> PlanningResult:
    return replace(result, outcome=outcome, **changes)


def _cheapest(
    choice: EngineChoice, quiet_window: float, deadline: float, timeout: float, engine_output
) -> PlanningResult:
    """The cheapest plan aries finds (``cost_search``)."""
    search = cheapest_plan(choice.problem, quiet_window, deadline, engine_output)
    warnings = list(choice.warnings)
    if search.failures:
        warnings.append(f"aries died searching {'; '.join(search.failures)}; other depths were searched")
    base = PlanningResult(Outcome.CRASHED, planner=choice.label, warnings=tuple(warnings))
    if search.plan is None and search.gave_up:
        warnings.append("the cost search gave up; aries was asked for any plan instead")
        first = _first(choice, engine_output)
        return _with(first, first.outcome, warnings=tuple(warnings))
    if search.plan is not None:
        return _with(
            base,
            Outcome.PLAN_FOUND,
            plan=plan_text(choice.original_plan(search.plan)),
            quality=search.describe() + "; not proven cost-optimal",
        )
    if search.proven_unsolvable:
        return _with(base, Outcome.NO_PLAN, message="aries reports UNSOLVABLE_PROVEN")
    if search.ran_out_of_time:
        return _with(base, Outcome.TIMEOUT, message=f"no plan within {timeout:g} s ({search.describe()})")
    status = search.status.name if search.status else "no answer"
    return _with(base, Outcome.CRASHED, message=f"aries ended with {status}")
