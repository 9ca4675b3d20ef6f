"""What the supervisor learns when the same action fails the same way attempt after attempt."""

import json

import pytest

from plp_rosplan.kb.items import REMOVE_KNOWLEDGE
from plp_rosplan.kb.kb_services import KnowledgeBaseError
from plp_rosplan.pddl.details import operator_details
from plp_rosplan.pddl.reader import read_domain_file
from plp_rosplan.planning.repeated_failures import ActionFailure, ModuleLocks, RepeatedFailures
from plp_rosplan.planning.supervisor import DispatchOutcome, StepFailed, Supervision
from plp_rosplan.plans.plan_model import PlanAction

DRIVE = PlanAction(0, "drive", (("r", "kenny"), ("from", "dock"), ("to", "shelf")), 1.0)
FLY = PlanAction(0, "fly", (("r", "kenny"), ("from", "dock"), ("to", "shelf")), 1.0)
GOTO = PlanAction(3, "goto_waypoint", (("v", "kenny"), ("from", "wp0"), ("to", "wp1")), 1.0)


class FakeKnowledgeBase:
    """The facts of the two-routes problem, and the domain's operators, as the KB services give them."""

    def __init__(self, domain_path, facts=("idle_drive kenny", "idle_fly kenny")):
        self.domain = read_domain_file(str(domain_path))
        self.facts = {tuple(text.split()) for text in facts}
        self.refuse = False

    def operator(self, name):
        return operator_details(self.domain, name)

    def labels(self, predicate):
        declared = {p.name: [q.name.lstrip("?") for q in p.params] for p in self.domain.predicates}
        return declared[predicate]

    def holds(self, item):
        return (item.attribute_name, *(value for _, value in item.values)) in self.facts

    def update(self, update_type, item):
        if self.refuse:
            raise KnowledgeBaseError("/rosplan_knowledge_base/update", "refused", refused=True)
        assert [key for key, _ in item.values] == self.labels(item.attribute_name)
        atom = (item.attribute_name, *(value for _, value in item.values))
        (self.facts.discard if update_type == REMOVE_KNOWLEDGE else self.facts.add)(atom)


class WorldPipeline:
    """Plans like a planner would on the two-routes domain: drive while (idle_drive kenny) holds,
    else fly while (idle_fly kenny) holds, else no plan; a dispatch runs the planned action."""

    def __init__(self, kb, outcomes):
        self.kb = kb
        self.outcomes = outcomes  # action name -> what its dispatch does
        self.planned = []

    def generate_problem(self):
        pass

    def plan(self):
        for action in (DRIVE, FLY):
            if ("idle_" + action.name, "kenny") in self.kb.facts:
                self.planned.append(action)
                return
        raise StepFailed("/rosplan_planner_interface/planning_server failed: no plan exists for this problem")

    def parse(self):
        pass

    def dispatch(self):
        return self.outcomes[self.planned[-1].name]

    def cancel_dispatch(self):
        pass


def blocked(action, mode="blocked", reason="the corridor is blocked"):
    failure = ActionFailure(action, mode, reason)
    return DispatchOutcome(False, False, f"action {action.action_id} {action} failed: {reason}", failure)


@pytest.fixture
def two_routes(pddl_dir):
    return pddl_dir / "two_routes" / "domain.pddl"


def supervise(kb, outcomes, limit=2, max_attempts=10):
    lines = []
    pipeline = WorldPipeline(kb, outcomes)
    rule = RepeatedFailures(ModuleLocks(kb), limit)
    result = Supervision(pipeline, max_attempts, lines.append, repeated_failures=rule).run()
    return result, lines, pipeline


def test_an_action_failing_the_same_way_twice_is_taken_out_of_service_and_the_next_plan_differs(two_routes):
    kb = FakeKnowledgeBase(two_routes)
    result, lines, pipeline = supervise(kb, {"drive": blocked(DRIVE), "fly": DispatchOutcome(True, True)})
    assert [str(action) for action in pipeline.planned] == ["(drive kenny dock shelf)"] * 2 + [
        "(fly kenny dock shelf)"
    ]
    assert result.goal_achieved and result.attempts == 3
    learned = (
        "(drive kenny dock shelf) failed 2 times in a row with 'blocked': taken out of service for this run: "
        "removed (idle_drive kenny)"
    )
    assert result.learned == [f"attempt 2: {learned}"]
    assert lines[2] == (
        "attempt 3/10: replanning because the previous attempt failed: dispatch failed: action 0 "
        f"(drive kenny dock shelf) failed: the corridor is blocked; learned: {learned}"
    )
    assert ("idle_drive", "kenny") in kb.facts, "the module is out of service for one run only"


def test_no_plan_without_the_failing_action_stops_the_run_early_with_the_reason(two_routes):
    kb = FakeKnowledgeBase(two_routes, facts=("idle_drive kenny",))
    result, lines, _ = supervise(kb, {"drive": blocked(DRIVE)})
    assert not result.goal_achieved and result.attempts == 3
    stop = (
        "(drive kenny dock shelf) failed 2 times in a row with 'blocked': no other plan reaches the goals "
        "without it (/rosplan_planner_interface/planning_server failed: no plan exists for this problem); "
        "stopping after attempt 3 of 10"
    )
    assert result.stopped_early == stop
    assert lines[-1] == stop
    assert result.describe() == f"goals not achieved: {stop}"
    assert json.loads(result.to_json())["stopped_early"] == stop
    assert ("idle_drive", "kenny") in kb.facts


def test_an_action_without_an_idle_lock_stops_the_run_because_the_next_plan_would_be_the_same(pddl_dir):
    kb = FakeKnowledgeBase(pddl_dir / "turtlebot" / "domain.pddl", facts=())
    outcome = blocked(GOTO, mode="", reason="simulated failure (success probability 0)")
    pipeline = WorldPipeline(kb, {})
    pipeline.plan = lambda: pipeline.planned.append(GOTO)
    pipeline.dispatch = lambda: outcome
    rule = RepeatedFailures(ModuleLocks(kb))
    result = Supervision(pipeline, 10, lambda line: None, repeated_failures=rule).run()
    assert result.attempts == 2
    assert result.stopped_early == (
        "(goto_waypoint kenny wp0 wp1) failed 2 times in a row with 'simulated failure (success "
        "probability 0)': operator goto_waypoint has no at-start condition (idle_goto_waypoint ...) whose "
        "removal would keep it out of the next plan, so the next plan would be the same; stopping after "
        "attempt 2 of 10"
    )


def test_a_single_failure_is_retried_as_before(two_routes):
    kb = FakeKnowledgeBase(two_routes)
    pipeline = WorldPipeline(kb, {})
    outcomes = iter([blocked(DRIVE, "cup_slipped", "gripper reports empty"), DispatchOutcome(True, True)])
    pipeline.dispatch = lambda: next(outcomes)
    rule = RepeatedFailures(ModuleLocks(kb))
    result = Supervision(pipeline, 10, lambda line: None, repeated_failures=rule).run()
    assert result.goal_achieved and result.attempts == 2 and result.learned == []
    assert [str(action) for action in pipeline.planned] == ["(drive kenny dock shelf)"] * 2
    assert kb.facts == {("idle_drive", "kenny"), ("idle_fly", "kenny")}


def test_failures_that_differ_in_mode_or_arguments_or_are_interrupted_are_not_the_same(two_routes):
    rule = RepeatedFailures(ModuleLocks(FakeKnowledgeBase(two_routes)), 2)
    other_place = PlanAction(7, "drive", (("r", "kenny"), ("from", "dock"), ("to", "hall")))
    assert rule.after_dispatch(ActionFailure(DRIVE, "blocked")).learned == ""
    assert rule.after_dispatch(ActionFailure(DRIVE, "stuck")).learned == ""
    assert rule.after_dispatch(ActionFailure(other_place, "stuck")).learned == ""
    assert rule.after_dispatch(None).learned == ""  # e.g. a replan request
    assert rule.after_dispatch(ActionFailure(other_place, "stuck")).learned == ""
    # the same action and mode with another id (a new plan) and other words is the same failure
    again = ActionFailure(PlanAction(9, "drive", other_place.parameters), "stuck", "stuck at 3.2 m")
    assert "taken out of service" in rule.after_dispatch(again).learned


def test_limit_zero_retries_every_failure(two_routes):
    kb = FakeKnowledgeBase(two_routes)
    result, _, pipeline = supervise(kb, {"drive": blocked(DRIVE)}, limit=0, max_attempts=4)
    assert result.attempts == 4 and result.stopped_early == "" and len(pipeline.planned) == 4


def test_a_knowledge_base_that_refuses_the_removal_stops_the_run_with_its_reason(two_routes):
    kb = FakeKnowledgeBase(two_routes)
    kb.refuse = True
    result, _, _ = supervise(kb, {"drive": blocked(DRIVE)})
    assert result.attempts == 2
    assert result.stopped_early.endswith(
        "the knowledge base cannot take it out of service: /rosplan_knowledge_base/update: refused; "
        "stopping after attempt 2 of 10"
    )


def test_a_negative_limit_is_refused():
    with pytest.raises(ValueError, match="use 0"):
        RepeatedFailures(None, -1)


def test_a_restarted_supervisor_gives_back_the_locks_the_one_that_died_had_taken(two_routes):
    kb = FakeKnowledgeBase(two_routes)
    died = RepeatedFailures(ModuleLocks(kb), 2)
    for _ in range(2):
        died.after_dispatch(ActionFailure(DRIVE, "blocked"))
    assert ("idle_drive", "kenny") not in kb.facts
    memory = (died.out_of_service, died.removed_locks)
    assert [lock.describe() for lock in memory[1]] == ["(idle_drive kenny)"]

    again = RepeatedFailures(ModuleLocks(kb), 2)
    again.recall(*memory)
    kb.facts.discard(("idle_fly", "kenny"))  # no plan without the module: the restarted one knows why
    assert (
        "(drive kenny dock shelf) failed 2 times in a row with 'blocked'"
        in again.after_planning_failure("no plan").stop
    )
    assert again.end_of_run() == []
    assert ("idle_drive", "kenny") in kb.facts
