"""What the rostest clients that run ``rosrun plp_rosplan plp run`` as a user types it share: the
command with its output shown in the test's log, the check that it stopped everything it started
and left the master it found running, and the execution log it wrote."""

import json
import subprocess
import sys
from pathlib import Path

import rosgraph

STARTED_NODES = ("/rosplan_knowledge_base", "/rosplan_plan_supervisor", "/plp_dispatchers", "/plp_monitor")


def plp_run(test, plps: Path, problem: Path, out: Path, *options: str) -> subprocess.CompletedProcess:
    """Runs plp run on ``plps`` and ``problem`` with its files in ``out``, then checks that it
    stopped what it started."""
    command = ["rosrun", "plp_rosplan", "plp", "run", str(plps), "--problem", str(problem)]
    run = subprocess.run([*command, "--out", str(out), *options], capture_output=True, text=True, timeout=240)
    print(run.stdout, run.stderr, sep="\n", file=sys.stderr)
    assert_everything_started_is_stopped(test)
    return run


def assert_everything_started_is_stopped(test):
    test.assertTrue(rosgraph.is_master_online(), "plp run stopped the master it did not start")
    state = rosgraph.Master("/plp_run_client").getSystemState()
    nodes = {node for kind in state for _, names in kind for node in names}
    test.assertEqual(sorted(nodes & set(STARTED_NODES)), [], "nodes plp run started are still up")


def events(out: Path) -> list[dict]:
    lines = (out / "execution_log.jsonl").read_text().splitlines()
    return [json.loads(line) for line in lines if line.strip()]


def dispatched(out: Path) -> list[list[str]]:
    return [[e["name"], *e["arguments"]] for e in events(out) if e["event"] == "dispatch"]
