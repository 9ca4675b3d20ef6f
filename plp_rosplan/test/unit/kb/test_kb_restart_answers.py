"""A knowledge base killed with SIGKILL and started again from its database answers every state
service as it did before the kill: instances, facts, functions, timed knowledge, goals, metric,
queries and the message store."""

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

from kb_fixtures import load, service_answers

from plp_rosplan.kb.items import fact

HERE = Path(__file__).resolve().parent
SRC = HERE.parents[2] / "src"

CHILD = """
import json, sys, time
sys.path[:0] = [{src!r}, {here!r}]
from kb_fixtures import NOW, load, service_answers
from plp_rosplan.kb.items import ADD_GOAL, ADD_KNOWLEDGE, REMOVE_GOAL, REMOVE_KNOWLEDGE
from plp_rosplan.kb.items import fact, function, instance
kb = load("rich/domain.pddl", "rich/problem.pddl", {path!r})
for update_type, item in [
    (ADD_KNOWLEDGE, instance("robot", "r3")),
    (ADD_KNOWLEDGE, fact("at", ("r", "r3"), ("p", "kitchen"))),
    (REMOVE_KNOWLEDGE, fact("at", ("r", "r1"), ("p", "base"))),
    (ADD_KNOWLEDGE, fact("at", ("r", "r1"), ("p", "hall"))),
    (ADD_KNOWLEDGE, function("energy", ("r", "r1"), value=35, assign_op=0)),
    (ADD_KNOWLEDGE, function("energy", ("r", "r2"), value=4, assign_op=2)),
    (ADD_GOAL, fact("done")),
    (REMOVE_GOAL, fact("at", ("r", "r1"), ("p", "kitchen"))),
]:
    assert kb.update(update_type, item, NOW) is None, item
kb.messages.put("kitchen", "geometry_msgs/Pose", "e45d45a5a1ce597b249e23fb30fc871f", bytes(range(56)))
kb.messages.put("note", "std_msgs/String", "992ce8a1687cec8c8bd883ec73ca41d1", b"\\x02\\x00\\x00\\x00hi")
kb.fire_due(NOW + 11_000_000_000)  # (charging r1) is due at 10 s: fired and kept as a fact
queries = [fact("at", ("r", "r1"), ("p", "hall")), fact("charging", ("r", "r1")), fact("done")]
print(json.dumps(service_answers(kb, queries)), flush=True)
time.sleep(600)
"""


QUERIES = [fact("at", ("r", "r1"), ("p", "hall")), fact("charging", ("r", "r1")), fact("done")]


def test_a_killed_kb_started_again_answers_as_before(tmp_path):
    path = str(tmp_path / "knowledge.sqlite")
    code = CHILD.format(src=str(SRC), here=str(HERE), path=path)
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        before = json.loads(child.stdout.readline())  # printed after every change was acknowledged
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait()
        child.stdout.close()
    again = load("rich/domain.pddl", "rich/problem.pddl", path)
    assert again.resumed
    assert service_answers(again, QUERIES) == before
    # the changes are there, not the problem's initial state
    located = sorted(item[0] for item in before["state/propositions at"])
    assert located == ["(at r1 hall)", "(at r2 hall)", "(at r3 kitchen)"]
    assert before["query_state"] == [True, True, False]
    assert len(before["message_store/list"]) == 2 and "r3" in before["state/instances"]["False False"]
