"""Fault drills: the coffee demo with one of its processes killed (SIGKILL) at chosen dispatches.

A drill runs ``demo.launch`` against a ROS master of its own (a free port, a ``ROS_HOME`` and a fork
server name of its own, so that it shares nothing with another run on the computer), follows the
demo's execution log, which records every ``/rosplan_plan_dispatcher/action_dispatch`` and
``action_feedback`` message as it comes, and once the N-th dispatched action has started (its
ACTION_ENABLED came: the kill lands while an action runs, the case that loses a feedback) kills the
target: a node by its name (the pid its own ROS API reports), or ``fork_server``, the server that
forked the demo's nodes.  A drill may kill its target again at a later dispatch, the node started
again in its place then.  Each kill is set off by the event, never by a sleep.  It then waits for
the demo to end and reads its summary: delivered or not, the planning attempts, the time the demo
took.  Used by the fault test (``test/machines/demo_faults.py``) and the fault benchmark
(``bench/fault_bench.py``).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import subprocess
import tempfile
import time
import uuid
import xmlrpc.client
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import rosgraph

# The variable that names the fork server a node script uses (node_start.server_link, which sits in
# this package's layer and so is not imported here).
SERVER_VARIABLE = "PLP_ROSPLAN_FORK_SERVER"
FORK_SERVER = "fork_server"  # the target that is no node: the fork server of the demo's nodes
FORK_SERVER_MODULE = b"plp_rosplan.node_start.fork_server"
DELIVERED = "coffee delivered"
ENABLED = 1  # ActionFeedback's ACTION_ENABLED: the dispatched action has started


@dataclass(frozen=True)
class Drill:
    target: str  # a node name (plp_dispatchers, rosplan_knowledge_base, ...) or FORK_SERVER; "" for none
    # kill once each of these dispatched actions runs (1: the first), in increasing order
    dispatches: tuple[int, ...] = (1,)
    seed: int = 0

    def __post_init__(self) -> None:
        points = list(self.dispatches)
        if not points or points != sorted(set(points)) or points[0] < 1:
            raise ValueError(f"kill points {self.dispatches}: give increasing dispatch numbers from 1")

    @property
    def at(self) -> str:
        """The kill points as the fault table prints them: ``1``, ``1+6``."""
        return "+".join(map(str, self.dispatches))

    def label(self) -> str:
        if not self.target:
            return "no kill"
        points = " and ".join(map(str, self.dispatches))
        return f"{self.target} at dispatch{'es' if len(self.dispatches) > 1 else ''} {points}"


@dataclass(frozen=True)
class DrillResult:
    drill: Drill
    delivered: bool
    verdict: str
    attempts: int
    seconds: float | None  # the demo's total time, from its summary
    killed: str  # what was killed, with its pid, or why nothing was
    came_back: bool | None  # the node was running again (a new pid) after each kill; None: not a node
    restarted_failures: int  # feedback "the dispatcher was restarted"
    out_dir: Path
    nodes: tuple[str, ...] = ()  # the nodes running when the first kill came (or would have)
    missed: tuple[int, ...] = ()  # kill points the run ended before


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def node_pid(master: rosgraph.Master, node: str) -> int | None:
    """The pid node ``node`` reports through its ROS API (None when it is not registered or does not
    answer: it is down)."""
    try:
        uri = master.lookupNode("/" + node.lstrip("/"))
        answer: Any = xmlrpc.client.ServerProxy(uri).getPid("/fault_drill")
    except (OSError, rosgraph.MasterError, xmlrpc.client.Error):
        return None
    code, _, pid = answer
    return int(pid) if code == 1 else None


def running_nodes(master: rosgraph.Master) -> list[str]:
    """The names of the nodes registered with ``master`` (publishers, subscribers, services)."""
    names: set[str] = set()
    for kind in master.getSystemState():
        for _, nodes in kind:
            names.update(nodes)
    return sorted(name.lstrip("/") for name in names)


def fork_server_pids(name: str, proc: Path = Path("/proc")) -> list[int]:
    """The fork server serving under ``name``.  A forked node shows the server's command line too;
    it leads a session of its own (the server does not), and until it has made that session it is
    the child of a server.  A node left by a killed server is no server, though its parent is gone."""
    found: dict[int, int] = {}
    for entry in proc.iterdir():
        if entry.name.isdigit():
            with contextlib.suppress(OSError, ValueError, IndexError):
                command = (entry / "cmdline").read_bytes().split(b"\0")
                if name.encode() in command and FORK_SERVER_MODULE in command:
                    fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
                    parent, session = int(fields[1]), int(fields[3])
                    if session != int(entry.name):
                        found[int(entry.name)] = parent
    return [pid for pid, parent in found.items() if parent not in found]


def running_dispatches(log: Path) -> int:
    """Dispatched actions that have started so far (their ACTION_ENABLED feedback came), as the
    demo's execution log holds them; cancels are not counted."""
    try:
        lines = log.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        return 0
    waiting: list[tuple[int, int]] = []
    started = 0
    for line in lines:
        with contextlib.suppress(ValueError):
            entry = json.loads(line)
            key = (entry.get("plan_id"), entry.get("action_id"))
            if entry.get("event") == "dispatch" and entry.get("name") != "cancel_action":
                waiting.append(key)
            elif entry.get("event") == "feedback" and entry.get("status") == ENABLED and key in waiting:
                waiting.remove(key)
                started += 1
    return started


def read_outcome(out_dir: Path) -> tuple[str, int, float | None, int]:
    """The verdict, planning attempts, total time and restart failures of a finished demo."""
    summary = out_dir / "summary.txt"
    text = summary.read_text(encoding="utf-8") if summary.exists() else ""
    lines = text.strip().splitlines()
    verdict = lines[-1] if lines else "no summary written"
    seconds = None
    for line in lines:
        if line.startswith("total time:"):
            with contextlib.suppress(ValueError):
                seconds = float(line.split(":", 1)[1].strip().rstrip("s").strip())
    attempts = restarted = 0
    log = out_dir / "execution_log.jsonl"
    if log.exists():
        for line in log.read_text(encoding="utf-8").splitlines():
            with contextlib.suppress(ValueError):
                entry = json.loads(line)
                # a restarted supervisor's line "going on with the run" is numbered 0: no attempt
                attempts += entry.get("event") == "attempt" and entry.get("attempt", 1) != 0
                restarted += entry.get("event") == "feedback" and "the dispatcher was restarted" in str(
                    entry.get("reason", "")
                )
    return verdict, attempts, seconds, restarted


def run_drill(
    drill: Drill, work: Path | None = None, budget: float = 240.0, timeout: float = 120.0
) -> DrillResult:
    """Runs the demo once with ``drill``'s kill; every process it starts is stopped at the end."""
    work = work or Path(tempfile.mkdtemp(prefix="plp_fault_drill_"))
    out_dir, ros_home = work / "out", work / "ros_home"
    ros_home.mkdir(parents=True, exist_ok=True)
    uri = f"http://127.0.0.1:{free_port()}"
    server = f"plp-fault-drill-{uuid.uuid4().hex[:12]}"
    env = {**os.environ, "ROS_MASTER_URI": uri, "ROS_IP": "127.0.0.1", "ROS_HOME": str(ros_home)}
    env[SERVER_VARIABLE] = server
    env.pop("ROS_HOSTNAME", None)
    master = rosgraph.Master("/fault_drill", master_uri=uri)
    nodes: tuple[str, ...] = ()
    command = ["roslaunch", "--skip-log-check", "plp_rosplan", "demo.launch", f"seed:={drill.seed}"]
    command += [f"out_dir:={out_dir}", f"timeout:={timeout:g}"]
    kills: list[tuple[str, bool | None]] = []
    pending = list(drill.dispatches)
    with open(work / "demo.log", "w") as log:
        demo = subprocess.Popen(
            command, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
        )
    deadline = time.monotonic() + budget
    try:
        while pending and demo.poll() is None and time.monotonic() < deadline:
            if running_dispatches(out_dir / "execution_log.jsonl") >= pending[0]:
                pending.pop(0)
                if not nodes:
                    with contextlib.suppress(OSError, rosgraph.MasterError):
                        nodes = tuple(running_nodes(master))
                if not drill.target:
                    break
                kills.append(_kill(drill.target, master, server))
            else:
                time.sleep(0.05)
        with contextlib.suppress(subprocess.TimeoutExpired):
            demo.wait(max(1.0, deadline - time.monotonic()))
    finally:
        if demo.poll() is None:
            os.killpg(demo.pid, signal.SIGINT)
            try:
                demo.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(demo.pid, signal.SIGKILL)
                demo.wait()
        for pid in fork_server_pids(server):
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGTERM)
    verdict, attempts, seconds, restarted = read_outcome(out_dir)
    told = [what for what, _ in kills] + [f"{drill.target}: dispatch {n} never came" for n in pending]
    backs = [back for _, back in kills if back is not None]
    return DrillResult(
        drill,
        verdict == DELIVERED,
        verdict,
        attempts,
        seconds,
        "; ".join(told) if drill.target else "nothing",
        all(backs) if backs else None,
        restarted,
        out_dir,
        nodes,
        tuple(pending) if drill.target else (),
    )


def _kill(target: str, master: rosgraph.Master, server: str) -> tuple[str, bool | None]:
    if target == FORK_SERVER:
        pids = fork_server_pids(server)
        for server_pid in pids:
            os.kill(server_pid, signal.SIGKILL)
        return (f"fork server pid {', '.join(map(str, pids))}" if pids else "no fork server ran"), None
    pid = node_pid(master, target)
    if pid is None:
        return f"{target} was not running", False
    os.kill(pid, signal.SIGKILL)
    deadline = time.monotonic() + 20.0
    while time.monotonic() < deadline:
        again = node_pid(master, target)
        if again is not None and again != pid:
            return f"{target} pid {pid}", True
        time.sleep(0.2)
    return f"{target} pid {pid}", False
