"""PO mode: failures and observations that refute the plan's assumptions revise the KB and replan."""

from __future__ import annotations

from diagnostic_msgs.srv import AddDiagnosticsResponse
from std_msgs.msg import Bool

from plp_rosplan.compiler.assumption_file import Assumption, Strength
from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE
from plp_rosplan.plans.plan_model import FeedbackStatus, PlanAction
from plp_rosplan.plp.glue import MessagePart
from plp_rosplan.plp_dispatcher.assumption_revision import AssumptionBook
from plp_rosplan.runs.termination import ModuleEnd

STRONG, WEAK, WEAKNC = Strength.STRONG, Strength.WEAK, Strength.WEAKNC


def test_a_failure_revises_the_assumed_precondition_and_asks_for_a_replan(rig_factory):
    book = AssumptionBook(
        [Assumption("near", ("cup1",), True, STRONG), Assumption("near", ("cup2",), True, STRONG)]
    )
    rig = rig_factory(
        "grasp_cup", facts={("near", ("cup1",)), ("know_near", ("cup1",))}, po=True, assumptions=book
    )
    rig.dispatch(3, "grasp_cup", cup="cup1")
    rig.runtime.on_module_end(
        rig.channel("/toy/grasp"), ModuleEnd(True, "answered"), AddDiagnosticsResponse(False, "")
    )
    assert rig.planner.statuses[-1] == (3, FeedbackStatus.FAILED)
    assert rig.kb.updates[-3:] == [
        (REMOVE_KNOWLEDGE, "near", (("cup", "cup1"),)),
        (REMOVE_KNOWLEDGE, "know_near", (("cup", "cup1"),)),
        (ADD_KNOWLEDGE, "know_not_near", (("cup", "cup1"),)),
    ]
    [reason] = rig.planner.replans
    assert "grasp_cup cup1" in reason and "(near cup1) = true is revised to false" in reason
    assert len(book) == 1  # near(cup2) still stands


def test_each_assumption_is_revised_once(rig_factory):
    book = AssumptionBook([Assumption("near", ("cup1",), True, STRONG)])
    rig = rig_factory("grasp_cup", po=True, assumptions=book)
    for action_id in (1, 2):
        rig.dispatch(action_id, "grasp_cup", cup="cup1")
        rig.runtime.on_module_end(
            rig.channel("/toy/grasp"), ModuleEnd(True, "answered"), AddDiagnosticsResponse(False, "")
        )
    assert len(rig.planner.replans) == 1


def test_an_observation_contradicting_an_assumption_triggers_a_replan(rig_factory):
    book = AssumptionBook([Assumption("open", ("door1",), True, WEAKNC)])
    rig = rig_factory("check_door", facts={("open", ("door1",))}, po=True, assumptions=book)
    rig.dispatch(1, "check_door", door="door1")
    rig.runtime.on_message(rig.channel("/door/open"), MessagePart.MESSAGE, Bool(False))
    rig.advance(0.1)
    assert rig.planner.statuses[-1] == (1, FeedbackStatus.SUCCEEDED)  # the observation worked
    assert {("know_not_open", ("door1",))} <= rig.kb.facts
    assert ("open", ("door1",)) not in rig.kb.facts
    [reason] = rig.planner.replans
    assert reason.startswith("observed (open door1) = false; the WEAKNC assumption")


def check_door_against_a_plan(rig_factory, plan):
    book = AssumptionBook([Assumption("open", ("door1",), True, WEAKNC)])
    rig = rig_factory("check_door", facts={("open", ("door1",))}, po=True, assumptions=book)
    rig.runtime.on_plan(plan)
    rig.dispatch(1, "check_door", door="door1")
    rig.runtime.on_message(rig.channel("/door/open"), MessagePart.MESSAGE, Bool(False))
    rig.advance(0.1)
    return rig


def test_a_refuted_assumption_a_coming_action_needs_replans_before_it_fails(rig_factory):
    plan = [
        PlanAction(1, "check_door", (("door", "door1"),)),
        PlanAction(2, "pass_door", (("door", "door1"),)),
    ]
    rig = check_door_against_a_plan(rig_factory, plan)
    [reason] = rig.planner.replans
    assert reason.endswith("action 2 (pass_door door1) of the running plan relies on it")


def test_a_refuted_assumption_no_coming_action_needs_keeps_the_plan(rig_factory):
    plan = [
        PlanAction(1, "check_door", (("door", "door1"),)),
        PlanAction(2, "pass_door", (("door", "door2"),)),
    ]
    rig = check_door_against_a_plan(rig_factory, plan)
    assert rig.planner.replans == []
    assert any("the plan stays valid" in line for line in rig.log.lines)
    assert ("know_not_open", ("door1",)) in rig.kb.facts


def test_an_action_already_dispatched_is_not_endangered(rig_factory):
    pass_first = [
        PlanAction(1, "pass_door", (("door", "door1"),)),
        PlanAction(2, "check_door", (("door", "door1"),)),
    ]
    book = AssumptionBook([Assumption("open", ("door1",), True, WEAKNC)])
    rig = rig_factory("check_door", po=True, assumptions=book)
    rig.runtime.on_plan(pass_first)
    rig.runtime.on_dispatch(pass_first[0])  # another interface's action: only recorded
    rig.dispatch(2, "check_door", door="door1")
    rig.runtime.on_message(rig.channel("/door/open"), MessagePart.MESSAGE, Bool(False))
    rig.advance(0.1)
    assert rig.planner.replans == []


def test_an_observation_confirming_an_assumption_changes_nothing_else(rig_factory):
    book = AssumptionBook([Assumption("open", ("door1",), True, WEAK)])
    rig = rig_factory("check_door", po=True, assumptions=book)
    rig.dispatch(1, "check_door", door="door1")
    rig.runtime.on_message(rig.channel("/door/open"), MessagePart.MESSAGE, Bool(True))
    rig.advance(0.1)
    assert rig.planner.replans == []
    assert {("open", ("door1",)), ("know_open", ("door1",))} <= rig.kb.facts
    assert len(book) == 0


def test_the_strong_assumption_is_blamed_before_a_weak_one():
    from plp_rosplan.pddl.details import FormulaRef, OperatorDetails

    details = OperatorDetails(
        FormulaRef("pass", (("d", "door"), ("c", "cup"))),
        at_start_simple_condition=(FormulaRef("open", (("d", "door"),)), FormulaRef("near", (("c", "cup"),))),
    )
    book = AssumptionBook(
        [Assumption("open", ("door1",), True, WEAK), Assumption("near", ("cup1",), True, STRONG)]
    )
    revision = book.refuted_by_failure(details, {"d": "door1", "c": "cup1"})
    assert revision.assumption.predicate == "near"
