"""The planner worker loads unified-planning's engines only after an answer that may have needed
them, and then before the next request."""

import io
import json
import os
import threading
from pathlib import Path

from plp_rosplan.planner.backends import Outcome, PlanningResult
from plp_rosplan.planner.embedded_worker import may_have_needed_engines, serve

PDDL = Path(__file__).resolve().parents[2] / "fixtures" / "pddl" / "test_domain"
REQUEST = {"domain": str(PDDL / "domain.pddl"), "problem": str(PDDL / "test_problem.pddl"), "timeout": 30}


class Worker:
    """``serve`` on a thread, fed through a pipe; records how many answers preceded the loading."""

    def __init__(self):
        read_fd, write_fd = os.pipe()
        self.writer = os.fdopen(write_fd, "w")
        self.replies = io.StringIO()
        self.answers_when_loading: list[int] = []
        self.loading = threading.Event()
        self.answered = threading.Semaphore(0)
        self.thread = threading.Thread(target=serve, args=(os.fdopen(read_fd), self, self.load))
        self.thread.start()

    def write(self, text: str) -> None:
        self.replies.write(text)

    def flush(self) -> None:
        self.answered.release()

    def load(self) -> None:
        self.answers_when_loading.append(len(self.answers()))
        self.loading.set()

    def ask(self, **request) -> dict:
        self.writer.write(json.dumps({**REQUEST, **request}) + "\n")
        self.writer.flush()
        assert self.answered.acquire(timeout=60)
        return self.answers()[-1]

    def answers(self) -> list[dict]:
        return [json.loads(line) for line in self.replies.getvalue().splitlines()]

    def close(self) -> None:
        self.writer.close()
        self.thread.join(60)


def test_answers_from_fast_downward_never_load_the_engines():
    worker = Worker()
    for _ in range(2):
        reply = worker.ask()
        assert reply["outcome"] == "plan_found" and reply["planner"] == "fast-downward"
    worker.close()
    assert worker.answers_when_loading == []


def test_an_answer_from_another_engine_loads_them_before_the_next_request():
    worker = Worker()
    assert worker.ask()["planner"] == "fast-downward"
    reply = worker.ask(engine="tamer")
    assert reply["outcome"] == "plan_found" and reply["planner"] == "tamer"
    assert worker.loading.wait(60)
    worker.ask()
    worker.close()
    assert worker.answers_when_loading == [2]


def test_which_answers_may_have_needed_unified_planning():
    def result(outcome, planner=""):
        return PlanningResult(outcome, planner=planner)

    assert not may_have_needed_engines(result(Outcome.PLAN_FOUND, "fast-downward"))
    assert not may_have_needed_engines(result(Outcome.NO_PLAN, "fast-downward-scheduled"))
    assert may_have_needed_engines(result(Outcome.PLAN_FOUND, "aries"))
    assert may_have_needed_engines(result(Outcome.TIMEOUT))  # a bare timeout says nothing
    assert may_have_needed_engines(result(Outcome.INVALID_INPUT))
