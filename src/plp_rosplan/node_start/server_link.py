"""The link between a node script and the fork server: where the server listens, and its messages.

One server serves every script that would import the same modules from the same files: its socket
name is made from the user, the Python executable, version and flags, and the environment's
``PYTHON*`` and ``LD_*`` settings, so two workspaces (or virtual environments, or library paths)
never share one.  The socket is a Linux abstract socket, so no file is left behind, and a
sequenced-packet one, so each message arrives whole, with the standard streams' file descriptors
it carries.

Messages are JSON objects:
- script -> server: ``{"target", "args", "argv", "env", "cwd", "path", "process", "streams"}`` with
  the file descriptors of the standard streams listed in ``streams``;
- server -> script: ``{"pid"}`` once the node is forked, then ``{"exit"}`` (the status, negative for
  a signal, as :func:`os.waitstatus_to_exitcode` gives it); or ``{"stale": true}`` when the server's
  modules changed on disk since it imported them, or ``{"error"}`` when it cannot fork the node;
- forked node -> script: ``{"unfit"}`` (before the server's ``{"exit"}``) when it could not take
  the script's process settings and ended without running.
"""

from __future__ import annotations

import json
import os
import socket
import sys
import zlib
from typing import Any

# Set to "off" to start every node in its own process, or to a name to use that server.
SERVER_VARIABLE = "PLP_ROSPLAN_FORK_SERVER"
# Large enough for a request with the whole environment; a sequenced packet is read whole.
MAX_MESSAGE = 1 << 20
STREAMS = (0, 1, 2)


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


def new_socket() -> socket.socket:
    return socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET)


def address(name: str) -> str:
    """The abstract-namespace address of ``name``."""
    return "\0" + name


def send(link: socket.socket, message: dict[str, Any], fds: list[int] | None = None) -> None:
    data = json.dumps(message).encode()
    if fds:
        socket.send_fds(link, [data], fds)
    else:
        link.sendall(data)


def receive(link: socket.socket) -> tuple[dict[str, Any] | None, list[int]]:
    """The next message and the file descriptors it carried; None when the other side closed."""
    data, fds, _flags, _address = socket.recv_fds(link, MAX_MESSAGE, len(STREAMS))
    try:
        message = json.loads(data)
    except ValueError:
        message = None
    if not isinstance(message, dict):
        for fd in fds:
            os.close(fd)
        if data:
            raise ValueError(f"fork server link: expected a JSON object, got {data[:80]!r}")
        return None, []
    return message, fds
