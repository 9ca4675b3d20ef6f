"""The fork server: imports the modules every node needs once, then forks a node for each script.

``python -m plp_rosplan.node_start.fork_server NAME MODULE...`` claims the name ``NAME`` (a lock
in the user's private socket folder, see :mod:`.server_link`), imports the modules, then listens
on the socket ``NAME`` in that folder and forks one process per request.  Scripts that come while it
imports find the name claimed and wait for the socket.  The forked process becomes the script's
node: it takes over the script's standard streams, environment, arguments, module path, working
folder and process settings (:mod:`.process_settings`), resets what rospy worked out from the
server's own arguments and environment at import, and runs the node's function; it dies if the
script dies.  The server reports each node's exit status to its script, and the node reports the
status its function ended with itself, for when the server is gone.

Only the server's own user is served: a connection from any other process is closed before
anything is read from it.  Each request is read when it arrives, so a script that connects and
says nothing delays no other, and it is served inside an error boundary: a malformed request is
answered with the reason and its descriptors are closed, and the server goes on.

It never serves modules older than the files on disk: a request arriving after one of them changed
is refused as stale, and the server gives up its name, so that the script starts a fresh one.  It
exits once it has had no node and no request for :data:`IDLE_EXIT` seconds.
"""

from __future__ import annotations

import contextlib
import fcntl
import gc
import importlib
import io
import os
import selectors
import signal
import socket
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from typing import Any

from plp_rosplan.node_start import process_settings, server_link

IDLE_EXIT = 30.0
# A script sends its request right after connecting; a connection silent for longer is dropped.
REQUEST_WAIT = 5.0
# Connections accepted and not yet heard from; beyond this the oldest is dropped.
MAX_PENDING = 32
# How long a starting server retries the lock on its name, which a script may hold for an instant
# to see whether a server holds it.
CLAIM_WAIT = 0.2
# Modules whose import-time state comes from the process's arguments or environment: a forked node
# runs them again, in place, with its own (rospy's remappings and namespace).  A maintainer adding
# a module to the preloaded ones (starter.PRELOAD, or what they import) that reads os.environ or
# sys.argv when imported must add it here, or the nodes see the server's values;
# test_process_state_modules.py finds such modules and fails until they are listed here (or, when
# their values are harmless, in its own commented list).
PROCESS_STATE_MODULES = ("rospy.names",)


@dataclass
class NodeRequest:
    """What a forked process needs to become a script's node."""

    link: socket.socket
    streams: dict[int, int]  # standard stream -> the received descriptor for it
    target: str  # "module:function"
    args: list[Any]
    argv: list[str]
    env: dict[str, str]
    cwd: str
    path: list[str]
    process: dict[str, Any]  # the script's process settings (process_settings.read)


class NameClaim:
    """The server's hold on its name: the checked socket folder and a lock in it that only one
    server at a time holds, so that a socket file there is either this server's or a dead one's."""

    def __init__(self, folder: int, name: str, lock: int) -> None:
        self.folder = folder
        self.name = name
        self.lock = lock

    @classmethod
    def take(cls, name: str) -> NameClaim | None:
        """The claim on ``name``, or None when another server holds it; raises
        :class:`server_link.UnsafeFolder` when the socket folder is not private."""
        folder = server_link.open_socket_folder()
        try:
            lock = os.open(
                server_link.lock_file(name),
                os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC,
                0o600,
                dir_fd=folder,
            )
        except OSError:
            os.close(folder)
            raise
        deadline = time.monotonic() + CLAIM_WAIT
        while True:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() > deadline:
                    os.close(lock)
                    os.close(folder)
                    return None
                time.sleep(0.01)
        # Left by a server that was killed: no live server holds the name.
        with contextlib.suppress(FileNotFoundError):
            os.unlink(server_link.socket_file(name), dir_fd=folder)
        return cls(folder, name, lock)

    def listen(self) -> socket.socket:
        listener = server_link.new_socket()
        listener.bind(server_link.address(self.folder, self.name))
        listener.listen(64)
        return listener

    def release(self) -> None:
        """Free the name for a fresh server: the socket file goes before the lock does."""
        with contextlib.suppress(OSError):
            os.unlink(server_link.socket_file(self.name), dir_fd=self.folder)
        self.leave()

    def leave(self) -> None:
        """Let go of the lock and the folder without touching the socket (a forked node does)."""
        os.close(self.lock)
        os.close(self.folder)


class ForkServer:
    def __init__(
        self, listener: socket.socket, module_files: dict[str, int], claim: NameClaim | None = None
    ) -> None:
        self.listener: socket.socket | None = listener
        self.claim = claim
        self.module_files = module_files
        self.nodes: dict[int, socket.socket] = {}  # pid -> the link to its script
        # connections not yet heard from -> when they are dropped; oldest first
        self.pending: dict[socket.socket, float] = {}
        self.last_activity = time.monotonic()
        self.selector = selectors.DefaultSelector()
        self.wake_read, self.wake_write = os.pipe()
        os.set_blocking(self.wake_read, False)
        os.set_blocking(self.wake_write, False)

    def serve(self) -> NodeRequest | None:
        """Serve until idle; returns only in a forked node, with its request."""
        signal.set_wakeup_fd(self.wake_write)
        signal.signal(signal.SIGCHLD, lambda *_: None)
        assert self.listener is not None
        self.listener.setblocking(False)
        self.selector.register(self.listener, selectors.EVENT_READ)
        self.selector.register(self.wake_read, selectors.EVENT_READ)
        while self.listener is not None or self.nodes:
            events = self.selector.select(self._timeout())
            for key, _ in events:
                if key.fileobj is self.wake_read:
                    self._drain_wakeups()
                    self._reap()
                elif key.fileobj is self.listener:
                    self._accept()
                elif key.fileobj in self.pending:
                    assert isinstance(key.fileobj, socket.socket)
                    request = self._serve_request(key.fileobj)
                    if request is not None:
                        return request
            self._drop_silent()
            if self._idle():
                break
        self._stop_listening()
        return None

    def _timeout(self) -> float | None:
        now = time.monotonic()
        deadlines = list(self.pending.values())[:1]
        if not self.nodes:
            deadlines.append(self.last_activity + IDLE_EXIT)
        return max(0.0, min(deadlines) - now) if deadlines else None

    def _idle(self) -> bool:
        quiet = not self.nodes and not self.pending
        return quiet and time.monotonic() >= self.last_activity + IDLE_EXIT

    def _accept(self) -> None:
        assert self.listener is not None
        try:
            link, _ = self.listener.accept()
        except OSError:
            return
        self.last_activity = time.monotonic()
        try:
            _pid, uid, _gid = server_link.peer_credentials(link)
        except OSError:
            uid = -1
        if uid != os.geteuid():
            # Nothing of another user's is read: not the request, not the descriptors it carries.
            link.close()
            return
        if len(self.pending) >= MAX_PENDING:
            self._drop(next(iter(self.pending)))
        link.setblocking(False)
        self.pending[link] = self.last_activity + REQUEST_WAIT
        self.selector.register(link, selectors.EVENT_READ)

    def _drop(self, link: socket.socket) -> None:
        del self.pending[link]
        self.selector.unregister(link)
        link.close()

    def _drop_silent(self) -> None:
        now = time.monotonic()
        for link in [link for link, deadline in self.pending.items() if deadline <= now]:
            self._drop(link)

    def _serve_request(self, link: socket.socket) -> NodeRequest | None:
        """Read and serve one script's request: any failure is that request's alone."""
        del self.pending[link]
        self.selector.unregister(link)
        self.last_activity = time.monotonic()
        fds: list[int] = []
        try:
            message, fds = server_link.receive(link)
            if message is None:
                link.close()
                return None
            request = _request_from(link, message, fds)
            if self._stale():
                self._stop_listening()
                self._answer(link, {"stale": True}, fds)
                return None
            return self._fork(request)
        except (KeyError, TypeError, ValueError) as error:
            self._answer(link, {"error": f"malformed request ({error})"}, fds)
        except Exception as error:  # a request the checks did not foresee still leaves the server up
            self._answer(link, {"error": f"cannot serve the request ({type(error).__name__}: {error})"}, fds)
        return None

    def _fork(self, request: NodeRequest) -> NodeRequest | None:
        request.link.setblocking(True)
        pid = os.fork()
        if pid == 0:
            try:
                self._leave_to_node(request)
            except BaseException:
                os._exit(70)  # never a second server
            return request
        for fd in request.streams.values():
            os.close(fd)
        self.nodes[pid] = request.link
        # If the script is gone, the node sees its link close and ends.
        with contextlib.suppress(OSError):
            server_link.send(request.link, {"pid": pid})
        return None

    def _leave_to_node(self, request: NodeRequest) -> None:
        """In the forked node: drop everything of the server's but the node's own link."""
        signal.set_wakeup_fd(-1)
        signal.signal(signal.SIGCHLD, signal.SIG_DFL)
        self.selector.close()
        if self.listener is not None:
            self.listener.close()
        if self.claim is not None:
            self.claim.leave()
        for link in [*self.nodes.values(), *self.pending]:
            link.close()
        os.close(self.wake_read)
        os.close(self.wake_write)

    def _reap(self) -> None:
        while self.nodes:
            try:
                pid, status = os.waitpid(-1, os.WNOHANG)
            except ChildProcessError:
                return
            if pid == 0:
                return
            link = self.nodes.pop(pid, None)
            if link is not None:
                self._answer(link, {"exit": os.waitstatus_to_exitcode(status)})
            self.last_activity = time.monotonic()

    def _drain_wakeups(self) -> None:
        try:
            while os.read(self.wake_read, 512):
                pass
        except BlockingIOError:
            pass

    def _stale(self) -> bool:
        for path, mtime in self.module_files.items():
            try:
                if os.stat(path).st_mtime_ns != mtime:
                    return True
            except OSError:
                return True
        return False

    def _stop_listening(self) -> None:
        """Free the name for a fresh server; keep reporting on the nodes already running.  The
        scripts still waiting to be heard are sent to that fresh server."""
        if self.listener is not None:
            self.selector.unregister(self.listener)
            self.listener.close()
            self.listener = None
            if self.claim is not None:
                self.claim.release()
                self.claim = None
        for link in list(self.pending):
            del self.pending[link]
            self.selector.unregister(link)
            self._answer(link, {"stale": True})

    @staticmethod
    def _answer(link: socket.socket, message: dict[str, Any], fds: list[int] | None = None) -> None:
        for fd in fds or ():
            with contextlib.suppress(OSError):
                os.close(fd)
        with contextlib.suppress(OSError):
            link.setblocking(True)
            server_link.send(link, message)
        link.close()


def _request_from(link: socket.socket, message: dict[str, Any], fds: list[int]) -> NodeRequest:
    """The request in ``message``; raises ValueError naming the first field that is not as the
    script sends it.  The descriptors stay the caller's to close when it raises."""
    streams = message.get("streams")
    if not isinstance(streams, list) or not all(type(s) is int for s in streams):
        raise ValueError(f"'streams': expected a list of stream numbers, got {streams!r}")
    if len(set(streams)) != len(streams) or not set(streams) <= set(server_link.STREAMS):
        raise ValueError(f"'streams' {streams}: each of {list(server_link.STREAMS)} at most once")
    if len(streams) != len(fds):
        raise ValueError(f"{len(fds)} descriptors for the streams {streams}")
    target = _field(message, "target", str)
    module, _, function = target.partition(":")
    if not module or not function:
        raise ValueError(f"target {target!r} is not module:function")
    return NodeRequest(
        link=link,
        streams=dict(zip(streams, fds)),
        target=target,
        args=_field(message, "args", list),
        argv=_strings(message, "argv"),
        env=_string_map(message, "env"),
        cwd=_field(message, "cwd", str),
        path=_strings(message, "path"),
        process=process_settings.check(_field(message, "process", dict)),
    )


def _field(message: dict[str, Any], name: str, kind: type) -> Any:
    if name not in message:
        raise ValueError(f"{name!r}: missing")
    value = message[name]
    if not isinstance(value, kind):
        raise ValueError(f"{name!r}: expected {kind.__name__}, got {type(value).__name__}")
    return value


def _strings(message: dict[str, Any], name: str) -> list[str]:
    value = _field(message, name, list)
    if not all(isinstance(v, str) for v in value):
        raise ValueError(f"{name!r}: expected a list of strings")
    return value


def _string_map(message: dict[str, Any], name: str) -> dict[str, str]:
    value = _field(message, name, dict)
    if not all(isinstance(k, str) and isinstance(v, str) for k, v in value.items()):
        raise ValueError(f"{name!r}: expected an object of strings")
    return value


def run_node(request: NodeRequest) -> None:
    """Become the script's node and run it; report the status its function ended with on the link
    (for the script, should the server be gone), then end as it would have."""
    try:
        become_node(request)
    except SystemExit as end:
        _report_status(request.link, _status_of(end.code))
        raise
    except KeyboardInterrupt:
        _report_status(request.link, -signal.SIGINT)  # Python ends by SIGINT on an uncaught one
        raise
    except BaseException:
        _report_status(request.link, 1)
        raise
    _report_status(request.link, 0)


def _status_of(code: object) -> int:
    if code is None:
        return 0
    if isinstance(code, int):
        return code & 0xFF
    return 1  # Python prints any other exit value and ends with 1


def _report_status(link: socket.socket, status: int) -> None:
    with contextlib.suppress(OSError):
        server_link.send(link, {"node_exit": status})


def become_node(request: NodeRequest) -> None:
    """Turn this forked process into the script's node and run it."""
    os.setsid()
    unfit = process_settings.take(request.process)
    if unfit is not None:
        server_link.send(request.link, {"unfit": unfit})
        os._exit(0)
    for stream, fd in request.streams.items():
        os.dup2(fd, stream)
        os.close(fd)
    os.chdir(request.cwd)
    os.environ.clear()
    os.environ.update(request.env)
    time.tzset()
    tempfile.tempdir = None
    sys.argv = request.argv
    sys.path[:] = request.path
    _reopen_standard_streams()
    _name_process(request.argv)
    threading.Thread(target=_end_with_script, args=(request.link,), name="script-link", daemon=True).start()
    for name in PROCESS_STATE_MODULES:
        if name in sys.modules:
            importlib.reload(sys.modules[name])
    module, function = request.target.split(":", 1)
    getattr(importlib.import_module(module), function)(*request.args)


def _reopen_standard_streams() -> None:
    """Streams buffered as a fresh interpreter buffers them, now on the script's descriptors: stdout
    by line on a terminal and by block otherwise, stderr by line, both unbuffered under
    ``PYTHONUNBUFFERED``."""
    unbuffered = bool(os.environ.get("PYTHONUNBUFFERED"))
    for fd, name in ((0, "stdin"), (1, "stdout"), (2, "stderr")):
        old = getattr(sys, name)
        encoding, errors = getattr(old, "encoding", None), getattr(old, "errors", None)
        try:
            raw = io.FileIO(fd, "r" if fd == 0 else "w", closefd=False)
        except OSError:
            continue  # the script has no such stream
        stream: io.TextIOWrapper
        if fd == 0:
            stream = io.TextIOWrapper(io.BufferedReader(raw), encoding=encoding, errors=errors)
        else:
            stream = io.TextIOWrapper(
                raw if unbuffered else io.BufferedWriter(raw),
                encoding=encoding,
                errors=errors,
                line_buffering=fd == 2 or raw.isatty(),
                write_through=unbuffered,
            )
        setattr(sys, name, stream)
        setattr(sys, f"__{name}__", stream)


def _name_process(argv: list[str]) -> None:
    """Show the node's name in ps and top, which read the process name, not the server's."""
    names = [a.split(":=", 1)[1] for a in argv if a.startswith("__name:=")]
    name = names[0] if names else os.path.basename(argv[0]) if argv else "node"
    try:
        with open("/proc/self/comm", "w", encoding="utf-8") as comm:
            comm.write(name[:15])
    except OSError:
        pass


def _end_with_script(link: socket.socket) -> None:
    """The script is the process roslaunch manages: when it is gone (killed), the node goes too."""
    try:
        while link.recv(64):
            pass
    except OSError:
        pass
    os.kill(os.getpid(), signal.SIGKILL)


def preload(modules: list[str]) -> dict[str, int]:
    """Import ``modules`` (a module that fails is left for the node to import, and report); the
    files of everything then imported, with their modification times."""
    for name in modules:
        try:
            importlib.import_module(name)
        except Exception:  # the node imports it again and reports the error itself
            continue
    files: dict[str, int] = {}
    for module in list(sys.modules.values()):
        path = getattr(module, "__file__", None)
        if isinstance(path, str):
            try:
                files[path] = os.stat(path).st_mtime_ns
            except OSError:
                continue
    return files


def main(argv: list[str] | None = None) -> None:
    name, *modules = sys.argv[1:] if argv is None else argv
    try:
        claim = NameClaim.take(name)
    except (server_link.UnsafeFolder, OSError):
        return  # the script that started this server finds none, says why and runs its node
    if claim is None:
        return  # another server has the name; the scripts use that one
    if sys.path and sys.path[0] in ("", os.getcwd()):
        del sys.path[0]  # the folder the server was started in is not the nodes' to import from
    module_files = preload(modules)
    # Objects imported once are never collected: keep the collector from touching (and so
    # copying) their memory in every node.
    gc.freeze()
    request = ForkServer(claim.listen(), module_files, claim).serve()
    if request is not None:
        run_node(request)


if __name__ == "__main__":
    main()
