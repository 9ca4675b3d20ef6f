#!/usr/bin/env python3
"""``rosrun plp_rosplan plp run`` where no master runs yet: roslaunch starts one for the run, the
user's module (the go_to_point_server package's action server) comes up only once that master
answers, the goal is reached, and the master is gone when the command ends.  A second run is
stopped by SIGTERM while its action runs: it exits 143 saying so, writes its report, and leaves
nothing running.  Exit 0: passed, 1: failed.  Every process it starts is stopped at the end.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import rosgraph

ROOT = Path(__file__).resolve().parents[2]
FIXTURE = ROOT / "test" / "fixtures" / "go_to_point"
RUN_BUDGET = 240.0  # s for one run, start to report


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def wait_until(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"FAIL: {what} within {timeout:g} s")
        time.sleep(0.2)


def check(condition: bool, message: str) -> None:
    if not condition:
        raise AssertionError(f"FAIL: {message}")


def main() -> int:
    work = Path(tempfile.mkdtemp(prefix="plp_rosplan_own_master_"))
    uri = f"http://127.0.0.1:{free_port()}"
    env = {**os.environ, "ROS_MASTER_URI": uri, "ROS_IP": "127.0.0.1"}
    env.pop("ROS_HOSTNAME", None)
    os.environ.update(ROS_MASTER_URI=uri)
    master = rosgraph.Master("/plp_run_own_master", master_uri=uri)

    def online() -> bool:
        try:
            master.getPid()
        except OSError:
            return False
        return True

    check(not online(), f"a master already answers at {uri}")
    command = ["rosrun", "plp_rosplan", "plp", "run", str(FIXTURE / "plps"), "--problem"]
    command += [str(FIXTURE / "problem.pddl"), "--out", str(work / "out"), "--service-wait", "60"]
    module = run = None
    try:
        with open(work / "run1.log", "w") as log:
            run = subprocess.Popen(
                [*command, "--timeout", "120"], env=env, stdout=log, stderr=subprocess.STDOUT
            )
            wait_until(online, 60, "the master plp run starts did not answer")
            # the module comes up after the planning system, as a user may start it
            module = subprocess.Popen(
                ["rosrun", "go_to_point_server", "go_to_point.py", "_max_speed:=0.2"],
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
            status = run.wait(RUN_BUDGET)
        output = (work / "run1.log").read_text()
        print(output)
        check(status == 0, f"the first run exited {status}")
        check(
            "system starting on a master roslaunch starts, and stops at the end" in output, "no master line"
        )
        check("(go_to_point wp1 wp3)" in output and "\nplp run: goal achieved\n" in output, "no story")
        wait_until(lambda: not online(), 30, "the master plp run started is still up")

        # without its module, the next run's action waits for it when SIGTERM comes
        os.killpg(module.pid, signal.SIGINT)
        module.wait(20)
        module = None
        with open(work / "run2.log", "w") as log:
            run = subprocess.Popen([*command, "--fresh"], env=env, stdout=log, stderr=subprocess.STDOUT)
            wait_until(
                lambda: "asking the supervisor for the goal" in (work / "run2.log").read_text(),
                120,
                "the second run did not ask for the goal",
            )
            time.sleep(2.0)  # the action is dispatched and waits for its module
            run.send_signal(signal.SIGTERM)
            status = run.wait(60)
        output = (work / "run2.log").read_text()
        print(output)
        check(status == 128 + signal.SIGTERM, f"the interrupted run exited {status}")
        check("plp run: goal NOT achieved: interrupted by SIGTERM" in output, "no interruption verdict")
        check((work / "out" / "summary.txt").read_text().endswith("interrupted by SIGTERM\n"), "no summary")
        wait_until(lambda: not online(), 30, "the master of the interrupted run is still up")
        print("PASS plp_run_own_master")
        return 0
    except AssertionError as failure:
        print(failure)
        return 1
    finally:
        if run is not None and run.poll() is None:
            run.send_signal(signal.SIGTERM)
            run.wait(60)
        if module is not None and module.poll() is None:
            os.killpg(module.pid, signal.SIGINT)
            module.wait(20)
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
