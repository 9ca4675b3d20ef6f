"""What the ROS benchmarks share: a ROS master of their own on a free port, and the child processes
(nodes) they start, all stopped when the benchmark ends."""

from __future__ import annotations

import os
import socket
import subprocess


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Processes:
    def __init__(self):
        self.children: list[subprocess.Popen] = []

    def start(self, args: list[str]) -> subprocess.Popen:
        child = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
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
