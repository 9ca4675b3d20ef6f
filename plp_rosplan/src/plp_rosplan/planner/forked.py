"""A planning function run in a forked child that is killed, with what it started, at its deadline.

Engines cannot be interrupted from inside the process, and some start helper processes (aries
starts a server); so each search runs in a child of its own process group, its result comes back as
JSON through a pipe, and at the deadline the whole group is killed.  A fork of a process that has
already loaded unified-planning costs milliseconds, where a new interpreter costs seconds.
"""

from __future__ import annotations

import contextlib
import json
import os
import select
import signal
import time
import traceback
from collections.abc import Callable

from plp_rosplan.planner.backends import Outcome, PlanningResult


def run_forked(work: Callable[[], PlanningResult], timeout: float, name: str = "") -> PlanningResult:
    """``work()`` in a forked child; TIMEOUT after ``timeout`` seconds, CRASHED if the child dies."""
    read_fd, write_fd = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read_fd)
        _child(write_fd, work)
    os.close(write_fd)
    try:
        return _wait(pid, read_fd, timeout, name)
    except BaseException:
        # the caller is being stopped (a signal, ^C): the search must not outlive it
        kill_group(pid)
        os.waitpid(pid, 0)
        raise
    finally:
        os.close(read_fd)


def _child(write_fd: int, work: Callable[[], PlanningResult]) -> None:
    os.setpgid(0, 0)  # engines may start helper processes (aries does): kill them with the child
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the parent's handler: the parent kills this group
    # stdout may be a reply channel (the worker's): engine chatter must not reach it.
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        reply = work().to_json()
    except BaseException:
        lines = traceback.format_exc(limit=-1).strip().splitlines()
        reply = {"outcome": Outcome.CRASHED.value, "message": lines[-1] if lines else "unknown error"}
    with contextlib.suppress(BrokenPipeError), os.fdopen(write_fd, "w") as pipe:
        json.dump(reply, pipe)  # a parent that is gone wants no reply, nor a traceback about it
    os._exit(0)


def _wait(pid: int, read_fd: int, timeout: float, name: str) -> PlanningResult:
    deadline = time.monotonic() + timeout
    chunks: list[bytes] = []
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            kill_group(pid)
            os.waitpid(pid, 0)
            return PlanningResult(
                Outcome.TIMEOUT, message=f"no plan within {timeout:.3g} s; search stopped", planner=name
            )
        readable, _, _ = select.select([read_fd], [], [], remaining)
        if not readable:
            continue
        chunk = os.read(read_fd, 65536)
        if not chunk:
            break
        chunks.append(chunk)
    _, status = os.waitpid(pid, 0)
    kill_group(pid)  # what the engine left running (a search cut short by the quiet window)
    if chunks:
        with contextlib.suppress(json.JSONDecodeError):
            return PlanningResult.from_json(json.loads(b"".join(chunks)))
    if os.WIFSIGNALED(status):
        why = f"planner process killed by signal {signal.Signals(os.WTERMSIG(status)).name}"
    else:
        why = f"planner process exited with status {os.WEXITSTATUS(status)}"
    return PlanningResult(Outcome.CRASHED, message=why, planner=name)


def kill_group(pid: int) -> None:
    """Kills the process group of the child ``pid``; while the child is unreaped, or any process of
    its group lives, the group id cannot be reused."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(pid, signal.SIGKILL)
