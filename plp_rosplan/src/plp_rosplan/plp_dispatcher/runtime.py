"""The dispatcher of one PLP: ROSPlan's action-interface protocol around a module that knows nothing
about planning.  Pure logic; :mod:`plp_rosplan.plp_dispatcher.dispatcher_node` connects the ports to ROS.

Per dispatched action (``ActionDispatch`` named like the compiled action):
1. resolve the execution parameters (:mod:`~plp_rosplan.plp_dispatcher.resolution`), send
   ``ACTION_ENABLED``, apply the at-start effects, and trigger the module (topic message, service
   call or actionlib goal, fields filled from the parameters and the glue's constants);
2. watch the module's topics, service response, action result and feedback, and end the run as the
   PLP says (:mod:`~plp_rosplan.runs.termination`): failure modes, termination conditions,
   goals, timeouts, progress measures;
3. on success store the output parameters in the message store, apply the at-end effects and the
   observed values, send ``ACTION_SUCCEEDED_TO_GOAL_STATE``; on failure stop the module, undo the
   at-start effects and send ``ACTION_FAILED`` with the reason and failure mode in ``information``;
4. in PO mode, revise the assumption a failure or an observation refutes and ask for a replan (for
   an observation, only if a coming action of the running plan relies on the assumption).

``cancel_action`` with the running action's id stops the module and ends the run without feedback
(the dispatcher that cancels knows), as ROSPlan's action interfaces do.  A module that cannot be
stopped (a service call runs to its end) may complete after its run was cancelled or failed: if its
late answer says it succeeded, the action's at-end effects are written anyway, so that the next plan
starts from what the module did.  A repeat PLP reports success after its first run and then
triggers its module again every period, storing each new output, until it is cancelled or
dispatched anew.  One action runs at a time: a dispatch while one runs fails at once, naming the
running one.  Every entry point holds one lock, so the ports may be called from any thread.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

from plp_rosplan.compiler.mapping import ActionMapping, FactPattern
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.plans.action_effects import FactUpdate
from plp_rosplan.plans.plan_model import (
    CANCEL_ACTION,
    FAILURE_MODE,
    FAILURE_REASON,
    UNCONFIRMED,
    FeedbackStatus,
    PlanAction,
)
from plp_rosplan.plp.glue import Channel, Glue, MessagePart
from plp_rosplan.plp.kinds import profile
from plp_rosplan.plp.plp_model import PLP, Parameter
from plp_rosplan.plp.value_sources import Lookups
from plp_rosplan.plp_dispatcher.assumption_revision import AssumptionBook, plan_relies_on
from plp_rosplan.plp_dispatcher.kb_facts import KnowledgeBase, KnowledgeBaseError, KnowledgeWorld
from plp_rosplan.plp_dispatcher.kb_writes import ActionEffects, Atom, observed_updates, undo
from plp_rosplan.plp_dispatcher.observation import ObservedFact, observed_facts
from plp_rosplan.plp_dispatcher.resolution import MessageStore, output_keys, resolve
from plp_rosplan.plp_dispatcher.triggering import ModuleDriver, ModulePort, TriggerError
from plp_rosplan.runs.message_types import ChannelTypes
from plp_rosplan.runs.termination import ModuleEnd, RunMonitor, Verdict
from plp_rosplan.runs.timeouts import TimeoutPolicy
from plp_rosplan.runs.transports import transport
from plp_rosplan.runs.values import ParameterValues
from plp_rosplan.runs.wiring import Route, Wiring


class PlannerPort(Protocol):
    """The plan dispatcher and the supervisor."""

    def feedback(self, action: PlanAction, status: int, information: Sequence[tuple[str, str]]) -> None: ...

    def request_replan(self, reason: str) -> tuple[bool, str]: ...


class Clock(Protocol):
    def now(self) -> float:
        """Seconds (ROS time in the node, so that simulated time works)."""


class Log(Protocol):
    def info(self, text: str) -> None: ...

    def warn(self, text: str) -> None: ...

    def error(self, text: str) -> None: ...


@dataclass(frozen=True)
class ActionBinding:
    """How the compiled action stands for the PLP (from :func:`compiler.mapping.action_mapping`):
    its name, the PDDL parameter of each PLP parameter, and the literals a sensing PLP observes."""

    action: str
    pddl_keys: Mapping[str, str]
    sensed: tuple[FactPattern, ...] = ()

    @classmethod
    def of(cls, mapping: ActionMapping) -> ActionBinding:
        return cls(mapping.action_name, {p.plp_name: p.name for p in mapping.parameters}, mapping.sensed)


@dataclass(frozen=True)
class Options:
    timeouts: TimeoutPolicy = TimeoutPolicy()
    partially_observable: bool = False


@dataclass
class _Run:
    action: PlanAction
    effects: ActionEffects
    start_updates: list[FactUpdate]
    end_updates: list[FactUpdate]
    written: frozenset[Atom]
    monitor: RunMonitor
    execution: Mapping[Parameter, Any]  # the run's execution and stored input values
    repeating: bool = False
    next_repeat: float = 0.0
    module_busy: bool = False  # a service call or action goal is outstanding
    ticket: int = 0  # of the outstanding call or goal (ModuleDriver.send)
    stored: dict[str, Any] = field(default_factory=dict)


class DispatcherRuntime:
    def __init__(
        self,
        plp: PLP,
        glue: Glue | None,
        wiring: Wiring,
        binding: ActionBinding,
        types: Mapping[Channel, ChannelTypes],
        unavailable: Mapping[Channel, str],
        module: ModulePort,
        planner: PlannerPort,
        kb: KnowledgeBase,
        store: MessageStore,
        clock: Clock,
        log: Log,
        options: Options = Options(),
        assumptions: AssumptionBook | None = None,
        lookups: Lookups | None = None,
    ):
        self.plp, self.glue, self.wiring, self.binding = plp, glue, wiring, binding
        self.repeat = profile(plp).repeat(plp)  # the module keeps running and updating its outputs
        self.driver = ModuleDriver(wiring, types, unavailable, module)
        self.planner, self.kb, self.store = planner, kb, store
        self.clock, self.log, self.options = clock, log, options
        self.assumptions = assumptions
        self.lookups = lookups  # where the glue's values from data are looked up
        self.values = ParameterValues(plp, glue.variable_bindings if glue else ())
        self._run: _Run | None = None
        self._unanswered: dict[int, _Run] = {}  # ended runs whose module may still answer, by ticket
        self._lock = threading.RLock()
        self._reported: set[str] = set()
        self._plan: tuple[PlanAction, ...] | None = None  # the plan being dispatched, if known
        self._dispatched: set[tuple[int, int]] = set()  # its (plan_id, action_id) seen on the topic
        located = {r.parameter for r in wiring.readings}
        self._stored_inputs = tuple(p for p in plp.input_parameters if p not in located)

    # ------------------------------------------------------------ events

    @property
    def running(self) -> PlanAction | None:
        with self._lock:
            return self._run.action if self._run is not None else None

    @property
    def has_run(self) -> bool:
        """Whether a run is on, read without the lock (a timer asks it while a slow event may
        hold the lock): without one, :meth:`tick` has nothing to do."""
        return self._run is not None

    def on_dispatch(self, action: PlanAction) -> None:
        """Every ActionDispatch: this action's, ``cancel_action``, and the other interfaces' (which
        tell how far the plan is)."""
        with self._lock:
            if action.name == CANCEL_ACTION:
                self._cancel(action)
                return
            self._dispatched.add((action.plan_id, action.action_id))
            if action.name == self.binding.action:
                self._dispatch(action)

    def on_plan(self, actions: Sequence[PlanAction]) -> None:
        """A new plan (from the parsing interface): what PO mode checks observations against."""
        with self._lock:
            self._plan, self._dispatched = tuple(actions), set()

    def on_message(self, channel: Channel, part: MessagePart, message: Any) -> None:
        """A message the dispatcher subscribes to (``MESSAGE``), or action feedback (``FEEDBACK``)."""
        with self._lock:
            self._read(self.wiring.readings_from(channel, part), message)

    def on_module_end(
        self, channel: Channel, end: ModuleEnd, answer: Any = None, ticket: int | None = None
    ) -> None:
        """A service response or action result (``answer``), or why the call failed; ``ticket``
        is the one the call or goal was sent with (None: the current one)."""
        with self._lock:
            run = self._run
            if run is None or (ticket is not None and ticket != run.ticket):
                ended = self._unanswered.pop(ticket, None) if ticket is not None else None
                if ended is not None:
                    self._answered_late(ended, channel, end, answer)
                return
            run.module_busy = False
            if answer is not None:
                self._read(self._answer_readings(channel), answer)
            if run.repeating:
                if end.succeeded:
                    self._store_outputs(run, self.values)
                else:
                    self.log.warn(
                        f"{self.plp.name}: repeated run of action {run.action.action_id} "
                        f"failed: {end.description}"
                    )
                return
            if end.succeeded and not transport(channel).answer_ends_work and profile(self.plp).runs_on:
                return  # the call started a module that runs on: its answer ends nothing
            self._conclude(run, run.monitor.check(self._world(run), self.clock.now(), end))

    def tick(self) -> None:
        """Called periodically: conditions, timeouts, progress measures, repetitions."""
        with self._lock:
            run = self._run
            if run is None:
                return
            now = self.clock.now()
            if run.repeating:
                self._store_outputs(run, self.values)
                if self.repeat is not None and now >= run.next_repeat and not run.module_busy:
                    run.next_repeat = now + self.repeat.period
                    try:
                        self._send(run, self.driver.messages(self.values))
                    except TriggerError as error:
                        self.log.warn(f"{self.plp.name}: cannot repeat: {error}")
                return
            self._conclude(run, run.monitor.check(self._world(run), now))

    def fail_interrupted(self, action: PlanAction, reason: str, mode: str) -> None:
        """An action an earlier process of this dispatcher enabled and never finished (it was
        killed): its at-start effects are undone, as for any failed run, and it is reported
        failed with ``reason``, so that the plan dispatcher moves on and the plan is made again
        from a knowledge base that does not hold the interrupted action's start."""
        with self._lock:
            try:
                details = self.kb.operator(action.name)
            except KnowledgeBaseError as error:
                details = None
                self.log.error(f"{self.plp.name}: cannot read the operator '{action.name}': {error}")
            if details is not None:
                try:
                    started = ActionEffects(details, self._labels).at_start(action.bindings)
                except ValueError as error:
                    self.log.error(f"{self.plp.name}: cannot undo the at-start effects of {action}: {error}")
                else:
                    self._update_kb(undo(started), f"undoing the at-start effects of {action}")
            self.log.warn(f"{self.plp.name}: action {action.action_id} {action} failed: {reason}")
            self.planner.feedback(action, FeedbackStatus.FAILED, _information(reason, mode))

    # ------------------------------------------------------------ dispatch

    def _dispatch(self, action: PlanAction) -> None:
        if self._run is not None and not self._run.repeating:
            running = self._run.action
            self._fail_at_once(
                action,
                f"{self.plp.name} is busy with action {running.action_id} "
                f"{running}; one action runs at a time",
                "busy",
            )
            return
        if self._run is not None:
            self._stop(self._run)
            self._run = None
        try:
            details = self.kb.operator(action.name)
        except KnowledgeBaseError as error:
            self._fail_at_once(action, f"cannot read the operator: {error}", "knowledge_base")
            return
        if details is None:
            self._fail_at_once(
                action, f"the knowledge base has no operator '{action.name}'", "knowledge_base"
            )
            return
        effects = ActionEffects(details, self._labels)
        bindings = action.bindings
        missing = effects.missing(bindings)
        if missing:
            self._fail_at_once(
                action, f"the dispatch lacks parameter(s) {', '.join(missing)} of {action.name}", "parameters"
            )
            return
        try:
            start_updates, end_updates = effects.at_start(bindings), effects.at_end(bindings)
        except ValueError as error:
            self._fail_at_once(action, f"cannot write the effects: {error}", "domain")
            return
        resolution = resolve(
            self.plp,
            self.binding.pddl_keys,
            bindings,
            self.store,
            self.driver.expected_type,
            self.driver.set_by_glue,
            self._stored_inputs,
        )
        problems = self.driver.unavailable_triggers() + list(resolution.problems)
        if problems:
            self._forget_unstored(action, effects, [p.name for p in resolution.unresolved])
            self._fail_at_once(action, "; ".join(problems), "parameters")
            return
        self.values.start_run(resolution.values)
        try:
            messages = self.driver.messages(self.values, self.lookups)
        except TriggerError as error:
            self._fail_at_once(action, str(error), "parameters")
            return
        self.planner.feedback(action, FeedbackStatus.ENABLED, ())
        self._update_kb(start_updates, f"at-start effects of {action}")
        written = effects.written_atoms(bindings)
        world = KnowledgeWorld(self.kb, written)
        done_when_sent = self.glue.done_when_sent if self.glue is not None else None
        monitor = RunMonitor.start(
            self.plp,
            self.values,
            world,
            self.clock.now(),
            self.options.timeouts,
            done_when_sent.settle_time if done_when_sent is not None else None,
        )
        run = _Run(action, effects, start_updates, end_updates, written, monitor, resolution.values)
        self._run = run
        sources = ", ".join(f"{k} from {v}" for k, v in (resolution.sources or {}).items())
        self.log.info(
            f"{self.plp.name}: action {action.action_id} {action} started"
            f"{' (' + sources + ')' if sources else ''}; timeout {monitor.budget}"
        )
        monitor.begin(self.clock.now())
        self._send(run, messages)
        unheard = self.driver.unheard(messages)
        if unheard and done_when_sent is not None:
            self._conclude(
                run,
                Verdict(
                    False,
                    f"sent on {', '.join(unheard)}, but no subscriber was listening: no module received "
                    "the command, so done_when_sent cannot count it as done",
                    "no_subscriber",
                ),
            )
        elif unheard:
            self.log.warn(
                f"{self.plp.name}: action {action.action_id} {action}: sent on {', '.join(unheard)}, "
                "but no subscriber was listening"
            )

    def _forget_unstored(self, action: PlanAction, effects: ActionEffects, names: list[str]) -> None:
        """The KB said these values were known (the plan relied on kv_ facts) but the store has
        none: the facts go, so that the next plan observes them again instead of retrying this."""
        try:
            updates = effects.known_value_conditions(action.bindings, names)
        except ValueError:
            return  # a condition the KB cannot name: nothing it holds to take back
        if updates:
            facts = ", ".join(update.item.describe() for update in updates)
            self.log.warn(
                f"{self.plp.name}: the knowledge base holds {facts}, but the message store has no value "
                "for it: removing the fact, so that the next plan observes the value again"
            )
            self._update_kb(updates, f"removal of {facts}")

    def _fail_at_once(self, action: PlanAction, reason: str, mode: str) -> None:
        self.log.error(f"{self.plp.name}: action {action.action_id} {action} failed: {reason}")
        self.planner.feedback(action, FeedbackStatus.FAILED, _information(reason, mode))

    def _send(self, run: _Run, messages: list) -> None:
        ticket = self.driver.send(messages)
        if ticket is not None:
            run.module_busy, run.ticket = True, ticket

    def _stop(self, run: _Run) -> None:
        problem = self.driver.stop(run.module_busy)
        if problem:
            self.log.error(f"{self.plp.name}: {problem}")
        run.module_busy = False

    # ------------------------------------------------------------ ending

    def _cancel(self, cancel: PlanAction) -> None:
        run = self._run
        if run is None or run.action.action_id != cancel.action_id or run.action.plan_id != cancel.plan_id:
            return
        self._end_unanswered(run)
        if not run.repeating:
            self._update_kb(undo(run.start_updates), f"undoing the at-start effects of {run.action}")
        self.log.info(f"{self.plp.name}: action {run.action.action_id} {run.action} cancelled")
        self._run = None

    def _conclude(self, run: _Run, verdict: Verdict | None) -> None:
        if verdict is None or self._run is not run:
            return
        action = run.action
        if not verdict.succeeded:
            self._end_unanswered(run)
            self._update_kb(undo(run.start_updates), f"undoing the at-start effects of {action}")
            self._run = None
            self.log.warn(f"{self.plp.name}: action {action.action_id} {action} failed: {verdict.reason}")
            self.planner.feedback(action, FeedbackStatus.FAILED, _information(verdict.reason, verdict.mode))
            self._revise_after_failure(run, verdict)
            return
        self._store_outputs(run, self.values)
        self._update_kb(run.end_updates, f"at-end effects of {action}")
        seen = self._observed(run, self.values)
        self._record_observation(seen)
        if profile(self.plp).runs_on:
            self._stop(run)
        if self.repeat is not None:
            run.repeating = True
            run.next_repeat = self.clock.now() + self.repeat.period
        else:
            self._run = None
        information: tuple[tuple[str, str], ...] = ((FAILURE_REASON, verdict.reason),)
        if verdict.unconfirmed:
            information += ((UNCONFIRMED, verdict.unconfirmed),)
            self.log.warn(
                f"{self.plp.name}: action {action.action_id} {action} succeeded unconfirmed: "
                f"{verdict.reason}; {verdict.unconfirmed}"
            )
        else:
            self.log.info(f"{self.plp.name}: action {action.action_id} {action} succeeded: {verdict.reason}")
        self.planner.feedback(action, FeedbackStatus.SUCCEEDED, information)
        self._revise_after_observation(seen)

    def _end_unanswered(self, run: _Run) -> None:
        """Stops the module of a run that ends now; keeps listening for its call or goal."""
        if run.module_busy:
            self._unanswered[run.ticket] = run
        self._stop(run)

    def _answered_late(self, run: _Run, channel: Channel, end: ModuleEnd, answer: Any) -> None:
        values = self.values.copy()  # the answer is of the ended run, not of the one going on
        if self._run is not None:
            # another run has put its parameters in place; the ended run's outputs are indexed by its own
            values.start_run(run.execution)
        if answer is not None:
            values.read(self._answer_readings(channel), answer)
        verdict = replace(run.monitor, values=values).check(self._world(run), self.clock.now(), end)
        if verdict is None or not verdict.succeeded:
            return
        self.log.warn(
            f"{self.plp.name}: the module of action {run.action.action_id} {run.action}, "
            f"which had ended, completed it after all ({verdict.reason}): storing its outputs and "
            "writing its at-end effects, so that the next plan starts from what the module did"
        )
        # Outputs first: an at-end effect such as kv_button_pose promises the next plan a stored value.
        self._store_outputs(run, values)
        self._update_kb(run.end_updates, f"at-end effects of {run.action}, completed late")
        self._record_observation(self._observed(run, values))

    def _store_outputs(self, run: _Run, values: ParameterValues) -> None:
        for parameter in self.plp.output_parameters:
            if not values.has_fresh(parameter):
                continue
            value = values.value(parameter)
            index = values.index_of(parameter)
            index = index if isinstance(index, tuple) else (() if index is None else (index,))
            for key in output_keys(parameter, index):
                if run.stored.get(key) is value:
                    continue
                try:
                    self.store.put(key, value)
                    run.stored[key] = value
                except (ValueError, RuntimeError) as error:
                    self._report_once(f"cannot store {parameter.ref} under '{key}': {error}")

    def _observed(self, run: _Run, values: ParameterValues) -> tuple[ObservedFact, ...]:
        try:
            return observed_facts(self.plp, self.binding.sensed, values, run.action.bindings)
        except ValueError as error:
            self._report_once(f"cannot write the observation: {error}")
            return ()

    def _record_observation(self, facts: Sequence[ObservedFact]) -> None:
        for seen in facts:
            labels = self._labels(seen.predicate)
            if labels is None or len(labels) != len(seen.args):
                self._report_once(
                    f"the observed fact {seen.text()} is not a predicate of the compiled domain; not written"
                )
                continue
            self._update_kb(
                observed_updates(
                    seen.predicate, seen.args, labels, seen.value, self.options.partially_observable
                ),
                f"observation {seen.text()}",
            )

    # ------------------------------------------------------------ PO mode

    def _revise_after_failure(self, run: _Run, verdict: Verdict) -> None:
        if self.assumptions is None:
            return
        details: OperatorDetails = run.effects.details
        revision = self.assumptions.refuted_by_failure(details, run.action.bindings)
        if revision is not None:
            self._apply_revision(
                revision.updates(self._labels),
                f"action {run.action} failed ({verdict.reason}); {revision.describe()}",
            )

    def _revise_after_observation(self, facts: Sequence[ObservedFact]) -> None:
        if self.assumptions is None:
            return
        for seen in facts:
            revision = self.assumptions.refuted_by_observation((seen.predicate, seen.args), seen.value)
            if revision is None:
                continue
            reason = f"observed {seen.text()}; {revision.describe()}"
            if self._plan is None:
                self._apply_revision([], f"{reason} (the running plan is not known)")
                continue
            coming = [a for a in self._plan if (a.plan_id, a.action_id) not in self._dispatched]
            needing = plan_relies_on(revision.assumption, coming, self._operator)
            if needing is None:
                self.log.info(
                    f"{self.plp.name}: {reason}; no coming action of the plan relies on "
                    "it, so the plan stays valid"
                )
            else:
                self._apply_revision(
                    [], f"{reason}; action {needing.action_id} {needing} of the running plan relies on it"
                )

    def _apply_revision(self, updates: list[FactUpdate], reason: str) -> None:
        if updates:
            self._update_kb(updates, "assumption revision")
        accepted, message = self.planner.request_replan(reason)
        self.log.info(
            f"{self.plp.name}: replan requested ({reason}): "
            f"{'accepted' if accepted else 'refused'} {message}".rstrip()
        )

    # ------------------------------------------------------------ helpers

    def _answer_readings(self, channel: Channel) -> tuple[Route, ...]:
        answer = transport(channel).answer_part
        return self.wiring.readings_from(channel, answer) if answer is not None else ()

    def _read(self, routes: Sequence[Any], message: Any) -> None:
        for problem in self.values.read(routes, message):
            self._report_once(problem)

    def _world(self, run: _Run) -> KnowledgeWorld:
        return KnowledgeWorld(self.kb, run.written)

    def _operator(self, name: str) -> OperatorDetails | None:
        try:
            return self.kb.operator(name)
        except KnowledgeBaseError as error:
            self._report_once(f"cannot read operator '{name}': {error}")
            return None

    def _labels(self, predicate: str) -> tuple[str, ...] | None:
        try:
            return self.kb.labels(predicate)
        except KnowledgeBaseError as error:
            self._report_once(f"cannot read predicate '{predicate}': {error}")
            return None

    def _update_kb(self, updates: list[FactUpdate], what: str) -> None:
        if not updates:
            return
        try:
            problem = self.kb.update(updates)
        except KnowledgeBaseError as error:
            problem = str(error)
        if problem:
            self.log.error(f"{self.plp.name}: the knowledge base refused the {what}: {problem}")

    def _report_once(self, text: str) -> None:
        if text not in self._reported:
            self._reported.add(text)
            self.log.warn(f"{self.plp.name}: {text}")


def _information(reason: str, mode: str) -> tuple[tuple[str, str], ...]:
    return ((FAILURE_REASON, reason), (FAILURE_MODE, mode)) if mode else ((FAILURE_REASON, reason),)
