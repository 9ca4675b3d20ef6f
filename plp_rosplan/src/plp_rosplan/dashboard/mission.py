"""What the dashboard shows, aggregated from the planning system's messages (as plain values).

Each update method returns the names of the sections it changed (``plan``, ``graph``, ``knowledge``,
``modules``, ``supervisor``); :meth:`Mission.section` gives a section as JSON-ready data, which the page
draws whole.  Every list kept is bounded, so a dashboard up for days holds a bounded state.
"""

from __future__ import annotations

import json
from collections import deque
from dataclasses import dataclass, field

from plp_rosplan.dashboard.plan_graph_layout import GraphEdge, GraphNode, layout, parse_plan_graph
from plp_rosplan.plans.plan_model import CANCEL_ACTION

SECTIONS = ("plan", "graph", "knowledge", "modules", "supervisor")
PLANNED, RUNNING, SUCCEEDED, FAILED = "planned", "running", "succeeded", "failed"
CANCELLED = "cancelled"  # still running when its plan was given up, and no end was heard of
# ROSPlan's ActionFeedback status numbers
_FEEDBACK_STATES = {0: FAILED, 1: RUNNING, 2: SUCCEEDED, 3: RUNNING, 4: RUNNING, 10: FAILED}
PRECONDITION_FALSE = 0
ROBOT_TYPE = "robot"
MOST_ACTIONS = 400  # actions kept on the timeline, the oldest dropped first
MOST_KNOWLEDGE_ITEMS = 5000  # facts, functions, instances, goals each
MOST_CHANGES = 150
MOST_ATTEMPTS = 100
MOST_RUNTIMES = 50  # per module
MOST_MODULE_WARNINGS = 10  # per module
MOST_MODULES = 200
CALIBRATION_MIN_RUNS = 5
# which action a knowledge change is put down to: one running or ended this recently (s)
ATTRIBUTION_WINDOW = 3.0
MOST_RECENT_ACTIONS = 20


@dataclass(frozen=True)
class PlannedAction:
    action_id: int
    name: str
    arguments: tuple[str, ...]
    dispatch_time: float  # s after the plan's start, as planned
    duration: float


@dataclass(frozen=True)
class GraphNodeAction:
    """Which action and which end of it an Esterel plan node stands for."""

    node_id: int
    action_id: int
    is_end: bool


@dataclass(frozen=True)
class KnowledgeState:
    instances: dict[str, str]  # name -> type
    facts: frozenset[str]  # "(predicate a b)", "(not (predicate a b))" for a negative fact
    functions: dict[str, float]  # "(function a b)" -> value
    goals: frozenset[str]


@dataclass(frozen=True)
class ModuleReport:
    """One PLPExecutionReport, as plain values."""

    plp_name: str
    execution_id: str
    event: str  # triggered, warning or ended
    elapsed: float
    message: str
    success_probability_low: float = float("nan")
    success_probability_high: float = float("nan")
    expected_runtime: float = float("nan")
    runtime_distribution: str = ""
    runtime_quantiles: tuple[tuple[float, float], ...] = ()  # (level, seconds)
    warning_kind: str = ""
    outcome: str = ""
    failure_mode: str = ""


@dataclass
class _Action:
    planned: PlannedAction
    robot: str
    state: str = PLANNED
    started: float | None = None
    ended: float | None = None
    reason: str = ""
    attempt: int = 0
    plan: int = 0  # which of the plans the dashboard received

    def data(self) -> dict:
        p = self.planned
        return {
            "key": f"{self.plan}.{p.action_id}",
            "action_id": p.action_id,
            "plan": self.plan,
            "name": p.name,
            "arguments": list(p.arguments),
            "robot": self.robot,
            "state": self.state,
            "planned_start": p.dispatch_time,
            "duration": p.duration,
            "started": self.started,
            "ended": self.ended,
            "reason": self.reason,
            "attempt": self.attempt,
        }


@dataclass
class _Module:
    name: str
    runs: int = 0
    successes: int = 0
    failures: dict[str, int] = field(default_factory=dict)  # failure mode (or outcome) -> count
    runtimes: deque = field(default_factory=lambda: deque(maxlen=MOST_RUNTIMES))  # (runtime, outcome)
    expected_runtime: float = float("nan")
    distribution: str = ""
    quantiles: tuple[tuple[float, float], ...] = ()
    declared: list[tuple[float, float]] = field(default_factory=list)  # success probability range per run
    late_runs: int = 0
    warnings: deque = field(default_factory=lambda: deque(maxlen=MOST_MODULE_WARNINGS))

    def calibration(self) -> list[str]:
        """Why the measured runs disagree with the PLP, once there are enough of them."""
        ended = self.successes + sum(self.failures.values())
        if ended < CALIBRATION_MIN_RUNS:
            return []
        found = []
        known = [(lo, hi) for lo, hi in self.declared if lo == lo and hi == hi]
        if known:
            low = sum(lo for lo, _ in known) / len(known)
            high = sum(hi for _, hi in known) / len(known)
            observed = self.successes / ended
            margin = 1.96 * (observed * (1 - observed) / ended) ** 0.5 + 0.5 / ended
            if observed + margin < low or observed - margin > high:
                found.append(
                    f"success rate {observed:.2f} over {ended} runs, the PLP declares "
                    f"{low:.2f}" + (f"-{high:.2f}" if high != low else "")
                )
        top = self.quantiles[-1] if self.quantiles else None
        if top is not None and self.late_runs * 10 > ended:
            found.append(
                f"{self.late_runs} of {ended} runs took longer than the PLP's {top[0]:g} quantile "
                f"({top[1]:.3g} s)"
            )
        return found

    def data(self) -> dict:
        successful = [t for t, outcome in self.runtimes if outcome == "success"]
        return {
            "name": self.name,
            "runs": self.runs,
            "successes": self.successes,
            "failures": dict(sorted(self.failures.items())),
            "runtimes": [round(t, 3) for t, _ in self.runtimes],
            "mean_runtime": round(sum(successful) / len(successful), 3) if successful else None,
            "expected_runtime": self.expected_runtime
            if self.expected_runtime == self.expected_runtime
            else None,
            "distribution": self.distribution,
            "quantiles": [list(q) for q in self.quantiles],
            "warnings": list(self.warnings),
            "calibration": self.calibration(),
        }


def _trimmed(items, most: int) -> list:
    return sorted(items)[:most]


class Mission:
    def __init__(self) -> None:
        self.origin: float | None = None  # time of the first event; the page shows times after it
        self.clock = 0.0  # time of the latest event, after origin
        # (plan, action id): the dispatcher may number every plan's actions from 0 with the same plan id,
        # so a plan is told apart by the order it arrived in
        self.actions: dict[tuple[int, int], _Action] = {}
        self.current_plan = 0
        self.replans: deque = deque(maxlen=MOST_ATTEMPTS)
        self.attempts: deque = deque(maxlen=MOST_ATTEMPTS)
        self.attempt_number = 0
        self.result: dict | None = None
        self.result_time: float | None = None
        self.run_started: float | None = None  # time of a supervised run's first attempt
        self.robots: set[str] = set()
        self.graph_nodes: dict[int, GraphNodeAction] = {}
        self.graph: tuple[list[GraphNode], list[GraphEdge], dict[str, tuple[int, int]]] = ([], [], {})
        self.graph_text = ""
        self.knowledge: KnowledgeState | None = None
        self.changes: deque = deque(maxlen=MOST_CHANGES)
        self.modules: dict[str, _Module] = {}
        self.recent_actions: deque = deque(maxlen=MOST_RECENT_ACTIONS)  # (time, arguments, "name(args)")

    def _at(self, now: float) -> float:
        if self.origin is None:
            self.origin = now
        self.clock = max(self.clock, round(now - self.origin, 3))
        return round(now - self.origin, 3)

    # ------------------------------------------------------------------ the plan
    def plan(self, actions: list[PlannedAction], graph_nodes: list[GraphNodeAction], now: float) -> set[str]:
        """A new plan from the parser: what was planned and not started of the previous plan goes, what
        was running is cancelled (the dispatcher stops it, and its end may never be reported)."""
        at = self._at(now)
        for key in [k for k, a in self.actions.items() if a.state == PLANNED]:
            del self.actions[key]
        for previous in self.actions.values():
            if previous.state == RUNNING:
                previous.state, previous.ended = CANCELLED, at
                previous.reason = previous.reason or "its plan was given up"
        self.current_plan += 1
        for action in actions:
            self.actions.setdefault(
                (self.current_plan, action.action_id),
                _Action(
                    action,
                    self._robot_of(action.arguments),
                    attempt=self.attempt_number,
                    plan=self.current_plan,
                ),
            )
        self.graph_nodes = {n.node_id: n for n in graph_nodes}
        self._bound_actions()
        return {"plan", "graph"} if self.graph_text else {"plan"}

    def _robot_of(self, arguments: tuple[str, ...]) -> str:
        return arguments[0] if arguments and arguments[0] in self.robots else ""

    def _bound_actions(self) -> None:
        while len(self.actions) > MOST_ACTIONS:
            del self.actions[next(iter(self.actions))]

    def _action(self, action_id: int, name: str, arguments: tuple[str, ...]) -> _Action:
        key = (self.current_plan, action_id)
        if key not in self.actions or self.actions[key].planned.name != name:
            # dispatched without the plan seen (the dashboard came up late)
            planned = PlannedAction(action_id, name, arguments, 0.0, 0.0)
            self.actions[key] = _Action(
                planned, self._robot_of(arguments), attempt=self.attempt_number, plan=self.current_plan
            )
            self._bound_actions()
        return self.actions[key]

    def dispatched(self, action_id: int, name: str, arguments: tuple[str, ...], now: float) -> set[str]:
        at = self._at(now)
        if name == CANCEL_ACTION:  # a stop request for the running action of that id, not an action
            running = self.actions.get((self.current_plan, action_id))
            if running is None or running.state != RUNNING:
                return set()
            running.reason = "cancel requested"
            return {"plan"}
        action = self._action(action_id, name, arguments)
        if action.state == PLANNED:
            action.state, action.started = RUNNING, at
        self.recent_actions.append((now, arguments, f"{name}({','.join(arguments)})"))
        return {"plan", "graph"} if self.graph_text else {"plan"}

    def feedback(self, action_id: int, status: int, reason: str, now: float) -> set[str]:
        action = self.actions.get((self.current_plan, action_id))
        state = _FEEDBACK_STATES.get(status)
        if action is None or state is None:
            return set()
        at = self._at(now)
        p = action.planned
        self.recent_actions.append((now, p.arguments, f"{p.name}({','.join(p.arguments)})"))
        if state == RUNNING:
            if action.state == PLANNED:
                action.state, action.started = RUNNING, at
        elif action.state in (PLANNED, RUNNING):
            action.state, action.ended = state, at
            if action.started is None:
                action.started = at
            action.reason = reason or ("precondition false" if status == PRECONDITION_FALSE else "")
        return {"plan", "graph"} if self.graph_text else {"plan"}

    def plan_graph(self, dot: str, now: float) -> set[str]:
        self._at(now)
        self.graph_text = dot
        self._relayout()
        return {"graph"}

    def _node_state(self, node_id: str, dot_state: str) -> str:
        """What the dashboard saw of the node's action, which outlives the dispatcher's colours (its
        last graph may be drawn after the dispatch ended); the colours for actions it did not see."""
        try:
            which = self.graph_nodes.get(int(node_id))
        except ValueError:
            which = None
        action = None if which is None else self.actions.get((self.current_plan, which.action_id))
        if which is None or action is None or action.state == PLANNED:
            return dot_state
        if action.state == RUNNING:
            return "running" if which.is_end else "done"
        return {SUCCEEDED: "done", FAILED: FAILED}.get(action.state, dot_state)

    def _relayout(self) -> None:
        nodes, edges = parse_plan_graph(self.graph_text)
        self.graph = (nodes, edges, layout(nodes, edges))

    def _graph_data(self) -> dict:
        nodes, edges, places = self.graph
        return {
            "nodes": [
                {
                    "id": n.node_id,
                    "label": n.label,
                    "state": self._node_state(n.node_id, n.dot_state),
                    "x": places[n.node_id][0],
                    "y": places[n.node_id][1],
                }
                for n in nodes
            ],
            "edges": [
                {"source": e.source, "sink": e.sink, "label": e.label, "active": e.active} for e in edges
            ],
        }

    # ------------------------------------------------------------------ the supervisor
    def attempt(self, line: str, now: float) -> set[str]:
        at = self._at(now)
        number = self.attempt_number + 1
        head, _, why = line.partition(": ")
        if head.startswith("attempt ") and head[len("attempt ") :].split("/")[0].isdigit():
            number = int(head[len("attempt ") :].split("/")[0])
            if number == 1:
                self.run_started, self.result, self.result_time = at, None, None
            else:
                self.replans.append({"time": at, "attempt": number, "reason": why})
        self.attempt_number = number
        self.attempts.append({"time": at, "line": line})
        return {"supervisor", "plan"}

    def supervisor_result(self, text: str, now: float) -> set[str]:
        at = self._at(now)
        try:
            result = json.loads(text)
        except ValueError:
            result = None
        self.result = result if isinstance(result, dict) else {"description": text}
        self.result_time = at
        return {"supervisor"}

    # ------------------------------------------------------------------ the knowledge base
    def set_robots(self, robots: set[str]) -> set[str]:
        if robots == self.robots:
            return set()
        self.robots = set(robots)
        for action in self.actions.values():
            action.robot = self._robot_of(action.planned.arguments)
        return {"plan"}

    def knowledge_state(self, state: KnowledgeState, client: str, now: float) -> set[str]:
        """The KB as read after it said it changed; each difference is put down to ``client`` (the
        node that changed it) and the action running or ended just before."""
        at = self._at(now)
        before = self.knowledge
        self.knowledge = state
        changed = self.set_robots({n for n, t in state.instances.items() if t == ROBOT_TYPE}) | {"knowledge"}
        if before is None:
            return changed
        found = [f"+ {f}" for f in sorted(state.facts - before.facts)]
        found += [f"- {f}" for f in sorted(before.facts - state.facts)]
        found += [
            f"{name} = {value:g}"
            for name, value in sorted(state.functions.items())
            if before.functions.get(name) != value
        ]
        found += [f"+ goal {g}" for g in sorted(state.goals - before.goals)]
        found += [f"- goal {g}" for g in sorted(before.goals - state.goals)]
        found += [f"+ {n} - {t}" for n, t in sorted(state.instances.items()) if n not in before.instances]
        for change in found:
            self.changes.append(
                {"time": at, "change": change, "by": client, "action": self._cause(change, now)}
            )
        return changed

    def _cause(self, change: str, now: float) -> str:
        """The action a change is put down to: of those running or ended in the last few seconds, the
        latest naming an object of the change, else the latest."""
        recent = [(args, text) for at, args, text in self.recent_actions if now - at <= ATTRIBUTION_WINDOW]
        if not recent:
            return ""
        words = set(change.replace("(", " ").replace(")", " ").split())
        for arguments, text in reversed(recent):
            if words & set(arguments):
                return text
        return recent[-1][1]

    # ------------------------------------------------------------------ the modules
    def module_report(self, report: ModuleReport, now: float) -> set[str]:
        at = self._at(now)
        module = self.modules.get(report.plp_name)
        if module is None:
            if len(self.modules) >= MOST_MODULES:
                return set()
            module = self.modules[report.plp_name] = _Module(report.plp_name)
        if report.event == "triggered":
            module.runs += 1
            module.expected_runtime = report.expected_runtime
            module.distribution = report.runtime_distribution
            module.quantiles = report.runtime_quantiles
            module.declared = [*module.declared[-MOST_RUNTIMES + 1 :], (
                report.success_probability_low, report.success_probability_high
            )]  # fmt: skip
        elif report.event == "warning":
            module.warnings.append({"time": at, "kind": report.warning_kind, "message": report.message})
        elif report.event == "ended":
            module.runtimes.append((report.elapsed, report.outcome))
            if report.outcome == "success":
                module.successes += 1
                if module.quantiles and report.elapsed > module.quantiles[-1][1]:
                    module.late_runs += 1
            elif report.outcome != "preempted":
                mode = report.failure_mode or report.outcome or "failure"
                module.failures[mode] = module.failures.get(mode, 0) + 1
        return {"modules"}

    # ------------------------------------------------------------------ what the page gets
    def section(self, name: str) -> dict:
        if name == "plan":
            actions = sorted(self.actions.values(), key=lambda a: (a.plan, a.planned.action_id))
            lanes = sorted({a.robot for a in actions})
            return {
                "current_plan": self.current_plan,
                "lanes": lanes,
                "actions": [a.data() for a in actions],
                "replans": list(self.replans),
                "clock": self.clock,
            }
        if name == "graph":
            return self._graph_data()
        if name == "knowledge":
            k = self.knowledge
            if k is None:
                return {"instances": [], "facts": [], "functions": [], "goals": [], "changes": []}
            latest = {}
            for change in self.changes:
                latest[change["change"].split(" ", 1)[-1]] = change
            return {
                "instances": [list(i) for i in _trimmed(k.instances.items(), MOST_KNOWLEDGE_ITEMS)],
                "facts": [
                    {
                        "fact": f,
                        "by": latest.get(f, {}).get("by", ""),
                        "action": latest.get(f, {}).get("action", ""),
                    }
                    for f in _trimmed(k.facts, MOST_KNOWLEDGE_ITEMS)
                ],
                "functions": [[n, v] for n, v in _trimmed(k.functions.items(), MOST_KNOWLEDGE_ITEMS)],
                "goals": _trimmed(k.goals, MOST_KNOWLEDGE_ITEMS),
                "changes": list(self.changes)[::-1],
            }
        if name == "modules":
            return {"modules": [m.data() for _, m in sorted(self.modules.items())]}
        if name == "supervisor":
            total = None
            if self.result_time is not None and self.run_started is not None:
                total = round(self.result_time - self.run_started, 3)
            return {"attempts": list(self.attempts), "result": self.result, "total_time": total}
        raise KeyError(name)

    def snapshot(self) -> dict:
        return {name: self.section(name) for name in SECTIONS}
