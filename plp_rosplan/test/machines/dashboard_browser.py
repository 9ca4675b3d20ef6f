#!/usr/bin/env python3
"""The mission dashboard in a real browser during the demo: ``roslaunch plp_rosplan demo.launch
dashboard:=true`` (seed 39: the first grasp slips and the supervisor replans; ``--robots 2``: the
fleet demo) with headless Chromium driven through the DevTools protocol over a pipe
(``--remote-debugging-pipe``: no extra package).  The page is loaded once, never reloaded.

Checks, through the DOM after the page's scripts ran: the plan's actions appear and change state
without a reload, the Esterel graph and the KB's facts appear, the replan and the final result are
shown; then text with markup sent on ROS topics (a supervisor line, a plan graph label) shows as
text and runs nothing; the dashboard wrote its picture of the page to the demo's out_dir
(dashboard.png).  Prints the latency from each action event on ROS to the DOM change (measured,
not asserted).  Exit 0: passed, 1: failed, 77: skipped (no chromium).  Every process it starts
is stopped at the end.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
from pathlib import Path

import rospy
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from std_msgs.msg import String

from plp_rosplan.dashboard.chromium import Browser, chromium, wait_until_connected

SKIPPED = 77
START_BUDGET = 120.0  # s for the demo to compile, start and serve the page
SCREENSHOT_BUDGET = 60.0  # s after the result for the dashboard's picture of the page
FEEDBACK_STATES = {1: "running", 2: "succeeded", 10: "failed", 0: "failed"}
MARKUP = '<img src=x onerror="window.__injected=1"><script>window.__injected=2</script>'

# Runs in the page (through the DevTools protocol, so the page's own policy does not apply to it):
# the first time each Gantt bar is seen in each state, by the browser's clock.
OBSERVER = """
(() => {
  window.__loadedOnce = window.__loadedOnce || Date.now();
  window.__seen = window.__seen || {};
  const note = () => {
    for (const bar of document.querySelectorAll('#gantt g.bar')) {
      const key = bar.dataset.key + ':' + bar.dataset.state;
      if (!(key in window.__seen)) window.__seen[key] = Date.now() / 1000;
    }
  };
  note();
  new MutationObserver(note).observe(document.body, {subtree: true, childList: true, attributes: true});
  return true;
})()
"""
READ_PAGE = """
(() => ({
  loadedOnce: window.__loadedOnce,
  navigations: performance.getEntriesByType('navigation').length,
  seen: window.__seen,
  bars: [...document.querySelectorAll('#gantt g.bar')].map(b => [b.dataset.key, b.dataset.state,
        b.querySelector('text').textContent]),
  graphNodes: document.querySelectorAll('#graph g.graph-node').length,
  facts: [...document.querySelectorAll('#facts tr.fact td:first-child')].map(td => td.textContent),
  replans: [...document.querySelectorAll('#replans li')].map(li => li.textContent),
  attempts: [...document.querySelectorAll('#attempts li')].map(li => li.textContent),
  graphText: [...document.querySelectorAll('#graph text')].map(t => t.textContent),
  result: document.getElementById('result').textContent,
  outcome: document.getElementById('result').dataset.outcome,
  lanes: [...document.querySelectorAll('#gantt text.lane')].map(t => t.textContent),
  modules: document.querySelectorAll('#modules tr.module').length,
  injected: window.__injected === undefined ? null : window.__injected,
  images: document.querySelectorAll('img').length,
  scripts: document.querySelectorAll('script').length,
}))()
"""


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


class RosEvents:
    """When each action event reached this process, by the same clock as the page's (Date.now)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.events: list[tuple[float, int, str]] = []  # (time, action id, state)
        rospy.Subscriber(
            "/rosplan_plan_dispatcher/action_dispatch", ActionDispatch, self._dispatch, queue_size=100
        )
        rospy.Subscriber(
            "/rosplan_plan_dispatcher/action_feedback", ActionFeedback, self._feedback, queue_size=100
        )

    def _dispatch(self, msg: ActionDispatch) -> None:
        with self.lock:
            self.events.append((time.time(), msg.action_id, "running"))

    def _feedback(self, msg: ActionFeedback) -> None:
        state = FEEDBACK_STATES.get(msg.status)
        if state is not None:
            with self.lock:
                self.events.append((time.time(), msg.action_id, state))


MATCH_WINDOW = 5.0  # s: a drawing later than this after an event is taken for another plan's action


def latencies(events: list[tuple[float, int, str]], seen: dict[str, float]) -> list[float]:
    """For each ROS event that changed what the page shows, how long until the page first drew that
    action in that state (an action numbered alike in an earlier plan is told apart by time)."""
    found = []
    for at, action_id, state in events:
        drawn = [
            t
            for key, t in seen.items()
            if key.endswith(f".{action_id}:{state}") and at - 0.005 <= t <= at + MATCH_WINDOW
        ]
        if drawn:
            found.append(min(drawn) - at)
    return found


def wait_for_page(url: str, launch: subprocess.Popen, budget: float) -> None:
    deadline = time.monotonic() + budget
    while time.monotonic() < deadline:
        if launch.poll() is not None:
            raise SystemExit(f"FAIL: the demo ended (exit {launch.returncode}) before the dashboard answered")
        try:
            with urllib.request.urlopen(url + "state.json", timeout=2) as reply:
                if reply.status == 200:
                    return
        except OSError:
            time.sleep(0.5)
    raise SystemExit(f"FAIL: the dashboard did not answer at {url} within {budget:.0f} s")


def check(page: dict, robots: int) -> list[str]:
    failures = []
    states_by_key: dict[str, set[str]] = {}
    for key_state in page["seen"]:
        key, state = key_state.rsplit(":", 1)
        states_by_key.setdefault(key, set()).add(state)
    if not page["bars"]:
        failures.append("no action of the plan is drawn")
    if not any(len(states) > 1 for states in states_by_key.values()):
        failures.append(f"no action changed state on the page: {page['seen']}")
    if page["navigations"] != 1:
        failures.append(f"the page was loaded {page['navigations']} times")
    if not page["graphNodes"]:
        failures.append("the Esterel graph shows no node")
    if not page["facts"]:
        failures.append("the knowledge base shows no fact")
    if not page["modules"] and robots == 1:
        failures.append("no module's runs are shown")
    if page["outcome"] != "achieved" or "goal achieved" not in page["result"]:
        failures.append(f"the final result is not shown as achieved: {page['result']!r}")
    if robots == 1:
        if not any("grasp_cup" in line for line in page["replans"]):
            failures.append(f"the replan after the slipped grasp is not shown: {page['replans']}")
        if "1 replan" not in page["result"]:
            failures.append(f"the result does not count the replan: {page['result']!r}")
        if "(cup_on coffee_cup office_desk)" not in page["facts"]:
            failures.append("the delivered cup's fact is not in the knowledge base shown")
    else:
        missing = {"robot1", "robot2"} - set(page["lanes"])
        if missing:
            failures.append(f"no Gantt lane for {', '.join(sorted(missing))}: {page['lanes']}")
    return failures


def check_screenshot(path: Path) -> list[str]:
    """The dashboard node's own picture of the page, taken after the result."""
    deadline = time.monotonic() + SCREENSHOT_BUDGET
    while not path.exists() and time.monotonic() < deadline:
        time.sleep(0.5)
    time.sleep(0.5)
    if not path.exists() or not path.read_bytes().startswith(b"\x89PNG"):
        return [f"the dashboard wrote no screenshot to {path}"]
    return []


def check_markup(page: dict) -> list[str]:
    failures = []
    if page["injected"] is not None or page["images"]:
        failures.append(f"markup from ROS ran or became elements: {page['injected']}, {page['images']} img")
    if page["scripts"] != 1:
        failures.append(f"the page has {page['scripts']} script elements, not its one")
    if not any(MARKUP in line for line in page["attempts"]):
        failures.append("the supervisor line with markup is not shown as text")
    if not any(MARKUP[:20] in text for text in page["graphText"]):
        failures.append(f"the plan graph label with markup is not shown as text: {page['graphText'][:5]}")
    return failures


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robots", type=int, default=1)
    parser.add_argument("--seed", type=int, default=39)
    parser.add_argument("--stall", type=int, default=0, help="with --robots 2: demo.launch's stall_robot1")
    options = parser.parse_args()
    if chromium() is None:
        print("SKIP: chromium is not installed (tools/install_deps.sh installs it)")
        return SKIPPED
    work = Path(tempfile.mkdtemp(prefix="plp_dashboard_browser_"))
    out_dir = work / "demo"
    master_port, page_port = free_port(), free_port()
    os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{master_port}"
    url = f"http://127.0.0.1:{page_port}/"
    demo = [
        "roslaunch", "-p", str(master_port), "plp_rosplan", "demo.launch", "dashboard:=true",
        f"dashboard_port:={page_port}", f"robots:={options.robots}", f"seed:={options.seed}",
        f"stall_robot1:={options.stall}",
        "exit_when_done:=false", f"timeout:={150 if options.robots == 1 else 400}", f"out_dir:={out_dir}",
    ]  # fmt: skip
    log = open(work / "demo.log", "w")  # noqa: SIM115  (closed with the process's end)
    launch = subprocess.Popen(demo, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    profile = work / "chromium"
    profile.mkdir()
    browser = None
    try:
        wait_for_page(url, launch, START_BUDGET)
        rospy.init_node("dashboard_browser", disable_signals=True)
        ros = RosEvents()
        browser = Browser(profile)
        browser.open(url)
        wait_until_connected(browser, url, 30.0)
        browser.evaluate(OBSERVER)
        result = rospy.wait_for_message(
            "/plp_demo/result", String, timeout=150 if options.robots == 1 else 400
        )
        time.sleep(1.0)
        page = browser.evaluate(READ_PAGE)
        failures = check(page, options.robots) + check_screenshot(out_dir / "dashboard.png")
        print(f"demo: {json.loads(result.data).get('description')}")
        attempts = rospy.Publisher("/rosplan_plan_supervisor/attempts", String, queue_size=1, latch=True)
        graph = rospy.Publisher("/rosplan_plan_dispatcher/plan_graph", String, queue_size=1, latch=True)
        time.sleep(1.0)
        attempts.publish(String(f"attempt 9/9: {MARKUP}"))
        graph.publish(String('digraph plan {\n0[ label="' + MARKUP.replace('"', '\\"') + '"];\n}\n'))
        time.sleep(1.5)
        failures += check_markup(browser.evaluate(READ_PAGE))
        with ros.lock:
            measured = latencies(ros.events, page["seen"])
    except (rospy.ROSException, RuntimeError, TimeoutError, OSError) as error:
        print(f"FAIL: {type(error).__name__}: {error} (logs in {work})")
        return 1
    finally:
        if browser is not None:
            browser.stop()
        if launch.poll() is None:
            os.killpg(launch.pid, signal.SIGINT)
            try:
                launch.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
                launch.wait()
    if measured:
        ordered = sorted(measured)
        print(
            f"latency ROS event -> DOM over {len(measured)} of {len(ros.events)} action events (the others"
            f" changed nothing drawn): median {statistics.median(measured) * 1000:.0f} ms, 90% "
            f"{ordered[int(0.9 * (len(ordered) - 1))] * 1000:.0f} ms, max {ordered[-1] * 1000:.0f} ms"
        )
    for failure in failures:
        print(f"FAIL: {failure} (logs in {work})")
    if not failures:
        print(f"PASS: the dashboard showed the demo live (its screenshot: {out_dir / 'dashboard.png'})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
