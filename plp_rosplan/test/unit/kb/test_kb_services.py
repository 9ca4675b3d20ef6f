"""When a KB call is tried again (by exception type, with a deadline), the KB's names (no ROS)."""

import pytest

from plp_rosplan.kb.kb_services import (
    KNOWLEDGE_BASE_NODE,
    ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT,
    Failure,
    KnowledgeBaseError,
    RetryPolicy,
    kb_path,
)


class LinkDown(Exception):
    """Stands for a transport error (connection refused, lost)."""


class NoSuchService(Exception):
    """Stands for a master lookup that found nothing."""


class Shutdown(Exception):
    """Stands for the node shutting down."""


class CallFailed(Exception):
    """Stands for the one exception type the ROS client raises for every failed call."""


POLICY = RetryPolicy(transient=(LinkDown, NoSuchService), final=(Shutdown,), deadline=2.0)


def raised_while_handling(inner: Exception, outer: Exception) -> Exception:
    try:
        try:
            raise inner
        except type(inner):
            raise outer  # noqa: B904 - the implicit chain is what a ROS client produces
    except type(outer) as error:
        return error


class FakeTime:
    def __init__(self):
        self.now = 100.0
        self.sleeps: list[float] = []

    def clock(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.sleeps.append(seconds)
        self.now += seconds


def scripted(*outcomes):
    """An attempt that raises or returns the outcomes in turn; ``calls`` counts the attempts."""
    remaining = list(outcomes)

    def attempt():
        attempt.calls += 1
        outcome = remaining.pop(0)
        if isinstance(outcome, BaseException):
            raise outcome
        return outcome

    attempt.calls = 0
    return attempt


def run(attempt, time: FakeTime, forgotten: list | None = None):
    return POLICY.run(
        "/kb/update",
        attempt,
        catch=(CallFailed, LinkDown, Shutdown),
        after_failure=(lambda: forgotten.append(True)) if forgotten is not None else (lambda: None),
        clock=time.clock,
        sleep=time.sleep,
    )


# ---------------------------------------------------------------- classification


def raised_from(cause: Exception, error: Exception) -> Exception:
    try:
        raise error from cause
    except type(error) as raised:
        return raised


@pytest.mark.parametrize(
    ("error", "failure"),
    [
        # what a ROS client raises while handling a transport error: tried again
        (
            raised_while_handling(LinkDown("connection reset"), CallFailed("transport error")),
            Failure.TRANSIENT,
        ),
        (LinkDown("broken pipe"), Failure.TRANSIENT),
        (raised_while_handling(NoSuchService("no provider"), CallFailed("unavailable")), Failure.TRANSIENT),
        (raised_from(LinkDown("refused"), CallFailed("unable to connect")), Failure.TRANSIENT),
        # the text of a refusal may mention connections: only the types decide
        (CallFailed("unable to communicate: connection does not exist"), Failure.REFUSED),
        # a shutdown ends the call even when it happens during a transport error
        (raised_while_handling(LinkDown("reset"), Shutdown("node shutdown")), Failure.INTERRUPTED),
    ],
    ids=["while-handling", "transport", "not-found", "raised-from", "refusal", "shutdown"],
)
def test_the_exception_types_decide_the_failure(error, failure):
    assert POLICY.classify(error) is failure


def test_a_cycle_in_the_exception_chain_ends_the_walk():
    first, second = CallFailed("a"), CallFailed("b")
    first.__context__, second.__context__ = second, first
    assert POLICY.classify(first) is Failure.REFUSED


# ---------------------------------------------------------------- running a call


def test_transient_failures_are_tried_again_until_the_call_answers():
    time, forgotten = FakeTime(), []
    attempt = scripted(LinkDown("refused"), LinkDown("refused"), "answer")
    assert run(attempt, time, forgotten) == "answer"
    assert attempt.calls == 3
    assert forgotten == [True, True]  # the broken connection is dropped after each failure
    assert time.sleeps == [POLICY.first_pause, 2 * POLICY.first_pause]


def test_a_refusal_is_not_tried_again_and_names_the_service_and_the_reason():
    time = FakeTime()
    attempt = scripted(CallFailed("service [/kb/update] responded with an error: no operator"))
    with pytest.raises(KnowledgeBaseError) as caught:
        run(attempt, time)
    assert attempt.calls == 1 and time.sleeps == []
    error = caught.value
    assert error.refused
    assert error.service == "/kb/update"
    assert error.reason == "service [/kb/update] responded with an error: no operator"
    assert str(error) == "/kb/update: service [/kb/update] responded with an error: no operator"


def test_a_shutdown_stops_at_once_and_is_no_refusal():
    time = FakeTime()
    with pytest.raises(KnowledgeBaseError) as caught:
        run(scripted(Shutdown("shutting down")), time)
    assert not caught.value.refused and time.sleeps == []


def test_a_kb_that_never_comes_up_fails_at_the_deadline_saying_so():
    time = FakeTime()
    attempt = scripted(*[LinkDown("connection refused")] * 100)
    with pytest.raises(KnowledgeBaseError) as caught:
        run(attempt, time)
    error = caught.value
    assert not error.refused
    assert "no answer within 2 s" in error.reason and "connection refused" in error.reason
    assert time.now == pytest.approx(102.0)  # waited exactly the deadline, never beyond
    assert sum(time.sleeps) == pytest.approx(POLICY.deadline)
    assert max(time.sleeps) <= POLICY.longest_pause


def test_errors_the_caller_does_not_name_pass_through():
    with pytest.raises(TypeError):
        run(scripted(TypeError("wrong request field")), FakeTime())


def test_pauses_double_up_to_the_longest():
    policy = RetryPolicy(transient=(), first_pause=0.1, longest_pause=0.5)
    pauses = policy.pauses()
    assert [next(pauses) for _ in range(5)] == [0.1, 0.2, 0.4, 0.5, 0.5]


# ---------------------------------------------------------------- names


def test_the_two_default_kb_names_are_rosplans():
    assert KNOWLEDGE_BASE_NODE == "rosplan_knowledge_base"  # the node's name, in every launch file
    assert ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT == "knowledge_base"  # the C++ nodes' ~knowledge_base default


@pytest.mark.parametrize(
    "name", ["rosplan_knowledge_base", "/rosplan_knowledge_base", "rosplan_knowledge_base/"]
)
def test_kb_paths_are_absolute_whatever_slashes_the_name_has(name):
    assert kb_path(name, "state/goals") == "/rosplan_knowledge_base/state/goals"
