"""The fork server: imports the modules every node needs once, then forks a node for each script.

``python -m plp_rosplan.node_start.fork_server NAME MODULE...`` listens on the abstract socket
``NAME`` at once (so scripts can queue their requests while it imports), imports the modules, and
forks one process per request.  The forked process becomes the script's node: it takes over the
script's standard streams, environment, arguments, module path, working folder and process
settings (:mod:`.process_settings`), resets what
rospy worked out from the server's own arguments and environment at import, and runs the node's
function; it dies if the script dies.  The server reports each node's exit status to its script.

It never serves modules older than the files on disk: a request arriving after one of them changed
is refused as stale, and the server stops listening, so that the script starts a fresh one.  It
exits once it has had no node and no request for :data:`IDLE_EXIT` seconds.
"""

from __future__ import annotations

import contextlib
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
# A script sends its request right after connecting; one that does not must not stall the others.
REQUEST_WAIT = 5.0
# Modules whose import-time state comes from the process's arguments or environment: a forked node
# runs them again, in place, with its own (rospy's remappings and namespace).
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


class ForkServer:
    def __init__(self, listener: socket.socket, module_files: dict[str, int]) -> None:
        self.listener: socket.socket | None = listener
        self.module_files = module_files
        self.nodes: dict[int, socket.socket] = {}  # pid -> the link to its script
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
        self.selector.register(self.listener, selectors.EVENT_READ)
        self.selector.register(self.wake_read, selectors.EVENT_READ)
        while self.listener is not None or self.nodes:
            timeout = None if self.nodes else max(0.0, self.last_activity + IDLE_EXIT - time.monotonic())
            events = self.selector.select(timeout)
            if not events and not self.nodes:
                return None
            for key, _ in events:
                if key.fileobj is self.wake_read:
                    self._drain_wakeups()
                    self._reap()
                elif self.listener is not None:
                    self.last_activity = time.monotonic()
                    request = self._accept()
                    if request is not None:
                        return request
        return None

    def _accept(self) -> NodeRequest | None:
        assert self.listener is not None
        try:
            link, _ = self.listener.accept()
        except OSError:
            return None
        try:
            link.settimeout(REQUEST_WAIT)
            message, fds = server_link.receive(link)
            link.settimeout(None)
        except (OSError, ValueError):
            link.close()
            return None
        if message is None:
            link.close()
            return None
        try:
            request = _request_from(link, message, fds)
        except (KeyError, TypeError, ValueError) as error:
            self._answer(link, {"error": f"malformed request ({error})"}, fds)
            return None
        if self._stale():
            self._stop_listening()
            self._answer(link, {"stale": True}, fds)
            return None
        return self._fork(request)

    def _fork(self, request: NodeRequest) -> NodeRequest | None:
        try:
            pid = os.fork()
        except OSError as error:
            self._answer(request.link, {"error": f"cannot fork: {error}"}, list(request.streams.values()))
            return None
        if pid == 0:
            self._leave_to_node(request)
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
        for link in self.nodes.values():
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
        """Free the socket name for a fresh server; keep reporting on the nodes already running."""
        if self.listener is not None:
            self.selector.unregister(self.listener)
            self.listener.close()
            self.listener = None

    @staticmethod
    def _answer(link: socket.socket, message: dict[str, Any], fds: list[int] | None = None) -> None:
        for fd in fds or ():
            os.close(fd)
        with contextlib.suppress(OSError):
            server_link.send(link, message)
        link.close()


def _request_from(link: socket.socket, message: dict[str, Any], fds: list[int]) -> NodeRequest:
    streams = [int(s) for s in message["streams"]]
    if len(streams) != len(fds) or not set(streams) <= set(server_link.STREAMS):
        raise ValueError(f"{len(fds)} descriptors for the streams {streams}")
    target = str(message["target"])
    if ":" not in target:
        raise ValueError(f"target {target!r} is not module:function")
    return NodeRequest(
        link=link,
        streams=dict(zip(streams, fds)),
        target=target,
        args=list(message["args"]),
        argv=[str(a) for a in message["argv"]],
        env={str(k): str(v) for k, v in dict(message["env"]).items()},
        cwd=str(message["cwd"]),
        path=[str(p) for p in message["path"]],
        process=dict(message["process"]),
    )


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
    listener = server_link.new_socket()
    try:
        listener.bind(server_link.address(name))
    except OSError:
        return  # another server took the name first; the scripts use that one
    listener.listen(64)
    if sys.path and sys.path[0] in ("", os.getcwd()):
        del sys.path[0]  # the folder the server was started in is not the nodes' to import from
    module_files = preload(modules)
    # Objects imported once are never collected: keep the collector from touching (and so
    # copying) their memory in every node.
    gc.freeze()
    request = ForkServer(listener, module_files).serve()
    if request is not None:
        become_node(request)


if __name__ == "__main__":
    main()
