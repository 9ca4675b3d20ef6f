import io
import json

import pytest

from plp_rosplan.plans.plan_model import FeedbackStatus
from plp_rosplan.report.journal import Journal
from plp_rosplan.report.timeline import draw_timeline


def story(journal):
    journal.record(0.0, "attempt", attempt=1, reason="planning from the current knowledge base")
    journal.record(0.1, "dispatch", plan_id=1, action_id=0, name="goto", arguments=["r", "a", "b"])
    journal.record(0.2, "feedback", plan_id=1, action_id=0, status=FeedbackStatus.ENABLED)
    done = journal.record(2.0, "feedback", plan_id=1, action_id=0, status=FeedbackStatus.SUCCEEDED)
    journal.record(2.1, "dispatch", plan_id=1, action_id=1, name="grasp", arguments=["r", "cup"])
    failed = journal.record(
        3.0,
        "feedback",
        plan_id=1,
        action_id=1,
        status=FeedbackStatus.FAILED,
        reason="failure mode grasp_slipped",
    )
    journal.record(3.1, "kb_change", update="ADD_KNOWLEDGE", item="(on_floor cup)")
    journal.record(3.2, "attempt", attempt=2, reason="dispatch failed: grasp failed")
    return done, failed


def test_feedback_closes_the_run_it_belongs_to():
    journal = Journal()
    done, failed = story(journal)
    assert (done.label, done.outcome, done.duration) == ("(goto r a b)", "succeeded", pytest.approx(1.9))
    assert (failed.label, failed.outcome, failed.reason) == (
        "(grasp r cup)",
        "failed",
        "failure mode grasp_slipped",
    )
    assert "failed  (failure mode grasp_slipped)" in Journal.progress_line(failed)


def test_enabled_feedback_does_not_end_a_run():
    journal = Journal()
    journal.record(0.0, "dispatch", plan_id=0, action_id=3, name="a", arguments=[])
    assert journal.record(0.5, "feedback", plan_id=0, action_id=3, status=FeedbackStatus.ENABLED) is None
    assert journal.runs[0].outcome == "running"


def test_cancel_action_marks_the_run_cancelled():
    journal = Journal()
    journal.record(0.0, "dispatch", plan_id=0, action_id=3, name="a", arguments=[])
    journal.record(1.0, "dispatch", plan_id=0, action_id=3, name="cancel_action", arguments=[])
    assert [run.outcome for run in journal.runs] == ["cancelled"]


def test_summary_counts_outcomes_and_replans():
    journal = Journal()
    story(journal)
    text = journal.summary(goal_achieved=True, total_time=12.5)
    assert "actions: 2 (1 failed, 1 succeeded)" in text
    assert "replans: 1" in text
    assert "total time: 12.50 s" in text
    assert text.endswith("goal achieved: yes")


def test_events_stream_as_json_lines_and_load_back(tmp_path):
    sink = io.StringIO()
    journal = Journal(sink)
    story(journal)
    lines = sink.getvalue().splitlines()
    assert [json.loads(line)["event"] for line in lines] == [
        "attempt",
        "dispatch",
        "feedback",
        "feedback",
        "dispatch",
        "feedback",
        "kb_change",
        "attempt",
    ]
    path = tmp_path / "log.jsonl"
    path.write_text(sink.getvalue())
    again = Journal.load(path)
    assert [(r.label, r.outcome) for r in again.runs] == [(r.label, r.outcome) for r in journal.runs]


def test_a_broken_line_is_reported_with_file_and_line(tmp_path):
    path = tmp_path / "log.jsonl"
    path.write_text('{"t": 0, "event": "attempt"}\nnot json\n')
    with pytest.raises(ValueError, match=r"log.jsonl:2: not a JSON line"):
        Journal.load(path)


def test_timeline_is_a_png(tmp_path):
    journal = Journal()
    story(journal)
    path = draw_timeline(journal, tmp_path / "timeline.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
