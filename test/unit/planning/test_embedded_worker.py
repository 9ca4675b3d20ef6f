"""The planner worker answers its first request before it loads unified-planning's engines."""

import io
import json
import os
import threading
from pathlib import Path

from plp_rosplan.planning.embedded_worker import serve

PDDL = Path(__file__).resolve().parents[2] / "fixtures" / "pddl" / "test_domain"


def test_the_first_request_is_answered_before_the_engines_load():
    read_fd, write_fd = os.pipe()
    requests, writer = os.fdopen(read_fd), os.fdopen(write_fd, "w")
    replies = io.StringIO()
    answers_when_loading: list[int] = []
    loading = threading.Event()

    def load() -> None:
        answers_when_loading.append(replies.getvalue().count("\n"))
        loading.set()

    worker = threading.Thread(target=serve, args=(requests, replies, load))
    worker.start()
    request = {"domain": str(PDDL / "domain.pddl"), "problem": str(PDDL / "test_problem.pddl"), "timeout": 30}
    writer.write(json.dumps(request) + "\n")
    writer.flush()
    assert loading.wait(60)
    writer.close()
    worker.join(60)
    assert answers_when_loading == [1]
    reply = json.loads(replies.getvalue())
    assert reply["outcome"] == "plan_found" and reply["planner"] == "fast-downward"
