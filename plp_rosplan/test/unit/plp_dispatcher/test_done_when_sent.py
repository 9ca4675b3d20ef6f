"""A topic command that answers nothing (glue ``done_when_sent``): done after its settle time, and
failed at once when nobody subscribed to the topic it was published on."""

from __future__ import annotations

from plp_rosplan.plans.plan_model import FAILURE_KINDS, UNCONFIRMED, FeedbackStatus

ENABLED, SUCCEEDED, FAILED = FeedbackStatus.ENABLED, FeedbackStatus.SUCCEEDED, FeedbackStatus.FAILED
# kinds/pass_door_glue.xml: the door command on /door/pass, done_when_sent with a 0.5 s settle time
OPEN = {("open", ("door1",)), ("idle_pass_door", ())}


def test_the_command_succeeds_after_the_settle_time_and_says_the_module_did_not_confirm(rig_factory):
    rig = rig_factory("pass_door", facts=OPEN)
    rig.dispatch(4, "pass_door", door="door1")
    assert [(topic, m.data) for topic, m in rig.module.published] == [("/door/pass", "door1")]
    rig.advance(0.4, ticks=4)
    assert rig.planner.statuses == [(4, ENABLED)]
    rig.advance(0.2)
    assert rig.planner.statuses == [(4, ENABLED), (4, SUCCEEDED)]
    information = rig.planner.last_information()
    assert information["reason"] == (
        "done when sent: the command was published 0.5 s ago and no failure condition held"
    )
    assert "did not confirm" in information[UNCONFIRMED]
    assert ("passed", ("door1",)) in rig.kb.facts  # at-end effects written
    assert any(
        line.startswith("warn: pass_door: action 4") and "unconfirmed" in line for line in rig.log.lines
    )
    assert not rig.runtime.has_run


def test_a_command_nobody_subscribed_to_fails_at_once_and_undoes_the_start_effects(rig_factory):
    rig = rig_factory("pass_door", facts=OPEN)
    rig.module.listeners["/door/pass"] = 0
    rig.dispatch(5, "pass_door", door="door1")
    assert rig.planner.statuses == [(5, ENABLED), (5, FAILED)]
    information = rig.planner.last_information()
    assert information["failure_mode"] == "no_subscriber"
    assert information["reason"].startswith("sent on /door/pass, but no subscriber was listening")
    assert "no_subscriber" in FAILURE_KINDS
    assert ("idle_pass_door", ()) in rig.kb.facts and ("passed", ("door1",)) not in rig.kb.facts
    assert not rig.runtime.has_run


def test_a_module_that_shows_its_success_needs_no_subscriber_count(rig_factory):
    rig = rig_factory("walk_to", facts={("idle_walk_to", ())})
    rig.module.listeners["/walk/command"] = 0
    rig.dispatch(1, "walk_to", target="kitchen")
    assert rig.planner.statuses == [(1, ENABLED)]  # its own conditions decide; the log says it
    assert any("no subscriber was listening" in line for line in rig.log.lines)
