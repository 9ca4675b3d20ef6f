"""The fault drill's reading of a demo's files: when the N-th dispatched action runs, and what the
demo's summary and execution log say of the run."""

import json

import pytest

from plp_rosplan.demo.fault_drill import Drill, fork_server_pids, read_outcome, running_dispatches


def write_log(path, *entries):
    path.write_text("".join(json.dumps(e) + "\n" for e in entries))


def test_an_action_counts_once_its_enabled_feedback_came_and_a_cancel_never(tmp_path):
    log = tmp_path / "execution_log.jsonl"
    assert running_dispatches(log) == 0  # not written yet
    write_log(
        log,
        {"event": "dispatch", "name": "localise", "plan_id": 0, "action_id": 0},
        {"event": "feedback", "plan_id": 0, "action_id": 0, "status": 1},
        {"event": "feedback", "plan_id": 0, "action_id": 0, "status": 2},
        {"event": "dispatch", "name": "navigate", "plan_id": 0, "action_id": 1},
        {"event": "dispatch", "name": "cancel_action", "plan_id": 0, "action_id": 1},
    )
    assert running_dispatches(log) == 1
    with log.open("a") as stream:
        stream.write(json.dumps({"event": "feedback", "plan_id": 0, "action_id": 1, "status": 1}) + "\n")
        stream.write('{"event": "dispatch", "na')  # a line being written
    assert running_dispatches(log) == 2


def test_the_outcome_is_the_summary_verdict_time_attempts_and_restart_failures(tmp_path):
    (tmp_path / "summary.txt").write_text("actions: 12\nreplans: 1\ntotal time: 24.28 s\ncoffee delivered\n")
    write_log(
        tmp_path / "execution_log.jsonl",
        {"event": "attempt", "attempt": 1},
        {"event": "feedback", "status": 10, "reason": "reason: the dispatcher was restarted"},
        {"event": "attempt", "attempt": 0, "reason": "going on with the run after a restart"},
        {"event": "attempt", "attempt": 2},
    )
    assert read_outcome(tmp_path) == ("coffee delivered", 2, 24.28, 1)
    assert read_outcome(tmp_path / "none") == ("no summary written", 0, None, 0)


def test_a_drill_kills_at_increasing_dispatches_and_says_where():
    assert Drill("plp_dispatchers").label() == "plp_dispatchers at dispatch 1"
    twice = Drill("rosplan_knowledge_base", (1, 6))
    assert (twice.label(), twice.at) == ("rosplan_knowledge_base at dispatches 1 and 6", "1+6")
    assert Drill("").label() == "no kill"
    for points in ((), (0,), (6, 1), (3, 3)):
        with pytest.raises(ValueError, match="give increasing dispatch numbers from 1"):
            Drill("sim_world", points)


def fake_process(proc, pid: int, parent: int, session: int, *command: str) -> None:
    entry = proc / str(pid)
    entry.mkdir()
    (entry / "cmdline").write_bytes(b"\0".join(part.encode() for part in command) + b"\0")
    (entry / "stat").write_text(f"{pid} (python3) S {parent} {session} {session} 0 -1 4194560 0\n")


def test_the_fork_server_is_told_from_the_nodes_it_forked_even_once_it_is_gone(tmp_path):
    serve = ("/usr/bin/python3", "-m", "plp_rosplan.node_start.fork_server", "drill-a", "rospy")
    fake_process(tmp_path, 300, 1, 299, *serve)  # the server: detached, in its starter's session
    fake_process(tmp_path, 310, 300, 310, *serve)  # a node it forked, leading its own session
    fake_process(tmp_path, 311, 300, 299, *serve)  # a node forked a moment ago, before its setsid
    fake_process(tmp_path, 320, 1, 320, *serve)  # a node whose server was killed earlier
    fake_process(tmp_path, 400, 1, 399, *serve[:3], "drill-b", "rospy")  # another drill's server
    (tmp_path / "self").mkdir()
    assert fork_server_pids("drill-a", tmp_path) == [300]
    assert fork_server_pids("drill-b", tmp_path) == [400]
    assert fork_server_pids("drill-c", tmp_path) == []
