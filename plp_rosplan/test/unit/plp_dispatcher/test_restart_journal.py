"""The dispatcher host's restart journal: an enabled action is written down and crossed out before
its final feedback; a host started again fails what a killed one left, undoing the at-start effects;
a journal that cannot be trusted is reported and nothing in it is acted on."""

from __future__ import annotations

import json
import os
import stat

import pytest

from plp_rosplan.plans.plan_model import FeedbackStatus, PlanAction
from plp_rosplan.plp_dispatcher.restart_journal import (
    RESTARTED_MODE,
    RESTARTED_REASON,
    JournalError,
    JournalingPlanner,
    RestartJournal,
    parse,
)

ENABLED, SUCCEEDED, FAILED = FeedbackStatus.ENABLED, FeedbackStatus.SUCCEEDED, FeedbackStatus.FAILED
RUN = "run-1"


def journal_at(folder, run_id=RUN, reports=None):
    return RestartJournal(
        folder / "journal" / "host.json", run_id, (reports if reports is not None else []).append
    )


def written(journal) -> list:
    return json.loads(journal.path.read_text())["entries"]


def journaled_rig(rig_factory, journal, **kwargs):
    rig = rig_factory("walk_to", facts={("idle_walk_to", ())}, **kwargs)
    rig.runtime.planner = JournalingPlanner(rig.planner, journal, "plp_walk_to_dispatcher")
    return rig


def test_an_enabled_action_is_written_down_until_it_ends(rig_factory, tmp_path):
    journal = journal_at(tmp_path)
    rig = journaled_rig(rig_factory, journal)
    rig.dispatch(6, "walk_to", target="kitchen")
    assert written(journal) == [
        {
            "dispatcher": "plp_walk_to_dispatcher",
            "action_id": 6,
            "plan_id": 0,
            "name": "walk_to",
            "parameters": [["target", "kitchen"]],
        }
    ]
    assert stat.S_IMODE(os.stat(journal.path).st_mode) == 0o600
    assert stat.S_IMODE(os.stat(journal.path.parent).st_mode) == 0o700
    rig.advance(1000.0, ticks=20)  # the run times out
    assert rig.planner.statuses == [(6, ENABLED), (6, FAILED)]
    assert written(journal) == []


def test_the_entry_is_crossed_out_before_the_final_feedback_goes_out(tmp_path):
    journal = journal_at(tmp_path)
    seen = []

    class Planner:
        def feedback(self, action, status, information):
            seen.append((status, len(journal.entries)))

        def request_replan(self, reason):
            return True, ""

    planner = JournalingPlanner(Planner(), journal, "d")
    action = PlanAction(3, "walk_to", (("target", "hall"),))
    planner.feedback(action, ENABLED, ())
    planner.feedback(action, SUCCEEDED, ())
    assert seen == [(ENABLED, 1), (SUCCEEDED, 0)]


def test_a_restarted_host_fails_what_the_killed_one_left_and_undoes_its_start(rig_factory, tmp_path):
    killed = journal_at(tmp_path)
    rig = journaled_rig(rig_factory, killed)
    rig.dispatch(6, "walk_to", target="kitchen")
    assert ("idle_walk_to", ()) not in rig.kb.facts  # the at-start effect the killed host wrote

    restarted = journal_at(tmp_path)
    loaded = restarted.load()
    assert loaded.problems == ()
    [entry] = loaded.entries
    assert (entry.dispatcher, entry.action.action_id, entry.action.bindings) == (
        "plp_walk_to_dispatcher",
        6,
        {"target": "kitchen"},
    )
    fresh = rig_factory("walk_to", kb=rig.kb)
    fresh.runtime.planner = JournalingPlanner(fresh.planner, restarted, entry.dispatcher)
    fresh.runtime.fail_interrupted(entry.action, RESTARTED_REASON, RESTARTED_MODE)
    assert fresh.planner.statuses == [(6, FAILED)]
    assert fresh.planner.last_information() == {
        "reason": "the dispatcher was restarted",
        "failure_mode": "restarted",
    }
    assert ("idle_walk_to", ()) in rig.kb.facts
    assert written(restarted) == []
    assert journal_at(tmp_path).load().entries == ()


def test_entries_not_yet_reported_survive_a_second_kill(tmp_path):
    journal_at(tmp_path).add("d", PlanAction(2, "walk_to", (), plan_id=4))
    assert len(journal_at(tmp_path).load().entries) == 1
    [entry] = journal_at(tmp_path).load().entries  # the first restart died before reporting
    assert (entry.action.action_id, entry.action.plan_id) == (2, 4)


@pytest.mark.parametrize(
    "text, said",
    [
        ("print('hello')", "is not JSON"),
        ('{"version": 1, "run_id": "run-1", "entries": "all"}', "'entries' is not a list"),
        ('{"version": 2, "run_id": "run-1", "entries": []}', "not a version-1 journal"),
        (
            '{"version": 1, "run_id": "run-1", "entries": [{"dispatcher": "d", "name": "walk_to", '
            '"action_id": "6; rm -rf", "plan_id": 0, "parameters": []}]}',
            "entry 1: 'action_id' is not an integer",
        ),
        (
            '{"version": 1, "run_id": "run-1", "entries": [{"dispatcher": "d", "name": "walk_to", '
            '"action_id": 6, "plan_id": 0, "parameters": [["target"]]}]}',
            "entry 1: 'parameters' is not a list of [key, value] texts",
        ),
    ],
)
def test_a_corrupt_journal_is_reported_and_nothing_in_it_is_acted_on(tmp_path, text, said):
    journal = journal_at(tmp_path)
    journal.path.write_text(text)
    loaded = journal.load()
    assert loaded.entries == ()
    [problem] = loaded.problems
    assert said in problem and str(journal.path) in problem
    assert "nothing in it is acted on" in problem
    assert written(journal) == []  # replaced by an empty journal


def test_a_journal_of_another_ros_session_is_dropped(tmp_path):
    journal_at(tmp_path, run_id="old-run").add("d", PlanAction(0, "walk_to"))
    loaded = journal_at(tmp_path, run_id="new-run").load()
    assert loaded.entries == ()
    assert loaded.problems == (
        f"{tmp_path / 'journal' / 'host.json'}: 1 unfinished action(s) of another ROS session dropped",
    )
    assert parse('{"version": 1, "run_id": "x", "entries": []}', "y", "f").problems == ()


def test_a_folder_others_may_enter_is_refused(tmp_path):
    folder = tmp_path / "journal"
    folder.mkdir(mode=0o755)
    folder.chmod(0o755)
    with pytest.raises(
        JournalError, match=r"may be read or entered by others \(mode 755\); make it mode 700"
    ):
        journal_at(tmp_path)
    link = tmp_path / "linked"
    link.symlink_to(folder)
    with pytest.raises(JournalError, match="is not a folder"):
        RestartJournal(link / "host.json", RUN, print)


def test_a_restarted_host_knows_what_the_killed_one_handled_so_a_latched_dispatch_is_not_run_again(tmp_path):
    killed = journal_at(tmp_path)
    done = PlanAction(1, "walk_to", (("target", "hall"),))
    running = PlanAction(2, "walk_to", (("target", "kitchen"),))
    planner = JournalingPlanner(FakeFeedback(), killed, "d")
    planner.feedback(done, ENABLED, ())
    planner.feedback(done, SUCCEEDED, ())
    planner.feedback(running, ENABLED, ())
    restarted = journal_at(tmp_path)
    assert not restarted.handled("d", running)  # not loaded yet
    loaded = restarted.load()
    assert [e.action for e in loaded.entries] == [running]
    assert restarted.handled("d", running) and restarted.handled("d", done)
    assert not restarted.handled("other", done)
    assert not restarted.handled("d", PlanAction(2, "walk_to", (("target", "office"),)))
    assert not restarted.handled("d", PlanAction(3, "walk_to", (("target", "kitchen"),)))


class FakeFeedback:
    def feedback(self, action, status, information):
        pass

    def request_replan(self, reason):
        return True, ""
