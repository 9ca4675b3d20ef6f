#!/usr/bin/env python3
"""Dispatcher start-up: from starting a generated dispatcher's process to its subscription to
``action_dispatch`` (when a plan dispatcher's first action would reach it), each alone and all of
them in one process (``plp_dispatchers``, what the generated launch file starts).

Generates the dispatchers of the demo PLPs (``plps/``) into a temporary folder, starts a master of
its own and then, one at a time, each dispatcher several times, polling the master for its
subscription.  Prints, per run, the wall time and the process's CPU time at that moment (CPU time
says what the start-up costs even on a loaded machine), then where the time goes inside one
process (imports, loading the PLP library, compiling it, importing the channel classes), and the
ratio to the 1 s budget.  Then the same for every dispatcher in one host process, ready when its
``~dispatchers`` parameter lists them all, started in a process of its own and forked by a warm
fork server (its CPU: the node's and its script's), against the CPU the same dispatchers cost as
separate processes.  It never passes or fails.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
import xmlrpc.client
from pathlib import Path

from processes import Processes, cpu_seconds, node_cpu_seconds, stop_fork_server

ROOT = Path(__file__).resolve().parents[1] / "plp_rosplan"  # the catkin package
sys.path.insert(0, str(ROOT / "src"))

BUDGET = 1.0
RUNS = 3
DISPATCH_TOPIC = "/rosplan_plan_dispatcher/action_dispatch"


def _subscribed(master: xmlrpc.client.ServerProxy, node: str) -> bool:
    _, _, (_, subscribers, _) = master.getSystemState("/bench")
    return any(topic == DISPATCH_TOPIC and node in nodes for topic, nodes in subscribers)


def _ready(processes: Processes, script: Path, node: str) -> tuple[float, float]:
    master = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"])
    started = time.perf_counter()
    child = processes.start([sys.executable, str(script), f"__name:={node.lstrip('/')}"])
    try:
        while not _subscribed(master, node):
            if child.poll() is not None:
                raise RuntimeError(f"{script.name} exited with status {child.returncode}")
            time.sleep(0.02)
        return time.perf_counter() - started, cpu_seconds(child.pid)
    finally:
        processes.stop(child)


def _host_ready(
    processes: Processes, scripts: list[Path], node: str, fork_server: str
) -> tuple[float, float]:
    """Wall and CPU time to ready of the host, forked by the fork server ``fork_server`` ("off": in
    a process of its own)."""
    master = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"])
    started = time.perf_counter()
    host = ROOT / "scripts" / "plp_dispatchers"
    child = processes.start(
        [sys.executable, str(host), *map(str, scripts), f"__name:={node.lstrip('/')}"],
        env={**os.environ, "PLP_ROSPLAN_FORK_SERVER": fork_server},
    )
    try:
        while True:
            code, _, hosted = master.getParam("/bench", f"{node}/dispatchers")
            if code == 1 and len(hosted) == len(scripts) and _subscribed(master, node):
                return time.perf_counter() - started, node_cpu_seconds(child.pid, fork_server)
            if child.poll() is not None:
                raise RuntimeError(f"plp_dispatchers exited with status {child.returncode}")
            time.sleep(0.02)
    finally:
        processes.stop(child)


def _wait_for_master() -> None:
    master = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"])
    for _ in range(500):
        try:
            master.getSystemState("/bench")
            return
        except OSError:
            time.sleep(0.05)
    raise RuntimeError("the ROS master did not start")


def _phases(plp_dir: Path, plp: str) -> list[tuple[str, float]]:
    """Where one process's start-up goes, measured in a fresh interpreter."""
    probe = f"""
import time
t = [time.perf_counter()]
import rospy
t.append(time.perf_counter())
from plp_rosplan.plp_dispatcher import dispatcher_node
from plp_rosplan.plp_dispatcher.configure import import_types
from plp_rosplan.compiler.mapping import action_mapping
from plp_rosplan.plp.library_loader import load_library
t.append(time.perf_counter())
library = load_library({str(plp_dir)!r})
t.append(time.perf_counter())
action_mapping(library.plps[{plp!r}], library)
t.append(time.perf_counter())
import_types(library.glue_for({plp!r}))
t.append(time.perf_counter())
print(" ".join(f"{{b - a:.3f}}" for a, b in zip(t, t[1:])))
"""
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    names = ("import rospy", "import the dispatcher", "load the PLP library", "compile it", "channel classes")
    return list(zip(names, (float(v) for v in out.split())))


def main() -> None:
    processes = Processes()
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "dispatchers"
        subprocess.run(
            [sys.executable, "-m", "plp_rosplan.cli", "generate", str(ROOT / "plps"), "-o", str(out)],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        scripts = sorted(out.glob("plp_*_dispatcher.py"))
        try:
            processes.start_master()
            _wait_for_master()
            print(f"{'dispatcher':<34} {'wall s':>8} {'cpu s':>8}")
            walls, cpus = [], []
            for script in scripts[:4]:
                for run in range(RUNS):
                    # A name of its own per run: a stopped node may stay registered for a while.
                    wall, cpu = _ready(processes, script, f"/bench_{script.stem}_{run}")
                    walls.append(wall)
                    cpus.append(cpu)
                    print(f"{script.stem:<34} {wall:>8.2f} {cpu:>8.2f}")
            print(
                f"median: wall {statistics.median(walls):.2f} s, cpu {statistics.median(cpus):.2f} s; "
                f"cpu / budget {statistics.median(cpus) / BUDGET:.2f}"
            )
            alone = statistics.median(cpus) * len(scripts)
            server = f"plp_rosplan-dispatcher-startup-bench-{os.getpid()}"
            _host_ready(processes, scripts, "/bench_host_warm_up", server)  # starts the fork server
            for how, fork_server in (("its own process", "off"), ("forked by a warm fork server", server)):
                hosted = [
                    _host_ready(processes, scripts, f"/bench_host_{fork_server}_{run}", fork_server)
                    for run in range(RUNS)
                ]
                wall = statistics.median(w for w, _ in hosted)
                cpu = statistics.median(c for _, c in hosted)
                print(
                    f"all {len(scripts)} in one process (plp_dispatchers), {how}: wall {wall:.2f} s, "
                    f"cpu {cpu:.2f} s (median of {RUNS}); as {len(scripts)} processes about {alone:.2f} s "
                    f"of cpu: ratio {cpu / alone:.2f}"
                )
            stop_fork_server(server)
        finally:
            processes.stop_all()
        plp = scripts[0].stem[len("plp_") : -len("_dispatcher")]
        print(f"where one start-up goes ({plp}, wall s):")
        for name, seconds in _phases(ROOT / "plps", plp):
            print(f"  {name:<24} {seconds:>6.3f}")


if __name__ == "__main__":
    main()
