"""The planner interface's problem inbox: a planning request that comes before the first problem
instance waits for it instead of refusing (the latched message may still be on its way)."""

import threading

from plp_rosplan.planning.inbox import Inbox


def test_a_request_before_the_first_message_gets_it_when_it_comes():
    inbox = Inbox()
    received = []
    waiter = threading.Thread(target=lambda: received.append(inbox.latest(wait=30.0)))
    waiter.start()
    waiter.join(0.2)
    assert waiter.is_alive() and received == []  # waiting, not refusing
    inbox.put("(define (problem p1) ...)")
    waiter.join()
    assert received == ["(define (problem p1) ...)"]


def test_the_latest_message_is_kept_and_nothing_is_none():
    inbox = Inbox()
    assert inbox.latest(wait=0.0) is None
    inbox.put("first")
    inbox.put("second")
    assert inbox.latest(wait=0.0) == "second"
