"""Dispatch state machines driven by hand: a recording port and a clock whose timers fire on demand."""

from dataclasses import dataclass, field

from plp_rosplan.planning.dispatch import DispatchOptions, DispatchResult, EsterelDispatch, SimpleDispatch
from plp_rosplan.plans.esterel import EdgeType, EsterelNode, EsterelPlan, NodeType
from plp_rosplan.plans.plan_model import CANCEL_ACTION, FeedbackStatus, PlanAction

ENABLED, SUCCEEDED, FAILED = FeedbackStatus.ENABLED, FeedbackStatus.SUCCEEDED, FeedbackStatus.FAILED


@dataclass
class ManualTimer:
    due: float
    callback: object
    cancelled: bool = False

    def cancel(self):
        self.cancelled = True


@dataclass
class ManualClock:
    time: float = 0.0
    timers: list = field(default_factory=list)

    def now(self):
        return self.time

    def call_later(self, delay, callback):
        timer = ManualTimer(self.time + delay, callback)
        self.timers.append(timer)
        return timer

    def advance(self, seconds):
        self.time += seconds
        for timer in sorted(self.timers, key=lambda t: t.due):
            if not timer.cancelled and timer.due <= self.time:
                timer.cancelled = True
                timer.callback()


@dataclass
class RecordingPort:
    """Holds the KB as a set of true facts; an action's conditions are facts that must be in it."""

    conditions: dict = field(default_factory=dict)  # action name -> required facts
    knowledge: set = field(default_factory=set)
    sent: list = field(default_factory=list)
    own_feedback: list = field(default_factory=list)
    abandoned: list = field(default_factory=list)
    changes: int = 0

    def dispatch(self, action):
        self.sent.append((action.name, action.action_id))

    def feedback(self, action, status, information=()):
        self.own_feedback.append((action.action_id, status, *([dict(information)] if information else [])))

    def unmet_conditions(self, action):
        return [f for f in self.conditions.get(action.name, ()) if f not in self.knowledge]

    def changed(self):
        self.changes += 1

    def abandon(self, action):
        self.abandoned.append(action.action_id)


def plan_of(*names, duration=1.0):
    return [PlanAction(i, name, (("v", "kenny"),), duration, float(i)) for i, name in enumerate(names)]


def test_simple_dispatch_sends_the_next_action_on_the_feedback_itself():
    port, clock = RecordingPort(), ManualClock()
    dispatch = SimpleDispatch(plan_of("undock", "localise"), port, clock)
    dispatch.start()
    assert port.sent == [("undock", 0)] and port.own_feedback == [(0, ENABLED)]
    dispatch.on_feedback(0, ENABLED)
    assert port.sent == [("undock", 0)]
    dispatch.on_feedback(0, SUCCEEDED)
    assert port.sent == [("undock", 0), ("localise", 1)]
    dispatch.on_feedback(1, SUCCEEDED)
    assert dispatch.result.success and dispatch.wait(0).success


def test_failed_action_ends_the_dispatch_with_its_name():
    port, clock = RecordingPort(), ManualClock()
    dispatch = SimpleDispatch(plan_of("undock", "localise"), port, clock)
    dispatch.start()
    dispatch.on_feedback(0, FAILED)
    assert not dispatch.result.success
    assert dispatch.result.reason == "action 0 (undock kenny) failed"
    assert port.sent == [("undock", 0)]


def test_failure_reason_and_mode_from_the_feedback_are_in_the_dispatch_reason():
    port, clock = RecordingPort(), ManualClock()
    plan = [
        PlanAction(0, "undock", (("v", "robot"),)),
        PlanAction(3, "grasp_cup", (("r", "robot"), ("c", "cup1"))),
    ]
    dispatch = SimpleDispatch(plan, port, clock)
    dispatch.start()
    dispatch.on_feedback(0, SUCCEEDED)
    dispatch.on_feedback(3, FAILED, [("reason", "gripper reports empty"), ("failure_mode", "cup_slipped")])
    assert dispatch.result.reason == (
        "action 3 (grasp_cup robot cup1) failed: failure mode 'cup_slipped': gripper reports empty"
    )


def test_esterel_failure_reason_from_the_feedback():
    port, clock = RecordingPort(), ManualClock()
    dispatch = EsterelDispatch(two_parallel_actions_then_one(), port, clock)
    dispatch.start()
    dispatch.on_feedback(1, FAILED, [("failure_mode", "timeout"), ("reason", "no termination within 4 s")])
    assert dispatch.result.reason == "action 1 (b kenny) failed: timeout: no termination within 4 s"


def test_precondition_false_feedback_keeps_its_reason():
    port, clock = RecordingPort(), ManualClock()
    dispatch = SimpleDispatch(plan_of("undock"), port, clock)
    dispatch.start()
    dispatch.on_feedback(0, FeedbackStatus.PRECONDITION_FALSE, [("reason", "(docked kenny) is false")])
    assert dispatch.result.reason == (
        "action 0 (undock kenny) reported its precondition false: (docked kenny) is false"
    )


def test_false_precondition_waits_for_the_kb_then_gives_up():
    port, clock = RecordingPort(conditions={"localise": ["undocked kenny"]}), ManualClock()
    dispatch = SimpleDispatch(
        plan_of("undock", "localise"), port, clock, DispatchOptions(precondition_wait=2.0)
    )
    dispatch.start()
    dispatch.on_feedback(0, SUCCEEDED)
    assert port.sent == [("undock", 0)] and dispatch.result is None
    clock.advance(1.0)
    port.knowledge.add("undocked kenny")
    dispatch.on_knowledge_changed()
    assert port.sent[-1] == ("localise", 1)

    port2, clock2 = RecordingPort(conditions={"undock": ["docked kenny"]}), ManualClock()
    blocked = SimpleDispatch(plan_of("undock"), port2, clock2, DispatchOptions(precondition_wait=2.0))
    blocked.start()
    clock2.advance(2.5)
    assert not blocked.result.success
    assert blocked.result.reason == "preconditions of action 0 (undock kenny) do not hold: docked kenny"
    assert port2.own_feedback == [(0, FeedbackStatus.PRECONDITION_FALSE)] and port2.sent == []


def test_action_deadline_from_planned_duration_cancels_it():
    port, clock = RecordingPort(), ManualClock()
    options = DispatchOptions(timeout_actions=True, action_timeout_fraction=0.5, action_timeout_margin=0.1)
    dispatch = SimpleDispatch(plan_of("dock", duration=2.0), port, clock, options)
    dispatch.start()
    clock.advance(3.0)
    assert dispatch.result is None
    clock.advance(0.2)
    assert not dispatch.result.success and "did not finish within its planned 2 s" in dispatch.result.reason
    assert port.sent == [("dock", 0), (CANCEL_ACTION, 0)]


DEADLINE = DispatchOptions(action_deadline_factor=3, action_deadline_margin=10)


def test_the_deadline_is_the_longer_of_factor_times_duration_and_duration_plus_margin():
    assert [DEADLINE.feedback_deadline(duration) for duration in (1.0, 4.5, 16.5)] == [11.0, 14.5, 49.5]
    assert DispatchOptions().feedback_deadline(16.5) is None  # off by default, as in ROSPlan


def test_an_action_without_final_feedback_is_reported_failed_at_its_deadline():
    port, clock = RecordingPort(), ManualClock()
    dispatch = SimpleDispatch(plan_of("dock", duration=2.0), port, clock, DEADLINE)
    dispatch.start()
    dispatch.on_feedback(0, ENABLED)  # the interface took it, then went silent
    clock.advance(11.9)
    assert dispatch.result is None
    clock.advance(0.1)
    reason = "no feedback from the action interface within 12 s"
    assert port.own_feedback[-1] == (0, FAILED, {"reason": reason, "failure_mode": "no_feedback"})
    assert dispatch.result == DispatchResult(False, f"action 0 (dock kenny) failed: {reason}")
    assert port.sent == [("dock", 0), (CANCEL_ACTION, 0)]  # a hung interface is told to stop
    assert dispatch.failed == {0} and not dispatch.running
    assert port.abandoned == [0]  # its at-start effects are taken back, as a failing interface does


def test_each_action_has_its_deadline_from_its_own_dispatch():
    port, clock = RecordingPort(), ManualClock()
    dispatch = SimpleDispatch(plan_of("undock", "dock", duration=2.0), port, clock, DEADLINE)
    dispatch.start()
    clock.advance(11.0)
    dispatch.on_feedback(0, SUCCEEDED)  # in time: its deadline passes without effect
    clock.advance(5.0)
    assert dispatch.result is None and port.sent == [("undock", 0), ("dock", 1)] and port.abandoned == []
    clock.advance(7.0)  # 12 s after dock was sent
    assert (
        not dispatch.result.success and "action 1 (dock kenny) failed: no feedback" in dispatch.result.reason
    )


def test_esterel_reports_the_silent_action_and_cancels_the_other():
    port, clock = RecordingPort(), ManualClock()
    dispatch = EsterelDispatch(two_parallel_actions_then_one(), port, clock, DEADLINE)
    dispatch.start()
    clock.advance(5.0)
    dispatch.on_feedback(1, ENABLED)
    clock.advance(6.0)  # 11 s: both actions of 1 s are past their deadline
    assert port.own_feedback[0][:2] == (0, FAILED) and len(port.own_feedback) == 1
    assert dispatch.result.reason.startswith("action 0 (a kenny) failed: no feedback from the action")
    assert sorted(port.sent) == sorted([("a", 0), ("b", 1), (CANCEL_ACTION, 0), (CANCEL_ACTION, 1)])


def test_without_a_deadline_a_silent_action_is_waited_for():
    port, clock = RecordingPort(), ManualClock()
    dispatch = SimpleDispatch(plan_of("dock", duration=2.0), port, clock)
    dispatch.start()
    clock.advance(3600.0)
    assert dispatch.result is None and clock.timers == []


def test_cancel_stops_running_actions_and_reports_failure():
    port, clock = RecordingPort(), ManualClock()
    dispatch = SimpleDispatch(plan_of("dock"), port, clock)
    dispatch.start()
    dispatch.cancel()
    assert dispatch.result.success is False and dispatch.result.reason == "dispatch cancelled"
    assert port.sent[-1] == (CANCEL_ACTION, 0)
    dispatch.on_feedback(0, SUCCEEDED)
    assert not dispatch.result.success


def two_parallel_actions_then_one():
    """a and b start together after plan_start; c starts when both have ended."""
    a, b, c = plan_of("a", "b", "c")
    nodes = [EsterelNode(NodeType.PLAN_START, 0, "plan_start")]
    for action in (a, b, c):
        nodes += [
            EsterelNode(NodeType.ACTION_START, len(nodes), action.name + "_start", action),
            EsterelNode(NodeType.ACTION_END, len(nodes) + 1, action.name + "_end", action),
        ]
    plan = EsterelPlan(nodes)
    for source, sink, kind in [
        (0, 1, EdgeType.CONDITION),
        (0, 3, EdgeType.CONDITION),
        (1, 2, EdgeType.START_END),
        (3, 4, EdgeType.START_END),
        (2, 5, EdgeType.CONDITION),
        (4, 5, EdgeType.CONDITION),
        (5, 6, EdgeType.START_END),
    ]:
        plan.add_edge(kind, source, sink, 1.0 if kind == EdgeType.START_END else 0, 1e308)
    return plan


def test_esterel_dispatches_concurrently_and_joins():
    port, clock = RecordingPort(), ManualClock()
    dispatch = EsterelDispatch(two_parallel_actions_then_one(), port, clock)
    dispatch.start()
    assert port.sent == [("a", 0), ("b", 1)]
    dispatch.on_feedback(0, ENABLED)
    dispatch.on_feedback(0, SUCCEEDED)
    assert port.sent == [("a", 0), ("b", 1)]
    dispatch.on_feedback(1, SUCCEEDED)
    assert port.sent[-1] == ("c", 2)
    dispatch.on_feedback(2, SUCCEEDED)
    assert dispatch.result.success
    assert port.own_feedback == []  # like ROSPlan's Esterel dispatcher


def test_esterel_failure_cancels_the_other_running_action():
    port, clock = RecordingPort(), ManualClock()
    dispatch = EsterelDispatch(two_parallel_actions_then_one(), port, clock)
    dispatch.start()
    dispatch.on_feedback(1, FAILED)
    assert dispatch.result.reason == "action 1 (b kenny) failed"
    assert port.sent == [("a", 0), ("b", 1), (CANCEL_ACTION, 0)]


def test_esterel_waits_for_preconditions_while_actions_run():
    port, clock = RecordingPort(conditions={"b": ["localised kenny"]}), ManualClock()
    dispatch = EsterelDispatch(
        two_parallel_actions_then_one(), port, clock, DispatchOptions(precondition_wait=1.0)
    )
    dispatch.start()
    assert port.sent == [("a", 0)]
    clock.advance(5.0)  # a still runs, so the wait does not expire
    assert dispatch.result is None
    port.knowledge.add("localised kenny")
    dispatch.on_knowledge_changed()
    assert port.sent == [("a", 0), ("b", 1)]


def test_esterel_time_window_delays_a_start():
    plan = two_parallel_actions_then_one()
    plan.edges[1].duration_lower_bound = 2.0  # b starts no earlier than 2 s after plan_start
    port, clock = RecordingPort(), ManualClock()
    dispatch = EsterelDispatch(
        plan, port, clock, DispatchOptions(timeout_actions=True, action_timeout_margin=10)
    )
    dispatch.start()
    assert port.sent == []  # ROSPlan's bounds are never 0: "0" is stored as 0.001
    clock.advance(0.001)
    assert port.sent == [("a", 0)]
    clock.advance(2.0)
    assert port.sent == [("a", 0), ("b", 1)]


def test_empty_esterel_plan_succeeds_at_once():
    dispatch = EsterelDispatch(
        EsterelPlan([EsterelNode(NodeType.PLAN_START, 0, "plan_start")]), RecordingPort(), ManualClock()
    )
    dispatch.start()
    assert dispatch.result.success


def test_a_plan_without_nodes_ends_at_once_instead_of_crashing_the_dispatcher():
    port = RecordingPort()
    dispatch = EsterelDispatch(EsterelPlan(), port, ManualClock())
    dispatch.start()
    assert dispatch.result.success and port.sent == []


def test_feedback_for_unknown_ids_is_ignored():
    port, clock = RecordingPort(), ManualClock()
    dispatch = SimpleDispatch(plan_of("a"), port, clock)
    dispatch.start()
    dispatch.on_feedback(7, FAILED)
    assert dispatch.result is None


def test_at_start_conditions_cover_negative_and_numeric_ones(pddl_dir):
    from plp_rosplan.kb.items import FACT, INEQUALITY
    from plp_rosplan.pddl.details import operator_details
    from plp_rosplan.pddl.reader import read_domain
    from plp_rosplan.pddl.rosplan_formulas import compare, evaluate
    from plp_rosplan.planning.dispatch import AtStartConditions

    domain = read_domain(
        """(define (domain d) (:requirements :typing :fluents :negative-preconditions)
      (:types robot) (:predicates (docked ?r - robot) (busy ?r - robot)) (:functions (energy ?r - robot))
      (:action go :parameters (?r - robot)
        :precondition (and (docked ?r) (not (busy ?r)) (>= (energy ?r) 5))
        :effect (not (docked ?r))))""",
        "d.pddl",
    )
    facts = {("docked", ("kenny",))}
    energy = {"kenny": 3.0}
    asked = []

    def query(items):
        asked.append(items)
        answers = []
        for item in items:
            if item.knowledge_type == FACT:
                answers.append((item.attribute_name, tuple(v for _, v in item.values)) in facts)
            else:
                assert item.knowledge_type == INEQUALITY

                def value(ref):
                    return energy[ref.typed_parameters[0][1]]

                answers.append(
                    compare(
                        item.ineq.comparison_type,
                        evaluate(item.ineq.lhs, value),
                        evaluate(item.ineq.rhs, value),
                    )
                )
        return answers

    conditions = AtStartConditions(lambda name: operator_details(domain, name), query)
    go = PlanAction(0, "go", (("r", "kenny"),))
    assert conditions.unmet(go) == ["(>=  (energy kenny) 5)"]
    energy["kenny"] = 7.0
    facts.add(("busy", ("kenny",)))
    assert conditions.unmet(go) == ["(not (busy kenny))"]
    facts.clear()
    assert conditions.unmet(go) == ["(docked kenny)"]
    assert conditions.unmet(PlanAction(1, "fly")) == ["operator 'fly' is unknown to the knowledge base"]
    assert len(asked) == 3  # one KB query per check, details fetched once
