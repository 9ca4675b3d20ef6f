"""Plan dispatch as event-driven state machines: simple (one action after the other) and Esterel (concurrent).

A dispatch reacts to events — action feedback, a knowledge-base change, a timer — and sends the next
action out in the same call, so no action waits for a polling tick (ROSPlan polls at 10 Hz).  Timers
are used only for time windows, action deadlines and the wait for preconditions.

Differences from ROSPlan, on purpose: ``ACTION_FAILED`` ends the dispatch with ``success = False``
(ROSPlan's Esterel dispatcher ignores it and waits forever), and the reason says what the action
interface put in the feedback's ``information`` (``reason``, ``failure_mode``); a cancelled dispatch reports
``success = False``; only actions still running are sent ``cancel_action`` when a dispatch ends;
at-start conditions with constants are checked with the constant (not a wildcard), and numeric
at-start conditions are checked too.

Beyond ROSPlan, ``action_deadline_factor`` gives every action a deadline of its own, whatever
``timeout_actions`` says: an action interface that died (or a module that hangs) never sends the
final feedback, and without a deadline the dispatch, and the supervisor above it, would wait for it
forever.  When no final feedback came in time, the dispatcher itself reports the action
``ACTION_FAILED`` with the reason, so the supervisor's log says what happened and it plans again,
and first takes back the action's at-start effects in the KB (``DispatchPort.abandon``), as an
action interface does when its action fails: a dead interface would otherwise leave its module's
lock taken and every later plan without it.
"""

from __future__ import annotations

import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from plp_rosplan.kb.items import FACT, INEQUALITY, KnowledgeItem
from plp_rosplan.pddl.details import OperatorDetails, grounded
from plp_rosplan.planning.problem import condition_text
from plp_rosplan.plans.esterel import EsterelPlan, NodeType
from plp_rosplan.plans.plan_model import (
    FAILURE_MODE,
    FAILURE_REASON,
    NO_FEEDBACK,
    FeedbackStatus,
    PlanAction,
    describe_failure,
)


@dataclass(frozen=True)
class DispatchResult:
    success: bool
    reason: str = ""  # why it failed, in words for the log and the supervisor


@dataclass(frozen=True)
class DispatchOptions:
    timeout_actions: bool = False  # enforce time windows and action deadlines
    action_timeout_fraction: float = 0.0  # ROSPlan's widening of every window, as a fraction of it
    action_timeout_margin: float = 1.0  # seconds added to every deadline (message latency)
    precondition_wait: float = 1.0  # seconds to wait for false preconditions while nothing runs
    # > 0: an action with no final feedback after max(duration x factor, duration + margin) s fails
    action_deadline_factor: float = 0.0
    action_deadline_margin: float = 10.0

    def feedback_deadline(self, duration: float) -> float | None:
        """Seconds an action planned for ``duration`` s may run without final feedback; None: no limit."""
        if self.action_deadline_factor <= 0:
            return None
        return max(duration * self.action_deadline_factor, duration + self.action_deadline_margin)


class DispatchPort(Protocol):
    """What a dispatch does to the world; the node implements it with topics and KB services."""

    def dispatch(self, action: PlanAction) -> None: ...

    def feedback(
        self, action: PlanAction, status: int, information: Sequence[tuple[str, str]] = ()
    ) -> None: ...

    def unmet_conditions(self, action: PlanAction) -> list[str]: ...

    def changed(self) -> None: ...

    def abandon(self, action: PlanAction) -> None:
        """Takes back the at-start effects of ``action``, whose interface went silent."""
        ...


class Timer(Protocol):
    def cancel(self) -> None: ...


class Clock(Protocol):
    def now(self) -> float: ...

    def call_later(self, delay: float, callback: Callable[[], None]) -> Timer: ...


class RealClock:
    def now(self) -> float:
        return time.monotonic()

    def call_later(self, delay: float, callback: Callable[[], None]) -> Timer:
        timer = threading.Timer(max(delay, 0.0), callback)
        timer.daemon = True
        timer.start()
        return timer


class AtStartConditions:
    """Checks an action's at-start conditions against the KB: positive, negative and numeric ones.

    ROSPlan checks positive and negative facts only, with constants turned into wildcards.  Negative
    conditions are asked as positive facts that must be false (the KB stores what is true).
    """

    def __init__(
        self,
        operator_details: Callable[[str], OperatorDetails | None],
        query: Callable[[list[KnowledgeItem]], list[bool]],
    ):
        self._operator_details = operator_details
        self._query = query
        self._details: dict[str, OperatorDetails | None] = {}

    def unmet(self, action: PlanAction) -> list[str]:
        if action.name not in self._details:
            self._details[action.name] = self._operator_details(action.name)
        details = self._details[action.name]
        if details is None:
            return [f"operator '{action.name}' is unknown to the knowledge base"]
        ground = grounded(details, action.bindings)
        checks = (
            [(_fact_item(ref), True) for ref in ground.at_start_simple_condition]
            + [(_fact_item(ref), False) for ref in ground.at_start_neg_condition]
            + [
                (KnowledgeItem(INEQUALITY, ineq=inequality), True)
                for inequality in ground.at_start_comparison
            ]
        )
        if not checks:
            return []
        answers = self._query([item for item, _ in checks])
        return [
            _describe(item, expected)
            for (item, expected), answer in zip(checks, answers)
            if answer != expected
        ]


def _fact_item(ref) -> KnowledgeItem:
    return KnowledgeItem(FACT, attribute_name=ref.name, values=ref.typed_parameters)


def _describe(item: KnowledgeItem, expected: bool) -> str:
    text = condition_text(item)
    return text if expected else f"(not {text})"


class Dispatch(ABC):
    """One execution of one plan.  Events may come from any thread; they are serialised here."""

    reports_feedback = True  # publishes its own "dispatched" / "precondition false" feedback

    def __init__(self, port: DispatchPort, clock: Clock, options: DispatchOptions = DispatchOptions()):
        self._port = port
        self._clock = clock
        self._options = options
        self._lock = threading.RLock()
        self._done = threading.Event()
        self._timers: list[Timer] = []
        self._precondition_timer: Timer | None = None
        self._blocked: dict[int, list[str]] = {}  # action id -> unmet conditions
        self.received: set[int] = set()
        self.dispatched: dict[int, float] = {}  # action id -> dispatch time
        self.completed: set[int] = set()
        self.failed: set[int] = set()
        self.result: DispatchResult | None = None

    # -------------------------------------------------------------- events
    def start(self) -> None:
        with self._lock:
            self._started = self._clock.now()
            self._begin()
            self._advance()
            self._port.changed()

    def on_feedback(self, action_id: int, status: int, information: Sequence[tuple[str, str]] = ()) -> None:
        """``information``: the feedback's key-value pairs; a failure's ``reason`` and ``failure_mode``
        become part of the dispatch's failure reason."""
        with self._lock:
            if self.result is not None:
                return
            if action_id not in self.dispatched:
                return  # feedback of another plan or of an action not sent yet
            if status == FeedbackStatus.ENABLED:
                self.received.add(action_id)
            elif status == FeedbackStatus.SUCCEEDED:
                self.completed.add(action_id)
            elif status in (FeedbackStatus.FAILED, FeedbackStatus.PRECONDITION_FALSE):
                self.failed.add(action_id)
                word = "failed" if status == FeedbackStatus.FAILED else "reported its precondition false"
                detail = describe_failure(information)
                self._finish(
                    False,
                    f"action {action_id} {self._describe(action_id)} {word}"
                    + (f": {detail}" if detail else ""),
                )
                return
            else:
                return
            self._advance()
            self._port.changed()

    def on_knowledge_changed(self) -> None:
        with self._lock:
            if self.result is None and self._blocked:
                self._advance()
                self._port.changed()

    def cancel(self, reason: str = "dispatch cancelled") -> None:
        with self._lock:
            if self.result is None:
                self._finish(False, reason)

    def wait(self, timeout: float | None = None) -> DispatchResult | None:
        self._done.wait(timeout)
        return self.result

    @property
    def running(self) -> set[int]:
        return set(self.dispatched) - self.completed - self.failed

    # -------------------------------------------------------------- for subclasses
    @abstractmethod
    def _begin(self) -> None:
        """Sets up the first state (called once, under the lock)."""

    @abstractmethod
    def _advance(self) -> None:
        """Sends every action that may go now, and finishes when the plan is done."""

    @abstractmethod
    def _action(self, action_id: int) -> PlanAction | None:
        """The plan's action with this id."""

    def _describe(self, action_id: int) -> str:
        action = self._action(action_id)
        return str(action) if action else ""

    def _try_dispatch(self, action: PlanAction) -> bool:
        """Sends ``action`` if its at-start conditions hold now; remembers what is missing otherwise."""
        unmet = self._port.unmet_conditions(action)
        if unmet:
            self._blocked[action.action_id] = unmet
            return False
        self._blocked.pop(action.action_id, None)
        self.dispatched[action.action_id] = self._clock.now()
        self._port.dispatch(action)
        if self._options.timeout_actions:
            deadline = (
                action.duration * (1 + self._options.action_timeout_fraction)
                + self._options.action_timeout_margin
            )
            self._later(deadline, lambda: self._check_deadline(action))
        feedback_deadline = self._options.feedback_deadline(action.duration)
        if feedback_deadline is not None:
            self._later(feedback_deadline, lambda: self._no_feedback(action, feedback_deadline))
        return True

    def _no_feedback(self, action: PlanAction, deadline: float) -> None:
        with self._lock:
            if self.result is not None or action.action_id not in self.running:
                return
            reason = f"no feedback from the action interface within {deadline:g} s"
            self._port.abandon(action)
            self._port.feedback(
                action, FeedbackStatus.FAILED, ((FAILURE_REASON, reason), (FAILURE_MODE, NO_FEEDBACK))
            )
            # still running here, so a hung interface is sent cancel_action with the other running ones
            self._finish(False, f"action {action.action_id} {action} failed: {reason}")
            self.failed.add(action.action_id)

    def _check_deadline(self, action: PlanAction) -> None:
        with self._lock:
            if self.result is None and action.action_id not in self.completed:
                self._finish(
                    False,
                    f"action {action.action_id} {action} did not finish within its "
                    f"planned {action.duration:g} s (+{self._options.action_timeout_fraction:g} "
                    f"x, +{self._options.action_timeout_margin:g} s)",
                )

    def _wait_for_preconditions(self) -> None:
        """Nothing runs, so only the KB can change: give it ``precondition_wait`` seconds."""
        if self._precondition_timer is None:
            self._precondition_timer = self._later(self._options.precondition_wait, self._give_up_waiting)

    def _stop_waiting_for_preconditions(self) -> None:
        if self._precondition_timer is not None:
            self._precondition_timer.cancel()
            self._precondition_timer = None

    def _give_up_waiting(self) -> None:
        with self._lock:
            self._precondition_timer = None
            if self.result is not None:
                return
            self._advance()
            if self.result is None and self._blocked and not self.running:
                action_id, unmet = next(iter(self._blocked.items()))
                action = self._action(action_id)
                if self.reports_feedback and action is not None:
                    self._port.feedback(action, FeedbackStatus.PRECONDITION_FALSE)
                self._finish(
                    False, f"preconditions of action {action_id} {action} do not hold: " + ", ".join(unmet)
                )

    def _later(self, delay: float, callback: Callable[[], None]) -> Timer:
        timer = self._clock.call_later(delay, callback)
        self._timers.append(timer)
        return timer

    def _finish(self, success: bool, reason: str = "") -> None:
        for timer in self._timers:
            timer.cancel()
        self._timers.clear()
        self._precondition_timer = None
        for action_id in sorted(self.running):
            running = self._action(action_id)
            if running is not None:  # a running id is always one of the plan's
                self._port.dispatch(running.as_cancel())
        self.result = DispatchResult(success, reason)
        self._port.changed()
        self._done.set()


class SimpleDispatch(Dispatch):
    """ROSPlan's simple dispatcher: each action in plan order, after the previous one succeeded."""

    def __init__(
        self,
        plan: Sequence[PlanAction],
        port: DispatchPort,
        clock: Clock,
        options: DispatchOptions = DispatchOptions(),
    ):
        super().__init__(port, clock, options)
        self.plan = list(plan)
        self._by_id = {action.action_id: action for action in self.plan}
        self._next = 0

    def _action(self, action_id: int) -> PlanAction | None:
        return self._by_id.get(action_id)

    def _begin(self) -> None:
        pass

    def _advance(self) -> None:
        if self.result is not None:
            return
        if self._next > 0 and self.plan[self._next - 1].action_id not in self.completed:
            return  # the current action is still running
        if self._next == len(self.plan):
            self._finish(True)
            return
        action = self.plan[self._next]
        if self._try_dispatch(action):
            self._stop_waiting_for_preconditions()
            self._next += 1
            self._port.feedback(action, FeedbackStatus.ENABLED)
        else:
            self._wait_for_preconditions()


@dataclass
class EsterelState:
    """Which nodes have fired and which edges are active; the DOT graph shows it."""

    active_edges: set[int] = field(default_factory=set)
    fired_nodes: set[int] = field(default_factory=set)
    node_times: dict[int, float] = field(default_factory=dict)  # seconds since the dispatch started


class EsterelDispatch(Dispatch):
    """ROSPlan's Esterel dispatcher: a node fires when all its in-edges are active (its causes fired)."""

    reports_feedback = False  # as ROSPlan's: only the action interfaces publish feedback

    def __init__(
        self,
        plan: EsterelPlan,
        port: DispatchPort,
        clock: Clock,
        options: DispatchOptions = DispatchOptions(),
    ):
        super().__init__(port, clock, options)
        self.plan = plan
        self.state = EsterelState()
        self._by_id = {action.action_id: action for action in plan.actions}
        self._window_timers: dict[int, Timer] = {}
        # Each event looks only at the nodes it may have enabled, not at the whole graph: on a plan
        # of a hundred actions a full scan per feedback costs more than the feedback's own trip.
        self._sinks: dict[int, list[int]] = {}  # edge -> the positions of the nodes it leads into
        for position, node in enumerate(plan.nodes):
            for edge_id in node.edges_in:
                self._sinks.setdefault(edge_id, []).append(position)
        self._ready: set[int] = set()  # positions of unfired nodes whose in-edges are all active

    def _action(self, action_id: int) -> PlanAction | None:
        return self._by_id.get(action_id)

    def _begin(self) -> None:
        # A dispatcher that has not received a plan yet holds one without nodes: nothing to start,
        # so the dispatch ends at once, as the simple dispatcher's does on an empty plan.
        if self.plan.nodes:
            self._fire(0)
            self._ready = {
                position
                for position, node in enumerate(self.plan.nodes)
                if node.node_id not in self.state.fired_nodes and self._enabled(node)
            }

    def _fire(self, position: int) -> None:
        node = self.plan.nodes[position]
        self.state.fired_nodes.add(node.node_id)
        self.state.node_times[node.node_id] = self._clock.now() - self._started
        self.state.active_edges.difference_update(node.edges_in)
        self.state.active_edges.update(node.edges_out)
        self._ready.discard(position)
        for edge_id in node.edges_in:  # a node sharing a consumed edge is no longer enabled
            self._ready.difference_update(self._sinks.get(edge_id, ()))
        for edge_id in node.edges_out:
            for sink in self._sinks.get(edge_id, ()):
                other = self.plan.nodes[sink]
                if other.node_id not in self.state.fired_nodes and self._enabled(other):
                    self._ready.add(sink)

    def _advance(self) -> None:
        progress = True
        while progress and self.result is None:
            progress = False
            self._blocked.clear()
            # One pass in graph order, as ROSPlan's: a node enabled by a firing later in the order
            # fires in the same pass, one earlier in the next.
            cursor = -1
            while self.result is None:
                position = min((p for p in self._ready if p > cursor), default=None)
                if position is None:
                    break
                cursor = position
                node = self.plan.nodes[position]
                if node.node_type == NodeType.ACTION_END:
                    if node.plan_action.action_id in self.completed:
                        self._fire(position)
                        progress = True
                elif (
                    node.node_type == NodeType.ACTION_START
                    and self._in_window(node)
                    and self._try_dispatch(node.plan_action)
                ):
                    self._fire(position)
                    progress = True
        if self.result is not None:
            return
        if len(self.state.fired_nodes) == len(self.plan.nodes):
            self._finish(True)
        elif self._blocked and not self.running:
            self._wait_for_preconditions()
        elif not self._blocked:
            self._stop_waiting_for_preconditions()
            if not self.running and not self._window_timers:
                self._finish(False, "the plan graph is stuck: no node can fire although nothing runs")

    def _enabled(self, node) -> bool:
        return all(edge_id in self.state.active_edges for edge_id in node.edges_in)

    def _in_window(self, node) -> bool:
        """With ``timeout_actions``: too early → wait for the window, too late → the dispatch fails."""
        if not self._options.timeout_actions:
            return True
        earliest, latest = 0.0, float("inf")
        fraction = self._options.action_timeout_fraction
        for edge_id in node.edges_in:
            edge = self.plan.edges[edge_id]
            source_time = self.state.node_times.get(edge.source_ids[0], 0.0)
            earliest = max(earliest, (source_time + edge.duration_lower_bound) * (1 - fraction))
            latest = min(
                latest,
                (source_time + edge.duration_upper_bound) * (1 + fraction)
                + self._options.action_timeout_margin,
            )
        now = self._clock.now() - self._started
        if now < earliest:
            if node.node_id not in self._window_timers:
                self._window_timers[node.node_id] = self._later(
                    earliest - now, lambda: self._window_opened(node.node_id)
                )
            return False
        if now > latest:
            self._finish(
                False,
                f"{node.name} {node.action} missed its time window "
                f"(latest {latest:.3f} s after the start, now {now:.3f} s)",
            )
            return False
        return True

    def _window_opened(self, node_id: int) -> None:
        with self._lock:
            self._window_timers.pop(node_id, None)
            if self.result is None:
                self._advance()
                self._port.changed()
