import json
import threading

from plp_rosplan.planning.supervisor import DispatchOutcome, RunProgress, StepFailed, Supervision

CANCELLED = DispatchOutcome(False, False, "dispatch cancelled")
WAIT = 30.0  # seconds; only a broken implementation waits this long


class ScriptedPipeline:
    """Each attempt takes the next scripted outcome: a DispatchOutcome, the step that fails, or a
    callable run during that step (standing for another thread acting at that moment)."""

    def __init__(self, script):
        self.script = list(script)
        self.current = None
        self.steps = []
        self.cancels = 0

    def generate_problem(self):
        self.current = self.script.pop(0)
        self.steps.append("problem")

    def plan(self):
        self.steps.append("plan")
        if self.current == "plan":
            raise StepFailed("planning failed: embedded tamer: no plan exists for this problem")

    def parse(self):
        self.steps.append("parse")
        if self.current == "parse":
            raise StepFailed("parsing failed")
        if isinstance(self.current, tuple) and self.current[0] == "parse":
            self.current[1]()
            self.current = DispatchOutcome(True, True)

    def dispatch(self):
        self.steps.append("dispatch")
        if callable(self.current):
            return self.current()
        return self.current

    def cancel_dispatch(self):
        self.cancels += 1


def test_replans_until_the_goals_hold_and_logs_why():
    lines = []
    pipeline = ScriptedPipeline(
        [
            DispatchOutcome(False, False, "action 2 (dock kenny wp0) failed"),
            "plan",
            DispatchOutcome(True, False),
            DispatchOutcome(True, True),
        ]
    )
    result = Supervision(pipeline, 5, lines.append).run()
    assert result.goal_achieved and result.attempts == 4
    assert lines == [
        "attempt 1/5: planning from the current knowledge base",
        "attempt 2/5: replanning because the previous attempt failed: dispatch failed: "
        "action 2 (dock kenny wp0) failed",
        "attempt 3/5: replanning because the previous attempt failed: planning failed: embedded tamer: "
        "no plan exists for this problem",
        "attempt 4/5: replanning because the previous attempt failed: the plan was executed but the goals do "
        "not hold (the world differs from what the plan expected)",
    ]


def test_gives_up_after_the_bound_and_reports_json():
    result = Supervision(ScriptedPipeline(["parse"] * 3), 3, lambda line: None).run()
    assert not result.goal_achieved and result.attempts == 3
    assert result.describe() == "goals not achieved after 3 attempt(s); last failure: parsing failed"
    assert json.loads(result.to_json()) == {
        "goal_achieved": False,
        "attempts": 3,
        "failures": ["parsing failed"] * 3,
        "learned": [],
        "stopped_early": "",
        "description": "goals not achieved after 3 attempt(s); last failure: parsing failed",
    }


def test_stops_when_asked():
    result = Supervision(
        ScriptedPipeline(["parse"] * 3), 3, lambda line: None, should_stop=lambda: True
    ).run()
    assert result.attempts == 0 and not result.goal_achieved


def test_replan_request_during_dispatch_cancels_it_and_names_the_reason():
    dispatching, cancelled = threading.Event(), threading.Event()

    def long_dispatch():
        dispatching.set()
        assert cancelled.wait(WAIT), "the dispatch was not cancelled"
        return CANCELLED

    class CancellablePipeline(ScriptedPipeline):
        def cancel_dispatch(self):
            super().cancel_dispatch()
            cancelled.set()

    lines, answers = [], []
    pipeline = CancellablePipeline([long_dispatch, DispatchOutcome(True, True)])
    supervision = Supervision(pipeline, 10, lines.append)
    runner = threading.Thread(target=lambda: answers.append(supervision.run()))
    runner.start()
    assert dispatching.wait(WAIT)
    accepted, message = supervision.request_replan("cup1 is not at table2 (observed)")
    runner.join(WAIT)
    assert accepted and "cancelled" in message
    assert pipeline.cancels == 1
    result = answers[0]
    assert result.goal_achieved and result.attempts == 2
    assert result.failures == ["replan requested: cup1 is not at table2 (observed)"]
    assert (
        lines[1]
        == "attempt 2/10: replanning because a replan was requested: cup1 is not at table2 (observed)"
    )


def test_replan_request_while_planning_skips_the_stale_plan():
    answers = []
    supervision = None

    def ask():
        answers.append(supervision.request_replan(" "))

    pipeline = ScriptedPipeline([("parse", ask), DispatchOutcome(True, True)])
    lines = []
    supervision = Supervision(pipeline, 10, lines.append)
    result = supervision.run()
    assert answers == [(True, "the current attempt is still planning: it will plan again before dispatching")]
    assert pipeline.cancels == 0
    assert pipeline.steps == ["problem", "plan", "parse", "problem", "plan", "parse", "dispatch"]
    assert result.goal_achieved and result.failures == ["replan requested: no reason given"]
    assert lines[1] == "attempt 2/10: replanning because a replan was requested: no reason given"


def test_replan_request_without_a_run_is_refused():
    supervision = Supervision(ScriptedPipeline([DispatchOutcome(True, True)]), 3, lambda line: None)
    before = supervision.request_replan("door closed")
    supervision.run()
    after = supervision.request_replan("door closed")
    assert (
        before == after == (False, "no supervised run is planning or dispatching: there is nothing to replan")
    )


def test_a_dispatch_that_cannot_be_cancelled_refuses_the_request():
    outcome = []

    class StubbornPipeline(ScriptedPipeline):
        def cancel_dispatch(self):
            raise StepFailed("/rosplan_plan_dispatcher/cancel_dispatch failed: service not available")

    def dispatch_asked_to_replan():
        outcome.append(supervision.request_replan("door closed"))
        return DispatchOutcome(False, False, "action 1 (goto_waypoint kenny wp0 wp1) failed")

    lines = []
    supervision = Supervision(
        StubbornPipeline([dispatch_asked_to_replan, DispatchOutcome(True, True)]), 3, lines.append
    )
    result = supervision.run()
    assert outcome == [
        (
            False,
            "the running dispatch could not be cancelled: /rosplan_plan_dispatcher/"
            "cancel_dispatch failed: service not available",
        )
    ]
    assert result.failures == ["dispatch failed: action 1 (goto_waypoint kenny wp0 wp1) failed"]


def test_a_dispatch_that_reached_the_goals_despite_a_request_ends_the_run():
    def dispatch_that_finishes():
        supervision.request_replan("late observation")
        return DispatchOutcome(True, True)

    pipeline = ScriptedPipeline([dispatch_that_finishes])
    supervision = Supervision(pipeline, 3, lambda line: None)
    result = supervision.run()
    assert result.goal_achieved and result.attempts == 1 and result.failures == []
    assert pipeline.cancels == 1


def test_the_progress_is_handed_on_at_each_attempt_and_after_each_failure():
    saved = []
    pipeline = ScriptedPipeline(["parse", DispatchOutcome(True, True)])
    Supervision(pipeline, 5, lambda line: None, on_progress=saved.append).run()
    assert saved == [
        RunProgress(1, [], [], "going on because the supervisor was started again during attempt 1"),
        RunProgress(
            1, ["parsing failed"], [], "replanning because the previous attempt failed: parsing failed"
        ),
        RunProgress(
            2, ["parsing failed"], [], "going on because the supervisor was started again during attempt 2"
        ),
    ]


def test_a_resumed_run_goes_on_from_the_attempts_spent_with_the_saved_reason():
    lines = []
    pipeline = ScriptedPipeline(["plan", DispatchOutcome(True, True)])
    saved = RunProgress(
        3, ["dispatch failed: x", "parsing failed"], ["attempt 1: y"], "going on because it restarted"
    )
    result = Supervision(pipeline, 5, lines.append).run(resume=saved)
    assert result.goal_achieved and result.attempts == 5
    assert result.failures == [
        "dispatch failed: x",
        "parsing failed",
        "planning failed: embedded tamer: no plan exists for this problem",
    ]
    assert result.learned == ["attempt 1: y"]
    assert lines[:2] == [
        "going on with the run after a restart: 3 of 5 attempt(s) spent",
        "attempt 4/5: going on because it restarted",
    ]


def test_a_resumed_run_whose_goals_hold_reports_success_without_planning():
    lines = []
    pipeline = ScriptedPipeline([])
    result = Supervision(pipeline, 5, lines.append, goals_hold=lambda: True).run(resume=RunProgress(2))
    assert result.goal_achieved and result.attempts == 2 and pipeline.steps == []
    assert lines[-1] == "the goals hold already: the run has reached them"


def test_a_resumed_run_with_no_attempt_left_ends_without_one():
    pipeline = ScriptedPipeline([])
    result = Supervision(pipeline, 3, lambda line: None).run(resume=RunProgress(3, ["a", "b", "c"]))
    assert not result.goal_achieved and result.attempts == 3 and pipeline.steps == []
    assert result.describe() == "goals not achieved after 3 attempt(s); last failure: c"
