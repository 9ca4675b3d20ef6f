"""The link between a node script and the fork server: where the server listens, and its messages.

One server serves every script that would import the same modules from the same files: its socket
name is made from the user, the Python executable, version and flags, and the environment's
``PYTHON*`` and ``LD_*`` settings, so two workspaces (or virtual environments, or library paths)
never share one.  The socket is a file in a folder only its user can enter
(:func:`open_socket_folder`), so no one else can connect, plant a socket or take the name; the
server and the script still check each other's user on every connection
(:func:`peer_credentials`).  Both reach the folder through the descriptor they checked it on
(:func:`address`), so the folder cannot be swapped after the check, and the address stays within
the length limit of a socket address however long the folder's path is.  The socket is a
sequenced-packet one, so each message arrives whole, with the standard streams' file descriptors it
carries.

Messages are JSON objects:
- script -> server: ``{"target", "args", "argv", "env", "cwd", "path", "process", "streams"}`` with
  the file descriptors of the standard streams listed in ``streams``;
- server -> script: ``{"pid"}`` once the node is forked, then ``{"exit"}`` (the status, negative for
  a signal, as :func:`os.waitstatus_to_exitcode` gives it); or ``{"stale": true}`` when the server's
  modules changed on disk since it imported them, or ``{"error"}`` when it cannot fork the node;
- forked node -> script: ``{"unfit"}`` when it could not take the script's process settings and
  ended without running, and ``{"node_exit"}`` with the status its function ended with, which the
  script uses when the server is gone before it could report.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import socket
import stat
import struct
import sys
import zlib
from typing import Any

# Set to "off" to start every node in its own process, or to a name to use that server.
SERVER_VARIABLE = "PLP_ROSPLAN_FORK_SERVER"
# Large enough for a request with the whole environment; a sequenced packet is read whole.
MAX_MESSAGE = 1 << 20
STREAMS = (0, 1, 2)
# A name used as it is for the socket's file; any other (too long, or with other characters) is hashed.
_PLAIN_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,79}")
_CREDENTIALS = struct.Struct("3i")  # struct ucred: pid, uid, gid


class UnsafeFolder(Exception):
    """The socket folder is not one only this user can enter: no fork server is used."""


def server_name() -> str | None:
    """The socket name of the server for this interpreter, or None when the user turned it off."""
    chosen = os.environ.get(SERVER_VARIABLE, "")
    if chosen == "off":
        return None
    if chosen:
        return chosen
    # What decides how the interpreter imports and loads: its own settings and those of the loader.
    settings = sorted(f"{k}={v}" for k, v in os.environ.items() if k.startswith(("PYTHON", "LD_")))
    identity = "\n".join([sys.executable, sys.version, repr(sys.flags), *settings])
    return f"plp_rosplan-fork-server-{os.getuid()}-{zlib.crc32(identity.encode()):08x}"


def socket_folder_path() -> str:
    """The folder the user's servers listen in: in the user's runtime folder when the system gave
    one (a private folder that is emptied at log-out), else in the user's cache folder."""
    runtime = os.environ.get("XDG_RUNTIME_DIR", "")
    if runtime and _is_private(runtime):
        return os.path.join(runtime, "plp_rosplan")
    cache = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(cache, "plp_rosplan", "fork_server")


def open_socket_folder() -> int:
    """A descriptor of the socket folder, made if missing, once checked to be a real folder (not a
    link) of this user that no one else may enter; raises :class:`UnsafeFolder` saying why not."""
    path = socket_folder_path()
    try:
        os.makedirs(os.path.dirname(path), mode=0o700, exist_ok=True)
        with contextlib.suppress(FileExistsError):
            os.mkdir(path, 0o700)
        folder = os.open(path, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC)
    except OSError as error:
        raise UnsafeFolder(f"cannot use the socket folder {path} ({error.strerror})") from error
    found = os.fstat(folder)
    if found.st_uid != os.geteuid() or found.st_mode & 0o077:
        os.close(folder)
        raise UnsafeFolder(
            f"the socket folder {path} is owned by uid {found.st_uid} with mode "
            f"{stat.S_IMODE(found.st_mode):o}; it must be this user's ({os.geteuid()}) with mode 700 "
            "(remove it, and it is made anew)"
        )
    return folder


def _is_private(path: str) -> bool:
    try:
        found = os.lstat(path)
    except OSError:
        return False
    return stat.S_ISDIR(found.st_mode) and found.st_uid == os.geteuid() and not found.st_mode & 0o077


def socket_file(name: str) -> str:
    """The name of the socket's file in the socket folder."""
    if _PLAIN_NAME.fullmatch(name):
        return name
    data = name.encode()
    return f"server-{zlib.crc32(data):08x}{zlib.adler32(data):08x}"


def lock_file(name: str) -> str:
    """The file the one server of ``name`` holds locked while it listens or starts to."""
    return socket_file(name) + ".lock"


def address(folder: int, name: str) -> str:
    """The socket address of the server ``name`` through the descriptor of its checked folder."""
    return f"/proc/self/fd/{folder}/{socket_file(name)}"


def socket_path(name: str) -> str:
    """Where the socket of the server ``name`` is, as people see it (for messages and tests)."""
    return os.path.join(socket_folder_path(), socket_file(name))


def new_socket() -> socket.socket:
    return socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET)


def peer_credentials(link: socket.socket) -> tuple[int, int, int]:
    """The pid, user and group of the process at the other end of ``link``, as the kernel saw them
    when it connected (the script) or started listening (the server)."""
    return _CREDENTIALS.unpack(link.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, _CREDENTIALS.size))


def send(link: socket.socket, message: dict[str, Any], fds: list[int] | None = None) -> None:
    data = json.dumps(message).encode()
    if fds:
        socket.send_fds(link, [data], fds)
    else:
        link.sendall(data)


def receive(link: socket.socket, max_fds: int = len(STREAMS)) -> tuple[dict[str, Any] | None, list[int]]:
    """The next message and the file descriptors it carried; None when the other side closed.
    Raises ValueError for a message that is cut short, carries too many descriptors, or is not a
    JSON object, having closed the descriptors it carried."""
    data, fds, flags, _address = socket.recv_fds(link, MAX_MESSAGE, max_fds)
    try:
        if flags & socket.MSG_TRUNC:
            raise ValueError(f"fork server link: a message longer than {MAX_MESSAGE} bytes")
        if flags & socket.MSG_CTRUNC:
            raise ValueError(f"fork server link: a message with more than {max_fds} file descriptors")
        try:
            message = json.loads(data) if data else None
        except (ValueError, RecursionError):
            message = None
        if not isinstance(message, dict):
            if data:
                raise ValueError(f"fork server link: expected a JSON object, got {data[:80]!r}")
            for fd in fds:
                os.close(fd)
            return None, []
    except ValueError:
        for fd in fds:
            os.close(fd)
        raise
    return message, fds
