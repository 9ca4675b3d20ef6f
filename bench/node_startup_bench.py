#!/usr/bin/env python3
"""Start-up of the nodes the first plan waits for: CPU seconds and wall time from exec to ready.

``python bench/node_startup_bench.py [--runs N]`` (``make bench`` runs it).  Compiles the demo PLPs
(``plps/``) as the demo does, reads the demo's launch files with roslaunch's own reader (so every node
gets the parameters, names and remappings ``make demo`` gives it) and then, on a master of its own,
starts each ROSPlan-named node alone, several times, in a process of its own and forked by a warm
fork server (as ``make demo`` starts it, its simulated robot having started the server), and reads
its CPU time (``/proc/<pid>/stat``, user + system; forked: the node's plus its script's) at the
moment it is ready: its ready log line, or for the supervisor, which logs none,
its last service registered with the master; and, on the first start, the CPU it uses per second
of the 3 s after that (what it takes from the nodes still starting).  The knowledge base also
prints the time it says it took to load the domain and problem.

Then the embedded planner's worker (``python -m plp_rosplan.planner.embedded_worker``, as the
planner node starts it): CPU at its ready line, at its answer to the demo's first planning request
(with the forked search child and Fast Downward's processes), once it has stood idle after that
answer (the engines it may load then), and at its answer to a second request.  Last, where each
node's imports go: the import time of the node module beyond ``import rospy``, in a fresh
interpreter.

CPU time says what a start-up costs even when the machine is busy; the wall time is the
uncontended delay only on a quiet machine, so the load average is printed first.  Prints tables
only; it never passes or fails.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import xmlrpc.client
from dataclasses import dataclass
from pathlib import Path

from processes import Processes, cpu_seconds, fork_server_pids, node_cpu_seconds, stop_fork_server

ROOT = Path(__file__).resolve().parents[1] / "plp_rosplan"  # the catkin package
WORKER_TIMEOUT = 10.0  # the demo's planner_timeout
QUIET_WINDOW = 0.5  # the demo's planner_quiet_window
IDLE_WINDOW = 3.0
_KB_READY = re.compile(r"ready in ([0-9.]+) s")


@dataclass(frozen=True)
class NodeSpec:
    name: str  # as the demo's launch files name it
    module: str  # the module its script imports, for the import table
    ready_line: str = ""  # text of its ready log line
    ready_service: str = ""  # or the (private) service it registers last


NODES = (
    NodeSpec("rosplan_knowledge_base", "plp_rosplan.kb.kb_node", ready_line="knowledge base: domain"),
    NodeSpec(
        "rosplan_problem_interface",
        "plp_rosplan.planning.nodes.problem_interface",
        ready_line="problem interface ready",
    ),
    NodeSpec(
        "rosplan_planner_interface",
        "plp_rosplan.planning.nodes.planner_interface",
        ready_line="planner interface ready",
    ),
    NodeSpec(
        "rosplan_parsing_interface",
        "plp_rosplan.planning.nodes.parsing_interface",
        ready_line="esterel plan parser ready",
    ),
    NodeSpec(
        "rosplan_plan_dispatcher",
        "plp_rosplan.planning.nodes.plan_dispatcher",
        ready_line="esterel plan dispatcher ready",
    ),
    NodeSpec(
        "rosplan_plan_supervisor",
        "plp_rosplan.planning.nodes.supervisor_node",
        ready_service="request_replan",
    ),
)


def compile_demo(out: Path) -> tuple[Path, Path]:
    subprocess.run(
        [
            sys.executable,
            "-m",
            "plp_rosplan.cli",
            "compile",
            str(ROOT / "plps"),
            "-o",
            str(out),
            "--problem",
            str(ROOT / "plps" / "problem_goal.pddl"),
        ],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    return out / "domain.pddl", out / "problem.pddl"


def demo_config(work: Path, domain: Path, problem: Path):
    """The demo's roslaunch configuration (demo_system.launch), without dispatchers or simulation
    nodes: an empty dispatchers launch file stands in for the generated one."""
    import roslaunch.config

    dispatchers = work / "dispatchers.launch"
    dispatchers.write_text(
        '<launch><arg name="monitor"/><arg name="monitor_log"/><arg name="service_wait"/></launch>\n'
    )
    args = {
        "domain_path": domain,
        "problem_path": problem,
        "generated_problem_path": work / "generated_problem.pddl",
        "data_path": f"{work}/",
        "persist_path": work / "knowledge.sqlite",
        "dispatchers_launch": dispatchers,
        "monitor_log": work / "monitor_log.jsonl",
    }
    launch = ROOT / "launch" / "demo_system.launch"
    argv = [f"{key}:={value}" for key, value in args.items()]
    return roslaunch.config.load_config_default([(str(launch), argv)], None, assign_machines=False)


def node_command(node) -> list[str]:
    import roslib.packages

    path = roslib.packages.find_node(node.package, node.type)[0]
    remaps = [f"{source}:={target}" for source, target in node.remap_args]
    return [path, *node.args.split(), *remaps, f"__name:={node.name}"]


class LineWatch:
    """The child's stdout read on a thread; ``wait`` returns the first line containing a text."""

    def __init__(self, child: subprocess.Popen):
        self.lines: list[str] = []
        self._condition = threading.Condition()
        self._thread = threading.Thread(target=self._read, args=(child,), daemon=True)
        self._thread.start()

    def _read(self, child: subprocess.Popen) -> None:
        for line in child.stdout:
            with self._condition:
                self.lines.append(line)
                self._condition.notify_all()

    def wait(self, text: str, timeout: float, start: int = 0) -> tuple[int, str] | None:
        def found() -> tuple[int, str] | None:
            for index in range(start, len(self.lines)):
                if text in self.lines[index]:
                    return index, self.lines[index]
            return None

        with self._condition:
            self._condition.wait_for(lambda: found() is not None or not self._thread.is_alive(), timeout)
            return found()


def stop(child: subprocess.Popen) -> None:
    """SIGINT, as roslaunch does (rospy shuts down cleanly); SIGKILL if it is still there after 10 s."""
    child.send_signal(signal.SIGINT)
    with contextlib.suppress(subprocess.TimeoutExpired):
        child.wait(timeout=10)
    child.kill()  # does nothing to a process that has exited
    child.wait()


def start_node(
    spec: NodeSpec,
    node,
    master: xmlrpc.client.ServerProxy,
    run: int,
    server: str,
    idle_window: float = 0.0,
) -> tuple[float, float, str, float]:
    """(wall s, CPU s, the ready line, CPU s per s while idle after ready) of one start of ``node``
    by the fork server ``server`` ("off": in its own process); the idle CPU is measured over
    ``idle_window`` seconds (none when 0)."""
    command = node_command(node)
    ready_service = ""
    if spec.ready_service:
        # A name of its own per run (with the node's parameters copied): a stopped node's
        # services may stay registered for a while.
        name = f"{node.name}_{run}"
        for key, value in master.getParam("/bench", f"/{node.name}")[2].items():
            master.setParam("/bench", f"/{name}/{key}", value)
        command[-1] = f"__name:={name}"
        ready_service = f"/{name}/{spec.ready_service}"
    environment = dict(os.environ, PYTHONUNBUFFERED="1", PLP_ROSPLAN_FORK_SERVER=server)
    started = time.perf_counter()
    child = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=environment
    )

    def cpu_now() -> float:
        return node_cpu_seconds(child.pid, server)

    try:
        line = ""
        if spec.ready_line:
            watch = LineWatch(child)
            found = watch.wait(spec.ready_line, 60.0)
            cpu, wall = cpu_now(), time.perf_counter() - started
            if found is None:
                raise RuntimeError(f"{spec.name} did not log '{spec.ready_line}'")
            line = found[1]
        else:
            while master.lookupService("/bench", ready_service)[0] != 1:
                if child.poll() is not None:
                    raise RuntimeError(f"{spec.name} exited with status {child.returncode}")
                time.sleep(0.005)
            wall, cpu = time.perf_counter() - started, cpu_now()
        idle = 0.0
        if idle_window > 0:
            time.sleep(0.5)  # what follows the ready line (the first log messages to rosout)
            before = cpu_now()
            time.sleep(idle_window)
            idle = (cpu_now() - before) / idle_window
        return wall, cpu, line, idle
    finally:
        stop(child)


def wait_for_master() -> xmlrpc.client.ServerProxy:
    master = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"])
    for _ in range(500):
        try:
            master.getSystemState("/bench")
            return master
        except OSError:
            time.sleep(0.05)
    raise RuntimeError("the ROS master did not start")


def set_params(master: xmlrpc.client.ServerProxy, config) -> None:
    for name, value in config.params.items():
        master.setParam("/bench", name, value.value)


def bench_nodes(config, runs: int) -> None:
    master = wait_for_master()
    set_params(master, config)
    by_name = {node.name: node for node in config.nodes}
    persist = Path(str(config.params["/rosplan_knowledge_base/persist_path"].value))
    server = f"plp_rosplan-node-startup-bench-{os.getpid()}"
    print(f"{'':<28} {'own process':^20}  {'forked (warm server)':^20}")
    print(f"{'node':<28} {'cpu s':>6} {'wall s':>6} {'idle':>6}  {'cpu s':>6} {'wall s':>6} {'idle':>6}")
    warm_up, preload = True, 0.0
    for spec in NODES:
        node = by_name[spec.name]
        row = []
        kb_says = []
        for how in ("off", server):
            if how != "off" and warm_up:
                # the first start starts the server; the demo's robot has done that before
                start_node(spec, node, master, runs, how)
                warm_up = False
                preload = sum(cpu_seconds(pid) for pid in fork_server_pids(server))
            cpus, walls, idle = [], [], 0.0
            for run in range(runs):
                for path in persist.parent.glob(persist.name + "*"):
                    path.unlink()  # a fresh durable state each time: the demo starts from the problem file
                window = IDLE_WINDOW if run == 0 else 0.0
                wall, cpu, line, idle_cpu = start_node(spec, node, master, run, how, window)
                cpus.append(cpu)
                walls.append(wall)
                idle = idle_cpu if run == 0 else idle
                if (match := _KB_READY.search(line)) is not None:
                    kb_says.append(float(match.group(1)))
            row.append(
                f"{statistics.median(cpus):>6.2f} {statistics.median(walls):>6.2f} {idle * 1000:>4.0f}ms"
            )
        print(f"{spec.name:<28} {'  '.join(row)}")
        if kb_says:
            print(f"  its log line: domain ready in {statistics.median(kb_says):.2f} s (median)")
    print(f"(idle: CPU per second of wall time over {IDLE_WINDOW:g} s after ready, first run)")
    print(f"(the fork server's own start, once for all nodes: {preload:.2f} s CPU)")
    stop_fork_server(server)


def bench_worker(domain: Path, problem: Path) -> None:
    """The worker as the planner node starts it: ready, first answer, engines preloaded."""
    environment = dict(os.environ, PYTHONUNBUFFERED="1")
    started = time.perf_counter()
    worker = subprocess.Popen(
        [sys.executable, "-m", "plp_rosplan.planner.embedded_worker"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        env=environment,
    )
    try:
        assert worker.stdout is not None and worker.stdin is not None
        json.loads(worker.stdout.readline())
        rows = [("ready", time.perf_counter() - started, cpu_seconds(worker.pid), cpu_seconds(worker.pid))]
        request = {
            "domain": str(domain),
            "problem": str(problem),
            "timeout": WORKER_TIMEOUT,
            "quiet_window": QUIET_WINDOW,
        }
        asked = time.perf_counter()
        worker.stdin.write(json.dumps(request) + "\n")
        worker.stdin.flush()
        answer = json.loads(worker.stdout.readline())
        rows.append(
            (
                f"first plan ({answer.get('planner', '?')})",
                time.perf_counter() - asked,
                cpu_seconds(worker.pid),
                cpu_seconds(worker.pid, children=True),
            )
        )
        idle = time.perf_counter()
        before, still = -1.0, 0
        while still < 10:  # idle once its CPU time stood still for 0.5 s
            time.sleep(0.05)
            now = cpu_seconds(worker.pid)
            still = still + 1 if now == before else 0
            before = now
        rows.append(
            (
                "idle after it (engines it loads then)",
                time.perf_counter() - idle - 0.5,
                cpu_seconds(worker.pid),
                cpu_seconds(worker.pid, children=True),
            )
        )
        asked = time.perf_counter()
        worker.stdin.write(json.dumps(request) + "\n")
        worker.stdin.flush()
        json.loads(worker.stdout.readline())
        rows.append(
            (
                "second plan",
                time.perf_counter() - asked,
                cpu_seconds(worker.pid),
                cpu_seconds(worker.pid, children=True),
            )
        )
    finally:
        if worker.stdin is not None:
            worker.stdin.close()
        worker.wait(timeout=10)
    print(f"{'embedded worker (cumulative)':<40} {'cpu s':>6} {'+child':>6} {'wall s':>6}")
    for what, wall, cpu, with_children in rows:
        print(f"  {what:<38} {cpu:>6.2f} {with_children:>6.2f} {wall:>6.2f}")
    print("(+child: with its forked searches and Fast Downward; wall: of that step)")


def import_seconds(module: str) -> tuple[float, float]:
    """(import rospy, the module beyond it), wall s, in a fresh interpreter."""
    probe = (
        "import time; a = time.perf_counter(); import rospy; b = time.perf_counter(); "
        f"import {module}; c = time.perf_counter(); print(b - a, c - b)"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    rospy_s, module_s = (float(value) for value in out.split())
    return rospy_s, module_s


def bench_imports() -> None:
    print(f"{'imports, wall s':<48} {'rospy':>6} {'module':>6}")
    modules = [spec.module for spec in NODES] + ["plp_rosplan.planner.embedded_worker"]
    for module in modules:
        rospy_s, module_s = import_seconds(module)
        print(f"  {module:<46} {rospy_s:>6.3f} {module_s:>6.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="starts of each node (default 3)")
    options = parser.parse_args()
    print(f"load average: {' '.join(f'{v:.2f}' for v in os.getloadavg())} on {os.cpu_count()} cores")
    processes = Processes()
    with tempfile.TemporaryDirectory(prefix="plp_node_startup_") as folder:
        work = Path(folder)
        domain, problem = compile_demo(work / "pddl")
        config = demo_config(work, domain, problem)
        try:
            processes.start_master()
            bench_nodes(config, options.runs)
        finally:
            processes.stop_all()
        bench_worker(domain, problem)
    bench_imports()


if __name__ == "__main__":
    main()
