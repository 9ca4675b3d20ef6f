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
import fcntl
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
    "plp_rosplan.plp_dispatcher.dispatcher_node",
    "plp_rosplan.monitor.monitor_node",
    "plp_rosplan.mock.sim_modules_node",
)
# How long a script waits for a server that is starting (it holds its name's lock) to listen before
# it runs the node itself; and how long, when the lock is free, for a server it started to take it.
SERVER_START_WAIT = 10.0
SERVER_CLAIM_WAIT = 2.0
# A listening server forks at once: one that has not said it forked the node by then is not used.
REPLY_WAIT = 2.0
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


class NotServed(Exception):
    """Why no fork server runs this script's node: the script says so and runs it itself."""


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
    """Passes the signals the script gets to the node, once the node is known (by a descriptor of
    the process, so a signal never reaches another process that took its pid)."""

    def __init__(self) -> None:
        self.node: int | None = None
        self.pending: list[int] = []
        self.previous: dict[int, Any] = {
            number: signal.signal(number, self._received) for number in FORWARDED_SIGNALS
        }

    def _received(self, number: int, _frame: object) -> None:
        if self.node is None:
            self.pending.append(number)
        else:
            _send_signal(self.node, number)

    def node_started(self, node: int) -> None:
        self.node = node
        for number in self.pending:
            _send_signal(node, number)
        self.pending.clear()

    def give_back(self) -> None:
        """The node was not forked: the script's own handlers, and the signals that came meanwhile."""
        for number, handler in self.previous.items():
            signal.signal(number, handler)
        for number in self.pending:
            os.kill(os.getpid(), number)


def _send_signal(node: int, number: int) -> None:
    # A node that has just ended has no one to signal; the server reports how it ended.
    with contextlib.suppress(ProcessLookupError):
        signal.pidfd_send_signal(node, number)


def _run_forked(name: str, target: str, args: list[Any]) -> int | None:
    """The node's exit status (negative: the signal that ended it), or None if it was not forked."""
    forwarder = _Forwarder()
    try:
        status = _fork_node(name, target, args, forwarder)
    except (NotServed, server_link.UnsafeFolder, OSError) as error:
        print(f"fork server: {error}; starting the node in this process", file=sys.stderr)
        status = None
    if status is None:
        forwarder.give_back()
    return status


def _fork_node(name: str, target: str, args: list[Any], forwarder: _Forwarder) -> int | None:
    """The status of the node the server forked, or None if it did not fork it; raises NotServed
    saying why no server could."""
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
    folder = server_link.open_socket_folder()
    try:
        # A stale server gives up its name as it answers, so the second try starts a fresh one.
        for _ in range(2):
            link, server = _connect(folder, name, modules)
            with link:
                status = _Node(link, server, forwarder).follow(request)
            if status is not _TRY_AGAIN:
                return status
    finally:
        os.close(folder)
    raise NotServed(f"the fork server at {server_link.socket_path(name)} did not fork the node")


_TRY_AGAIN: Any = object()


class _Node:
    """The forked node as the script follows it: the server's and the node's messages on the link."""

    def __init__(self, link: socket.socket, server: int, forwarder: _Forwarder) -> None:
        self.link = link
        self.server = server
        self.forwarder = forwarder
        self.pid: int | None = None
        self.watch: int | None = None  # a descriptor of the node's process, once checked
        self.ended = False  # the watched process has ended
        self.own_report: int | None = None

    def follow(self, request: dict[str, Any]) -> int | None:
        """The node's status; None when it was not forked here; _TRY_AGAIN when the server said
        it is stale or closed the link unanswered."""
        streams = [fd for fd in server_link.STREAMS if _is_open(fd)]
        server_link.send(self.link, {**request, "streams": streams}, streams)
        deadline = time.monotonic() + REPLY_WAIT
        try:
            while True:
                waited: list[Any] = [self.link]
                if self.watch is not None and not self.ended:
                    waited.append(self.watch)
                timeout = None if self.pid is not None else max(0.0, deadline - time.monotonic())
                if self.ended:
                    timeout = max(0.0, deadline - time.monotonic())
                ready, _, _ = select.select(waited, [], [], timeout)
                if not ready:
                    return self._no_report()
                if self.watch in ready:
                    self.ended = True
                    deadline = time.monotonic() + STATUS_WAIT
                    continue
                outcome = self._read()
                if outcome is not None:
                    return None if outcome is _NOT_FORKED else outcome
        finally:
            if self.watch is not None:
                os.close(self.watch)

    def _read(self) -> Any:
        try:
            message, fds = server_link.receive(self.link)
        except (OSError, ValueError):
            message, fds = None, []
        for fd in fds:
            os.close(fd)
        if message is None:
            # The server and the node have both closed the link: neither runs any more.
            if self.pid is None:
                return _TRY_AGAIN
            return self.own_report if self.own_report is not None else self._lost()
        if "exit" in message:
            return int(message["exit"])
        if "node_exit" in message:
            self.own_report = int(message["node_exit"])
        elif "stale" in message:
            return _TRY_AGAIN
        elif "error" in message:
            raise NotServed(str(message["error"]))
        elif "unfit" in message:
            print(
                f"fork server: the node cannot take {message['unfit']}; starting the node in this process",
                file=sys.stderr,
            )
            return _NOT_FORKED
        elif "pid" in message and self.pid is None:
            self.pid = int(message["pid"])
            self.watch = _checked_node(self.pid, self.server)
            if self.watch is not None:
                self.forwarder.node_started(self.watch)
        return None

    def _no_report(self) -> int:
        if self.pid is None:
            raise NotServed(f"the fork server (pid {self.server}) did not answer within {REPLY_WAIT:g} s")
        if self.own_report is not None:
            return self.own_report
        print(f"fork server: no exit status came for node {self.pid}; exiting with 1", file=sys.stderr)
        return 1

    def _lost(self) -> int:
        print(
            f"fork server: node {self.pid} ended without reporting its status and the fork server "
            "that would have is gone (a signal ended the node, or it crashed); exiting with 1",
            file=sys.stderr,
        )
        return 1


_NOT_FORKED: Any = object()


def _checked_node(pid: int, server: int) -> int | None:
    """A descriptor of the process ``pid`` once it is checked to be a child of the server, of this
    user; None when it has already ended (its status follows).  Raises NotServed when it is not
    such a process: the script never signals a process it has not checked."""
    try:
        watch = os.pidfd_open(pid)
    except ProcessLookupError:
        return None
    # Read after the descriptor is open, so the process checked is the one it refers to.
    try:
        with open(f"/proc/{pid}/stat", "rb") as stat:
            parent = int(stat.read().rsplit(b")", 1)[1].split()[1])
        with open(f"/proc/{pid}/status", "rb") as status:
            uid = next(int(line.split()[2]) for line in status if line.startswith(b"Uid:"))
    except (OSError, StopIteration, ValueError, IndexError):
        os.close(watch)
        return None
    if parent != server or uid != os.geteuid():
        os.close(watch)
        raise NotServed(
            f"the fork server (pid {server}) said it forked process {pid}, which is not its child "
            "of this user; the node is not forked"
        )
    return watch


def _connect(folder: int, name: str, modules: list[str]) -> tuple[socket.socket, int]:
    """A link to this user's server ``name`` and the server's pid, starting the server if none has
    the name; raises NotServed when none comes up."""
    connected = _try_connect(folder, name)
    if connected is not None:
        return connected
    started = time.monotonic()
    if not _name_claimed(folder, name):
        _start_server(name, modules)
    while time.monotonic() < started + SERVER_START_WAIT:
        time.sleep(0.005)
        connected = _try_connect(folder, name)
        if connected is not None:
            return connected
        if time.monotonic() > started + SERVER_CLAIM_WAIT and not _name_claimed(folder, name):
            break  # the server it started failed, or gave up the name
    raise NotServed(f"no fork server came to listen at {server_link.socket_path(name)}")


def _try_connect(folder: int, name: str) -> tuple[socket.socket, int] | None:
    link = server_link.new_socket()
    try:
        link.connect(server_link.address(folder, name))
        pid, uid, _gid = server_link.peer_credentials(link)
    except (ConnectionRefusedError, FileNotFoundError):
        link.close()
        return None
    except OSError:
        link.close()
        raise
    if uid != os.geteuid():
        link.close()
        raise NotServed(f"the socket {server_link.socket_path(name)} is served by uid {uid}, not this user")
    return link, pid


def _name_claimed(folder: int, name: str) -> bool:
    """Whether a server holds the lock on ``name`` (is starting, or listens)."""
    try:
        lock = os.open(
            server_link.lock_file(name),
            os.O_RDONLY | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC,
            0o600,
            dir_fd=folder,
        )
    except OSError:
        return False
    try:
        fcntl.flock(lock, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(lock)
    return False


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


def _exit_as(status: int) -> None:
    if status >= 0:
        sys.exit(status)
    if -status in FORWARDED_SIGNALS:
        signal.signal(-status, signal.SIG_DFL)
    os.kill(os.getpid(), -status)
    sys.exit(128 - status)
