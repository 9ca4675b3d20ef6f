#!/usr/bin/env python3
"""The two-robot demo as on three computers: the master, the planning system and the simulated
building at 127.0.0.1, robot1's modules and dispatchers at 127.0.0.2, robot2's at 127.0.0.3, each
started by its own roslaunch in its own session with its own ROS_IP, sharing one ROS_MASTER_URI.
A ROS node whose ROS_IP is a loopback address listens on that address only, so the robots' nodes
are reached through the addresses they gave the master, as on separate machines, and nothing
relies on being one process tree.

Checks that both cups are delivered, that each robot finished actions, and that the master lists
every robot node at its robot's address.  Exit 0: passed, 1: failed, 77: skipped (the addresses
cannot be bound here).  Every process it starts is stopped at the end.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from urllib.parse import urlparse

import rosgraph
import rospy
from std_msgs.msg import String

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "rostest"))
from demo_fleet_client import runs  # the rostest's reading of the journal

SKIPPED = 77
MASTER_IP = "127.0.0.1"
ROBOT_IPS = {"robot1": "127.0.0.2", "robot2": "127.0.0.3"}
START_BUDGET = 120.0  # s for the planning system to write the dispatchers and load the building
RESULT_BUDGET = 360.0  # s for the demo's result (about 70 s of simulated work)


def bindable(address: str) -> bool:
    with socket.socket() as probe:
        try:
            probe.bind((address, 0))
        except OSError:
            return False
    return True


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind((MASTER_IP, 0))
        return int(probe.getsockname()[1])


class Processes:
    """The processes this test started, each in its own session, stopped together at the end."""

    def __init__(self, logs: Path) -> None:
        self.logs = logs
        self.started: list[subprocess.Popen] = []

    def start(self, name: str, command: list[str], ros_ip: str, master_uri: str) -> None:
        env = {**os.environ, "ROS_IP": ros_ip, "ROS_MASTER_URI": master_uri}
        env.pop("ROS_HOSTNAME", None)
        log = open(self.logs / f"{name}.log", "w")  # noqa: SIM115  (closed with the process's end)
        self.started.append(
            subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        )

    def stop(self) -> None:
        for process in reversed(self.started):
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGINT)
        for process in reversed(self.started):
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()


def wait_until(what: str, ready: Callable[[], bool], budget: float) -> None:
    deadline = time.monotonic() + budget
    while not ready():
        if time.monotonic() > deadline:
            raise SystemExit(f"FAIL: {what} within {budget:.0f} s")
        time.sleep(0.5)


def master_online(master: rosgraph.Master) -> bool:
    try:
        return bool(master.getPid())
    except OSError:
        return False


def robot_node_addresses(master: rosgraph.Master) -> dict[str, str]:
    """Every node of a robot's namespace with the host of the URI it gave the master."""
    publishers, subscribers, services = master.getSystemState()
    nodes = {node for _, names in (*publishers, *subscribers, *services) for node in names}
    return {
        node: str(urlparse(master.lookupNode(node)).hostname)
        for node in sorted(nodes)
        if node.split("/")[1] in ROBOT_IPS
    }


def main() -> int:
    missing = [address for address in ROBOT_IPS.values() if not bindable(address)]
    if missing:
        print(f"SKIP: cannot listen on {', '.join(missing)} here (no 127.0.0.0/8 loopback routes)")
        return SKIPPED
    work = Path(tempfile.mkdtemp(prefix="plp_fleet_machines_"))
    out_dir = work / "demo"
    master_uri = f"http://{MASTER_IP}:{free_port()}"
    os.environ.update(ROS_MASTER_URI=master_uri, ROS_IP=MASTER_IP)
    master = rosgraph.Master("/fleet_two_addresses")
    processes = Processes(work)
    try:
        processes.start("roscore", ["roscore", "-p", str(urlparse(master_uri).port)], MASTER_IP, master_uri)
        wait_until("the master is up", lambda: master_online(master), START_BUDGET)
        demo = [
            "roslaunch", "plp_rosplan", "demo.launch", "robots:=2", "seed:=0", "robot_modules:=false",
            "exit_when_done:=false", "timeout:=300", f"out_dir:={out_dir}",
        ]  # fmt: skip
        processes.start("planning_system", demo, MASTER_IP, master_uri)
        dispatchers_launch = out_dir / "dispatchers" / "dispatchers.launch"
        wait_until(
            "the demo wrote its dispatchers and loaded the building",
            lambda: dispatchers_launch.exists() and master.hasParam("/building"),
            START_BUDGET,
        )
        for robot, address in ROBOT_IPS.items():
            command = [
                "roslaunch", "plp_rosplan", "robot_modules.launch", f"robot:={robot}",
                f"dispatchers_launch:={dispatchers_launch}",
            ]  # fmt: skip
            processes.start(robot, command, address, master_uri)
        rospy.init_node("fleet_two_addresses", disable_signals=True)
        reply = rospy.wait_for_message("/plp_demo/result", String, timeout=RESULT_BUDGET)
        result = json.loads(reply.data)
        addresses = robot_node_addresses(master)
    except rospy.ROSException as error:
        print(f"FAIL: no result from the demo: {error} (logs in {work})")
        return 1
    finally:
        processes.stop()
    return check(result, addresses, out_dir / "execution_log.jsonl", work)


def check(result: dict, addresses: dict[str, str], journal: Path, work: Path) -> int:
    failures = []
    if not result.get("delivered"):
        failures.append(f"the coffee was not delivered: {result.get('description')}")
    events = [json.loads(line) for line in journal.read_text().splitlines() if line.strip()]
    finished = {r["robot"] for r in runs(events) if r["succeeded"]}
    failures += [f"{robot} finished no action" for robot in ROBOT_IPS if robot not in finished]
    for robot, address in ROBOT_IPS.items():
        mine = {node: host for node, host in addresses.items() if node.startswith(f"/{robot}/")}
        if not mine:
            failures.append(f"the master lists no node of {robot}")
        failures += [f"{node} is at {host}, not {address}" for node, host in mine.items() if host != address]
    for failure in failures:
        print(f"FAIL: {failure} (logs in {work})")
    if not failures:
        print(
            f"PASS: two robots at {', '.join(ROBOT_IPS.values())} delivered both cups"
            f" ({len(addresses)} robot nodes)"
        )
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
