"""The dispatcher runtime, one PLP kind at a time, through fake ports (no ROS master)."""

from __future__ import annotations

from pathlib import Path

from diagnostic_msgs.srv import AddDiagnosticsResponse
from geometry_msgs.msg import Point, Pose, PoseStamped
from move_base_msgs.msg import MoveBaseResult
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, Float64
from std_srvs.srv import SetBoolResponse, TriggerResponse

from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE
from plp_rosplan.plans.plan_model import FeedbackStatus, PlanAction
from plp_rosplan.plp.glue import MessagePart
from plp_rosplan.runs.termination import ModuleEnd, TimeoutPolicy

ENABLED, SUCCEEDED, FAILED = FeedbackStatus.ENABLED, FeedbackStatus.SUCCEEDED, FeedbackStatus.FAILED


def pose_stamped(x: float) -> PoseStamped:
    message = PoseStamped()
    message.pose.position = Point(x, 2.0, 0.0)
    return message


def odometry(x: float) -> Odometry:
    message = Odometry()
    message.pose.pose.position.x = x
    return message


# ---------------------------------------------------------------- observe a parameter


def test_observe_triggers_with_the_object_name_and_succeeds_on_the_observed_value(rig_factory):
    rig = rig_factory("locate_cup")
    rig.dispatch(7, "locate_cup", cup="cup1")
    assert rig.planner.statuses == [(7, ENABLED)]
    [(topic, command)] = rig.module.published
    assert (topic, command.data) == ("/toy/locate/command", "cup1")
    rig.advance(0.1)
    assert rig.planner.statuses == [(7, ENABLED)]  # nothing observed yet
    rig.runtime.on_message(rig.channel("/toy/locate/pose"), MessagePart.MESSAGE, pose_stamped(3.0))
    rig.advance(0.1)
    assert rig.planner.statuses == [(7, ENABLED), (7, SUCCEEDED)]
    assert rig.planner.last_information()["reason"] == "cup_pose(cup) was observed"
    assert (ADD_KNOWLEDGE, "kv_cup_pose", (("cup", "cup1"),)) in rig.kb.updates
    stored = rig.store.items["output_cup_pose(cup1)"]
    assert stored.position.x == 3.0 and rig.store.items["cup1"] is stored


def test_a_value_received_before_the_trigger_does_not_end_the_run(rig_factory):
    rig = rig_factory("locate_cup")
    rig.runtime.on_message(rig.channel("/toy/locate/pose"), MessagePart.MESSAGE, pose_stamped(1.0))
    rig.dispatch(1, "locate_cup", cup="cup1")
    rig.advance(0.2)
    assert rig.planner.statuses == [(1, ENABLED)]


def test_an_answer_before_the_observation_waits_for_the_observed_value(rig_factory):
    # A sensor that answers its request first and publishes what it saw a moment later.
    rig = rig_factory("locate_cup")
    rig.dispatch(4, "locate_cup", cup="cup1")
    rig.runtime.on_module_end(rig.channel("/toy/locate/command"), ModuleEnd(True, "answered"))
    rig.advance(0.1)
    assert rig.planner.statuses == [(4, ENABLED)]
    rig.runtime.on_message(rig.channel("/toy/locate/pose"), MessagePart.MESSAGE, pose_stamped(2.0))
    rig.advance(0.1)
    assert rig.planner.statuses == [(4, ENABLED), (4, SUCCEEDED)]


def test_an_answer_without_an_observation_times_out_saying_so(rig_factory):
    rig = rig_factory("locate_cup")
    rig.dispatch(4, "locate_cup", cup="cup1")
    rig.runtime.on_module_end(rig.channel("/toy/locate/command"), ModuleEnd(True, "answered"))
    rig.advance(1.1, ticks=11)
    assert rig.planner.statuses == [(4, ENABLED), (4, FAILED)]
    information = rig.planner.last_information()
    assert information["failure_mode"] == "timeout"
    assert "(answered, but cup_pose(cup) was not observed)" in information["reason"]


def test_a_module_that_never_answers_times_out_at_the_runtime_quantile(rig_factory):
    # uniform(0.1, 0.6): the 0.99 quantile is 0.595 s, raised to the 1 s floor.
    rig = rig_factory("locate_cup")
    rig.dispatch(3, "locate_cup", cup="cup1")
    rig.advance(0.9, ticks=9)
    assert rig.planner.statuses == [(3, ENABLED)]
    rig.advance(0.2, ticks=2)
    assert rig.planner.statuses == [(3, ENABLED), (3, FAILED)]
    information = rig.planner.last_information()
    assert information["failure_mode"] == "timeout"
    assert "0.99 quantile of runtime_given_success" in information["reason"]
    assert "1 s floor" in information["reason"]
    assert "kv_cup_pose" not in {name for _, name, _ in rig.kb.updates}


def test_a_dispatcher_has_a_run_from_its_dispatch_to_its_verdict(rig_factory):
    # The node's timer queues ticks only for dispatchers with a run; this is what it asks.
    rig = rig_factory("locate_cup")
    assert not rig.runtime.has_run
    rig.dispatch(3, "locate_cup", cup="cup1")
    assert rig.runtime.has_run
    rig.advance(1.1, ticks=11)
    assert rig.planner.statuses[-1] == (3, FAILED)
    assert not rig.runtime.has_run


def test_the_timeout_is_the_longer_of_the_success_and_failure_quantiles(rig_factory):
    # success normal(5, 1): 7.33 s at 0.99; failure uniform(0, 12): 11.88 s.
    rig = rig_factory("walk_to", facts={("idle_walk_to", ())})
    rig.dispatch(1, "walk_to", target="kitchen")
    rig.advance(11.8, ticks=4)
    assert rig.planner.statuses == [(1, ENABLED)]
    rig.advance(0.2)
    assert rig.planner.statuses[-1] == (1, FAILED)
    reason = rig.planner.last_information()["reason"]
    assert "0.99 quantile of runtime_given_failure (uniform(0, 12)) is 11.9 s" in reason


def test_the_timeout_quantile_and_default_are_options(rig_factory):
    rig = rig_factory("spot_person", timeouts=TimeoutPolicy(default=5.0))
    rig.dispatch(1, "spot_person", room="kitchen")
    rig.advance(4.9, ticks=2)
    assert rig.planner.statuses == [(1, ENABLED)]
    rig.advance(0.2)
    assert rig.planner.statuses[-1] == (1, FAILED)
    assert "default timeout of 5 s" in rig.planner.last_information()["reason"]


def test_the_timeout_margin_is_added_to_the_quantile(rig_factory):
    # uniform(0.1, 0.6): 0.595 s at 0.99, plus a 2 s margin for ROS latency.
    rig = rig_factory("locate_cup", timeouts=TimeoutPolicy(margin=2.0))
    rig.dispatch(3, "locate_cup", cup="cup1")
    rig.advance(2.5, ticks=25)
    assert rig.planner.statuses == [(3, ENABLED)]
    rig.advance(0.2, ticks=2)
    assert rig.planner.statuses == [(3, ENABLED), (3, FAILED)]
    assert "plus the 2 s margin" in rig.planner.last_information()["reason"]


# ---------------------------------------------------------------- output -> store -> next module


def test_an_output_stored_by_one_module_fills_the_next_modules_goal(rig_factory):
    locate = rig_factory("locate_cup")
    locate.dispatch(1, "locate_cup", cup="cup1")
    locate.runtime.on_message(locate.channel("/toy/locate/pose"), MessagePart.MESSAGE, pose_stamped(4.5))
    locate.advance(0.1)
    goto = rig_factory("goto_cup", store=locate.store, kb=locate.kb)
    goto.dispatch(2, "goto_cup", cup="cup1")
    assert goto.planner.statuses == [(2, ENABLED)]
    [(server, goal)] = goto.module.goals
    assert server == "/toy/move_base"
    assert goal.target_pose.pose.position.x == 4.5
    assert goal.target_pose.header.frame_id == "cup1"
    goto.clock.t += 0.3
    goto.runtime.on_module_end(
        goto.channel("/toy/move_base"), ModuleEnd(True, "goal succeeded"), MoveBaseResult()
    )
    assert goto.planner.statuses == [(2, ENABLED), (2, SUCCEEDED)]
    # near(cup1) is goto_cup's own effect: only the module's report could decide the goal.
    assert "goal succeeded" in goto.planner.last_information()["reason"]
    assert ("near", ("cup1",)) in goto.kb.facts


def test_a_parameter_with_no_value_anywhere_fails_the_dispatch_naming_it(rig_factory):
    rig = rig_factory("goto_cup")
    rig.dispatch(5, "goto_cup", cup="cup9")
    assert rig.planner.statuses == [(5, FAILED)]
    reason = rig.planner.last_information()["reason"]
    assert "cup_pose(cup)" in reason and "'output_cup_pose(cup9)'" in reason
    assert rig.module.goals == []


def test_a_dispatch_lacking_an_operator_parameter_fails_at_once(rig_factory):
    rig = rig_factory("locate_cup")
    rig.dispatch(5, "locate_cup")
    assert rig.planner.statuses == [(5, FAILED)]
    assert "lacks parameter(s) cup" in rig.planner.last_information()["reason"]


def test_other_actions_are_ignored(rig_factory):
    rig = rig_factory("locate_cup")
    rig.dispatch(5, "goto_cup", cup="cup1")
    assert rig.planner.feedback_sent == [] and rig.module.published == []


# ---------------------------------------------------------------- achieve through a service


def grasp_answer(rig, success: bool) -> None:
    rig.runtime.on_module_end(
        rig.channel("/toy/grasp"),
        ModuleEnd(True, "service /toy/grasp answered"),
        AddDiagnosticsResponse(success, ""),
    )


def test_a_service_module_succeeds_on_its_success_termination_condition(rig_factory):
    rig = rig_factory("grasp_cup", facts={("near", ("cup1",))})
    rig.dispatch(4, "grasp_cup", cup="cup1")
    [(service, request)] = rig.module.calls
    assert (service, request.load_namespace) == ("/toy/grasp", "cup1")
    grasp_answer(rig, True)
    assert rig.planner.statuses == [(4, ENABLED), (4, SUCCEEDED)]
    assert "gripper_closed_on_cup" in rig.planner.last_information()["reason"]
    assert ("holding", ("cup1",)) in rig.kb.facts
    assert rig.store.items["output_grasped"] is True


def test_a_failure_mode_is_named_in_the_feedback(rig_factory):
    rig = rig_factory("grasp_cup")
    rig.dispatch(4, "grasp_cup", cup="cup1")
    grasp_answer(rig, False)
    assert rig.planner.statuses == [(4, ENABLED), (4, FAILED)]
    assert rig.planner.last_information()["failure_mode"] == "cup_slipped"
    assert ("holding", ("cup1",)) not in rig.kb.facts
    assert "output_grasped" not in rig.store.items


def test_a_failed_service_call_fails_the_action(rig_factory):
    rig = rig_factory("grasp_cup")
    rig.dispatch(4, "grasp_cup", cup="cup1")
    rig.runtime.on_module_end(
        rig.channel("/toy/grasp"), ModuleEnd(False, "service /toy/grasp failed: not available")
    )
    assert rig.planner.statuses[-1] == (4, FAILED)
    assert rig.planner.last_information() == {
        "reason": "service /toy/grasp failed: not available",
        "failure_mode": "module",
    }


def test_an_aborted_action_goal_fails_the_action(
    rig_factory,
):
    store = {"output_cup_pose(cup1)": Pose()}
    rig = rig_factory("goto_cup")
    rig.store.items.update(store)
    rig.dispatch(2, "goto_cup", cup="cup1")
    rig.runtime.on_module_end(
        rig.channel("/toy/move_base"), ModuleEnd(False, "action /toy/move_base ended ABORTED: no path")
    )
    assert rig.planner.statuses == [(2, ENABLED), (2, FAILED)]
    assert "ABORTED: no path" in rig.planner.last_information()["reason"]


def push_answered(rig) -> None:
    rig.runtime.on_module_end(
        rig.channel("/arm/push"),
        ModuleEnd(True, "service /arm/push answered"),
        TriggerResponse(True, "pushed"),
    )


def test_an_answer_before_the_effect_shows_waits_for_the_success_termination_condition(rig_factory):
    # The goal door_open(door) is push_button's own effect, so only the door's angle can decide.
    rig = rig_factory("push_button", folder="answer_first")
    door = rig.channel("/door/angle")
    rig.runtime.on_message(door, MessagePart.MESSAGE, Float64(0.0))
    rig.dispatch(3, "push_button", door="door1")
    push_answered(rig)
    rig.advance(0.1)
    assert rig.planner.statuses == [(3, ENABLED)]
    rig.runtime.on_message(door, MessagePart.MESSAGE, Float64(1.5))
    rig.advance(0.1)
    assert rig.planner.statuses == [(3, ENABLED), (3, SUCCEEDED)]
    assert "door_swung_open" in rig.planner.last_information()["reason"]


def test_an_answer_whose_effect_never_shows_ends_at_the_timeout_saying_so(rig_factory):
    rig = rig_factory("push_button", folder="answer_first")
    rig.runtime.on_message(rig.channel("/door/angle"), MessagePart.MESSAGE, Float64(0.0))
    rig.dispatch(3, "push_button", door="door1")
    push_answered(rig)
    rig.advance(4.0, ticks=40)
    assert rig.planner.statuses == [(3, ENABLED), (3, FAILED)]
    information = rig.planner.last_information()
    assert information["failure_mode"] == "timeout"
    assert "service /arm/push answered, but" in information["reason"]
    assert ("door_open", ("door1",)) not in rig.kb.facts


# ---------------------------------------------------------------- one at a time, cancel


def test_a_second_dispatch_while_busy_fails_with_a_clear_reason(rig_factory):
    rig = rig_factory("locate_cup")
    rig.dispatch(1, "locate_cup", cup="cup1")
    rig.dispatch(2, "locate_cup", cup="cup2")
    assert rig.planner.statuses == [(1, ENABLED), (2, FAILED)]
    assert rig.planner.last_information()["failure_mode"] == "busy"
    assert "busy with action 1 (locate_cup cup1)" in rig.planner.last_information()["reason"]
    assert len(rig.module.published) == 1


def test_cancel_stops_the_module_undoes_start_effects_and_sends_no_feedback(rig_factory):
    rig = rig_factory("walk_to", facts={("idle_walk_to", ())})
    action = rig.dispatch(6, "walk_to", target="kitchen")
    assert ("idle_walk_to", ()) not in rig.kb.facts  # at-start effect applied
    rig.runtime.on_dispatch(action.as_cancel())
    assert rig.planner.statuses == [(6, ENABLED)]
    assert [m.data for _, m in rig.module.published] == ["kitchen", "stop"]
    assert ("idle_walk_to", ()) in rig.kb.facts
    assert rig.runtime.running is None
    rig.dispatch(7, "walk_to", target="hall")  # free again
    assert rig.planner.statuses[-1] == (7, ENABLED)


def grasp_answered_late(rig, ticket: int, success: bool) -> None:
    rig.runtime.on_module_end(
        rig.channel("/toy/grasp"),
        ModuleEnd(True, "service /toy/grasp answered"),
        AddDiagnosticsResponse(success, ""),
        ticket,
    )


def test_a_module_that_completes_after_its_cancel_has_its_effects_written(rig_factory):
    # A service call cannot be stopped: the grasp goes on after the plan dropped it, and the KB must
    # know that the cup is held, or the next plan starts from a world that is not there.
    rig = rig_factory("grasp_cup", facts={("near", ("cup1",))})
    action = rig.dispatch(4, "grasp_cup", cup="cup1")
    rig.runtime.on_dispatch(action.as_cancel())
    assert ("holding", ("cup1",)) not in rig.kb.facts
    [ticket] = rig.module.tickets
    grasp_answered_late(rig, ticket, success=True)
    assert ("holding", ("cup1",)) in rig.kb.facts
    assert rig.planner.statuses == [(4, ENABLED)]  # the cancel had ended the action: no feedback
    assert any("completed it after all" in line for line in rig.log.lines)


DEMO_PLPS = Path(__file__).resolve().parents[3] / "plps"


def button_seen_late(rig, ticket: int, x: float | None) -> None:
    """The demo's button detector: the pose it saw (if any) is published, then the call answers."""
    if x is not None:
        rig.runtime.on_message(
            rig.channel("/button_detector/button_pose"), MessagePart.MESSAGE, pose_stamped(x)
        )
    rig.runtime.on_module_end(
        rig.channel("/button_detector/detect"),
        ModuleEnd(True, "service /button_detector/detect answered"),
        TriggerResponse(True, "button seen"),
        ticket,
    )


def test_an_observation_completed_after_its_cancel_stores_what_it_saw(rig_factory):
    # The next plan presses the button at kv_button_pose's promise: the pose must be in the store,
    # or the press fails for want of it, again and again.
    rig = rig_factory("observe_button", folder=str(DEMO_PLPS))
    action = rig.dispatch(2, "observe_button", button="office_door_button", room="kitchen")
    rig.runtime.on_dispatch(action.as_cancel())
    [ticket] = rig.module.tickets
    button_seen_late(rig, ticket, 1.25)
    assert ("kv_button_pose", ("office_door_button",)) in rig.kb.facts
    assert rig.store.items["output_button_pose(office_door_button)"].pose.position.x == 1.25
    assert rig.planner.statuses == [(2, ENABLED)]
    assert any("storing its outputs and writing its at-end effects" in line for line in rig.log.lines)


def test_a_late_observation_during_another_run_promises_nothing_it_cannot_tell_apart(rig_factory):
    # The pose topic says nothing of which request it answers: once another run has begun, a pose
    # is that run's, so the ended run gets neither a store entry nor a kv_ fact from it.
    rig = rig_factory("observe_button", folder=str(DEMO_PLPS))
    first = rig.dispatch(2, "observe_button", button="office_door_button", room="kitchen")
    rig.runtime.on_dispatch(first.as_cancel())
    rig.dispatch(3, "observe_button", button="lab_door_button", room="lab")
    button_seen_late(rig, rig.module.tickets[0], 2.0)
    assert ("kv_button_pose", ("office_door_button",)) not in rig.kb.facts
    assert "output_button_pose(office_door_button)" not in rig.store.items
    rig.advance(0.1)
    assert rig.planner.statuses == [(2, ENABLED), (3, ENABLED), (3, SUCCEEDED)]
    assert rig.store.items["output_button_pose(lab_door_button)"].pose.position.x == 2.0
    assert "output_button_pose(office_door_button)" not in rig.store.items


def test_a_known_value_with_nothing_stored_is_forgotten_so_that_it_is_observed_again(rig_factory):
    # kv_button_pose promised the plan a stored pose; without one the press cannot run, and
    # pressing again would fail the same way: the next plan must observe the button first.
    known = ("kv_button_pose", ("office_door_button",))
    rig = rig_factory("press_button", folder=str(DEMO_PLPS), facts={known, ("hand_empty", ())})
    rig.dispatch(4, "press_button", button="office_door_button", door="office_door", room="kitchen")
    assert rig.planner.statuses == [(4, FAILED)]
    assert rig.planner.last_information()["failure_mode"] == "parameters"
    assert "output_button_pose(office_door_button)" in rig.planner.last_information()["reason"]
    assert known not in rig.kb.facts and ("hand_empty", ()) in rig.kb.facts
    assert any(
        "holds (kv_button_pose office_door_button), but the message store has no value" in line
        for line in rig.log.lines
    )
    assert rig.module.tickets == []  # the arm was not called


def test_a_module_that_fails_after_its_cancel_changes_nothing(rig_factory):
    rig = rig_factory("grasp_cup", facts={("near", ("cup1",))})
    action = rig.dispatch(4, "grasp_cup", cup="cup1")
    rig.runtime.on_dispatch(action.as_cancel())
    facts = set(rig.kb.facts)
    grasp_answered_late(rig, rig.module.tickets[0], success=False)
    assert rig.kb.facts == facts
    assert rig.planner.statuses == [(4, ENABLED)]


def test_a_late_answer_does_not_end_the_run_going_on(rig_factory):
    rig = rig_factory("grasp_cup", facts={("near", ("cup1",))})
    rig.runtime.on_dispatch(rig.dispatch(4, "grasp_cup", cup="cup1").as_cancel())
    rig.dispatch(5, "grasp_cup", cup="cup1")
    first, second = rig.module.tickets
    grasp_answered_late(rig, first, success=True)
    rig.advance(0.1)
    assert rig.planner.statuses == [(4, ENABLED), (5, ENABLED)]
    grasp_answered_late(rig, second, success=False)
    assert rig.planner.statuses[-1] == (5, FAILED)
    assert rig.planner.last_information()["failure_mode"] == "cup_slipped"


def test_cancel_of_another_action_id_is_ignored(rig_factory):
    rig = rig_factory("walk_to")
    rig.dispatch(6, "walk_to", target="kitchen")
    rig.runtime.on_dispatch(PlanAction(9, "cancel_action", (("target", "kitchen"),)))
    assert rig.runtime.running is not None


def test_cancel_of_an_action_goal_cancels_it(rig_factory):
    rig = rig_factory("goto_cup")
    rig.store.items["output_cup_pose(cup1)"] = Pose()
    action = rig.dispatch(2, "goto_cup", cup="cup1")
    rig.runtime.on_dispatch(action.as_cancel())
    assert rig.module.cancelled == ["/toy/move_base"]


# ---------------------------------------------------------------- progress, variables, failure modes


def test_variables_from_bindings_end_the_run_on_the_success_condition(rig_factory):
    rig = rig_factory("walk_to", facts={("idle_walk_to", ())})
    rig.dispatch(1, "walk_to", target="kitchen")
    odom = rig.channel("/walk/odometry")
    for x in (2.0, 1.5, 0.9, 0.04):
        rig.runtime.on_message(odom, MessagePart.MESSAGE, odometry(x))
        rig.advance(0.5)
    assert rig.planner.statuses == [(1, ENABLED), (1, SUCCEEDED)]
    assert "arrived" in rig.planner.last_information()["reason"]
    assert {("at", ("kitchen",)), ("idle_walk_to", ())} <= rig.kb.facts


def test_a_progress_measure_that_stops_holding_fails_the_run(rig_factory):
    rig = rig_factory("walk_to", facts={("idle_walk_to", ())})
    rig.dispatch(1, "walk_to", target="kitchen")
    odom = rig.channel("/walk/odometry")
    rig.runtime.on_message(odom, MessagePart.MESSAGE, odometry(3.0))
    rig.advance(1.0)  # first check: the start values were not known, undecided
    rig.runtime.on_message(odom, MessagePart.MESSAGE, odometry(2.5))
    rig.advance(1.0)  # 0.5 m closer in a second: progress
    assert rig.planner.statuses == [(1, ENABLED)]
    rig.runtime.on_message(odom, MessagePart.MESSAGE, odometry(2.45))
    rig.advance(1.0)  # 5 cm in a second: too slow
    assert rig.planner.statuses == [(1, ENABLED), (1, FAILED)]
    information = rig.planner.last_information()
    assert information["failure_mode"] == "progress_measure"
    assert "getting_closer" in information["reason"]
    assert [m.data for _, m in rig.module.published] == ["kitchen", "stop"]
    assert ("idle_walk_to", ()) in rig.kb.facts  # at-start effect undone


def test_time_spent_working_out_the_budgets_is_not_counted_against_the_module(rig_factory, monkeypatch):
    # The first quantile a dispatcher computes loads scipy, which may take a second or more: the
    # progress periods and the timeout start when the module is triggered, after that.
    from plp_rosplan.runs import termination

    rig = rig_factory("walk_to", facts={("idle_walk_to", ())})
    computed = termination.timeout

    def slow_timeout(*arguments):
        rig.clock.t += 1.5
        return computed(*arguments)

    monkeypatch.setattr(termination, "timeout", slow_timeout)
    rig.runtime.on_message(rig.channel("/walk/odometry"), MessagePart.MESSAGE, odometry(3.0))
    rig.dispatch(1, "walk_to", target="kitchen")
    rig.advance(0.1)  # the module was triggered 0.1 s ago: no progress period has passed
    assert rig.planner.statuses == [(1, ENABLED)]
    rig.advance(1.0)  # a whole period without getting closer
    assert rig.planner.statuses == [(1, ENABLED), (1, FAILED)]
    assert rig.planner.last_information()["failure_mode"] == "progress_measure"


def test_a_failure_mode_from_a_sensor_topic(rig_factory):
    rig = rig_factory("walk_to", facts={("idle_walk_to", ())})
    rig.dispatch(1, "walk_to", target="kitchen")
    rig.runtime.on_message(rig.channel("/walk/obstacle"), MessagePart.MESSAGE, Bool(True))
    rig.advance(0.1)
    assert rig.planner.statuses[-1] == (1, FAILED)
    assert rig.planner.last_information()["failure_mode"] == "blocked"


def test_a_predicate_goal_is_decided_by_the_kb_when_not_an_own_effect(rig_factory):
    # spot_person's goal person_in(room) is not one of its effects: a sensor writes it to the KB.
    rig = rig_factory("spot_person")
    rig.dispatch(1, "spot_person", room="kitchen")
    rig.advance(0.1)
    assert rig.planner.statuses == [(1, ENABLED)]
    rig.kb.facts.add(("person_in", ("kitchen",)))
    rig.advance(0.1)
    assert rig.planner.statuses == [(1, ENABLED), (1, SUCCEEDED)]


def test_a_kb_that_cannot_be_asked_leaves_predicates_undecided(rig_factory):
    rig = rig_factory("spot_person")
    rig.kb.down = True
    rig.kb.facts.add(("person_in", ("kitchen",)))
    rig.dispatch(1, "spot_person", room="kitchen")
    rig.advance(0.1)
    assert rig.planner.statuses == [(1, ENABLED)]


# ---------------------------------------------------------------- detect, maintain, repeat


def test_detect_waits_for_a_true_result(rig_factory):
    rig = rig_factory("spot_person")
    rig.dispatch(1, "spot_person", room="kitchen")
    seen = rig.channel("/spot/seen")
    rig.runtime.on_message(seen, MessagePart.MESSAGE, Bool(False))
    rig.advance(0.1)
    assert rig.planner.statuses == [(1, ENABLED)]
    rig.runtime.on_message(seen, MessagePart.MESSAGE, Bool(True))
    rig.advance(0.1)
    assert rig.planner.statuses == [(1, ENABLED), (1, SUCCEEDED)]
    assert (ADD_KNOWLEDGE, "person_in", (("room", "kitchen"),)) in rig.kb.updates
    assert ("kv_seen", ()) in rig.kb.facts


def test_maintain_succeeds_at_its_time_exception_and_stops_the_module(rig_factory):
    rig = rig_factory("hold_position")
    rig.dispatch(1, "hold_position")
    [(service, request)] = rig.module.calls
    assert (service, request.data) == ("/hold/start", True)
    rig.runtime.on_module_end(
        rig.channel("/hold/start"), ModuleEnd(True, "started"), SetBoolResponse(True, "")
    )
    assert rig.planner.statuses == [(1, ENABLED)]  # the service answering does not end maintenance
    drift = rig.channel("/hold/drift")
    rig.runtime.on_message(drift, MessagePart.MESSAGE, Float64(0.1))
    rig.advance(1.0)
    assert rig.planner.statuses == [(1, ENABLED)]
    rig.advance(1.1)
    assert rig.planner.statuses == [(1, ENABLED), (1, SUCCEEDED)]
    assert "time exception of 2 s" in rig.planner.last_information()["reason"]
    assert [r.data for _, r in rig.module.calls] == [True, False]


def test_maintain_fails_when_the_maintained_condition_stops_holding(rig_factory):
    rig = rig_factory("hold_position")
    rig.dispatch(1, "hold_position")
    rig.runtime.on_module_end(
        rig.channel("/hold/start"), ModuleEnd(True, "started"), SetBoolResponse(True, "")
    )
    drift = rig.channel("/hold/drift")
    rig.runtime.on_message(drift, MessagePart.MESSAGE, Float64(0.1))
    rig.advance(0.5)
    rig.runtime.on_message(drift, MessagePart.MESSAGE, Float64(0.9))
    rig.advance(0.5)
    assert rig.planner.statuses == [(1, ENABLED), (1, FAILED)]
    assert rig.planner.last_information()["failure_mode"] == "maintained_condition"
    assert [r.data for _, r in rig.module.calls] == [True, False]


def test_repeat_succeeds_once_then_keeps_triggering_and_storing_until_cancelled(rig_factory):
    rig = rig_factory("track_cup")
    action = rig.dispatch(1, "track_cup", cup="cup1")
    pose = rig.channel("/track/pose")
    first = Pose()
    first.position.x = 1.0
    rig.runtime.on_message(pose, MessagePart.MESSAGE, first)
    rig.advance(0.1)
    assert rig.planner.statuses == [(1, ENABLED), (1, SUCCEEDED)]
    assert rig.store.items["output_cup_pose(cup1)"].position.x == 1.0
    rig.advance(0.5)
    assert len(rig.module.published) == 2  # triggered again after the period
    second = Pose()
    second.position.x = 2.0
    rig.runtime.on_message(pose, MessagePart.MESSAGE, second)
    rig.advance(0.1)
    assert rig.store.items["output_cup_pose(cup1)"].position.x == 2.0
    rig.runtime.on_dispatch(action.as_cancel())
    rig.advance(1.0, ticks=4)
    assert len(rig.module.published) == 2
    assert rig.planner.statuses == [(1, ENABLED), (1, SUCCEEDED)]  # no feedback after success


def test_a_new_dispatch_replaces_a_repeating_run(rig_factory):
    rig = rig_factory("track_cup")
    rig.dispatch(1, "track_cup", cup="cup1")
    rig.runtime.on_message(rig.channel("/track/pose"), MessagePart.MESSAGE, Pose())
    rig.advance(0.1)
    rig.dispatch(2, "track_cup", cup="cup2")
    assert rig.planner.statuses[-1] == (2, ENABLED)
    assert rig.module.published[-1][1].data == "cup2"


# ---------------------------------------------------------------- observe a condition, PO mode


def test_an_observed_condition_is_written_with_its_value(rig_factory):
    rig = rig_factory("check_door", facts={("open", ("door1",))})
    rig.dispatch(1, "check_door", door="door1")
    rig.runtime.on_message(rig.channel("/door/open"), MessagePart.MESSAGE, Bool(False))
    rig.advance(0.1)
    assert rig.planner.statuses == [(1, ENABLED), (1, SUCCEEDED)]
    assert (REMOVE_KNOWLEDGE, "open", (("door", "door1"),)) in rig.kb.updates
    assert ("open", ("door1",)) not in rig.kb.facts
    assert rig.planner.replans == []  # NFO: no assumptions to revise


def test_a_late_answer_to_an_earlier_run_is_ignored(rig_factory):
    rig = rig_factory("grasp_cup")
    rig.dispatch(1, "grasp_cup", cup="cup1")
    rig.advance(1.5, ticks=3)  # uniform(0.1, 1): times out after 1 s
    assert rig.planner.statuses[-1] == (1, FAILED)
    rig.dispatch(2, "grasp_cup", cup="cup1")
    first, second = rig.module.tickets
    rig.runtime.on_module_end(
        rig.channel("/toy/grasp"), ModuleEnd(True, "late"), AddDiagnosticsResponse(True, ""), first
    )
    assert rig.planner.statuses[-1] == (2, ENABLED)
    rig.runtime.on_module_end(
        rig.channel("/toy/grasp"), ModuleEnd(True, "answered"), AddDiagnosticsResponse(True, ""), second
    )
    assert rig.planner.statuses[-1] == (2, SUCCEEDED)


def test_an_unavailable_trigger_type_fails_the_action_naming_the_glue_line(rig_factory):
    rig = rig_factory("observe_gateway", folder="reference")
    rig.dispatch(1, "observe_gateway", areaa="a", areab="b", gateway="door1")
    assert rig.planner.statuses == [(1, FAILED)]
    reason = rig.planner.last_information()["reason"]
    assert "observe_gateway_glue.xml:24: ROS_topic /observe_gateway_cmd" in reason
    assert "service_robot_msgs" in reason
    assert rig.module.published == []


def test_an_unavailable_sensor_type_only_leaves_its_values_unknown(rig_factory):
    # walk_through_gateway's arm_controller (dynamixel_msgs) cannot be read; its other topics can.
    rig = rig_factory("walk_through_gateway", folder="reference")
    readable = {c.name for c in rig.runtime.driver.types}
    assert "/komodo_1/scan" in readable and "/komodo_1/motor_states/arm_port" not in readable


# ---------------------------------------------------------------- goal fields from data


class PlaceData:
    """The message store, a KB function and ROS parameters, as the dispatcher's ROS edge answers them."""

    def __init__(self, store):
        self.store = store
        self.functions = {("y_of", "wp2"): -1.5}
        self.parameters = {"/waypoints/wp2/w": 1.0}

    def stored(self, name):
        return self.store.get(name, None)

    def ros_parameter(self, name):
        return self.parameters.get(name)

    def kb_function(self, function, args):
        return self.functions.get((function, *args))


def test_goal_fields_come_from_the_store_a_kb_function_and_a_ros_parameter(rig_factory):
    rig = rig_factory("go_to_place", folder="places", facts=[("robot_at", ("wp1",))])
    rig.store.put("wp2", Point(2.5, 1.0, 0.0))
    rig.runtime.lookups = PlaceData(rig.store)
    rig.dispatch(3, "go_to_place", origin="wp1", destination="wp2")
    assert rig.planner.statuses == [(3, ENABLED)]
    [(server, goal)] = rig.module.goals
    pose = goal.target_pose
    assert (server, pose.header.frame_id) == ("/move_base", "map")
    assert (pose.pose.position.x, pose.pose.position.y, pose.pose.orientation.w) == (2.5, -1.5, 1.0)


def test_a_place_missing_from_the_data_fails_the_dispatch_naming_it(rig_factory):
    rig = rig_factory("go_to_place", folder="places", facts=[("robot_at", ("wp1",))])
    rig.runtime.lookups = PlaceData(rig.store)
    rig.dispatch(4, "go_to_place", origin="wp1", destination="wp2")
    assert rig.planner.statuses == [(4, FAILED)]
    assert rig.planner.last_information()["reason"] == (
        "cannot fill the goal of /move_base: target_pose.pose.position.x: "
        "the message store has nothing under 'wp2'"
    )
