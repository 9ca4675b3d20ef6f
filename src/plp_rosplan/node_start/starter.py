"""A node script's start: have the fork server fork the node, or run the node in this process.

Every node script of the package is two lines, ``start_node("module:function", *args)``.  The
script connects to the fork server of its interpreter and workspace, starting one if none listens,
hands over its standard streams, arguments, environment, working folder and process settings, and
then stands in for the node: the signals it gets (roslaunch's SIGINT and SIGTERM, Ctrl-C) go to the
node, and it exits with the node's status, or by the signal that ended it.  If the script is killed
outright, the node ends too.

The script runs the node itself, as any rospy script does, with ``PLP_ROSPLAN_FORK_SERVER=off``,
under a debugger, profiler or coverage tool, and when no server can serve: it cannot start, it
fails before forking, or its node cannot take the script's priority or limits.
"""

from __future__ import annotations

import contextlib
import importlib
import os
import select
import signal
import socket
import sys
import time
from typing import Any

from plp_rosplan.node_start import process_settings, server_link

# What the fork server imports before it forks: rospy, actionlib, the modules of the nodes a
# robot's system starts together (with everything they import), and lark, which the PLP
# expressions import on first use, so that each node only initialises itself.
PRELOAD = (
    "rospy",
    "actionlib",
    "lark",
    "plp_rosplan.kb.kb_node",
    "plp_rosplan.planning.nodes.problem_interface",
    "plp_rosplan.planning.nodes.planner_interface",
    "plp_rosplan.planning.nodes.parsing_interface",
    "plp_rosplan.planning.nodes.plan_dispatcher",
    "plp_rosplan.planning.nodes.supervisor_node",
    "plp_rosplan.action_interface.dispatcher_node",
    "plp_rosplan.monitor.monitor_node",
    "plp_rosplan.mock.sim_modules_node",
)
# How long a script waits for a server it started to listen before it runs the node itself.
SERVER_START_WAIT = 3.0
# How long the server may take to report the status of a node that has ended.
STATUS_WAIT = 5.0
FORWARDED_SIGNALS = (
    signal.SIGINT,
    signal.SIGTERM,
    signal.SIGHUP,
    signal.SIGQUIT,
    signal.SIGUSR1,
    signal.SIGUSR2,
)


def start_node(target: str, *args: Any) -> None:
    """Run the node ``target`` ("module:function", called with ``args``), forked by the server
    when one can serve, else here; exits with the node's status."""
    name = server_link.server_name()
    # A debugger, profiler or coverage tool that watches the script must see the node run in it.
    watched = sys.gettrace() is not None or sys.getprofile() is not None or "coverage" in sys.modules
    status = None if name is None or watched else _run_forked(name, target, list(args))
    if status is None:
        _run_here(target, args)
    else:
        _exit_as(status)


def _run_here(target: str, args: Any) -> None:
    module, function = target.split(":", 1)
    getattr(importlib.import_module(module), function)(*args)


class _Forwarder:
    """Passes the signals the script gets to the node, once the node's pid is known."""

    def __init__(self) -> None:
        self.pid: int | None = None
        self.pending: list[int] = []
        self.previous: dict[int, Any] = {
            number: signal.signal(number, self._received) for number in FORWARDED_SIGNALS
        }

    def _received(self, number: int, _frame: object) -> None:
        if self.pid is None:
            self.pending.append(number)
        else:
            _send_signal(self.pid, number)

    def node_started(self, pid: int) -> None:
        self.pid = pid
        for number in self.pending:
            _send_signal(pid, number)
        self.pending.clear()

    def give_back(self) -> None:
        """The node was not forked: the script's own handlers, and the signals that came meanwhile."""
        for number, handler in self.previous.items():
            signal.signal(number, handler)
        for number in self.pending:
            os.kill(os.getpid(), number)


def _send_signal(pid: int, number: int) -> None:
    # A node that has just ended has no one to signal; the server reports how it ended.
    with contextlib.suppress(ProcessLookupError):
        os.kill(pid, number)


def _run_forked(name: str, target: str, args: list[Any]) -> int | None:
    """The node's exit status (negative: the signal that ended it), or None if it was not forked."""
    forwarder = _Forwarder()
    try:
        forked = _fork_node(name, target, args)
    except OSError as error:
        print(f"fork server: {error}; starting the node in this process", file=sys.stderr)
        forked = None
    if forked is None:
        forwarder.give_back()
        return None
    link, pid = forked
    forwarder.node_started(pid)
    status = _follow(link, pid)
    if status is None:
        forwarder.give_back()
    return status


def _fork_node(name: str, target: str, args: list[Any]) -> tuple[socket.socket, int] | None:
    """The link to the server and the pid of the node it forked; None if no server forked it."""
    request = {
        "target": target,
        "args": args,
        "argv": sys.argv,
        "env": dict(os.environ),
        "cwd": os.getcwd(),
        "path": sys.path,
        "process": process_settings.read(),
    }
    modules = list(dict.fromkeys([*PRELOAD, target.split(":", 1)[0]]))
    # A stale server stops listening as it answers, so the second try starts a fresh one.
    for _ in range(2):
        link = _connect(name, modules)
        if link is None:
            return None
        reply = _ask(link, request)
        if reply is not None and "pid" in reply:
            return link, int(reply["pid"])
        link.close()
        # The node may say it cannot take the script's settings before the server says it forked it.
        if reply is not None and ("error" in reply or "unfit" in reply):
            _say_not_forked(reply)
            return None
    return None


def _say_not_forked(reply: dict[str, Any]) -> None:
    reason = reply["error"] if "error" in reply else f"the node cannot take {reply['unfit']}"
    print(f"fork server: {reason}; starting the node in this process", file=sys.stderr)


def _connect(name: str, modules: list[str]) -> socket.socket | None:
    link = _try_connect(name)
    if link is not None:
        return link
    _start_server(name, modules)
    deadline = time.monotonic() + SERVER_START_WAIT
    while time.monotonic() < deadline:
        time.sleep(0.005)
        link = _try_connect(name)
        if link is not None:
            return link
    return None


def _try_connect(name: str) -> socket.socket | None:
    link = server_link.new_socket()
    try:
        link.connect(server_link.address(name))
    except (ConnectionRefusedError, FileNotFoundError):
        link.close()
        return None
    return link


def _ask(link: socket.socket, request: dict[str, Any]) -> dict[str, Any] | None:
    streams = [fd for fd in server_link.STREAMS if _is_open(fd)]
    server_link.send(link, {**request, "streams": streams}, streams)
    try:
        reply, _ = server_link.receive(link)
    except (ConnectionResetError, ValueError):
        return None
    return reply


def _is_open(fd: int) -> bool:
    try:
        os.fstat(fd)
    except OSError:
        return False
    return True


def _start_server(name: str, modules: list[str]) -> None:
    """Start a server detached from this script (its own session, not this process's child), so
    that it outlives the script and roslaunch's signals to the script's process group miss it."""
    middle = os.fork()
    if middle:
        os.waitpid(middle, 0)
        return
    try:
        os.setsid()
        if os.fork() == 0:
            quiet = os.open(os.devnull, os.O_RDWR)
            for fd in server_link.STREAMS:
                os.dup2(quiet, fd)
            os.chdir("/")
            # One BLAS thread: a process forks cleanly only without other threads.
            environment = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
            command = [sys.executable, "-m", "plp_rosplan.node_start.fork_server", name, *modules]
            os.execve(sys.executable, command, environment)
    finally:
        os._exit(0)


def _follow(link: socket.socket, pid: int) -> int | None:
    """Wait for the forked node to end: its status as the server reports it, or None when the node
    could not take the script's process settings and did not run."""
    try:
        watch: int | None = os.pidfd_open(pid)
    except OSError:
        watch = None  # it has already ended: the server's report follows
    waited_on: list[socket.socket | int] = [link] if watch is None else [link, watch]
    ready, _, _ = select.select(waited_on, [], [])
    # Either the link speaks (a report, or the server's end) or the node ended and its report is due.
    if link in ready or select.select([link], [], [], STATUS_WAIT)[0]:
        try:
            report, _ = server_link.receive(link)
        except (OSError, ValueError):
            report = None
        if report is not None and "unfit" in report:
            _say_not_forked(report)
            link.close()
            return None
        if report is not None:
            return int(report["exit"])
        if watch is not None:
            select.select([watch], [], [])  # the server is gone: the node's end is all there is to see
    print(f"fork server: no exit status came for node {pid}; exiting with 1", file=sys.stderr)
    return 1


def _exit_as(status: int) -> None:
    if status >= 0:
        sys.exit(status)
    if -status in FORWARDED_SIGNALS:
        signal.signal(-status, signal.SIG_DFL)
    os.kill(os.getpid(), -status)
    sys.exit(128 - status)
