"""What the ROS benchmarks share: a ROS master of their own on a free port, the child processes
(nodes) they start, all stopped when the benchmark ends, and the CPU time of a process and of the
nodes a fork server forked."""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
from pathlib import Path

TICKS = os.sysconf("SC_CLK_TCK")
FORK_SERVER_MODULE = b"plp_rosplan.node_start.fork_server"


def cpu_seconds(pid: int, children: bool = False) -> float:
    """user + system time of ``pid``; with ``children``, plus that of its children it has waited for."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    ticks = int(fields[11]) + int(fields[12])
    if children:
        ticks += int(fields[13]) + int(fields[14])
    return ticks / TICKS


def fork_server_pids(name: str) -> list[int]:
    """The fork server processes serving under the name ``name``."""
    pids = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            with contextlib.suppress(OSError):
                command = (entry / "cmdline").read_bytes().split(b"\0")
                if name.encode() in command and FORK_SERVER_MODULE in command:
                    pids.append(int(entry.name))
    return pids


def forked_nodes(name: str) -> list[int]:
    """The nodes the fork server ``name`` forked that still run."""
    servers = set(fork_server_pids(name))
    nodes = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            with contextlib.suppress(OSError, ValueError):
                if int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1]) in servers:
                    nodes.append(int(entry.name))
    return nodes


def node_cpu_seconds(script_pid: int, fork_server: str) -> float:
    """CPU time of a node script and, if the fork server ``fork_server`` forked its node ("off":
    none), of the nodes it forked (the benchmarks start one node at a time)."""
    forked = [] if fork_server == "off" else forked_nodes(fork_server)
    return cpu_seconds(script_pid) + sum(cpu_seconds(pid) for pid in forked)


def stop_fork_server(name: str) -> None:
    for pid in fork_server_pids(name):
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGTERM)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Processes:
    def __init__(self):
        self.children: list[subprocess.Popen] = []

    def start(self, args: list[str], env: dict[str, str] | None = None) -> subprocess.Popen:
        child = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        self.children.append(child)
        return child

    def stop(self, child: subprocess.Popen) -> None:
        child.terminate()
        try:
            child.wait(timeout=10)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait()
        self.children.remove(child)

    def stop_all(self) -> None:
        for child in reversed(list(self.children)):
            self.stop(child)

    def start_master(self) -> None:
        """A roscore on a free port, so a benchmark never meets another run's nodes."""
        port = free_port()
        os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{port}"
        self.start(["roscore", "-p", str(port)])
