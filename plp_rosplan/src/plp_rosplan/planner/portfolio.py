"""The embedded planner: engines chosen from the problem's features, each tried until one plans.

``solve`` reads the files with plp_rosplan's own PDDL reader (fast, and its errors name file and line),
makes a PPDDL model deterministic (``determinisation``), folds static functions into the model
(``static_folding``; the log line's notes say what either rewrote), classifies the problem (classical,
numeric, temporal, temporal-numeric; with a metric or not) and asks the engines of that row of
``engine_registry.PORTFOLIO`` in order. An engine that is not installed, refuses the problem, crashes,
runs out of its share of the time or cannot plan the problem's classical form moves the search on to the
next one; an engine that proves on the problem itself that no plan exists ends it. The result names the
engine that answered, the route a temporal problem took (a classical or numeric plan scheduled, or a
temporal search) and, in ``notes``, why the other engines were not used.

A file that plp_rosplan's reader rejects but unified-planning's reads is planned by the
unified-planning engines alone; one that both reject is the user's invalid input, reported with the
reader's ``file:line: reason``.  A file beyond a bound of ``input_limits`` (size, nesting) is invalid
input at once, without asking unified-planning's reader, and reading counts against the timeout.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path

from plp_rosplan.pddl.input_limits import ReadingTimedOut
from plp_rosplan.pddl.model import (
    Assign,
    Comparison,
    Domain,
    Formula,
    PDDLError,
    PDDLLimitError,
    Problem,
)
from plp_rosplan.pddl.reader import read_domain_file, read_problem_file
from plp_rosplan.pddl.walk import effect_parts, nodes
from plp_rosplan.pddl.writer import write_domain, write_problem
from plp_rosplan.planner import enhsp, fast_downward
from plp_rosplan.planner.backends import Outcome, PlanningResult
from plp_rosplan.planner.canonical_pddl import canonical_files
from plp_rosplan.planner.determinisation import Determinised, all_outcomes, original_plan
from plp_rosplan.planner.engine_registry import Engine, engine_named, engine_order
from plp_rosplan.planner.fleet_split import FLEET_ROUTE, FleetPlan, fleet_plan
from plp_rosplan.planner.forked import run_forked
from plp_rosplan.planner.integer_costs import integer_costs
from plp_rosplan.planner.schedule import ScheduleError, schedule
from plp_rosplan.planner.sequential_form import (
    RouteUnavailable,
    SequentialDomain,
    classical_requirements,
    condition_conjuncts,
    plan_steps,
    sequential_domain,
    timed_conditions,
    timed_effects,
)
from plp_rosplan.planner.static_folding import fold_statics
from plp_rosplan.plans.plan_lines import format_plan_line, read_plan_lines

# An engine that is not the last may use this share of the time left, so that the next ones get
# some when it fails; the last one gets all of it.
TIME_SHARE = 0.6
SEQUENTIAL_STEP = 0.001  # POPF prints classical plans one action per millisecond
_ANSWER_MARGIN = 0.5  # seconds a forked engine leaves to the answer before the caller's deadline
SCHEDULED_ROUTE = "classical plan, scheduled"
TEMPORAL_ROUTE = "temporal search"
NUMERIC_SCHEDULED_ROUTE = "numeric plan, scheduled"
# Their "no plan" is about the problem made sequential, not the problem itself.
_SEQUENTIAL_RUNNERS = frozenset({"scheduled", "numeric-scheduled"})


@dataclass(frozen=True)
class Features:
    problem_class: str  # "classical", "numeric", "temporal" or "temporal-numeric"
    metric: bool  # the problem minimises total-cost (FD) or has some metric (unified-planning)


def features_of(domain: Domain, problem: Problem) -> Features:
    temporal = any(action.durative for action in domain.actions)
    numeric = any(_numeric(action) for action in domain.actions)
    problem_class = ("temporal" if temporal else "") + ("-numeric" if temporal and numeric else "")
    problem_class = problem_class or ("numeric" if numeric else "classical")
    return Features(problem_class, problem.metric is not None)


def _numeric(action) -> bool:
    """Conditions comparing numbers, or effects changing a number other than the plan's cost."""
    try:
        return _numeric_parts(action)
    except RouteUnavailable:  # times where the classical route does not look for them
        return action.condition is not None and _has_comparison(action.condition)


def _numeric_parts(action) -> bool:
    parts = list(timed_conditions(action)) if action.durative else []
    conditions: list[Formula] = [c for _, c in parts] or list(condition_conjuncts(action.condition))
    if any(_has_comparison(c) for c in conditions):
        return True
    effects = [e for _, e in timed_effects(action)] if action.durative else [action.effect]
    return any(
        isinstance(part, Assign) and part.target.name != "total-cost"
        for effect in effects
        for part in effect_parts(effect)
    )


def _has_comparison(formula: Formula) -> bool:
    return any(isinstance(node, Comparison) for node in nodes(formula))


def _features_from_unified_planning(problem) -> Features:
    kind = problem.kind
    temporal = bool({"CONTINUOUS_TIME", "DISCRETE_TIME"} & set(kind.features))
    numeric = bool({"NUMERIC_FLUENTS", "INT_FLUENTS", "REAL_FLUENTS"} & set(kind.features))
    problem_class = ("temporal" if temporal else "") + ("-numeric" if temporal and numeric else "")
    return Features(problem_class or ("numeric" if numeric else "classical"), kind.has_quality_metrics())


class _Search:
    """One request: the engines asked so far, what they said, and the time left."""

    def __init__(self, domain_path: str, problem_path: str, timeout: float, quiet_window: float):
        self.domain_path, self.problem_path = domain_path, problem_path
        self.deadline = time.monotonic() + timeout
        self.quiet_window = quiet_window
        self.notes: list[str] = []
        self.outcomes: list[Outcome] = []
        self.domain: Domain | None = None
        self.problem: Problem | None = None
        self._up_problem: object = None
        self._up_error: str = ""

    def remaining(self) -> float:
        return self.deadline - time.monotonic()

    def up_problem(self):
        """The problem as unified-planning reads it (once); None with the reason in ``_up_error``."""
        if self._up_problem is None and not self._up_error:
            from plp_rosplan.planner import up_engines

            up_engines.configure_environment()
            try:
                self._up_problem = up_engines.read_problem(self.domain_path, self.problem_path)
            except Exception as error:  # the reader raises many types for PDDL it cannot take
                self._up_error = f"unified-planning cannot read it: {str(error).strip().splitlines()[0]}"
        return self._up_problem


def solve(
    domain_path: str, problem_path: str, timeout: float, quiet_window: float, engine: str = ""
) -> PlanningResult:
    """A plan, or the reason there is none; never raises for bad input."""
    with tempfile.TemporaryDirectory(prefix="plp_rosplan_plain_pddl_") as folder:
        return _solve(domain_path, problem_path, timeout, quiet_window, engine, Path(folder))


def _solve(
    domain_path: str, problem_path: str, timeout: float, quiet_window: float, engine: str, folder: Path
) -> PlanningResult:
    started = time.monotonic()
    search = _Search(domain_path, problem_path, timeout, quiet_window)
    determinised: Determinised | None = None
    try:
        search.domain = read_domain_file(domain_path, search.deadline)
        search.problem = read_problem_file(problem_path, search.domain, search.deadline)
        if search.remaining() <= 0:
            raise ReadingTimedOut(problem_path)
        determinised = _determinised(search, domain_path)
        plain = _folded_files(search, folder)
        features = features_of(search.domain, search.problem)
        if plain is not None:
            search.domain_path, search.problem_path = plain
    except ReadingTimedOut as timed_out:
        return PlanningResult(Outcome.TIMEOUT, message=str(timed_out), seconds=time.monotonic() - started)
    except PDDLLimitError as error:
        return PlanningResult(Outcome.INVALID_INPUT, message=str(error), seconds=time.monotonic() - started)
    except (PDDLError, OSError) as error:
        invalid = _reader_error(error, domain_path, problem_path)
        up_problem = search.up_problem()
        if up_problem is None:
            return PlanningResult(Outcome.INVALID_INPUT, message=invalid, seconds=time.monotonic() - started)
        search.notes.append(f"plp_rosplan's reader: {invalid}; planned with unified-planning engines only")
        features = _features_from_unified_planning(up_problem)
    if engine:
        chosen = engine_named(engine)
        if chosen is None:
            return PlanningResult(Outcome.INVALID_INPUT, message=f"unknown engine '{engine}'")
        order: tuple[Engine, ...] = (chosen,)
    else:
        order = engine_order(features.problem_class, features.metric)
    result = _ask_in_order(search, order, features)
    if determinised is not None and result.found:
        result = replace(result, plan=original_plan(result.plan, determinised.original_names))
    return replace(result, notes=tuple(search.notes), seconds=time.monotonic() - started)


def _determinised(search: _Search, domain_path: str) -> Determinised | None:
    """A PPDDL problem made deterministic in ``search`` (``determinisation``); None for PDDL."""
    assert search.domain is not None and search.problem is not None
    try:
        determinised = all_outcomes(search.domain, search.problem)
    except PDDLError as error:
        raise PDDLError(domain_path, error.line, error.message) from None
    if determinised is not None:
        search.domain, search.problem = determinised.domain, determinised.problem
        search.notes.extend(determinised.notes)
    return determinised


def _folded_files(search: _Search, folder: Path) -> tuple[str, str] | None:
    """The model with its static functions folded in (``static_folding``), written for the engines;
    the model as read when the rewrite would not read back the same."""
    assert search.domain is not None and search.problem is not None
    folded = fold_statics(search.domain, search.problem)
    if folded.notes:
        plain = canonical_files(folded.domain, folded.problem, folder, search.deadline)
        if plain is not None:
            search.domain, search.problem = folded.domain, folded.problem
            search.notes.append(f"preprocessed: {'; '.join(folded.notes)}")
            return plain
        search.notes.append("preprocessing skipped: its rewrite does not read back the same")
    return canonical_files(search.domain, search.problem, folder, search.deadline)


def _reader_error(error: Exception, domain_path: str, problem_path: str) -> str:
    if isinstance(error, PDDLError):
        return str(error)
    return f"{getattr(error, 'filename', None) or problem_path}: {getattr(error, 'strerror', None) or error}"


def _ask_in_order(search: _Search, order: tuple[Engine, ...], features: Features) -> PlanningResult:
    last: PlanningResult | None = None
    for position, engine in enumerate(order):
        remaining = search.remaining()
        if remaining <= 0:
            search.notes.append(f"{', '.join(e.name for e in order[position:])}: no time left")
            search.outcomes.append(Outcome.TIMEOUT)
            break
        share = remaining if position == len(order) - 1 else remaining * TIME_SHARE
        result = _ask(search, engine, features, share)
        if result.found:
            rest = [e.name for e in order[position + 1 :]]
            if rest:
                search.notes.append(f"{', '.join(rest)} not needed")
            return replace(result, planner=result.planner or engine.name)
        search.outcomes.append(result.outcome)
        last = result
        if result.outcome is Outcome.NO_PLAN and engine.runner not in _SEQUENTIAL_RUNNERS:
            return replace(result, planner=result.planner or engine.name)
        search.notes.append(f"{engine.name}: {_short(result)}")
    return _no_engine_planned(search, last)


def _short(result: PlanningResult) -> str:
    what = {
        Outcome.NO_PLAN: "no plan",
        Outcome.TIMEOUT: "timed out",
        Outcome.CRASHED: "failed",
        Outcome.INVALID_INPUT: "refused",
        Outcome.NOT_INSTALLED: "not installed",
    }[result.outcome]
    return f"{what} ({result.message})" if result.message else what


def _no_engine_planned(search: _Search, last: PlanningResult | None) -> PlanningResult:
    if last is not None and len(search.outcomes) == 1:
        search.notes.pop()  # the answer itself says it
        # an engine refusing the problem is the planner's failure, not the user's invalid input
        return replace(last, outcome=Outcome.CRASHED) if last.outcome is Outcome.INVALID_INPUT else last
    if Outcome.TIMEOUT in search.outcomes:
        return PlanningResult(Outcome.TIMEOUT, message="no engine found a plan in time")
    if Outcome.NO_PLAN in search.outcomes:
        return PlanningResult(
            Outcome.NO_PLAN, message="no engine found a plan (none proved that none exists)"
        )
    if search.outcomes and all(outcome is Outcome.NOT_INSTALLED for outcome in search.outcomes):
        return PlanningResult(Outcome.NOT_INSTALLED, message="no engine for this problem is installed")
    return PlanningResult(
        Outcome.CRASHED,
        message="no installed engine could plan this problem" + (f"; last: {last.message}" if last else ""),
    )


def _ask(search: _Search, engine: Engine, features: Features, seconds: float) -> PlanningResult:
    if engine.runner == "fast-downward":
        return _fast_downward(search, engine, features, seconds)
    if engine.runner == "scheduled":
        return _scheduled(search, engine, features, seconds)
    if engine.runner == "numeric-scheduled":
        return _numeric_scheduled(search, engine, features, seconds)
    if (
        engine.up_name == "enhsp"
        and search.domain is not None
        and not features.problem_class.startswith("temporal")
    ):
        return _enhsp(search, engine, seconds)
    return _unified_planning(search, engine, seconds)


def _enhsp(search: _Search, engine: Engine, seconds: float) -> PlanningResult:
    """ENHSP on the files as written for the engines (``enhsp``), or through unified-planning when
    its own parser refuses them."""
    if enhsp.jar() is None:
        return _not_installed(engine)
    found = enhsp.search(Path(search.domain_path), Path(search.problem_path), seconds, engine.name)
    if found.outcome not in (Outcome.INVALID_INPUT, Outcome.CRASHED):
        return found
    search.notes.append(_asked_again(engine, found))
    return _unified_planning(search, engine, search.remaining())


def _asked_again(engine: Engine, found: PlanningResult) -> str:
    return f"{engine.name} on plp_rosplan's files: {_short(found)}; asked again through unified-planning"


def _unavailable(engine: Engine, why: str) -> PlanningResult:
    """The engine refuses the problem."""
    return PlanningResult(Outcome.INVALID_INPUT, message=why, planner=engine.name)


def _not_installed(engine: Engine) -> PlanningResult:
    return PlanningResult(Outcome.NOT_INSTALLED, message=f"pip package {engine.package}", planner=engine.name)


def _fast_downward(search: _Search, engine: Engine, features: Features, seconds: float) -> PlanningResult:
    if fast_downward.driver() is None:
        return _not_installed(engine)
    if features.problem_class != "classical":
        return _unavailable(engine, f"not for {features.problem_class} problems")
    with tempfile.TemporaryDirectory(prefix="plp_classical_") as work:
        domain_file, problem_file = Path(search.domain_path), Path(search.problem_path)
        factor = 1
        if search.domain is not None and search.problem is not None:
            # FD refuses requirements it does not know (":fluents")
            domain_file, problem_file, factor = _fast_downward_files(
                classical_requirements(search.domain), search.problem, problem_file, Path(work)
            )
        found = _unscaled(
            fast_downward.search(domain_file, problem_file, features.metric, seconds, search.quiet_window),
            factor,
        )
    plan = "".join(
        format_plan_line(index * SEQUENTIAL_STEP, name, arguments, SEQUENTIAL_STEP)
        for index, (name, arguments) in enumerate(found.plan)
    )
    return _from_search(engine, found, plan, features.metric, seconds)


def _fast_downward_files(
    domain: Domain, problem: Problem, problem_file: Path, work: Path
) -> tuple[Path, Path, int]:
    """The files Fast Downward is given, and the factor its costs were multiplied by to make them
    integers (``integer_costs``; 1 when they are already)."""
    domain_file = work / "domain.pddl"
    scaled = integer_costs(domain, problem)
    if scaled is None:
        domain_file.write_text(write_domain(domain))
        return domain_file, problem_file, 1
    domain_file.write_text(write_domain(scaled.domain))
    problem_file = work / "problem.pddl"
    problem_file.write_text(write_problem(scaled.problem))
    return domain_file, problem_file, scaled.factor


def _unscaled(found: fast_downward.SearchResult, factor: int) -> fast_downward.SearchResult:
    if factor == 1:
        return found
    return replace(
        found,
        cost=None if found.cost is None else found.cost / factor,
        first_cost=None if found.first_cost is None else found.first_cost / factor,
    )


def _from_search(
    engine: Engine,
    found: fast_downward.SearchResult,
    plan: str,
    metric: bool,
    seconds: float,
    route: str = "",
) -> PlanningResult:
    if found.status == "solved":
        return PlanningResult(
            Outcome.PLAN_FOUND, plan, planner=engine.name, quality=_quality(found, metric), route=route
        )
    outcome = {
        "unsolvable": Outcome.NO_PLAN,
        "timeout": Outcome.TIMEOUT,
        "unsupported": Outcome.INVALID_INPUT,
        "input_error": Outcome.INVALID_INPUT,
    }.get(found.status, Outcome.CRASHED)
    message = {
        "unsolvable": "fast-downward proved that no plan exists",
        "timeout": f"no plan within {seconds:.3g} s",
        "unsupported": "does not support this problem",
        "input_error": "cannot read this PDDL",
    }.get(found.status, found.message)
    return PlanningResult(outcome, message=message, planner=engine.name, route=route)


def _quality(found: fast_downward.SearchResult, metric: bool) -> str:
    if not metric or found.cost is None:
        return ""
    improved = f", {found.improvements} improvement(s) on the first plan (cost {found.first_cost:g})"
    stop = "; no cheaper plan within the quiet window" if found.stopped_by_window else ""
    return f"cost {found.cost:g}{improved if found.improvements else ''}{stop}; not proven cost-optimal"


def _scheduled(search: _Search, engine: Engine, features: Features, seconds: float) -> PlanningResult:
    if search.domain is None or search.problem is None:
        return _unavailable(engine, "needs plp_rosplan's reader to accept the files")
    if fast_downward.driver() is None:
        return _not_installed(engine)
    if not features.problem_class.startswith("temporal"):
        return _unavailable(engine, "only for temporal problems")
    try:
        form = sequential_domain(search.domain, search.problem)
    except RouteUnavailable as why:
        return _unavailable(engine, f"the problem needs a temporal planner: {why}")
    started = time.monotonic()
    fleet = _fleet_split(search, form, features, seconds)
    if fleet is not None:
        return replace(fleet, planner=engine.name)
    seconds -= time.monotonic() - started
    with tempfile.TemporaryDirectory(prefix="plp_sequential_") as work:
        domain_file, problem_file, factor = _fast_downward_files(
            form.domain, search.problem, Path(search.problem_path), Path(work)
        )
        metric = features.metric and search.problem.metric is not None
        found = _unscaled(
            fast_downward.search(domain_file, problem_file, metric, seconds, search.quiet_window), factor
        )
    if found.status != "solved":
        result = _from_search(engine, found, "", metric, seconds, SCHEDULED_ROUTE)
        if result.outcome is Outcome.NO_PLAN:
            return replace(result, message="its classical form has no plan; the problem may need concurrency")
        return result
    try:
        timing = schedule(plan_steps(form, search.problem, found.plan))
    except (ScheduleError, RouteUnavailable) as why:
        return PlanningResult(
            Outcome.CRASHED, message=f"the classical plan has no schedule: {why}", planner=engine.name
        )
    plan = "".join(
        format_plan_line(start, name, arguments, duration)
        for (name, arguments), start, duration in zip(found.plan, timing.starts, timing.durations)
    )
    quality = "; ".join(q for q in (_quality(found, metric), f"makespan {timing.makespan:.3f}") if q)
    return PlanningResult(
        Outcome.PLAN_FOUND, plan, planner=engine.name, quality=quality, route=SCHEDULED_ROUTE
    )


def _fleet_split(
    search: _Search, form: SequentialDomain, features: Features, seconds: float
) -> PlanningResult | None:
    """A fleet's goals shared among its robots and planned per robot (``fleet_split``); None, with
    the reason in the notes, where that does not apply or fails."""
    assert search.problem is not None
    metric = features.metric and search.problem.metric is not None

    def plan_agent(problem: Problem, limit: float) -> fast_downward.SearchResult:
        with tempfile.TemporaryDirectory(prefix="plp_fleet_") as work:
            problem_file = Path(work) / "agent_problem.pddl"
            problem_file.write_text(write_problem(problem))
            domain_file, problem_file, factor = _fast_downward_files(
                form.domain, problem, problem_file, Path(work)
            )
            found = fast_downward.search(domain_file, problem_file, metric, limit, search.quiet_window)
            return _unscaled(found, factor)

    fleet, why = fleet_plan(form, search.problem, seconds * TIME_SHARE, plan_agent)
    if fleet is None:
        if why:
            search.notes.append(f"fleet split not used: {why}")
        return None
    search.notes.append(f"fleet split: {fleet.summary()}")
    return PlanningResult(
        Outcome.PLAN_FOUND, _timed_plan(fleet), quality=_fleet_quality(fleet, metric), route=FLEET_ROUTE
    )


def _timed_plan(fleet: FleetPlan) -> str:
    timing = fleet.timing
    return "".join(
        format_plan_line(start, name, arguments, duration)
        for (name, arguments), start, duration in zip(fleet.sequence, timing.starts, timing.durations)
    )


def _fleet_quality(fleet: FleetPlan, metric: bool) -> str:
    cost = f"cost {fleet.cost:g}; " if metric else ""
    return f"{cost}makespan {fleet.timing.makespan:.3f}"


def _numeric_scheduled(search: _Search, engine: Engine, features: Features, seconds: float) -> PlanningResult:
    """The temporal problem made sequential with its numbers kept, planned by a numeric engine, and
    scheduled with each duration read in the state where its action starts."""
    if search.domain is None or search.problem is None:
        return _unavailable(engine, "needs plp_rosplan's reader to accept the files")
    if features.problem_class != "temporal-numeric":
        return _unavailable(engine, "only for temporal problems with numbers")
    if enhsp.jar() is None:
        return _not_installed(engine)
    try:
        form = sequential_domain(search.domain, search.problem, changing_durations=True)
    except RouteUnavailable as why:
        return _unavailable(engine, f"the problem needs a temporal planner: {why}")
    numeric = replace(form.domain, requirements=(*form.domain.requirements, ":numeric-fluents"))
    with tempfile.TemporaryDirectory(prefix="plp_numeric_") as work:
        domain_file = Path(work) / "domain.pddl"
        domain_file.write_text(write_domain(numeric))
        seconds = min(seconds, search.remaining())
        found = enhsp.search(domain_file, Path(search.problem_path), seconds, engine.name)
        if found.outcome in (Outcome.INVALID_INPUT, Outcome.CRASHED):
            # ENHSP's own parser is stricter than unified-planning's: let unified-planning write the
            # files for it, as the engines' other route does.
            search.notes.append(
                f"{engine.name} on plp_rosplan's files: {_short(found)}; asked again through unified-planning"
            )
            found = _numeric_through_unified_planning(search, engine, domain_file)
    if not found.found:
        if found.outcome is Outcome.NO_PLAN:
            found = replace(
                found, message="its sequential form has no plan; the problem may need concurrency"
            )
        return replace(found, planner=engine.name, route=NUMERIC_SCHEDULED_ROUTE)
    sequence = [(line.name, line.arguments) for line in read_plan_lines(found.plan)]
    try:
        timing = schedule(plan_steps(form, search.problem, sequence))
    except (ScheduleError, RouteUnavailable) as why:
        return PlanningResult(
            Outcome.CRASHED, message=f"the numeric plan has no schedule: {why}", planner=engine.name
        )
    plan = "".join(
        format_plan_line(start, name, arguments, duration)
        for (name, arguments), start, duration in zip(sequence, timing.starts, timing.durations)
    )
    return PlanningResult(
        Outcome.PLAN_FOUND,
        plan,
        planner=engine.name,
        quality=f"makespan {timing.makespan:.3f}",
        warnings=found.warnings,
        route=NUMERIC_SCHEDULED_ROUTE,
    )


def _numeric_through_unified_planning(search: _Search, engine: Engine, domain_file: Path) -> PlanningResult:
    from plp_rosplan.planner import up_engines

    up_engines.configure_environment()
    try:
        problem = up_engines.read_problem(str(domain_file), search.problem_path)
    except Exception as error:  # the reader raises many types for PDDL it cannot take
        return _unavailable(engine, f"unified-planning cannot read its sequential form: {error}")
    seconds = search.remaining()
    limit = max(seconds - _ANSWER_MARGIN, 0.05)
    return run_forked(
        lambda: up_engines.solve(problem, engine.up_name, limit, search.quiet_window), seconds, engine.name
    )


def _unified_planning(search: _Search, engine: Engine, seconds: float) -> PlanningResult:
    from plp_rosplan.planner import up_engines

    up_engines.configure_environment()
    if not up_engines.installed(engine.up_name):
        return _not_installed(engine)
    problem = search.up_problem()
    if problem is None:
        return _unavailable(engine, search._up_error)
    temporal = "CONTINUOUS_TIME" in problem.kind.features
    seconds = min(seconds, search.remaining())  # reading the problem took some of it
    if seconds <= 0:
        return PlanningResult(
            Outcome.TIMEOUT, message="no time left after reading the problem", planner=engine.name
        )
    limit = max(seconds - _ANSWER_MARGIN, 0.05)
    result = run_forked(
        lambda: up_engines.solve(problem, engine.up_name, limit, search.quiet_window), seconds, engine.name
    )
    return replace(result, planner=result.planner or engine.name, route=TEMPORAL_ROUTE if temporal else "")
