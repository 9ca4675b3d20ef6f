"""What a client of the knowledge base's ROS services must know, without rospy: the KB's names, the
one error a call raises, and when a failed call is tried again.

Two default names, because ROSPlan has two: the KB node calls itself ``rosplan_knowledge_base`` (and
every ROSPlan launch file passes that name), while ROSPlan's C++ nodes (problem interface, plan
parser, plan dispatcher, simulated action, the action interface base) default their
``~knowledge_base`` parameter to ``knowledge_base``.  The nodes that reimplement those keep that
default; the nodes of our own and ROSPlan's Python ones default to the KB node's name.

Whether a failed call is tried again is decided by the type of the exception (or of the exception
it was raised while handling): a service that is not up yet, or a connection that broke because the
KB restarted, is transient and tried again until a deadline; a refusal by the KB (its handler failed
the call) is final.  The exception types of the transport are given by the ROS client, so this
policy is tested without a master.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from enum import Enum
from typing import TypeVar

__all__ = [
    "KNOWLEDGE_BASE_NODE",
    "ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT",
    "SERVICE_WAIT",
    "Failure",
    "KnowledgeBaseError",
    "RetryPolicy",
    "kb_path",
]

# The KB node's own name, and the default of every node of ours that talks to it.
KNOWLEDGE_BASE_NODE = "rosplan_knowledge_base"
# The ``~knowledge_base`` default of ROSPlan's C++ nodes, kept by the nodes that reimplement them.
ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT = "knowledge_base"
# Seconds a call keeps trying while the KB is not up: ROSPlan's action interface waits this long.
SERVICE_WAIT = 20.0

T = TypeVar("T")


def kb_path(knowledge_base: str, name: str) -> str:
    """The absolute name of a KB service or topic: ROSPlan builds ``"/" + KB + "/" + name``."""
    return f"/{knowledge_base.strip('/')}/{name}"


class KnowledgeBaseError(RuntimeError):
    """A KB call that failed: the KB refused it (``refused`` true: an unknown operator, an update
    it did not accept, ...) or it got no answer (the KB is not up, the node is shutting down)."""

    def __init__(self, service: str, reason: str, *, refused: bool):
        super().__init__(f"{service}: {reason}")
        self.service = service
        self.reason = reason
        self.refused = refused


def _causes(error: BaseException) -> Iterator[BaseException]:
    """The error and the exceptions it was raised from or while handling, innermost last."""
    seen: set[int] = set()
    current: BaseException | None = error
    while current is not None and id(current) not in seen:
        seen.add(id(current))
        yield current
        current = current.__cause__ or current.__context__


class Failure(Enum):
    TRANSIENT = "transient"  # the transport may recover: try again
    INTERRUPTED = "interrupted"  # the caller is going away: stop at once
    REFUSED = "refused"  # the KB answered that it will not do it: trying again changes nothing


@dataclass(frozen=True)
class RetryPolicy:
    """When a failed call is tried again.

    ``transient``: exception types of a transport that may recover (not up yet, connection lost);
    an error is transient when it or an exception in its chain is one of them.  ``final``: types
    that end the call at once even when chained to a transient one (the node shutting down).
    """

    transient: tuple[type[BaseException], ...]
    final: tuple[type[BaseException], ...] = ()
    deadline: float = SERVICE_WAIT
    first_pause: float = 0.02
    longest_pause: float = 0.5

    def classify(self, error: BaseException) -> Failure:
        if isinstance(error, self.final):
            return Failure.INTERRUPTED
        if any(isinstance(cause, self.transient) for cause in _causes(error)):
            return Failure.TRANSIENT
        return Failure.REFUSED

    def pauses(self) -> Iterator[float]:
        """The waits between attempts: doubling from ``first_pause`` up to ``longest_pause``."""
        pause = self.first_pause
        while True:
            yield pause
            pause = min(pause * 2, self.longest_pause)

    def run(
        self,
        service: str,
        attempt: Callable[[], T],
        *,
        catch: tuple[type[BaseException], ...],
        after_failure: Callable[[], None] = lambda: None,
        clock: Callable[[], float] = time.monotonic,
        sleep: Callable[[float], None] = time.sleep,
    ) -> T:
        """``attempt()`` until it returns, a final error, or the deadline.  Errors of the types in
        ``catch`` become :class:`KnowledgeBaseError`; ``after_failure`` runs after each (to drop a
        broken connection)."""
        give_up = clock() + self.deadline
        pauses = self.pauses()
        while True:
            try:
                return attempt()
            except catch as error:
                after_failure()
                failure = self.classify(error)
                if failure is not Failure.TRANSIENT:
                    raise KnowledgeBaseError(
                        service, _reason(error), refused=failure is Failure.REFUSED
                    ) from error
                left = give_up - clock()
                if left <= 0:
                    raise KnowledgeBaseError(
                        service,
                        f"no answer within {self.deadline:g} s, is the knowledge base running? "
                        f"({_reason(error)})",
                        refused=False,
                    ) from error
                sleep(min(next(pauses), left))


def _reason(error: BaseException) -> str:
    return str(error) or type(error).__name__
