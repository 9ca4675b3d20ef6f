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


def test_a_take_right_after_the_publisher_answered_waits_for_the_new_message():
    # the parser publishes a new plan, then answers; the dispatcher is asked to dispatch before
    # the plan reached it: it must dispatch the new plan, not the one it dispatched before
    inbox = Inbox()
    inbox.put("plan 1")
    assert inbox.take(wait=0.0) == ("plan 1", True)
    taken = []
    waiter = threading.Thread(target=lambda: taken.append(inbox.take(wait=30.0)))
    waiter.start()
    waiter.join(0.2)
    assert waiter.is_alive() and taken == []
    inbox.put("plan 2")
    waiter.join()
    assert taken == [("plan 2", True)]


def test_with_nothing_new_a_take_gives_the_last_value_as_not_new():
    inbox = Inbox()
    assert inbox.take(wait=0.0) == (None, False)
    inbox.put("plan 1")
    inbox.put("plan 2")
    assert inbox.take(wait=0.0) == ("plan 2", True)
    assert inbox.take(wait=0.05) == ("plan 2", False)
