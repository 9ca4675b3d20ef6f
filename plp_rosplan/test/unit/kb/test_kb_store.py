"""Durable state (SQLite) and the message store."""

import os
import signal
import sqlite3
import subprocess
import sys
from pathlib import Path

from kb_fixtures import NOW, described, fixture, load

from plp_rosplan.kb.items import ADD_GOAL, ADD_KNOWLEDGE, REMOVE_KNOWLEDGE, fact, function, instance
from plp_rosplan.kb.store import MessageStore, open_database

SRC = Path(__file__).resolve().parents[3] / "src"


def everything(kb):
    st = kb.state
    return (
        described(st.propositions("")),
        [i.initial_time for i in st.propositions("")],
        described(st.function_items("")),
        described(st.goal_items()),
        st.instance_names("", True, False),
        [(i.describe(), i.initial_time) for i in st.timed_knowledge("")],
        st.metric,
        {k: v[1] for k, v in st.sensed.items()},
        [described(o) for o in st.oneof.values()],
    )


def test_restart_resumes_the_exact_state(tmp_path):
    path = str(tmp_path / "kb.db")
    kb = load("rich/domain.pddl", "rich/problem.pddl", path)
    assert not kb.resumed
    kb.update(ADD_KNOWLEDGE, fact("charging", "r2"), NOW)  # flips the stored negative fact in place
    kb.update(ADD_KNOWLEDGE, function("energy", "r1", value=1, assign_op=1), NOW)
    kb.update(REMOVE_KNOWLEDGE, fact("connected", "", ""), NOW)
    kb.update(ADD_KNOWLEDGE, fact("Connected", "hall", "base"), NOW)
    kb.update(ADD_KNOWLEDGE, instance("robot", "r3"), NOW)
    kb.update(ADD_GOAL, fact("done"), NOW)
    kb.update_oneof([fact("free", "left")])
    kb.set_sensed("free", True)
    kb.fire_due(NOW + 11_000_000_000)
    expected = everything(kb)
    assert described(kb.state.propositions(""))[1] == "(at r2 hall)"
    again = load("rich/domain.pddl", "rich/problem.pddl", path)
    assert again.resumed and not again.domain_changed
    assert everything(again) == expected
    again.update(ADD_KNOWLEDGE, fact("done"), NOW)  # ids continue after the restored ones
    assert described(load("rich/domain.pddl", None, path).state.propositions(""))[-1] == "(done)"


def test_clear_persists(tmp_path):
    path = str(tmp_path / "kb.db")
    kb = load("amazon/domain.pddl", "amazon/problem.pddl", path)
    kb.clear()
    kb.update(ADD_KNOWLEDGE, instance("driver", "martin"), NOW)
    again = load("amazon/domain.pddl", "amazon/problem.pddl", path)
    assert again.state.instance_names("", False, False) == ["martin"]
    assert again.state.propositions("") == [] and again.state.goal_items() == []


def test_update_array_is_one_transaction(tmp_path):
    path = str(tmp_path / "kb.db")
    kb = load("turtlebot/domain.pddl", None, path)
    statements = []
    kb.store.db.set_trace_callback(statements.append)
    items = [instance("waypoint", f"wp{i}") for i in range(1000)] + [
        fact("visited", f"wp{i}") for i in range(1000)
    ]
    assert kb.update_array([ADD_KNOWLEDGE] * len(items), items, NOW) is None
    assert statements.count("COMMIT") == 1
    rows = sqlite3.connect(path).execute("SELECT COUNT(*) FROM state WHERE collection='fact'").fetchone()
    assert rows == (1000,)


def test_a_failed_write_leaves_the_last_committed_state(tmp_path):
    path = str(tmp_path / "kb.db")
    kb = load("amazon/domain.pddl", "amazon/problem.pddl", path)
    before = everything(kb)

    class FailingConnection:
        def __init__(self, db):
            self.db = db

        def executemany(self, *args):
            raise sqlite3.OperationalError("disk I/O error")

        def __getattr__(self, name):
            return getattr(self.db, name)

    kb.store.db = FailingConnection(kb.store.db)
    reason = kb.update(REMOVE_KNOWLEDGE, fact("at", "", ""), NOW)
    assert "could not write the KB state: disk I/O error; the change was not applied" in reason
    assert everything(kb) == before


CHILD = """
import sys
sys.path.insert(0, {src!r})
from plp_rosplan.kb.base import KnowledgeBase
from plp_rosplan.kb.items import ADD_KNOWLEDGE, fact
from plp_rosplan.pddl.reader import read_domain_file
kb = KnowledgeBase(read_domain_file({domain!r}), {path!r})
kb.load_problem(None, 1)
i = 0
while True:
    assert kb.update(ADD_KNOWLEDGE, fact("visited", "wp%d" % i), 1) is None
    print("ack", i, flush=True)
    i += 1
"""


def test_sigkill_after_acknowledged_updates_loses_nothing(tmp_path):
    path = str(tmp_path / "kb.db")
    code = CHILD.format(src=str(SRC), domain=fixture("turtlebot/domain.pddl"), path=path)
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    acked = -1
    for line in child.stdout:
        acked = int(line.split()[1])
        if acked >= 200:
            break
    os.kill(child.pid, signal.SIGKILL)
    child.wait()
    child.stdout.close()
    kb = load("turtlebot/domain.pddl", None, path)
    assert kb.resumed
    stored = [v for f in kb.state.propositions("visited") for _, v in f.values]
    assert stored[: acked + 1] == [f"wp{i}" for i in range(acked + 1)]


def test_message_store(tmp_path):
    path = str(tmp_path / "kb.db")
    store = MessageStore(open_database(path), path)
    store.put("door1", "geometry_msgs/Pose", "e45d45a5a1ce597b249e23fb30fc871f", b"\x01\x02")
    store.put("answer", "std_msgs/String", "992ce8a1687cec8c8bd883ec73ca41d1", b"\x02\x00\x00\x00hi")
    store.put("door1", "geometry_msgs/Pose", "e45d45a5a1ce597b249e23fb30fc871f", b"\x03")  # replaces
    assert [(m.name, m.type) for m in store.list()] == [
        ("answer", "std_msgs/String"),
        ("door1", "geometry_msgs/Pose"),
    ]
    assert [m.name for m in store.list("std_msgs/String")] == ["answer"]
    reopened = MessageStore(open_database(path), path)
    got = reopened.get("door1")
    assert (got.type, got.md5sum, got.data) == (
        "geometry_msgs/Pose",
        "e45d45a5a1ce597b249e23fb30fc871f",
        b"\x03",
    )
    assert reopened.get("nothing") is None
    assert reopened.delete("door1") and not reopened.delete("door1")
    assert [m.name for m in reopened.list()] == ["answer"]
