"""``rosrun plp_rosplan dashboard [--port P] [--bind ADDRESS]``: the mission in a browser, read only.

Listens to what the planning system already publishes: the parser's Esterel plan, the dispatcher's
``plan_graph``, ``action_dispatch`` and ``action_feedback``, the knowledge base's ``status/update``
(after which it reads the KB's state services once, coalescing bursts, never on a timer), the PLP
monitor's reports and the supervisor's ``attempts`` and ``result``.  It calls only the KB's reading
services.  Binds to 127.0.0.1 unless told otherwise: whoever reaches the port sees the plan, the
knowledge base and the modules' record.
"""

from __future__ import annotations

import argparse
import math
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import replace
from functools import partial
from pathlib import Path

import rospy
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from rosplan_dispatch_msgs.msg import EsterelPlan as EsterelPlanMsg
from rosplan_knowledge_msgs.msg import StatusUpdate
from std_msgs.msg import String

from plp_rosplan.dashboard.chromium import screenshot
from plp_rosplan.dashboard.event_hub import EventHub
from plp_rosplan.dashboard.http_server import DEFAULT_PORT, DashboardServer
from plp_rosplan.dashboard.mission import (
    GraphNodeAction,
    KnowledgeState,
    Mission,
    ModuleReport,
    PlannedAction,
)
from plp_rosplan.kb.items import FACT
from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE
from plp_rosplan.msg import PLPExecutionReport
from plp_rosplan.plans.plan_model import FAILURE_MODE, FAILURE_REASON
from plp_rosplan.ros_node_support import ACTION_DISPATCH_TOPIC, ACTION_FEEDBACK_TOPIC, param

DEFAULT_BIND = "127.0.0.1"
ESTEREL_ACTION_END = 1
ESTEREL_PLAN_START = 2
SCREENSHOT_DELAY = 1.0  # s after the result: the page has drawn it
SCREENSHOT_WAIT = 30.0  # s shutdown waits for a screenshot under way


def planned_actions(msg: EsterelPlanMsg) -> tuple[list[PlannedAction], list[GraphNodeAction]]:
    actions: dict[int, PlannedAction] = {}
    nodes = []
    for node in msg.nodes:
        if node.node_type == ESTEREL_PLAN_START:
            continue
        a = node.action
        nodes.append(GraphNodeAction(node.node_id, a.action_id, node.node_type == ESTEREL_ACTION_END))
        actions.setdefault(
            a.action_id,
            PlannedAction(
                a.action_id,
                a.name,
                tuple(kv.value for kv in a.parameters),
                float(a.dispatch_time),
                float(a.duration),
            ),
        )
    return list(actions.values()), nodes


def module_report(msg: PLPExecutionReport) -> ModuleReport:
    return ModuleReport(
        plp_name=msg.plp_name,
        execution_id=msg.execution_id,
        event=msg.event,
        elapsed=float(msg.elapsed),
        message=msg.message,
        success_probability_low=float(msg.success_probability_low),
        success_probability_high=float(msg.success_probability_high),
        expected_runtime=float(msg.expected_runtime),
        runtime_distribution=msg.runtime_distribution,
        runtime_quantiles=tuple(
            (float(level), float(s))
            for level, s in zip(msg.runtime_quantile_levels, msg.runtime_quantiles)
            if math.isfinite(s)
        ),
        warning_kind=msg.warning_kind,
        outcome=msg.outcome,
        failure_mode=msg.failure_mode,
    )


class KnowledgeReader(threading.Thread):
    """Reads the KB's state after it announced a change; changes during a read make one more read."""

    def __init__(self, kb: KnowledgeBaseClient, hub: EventHub):
        super().__init__(name="dashboard-kb", daemon=True)
        self.kb = kb
        self.hub = hub
        self._stale = threading.Event()
        self._client = ""

    def changed(self, client: str) -> None:
        self._client = client
        self._stale.set()

    def run(self) -> None:
        while not rospy.is_shutdown():
            if not self._stale.wait(1.0):
                continue
            self._stale.clear()
            client = self._client
            try:
                state = self.read()
            except Exception as error:  # the KB restarting or gone: the next announcement reads again
                rospy.logwarn_throttle(30, f"dashboard: cannot read the knowledge base: {error}")
                continue
            now = rospy.get_time()
            self.hub.update(partial(Mission.knowledge_state, state=state, client=client, now=now))

    def read(self) -> KnowledgeState:
        instances: dict[str, str] = {}
        for type_name in self.kb.domain_types():
            for name in self.kb.instances(type_name):
                instances.setdefault(name, type_name)
        facts = frozenset(item.describe() for item in self.kb.propositions())
        functions = {
            replace(item, knowledge_type=FACT, is_negative=False).describe(): float(item.function_value)
            for item in self.kb.function_values()
        }
        goals = frozenset(item.describe() for item in self.kb.goals())
        return KnowledgeState(instances, facts, functions, goals)


class Screenshots:
    """A PNG of the page after each supervised run's result, by headless Chromium, off the ROS threads;
    shutdown waits for one under way, so that the demo's last picture is written."""

    def __init__(self, url: str, path: Path):
        self.url = url
        self.path = path
        self._thread: threading.Thread | None = None

    def take(self) -> None:
        if self._thread is not None and self._thread.is_alive():
            return
        self._thread = threading.Thread(target=self._take, name="dashboard-screenshot", daemon=True)
        self._thread.start()

    def _take(self) -> None:
        time.sleep(SCREENSHOT_DELAY)
        try:
            screenshot(self.url, self.path)
        except (OSError, RuntimeError, TimeoutError) as error:
            rospy.logwarn(f"dashboard: no screenshot of the page in {self.path}: {error}")
            return
        rospy.loginfo(f"dashboard: screenshot of the page in {self.path}")

    def finish(self) -> None:
        if self._thread is not None:
            self._thread.join(SCREENSHOT_WAIT)


class DashboardNode:
    def __init__(self, hub: EventHub, on_result: Callable[[], None] = lambda: None):
        self.hub = hub
        self.on_result = on_result
        self.kb = KnowledgeBaseClient(str(param("knowledge_base", KNOWLEDGE_BASE_NODE)))
        self.reader = KnowledgeReader(self.kb, hub)
        self.reader.start()
        self.reader.changed("")
        dispatcher = str(param("plan_dispatcher", "rosplan_plan_dispatcher"))
        supervisor = str(param("plan_supervisor", "rosplan_plan_supervisor"))
        self._listen(
            param("plan_topic", "/rosplan_parsing_interface/complete_plan"), EsterelPlanMsg, self._plan
        )
        self._listen(param("plan_graph_topic", f"/{dispatcher}/plan_graph"), String, self._graph)
        self._listen(param("action_dispatch_topic", ACTION_DISPATCH_TOPIC), ActionDispatch, self._dispatch)
        self._listen(param("action_feedback_topic", ACTION_FEEDBACK_TOPIC), ActionFeedback, self._feedback)
        self._listen(self.kb.path("status/update"), StatusUpdate, self._knowledge)
        self._listen(param("monitor_topic", "/plp_monitor/reports"), PLPExecutionReport, self._report)
        self._listen(f"/{supervisor}/attempts", String, self._attempt)
        self._listen(f"/{supervisor}/result", String, self._result)

    def _listen(self, topic: str, message_type: type, handle) -> None:
        def callback(message) -> None:
            try:
                handle(message, rospy.get_time())
            except Exception as error:  # one bad message must not stop the dashboard
                rospy.logerr(f"dashboard: {topic}: {type(error).__name__}: {error}")

        rospy.Subscriber(topic, message_type, callback, queue_size=100)

    def _plan(self, msg: EsterelPlanMsg, now: float) -> None:
        actions, nodes = planned_actions(msg)
        self.hub.update(lambda mission: mission.plan(actions, nodes, now))

    def _graph(self, msg: String, now: float) -> None:
        self.hub.update(lambda mission: mission.plan_graph(msg.data, now))

    def _dispatch(self, msg: ActionDispatch, now: float) -> None:
        arguments = tuple(kv.value for kv in msg.parameters)
        self.hub.update(lambda mission: mission.dispatched(msg.action_id, msg.name, arguments, now))

    def _feedback(self, msg: ActionFeedback, now: float) -> None:
        information = {kv.key: kv.value for kv in msg.information}
        reason = information.get(FAILURE_REASON, "")
        if information.get(FAILURE_MODE):
            reason = f"{information[FAILURE_MODE]}: {reason}" if reason else information[FAILURE_MODE]
        self.hub.update(lambda mission: mission.feedback(msg.action_id, msg.status, reason, now))

    def _knowledge(self, msg: StatusUpdate, _now: float) -> None:
        self.reader.changed(msg.last_update_client)

    def _report(self, msg: PLPExecutionReport, now: float) -> None:
        report = module_report(msg)
        self.hub.update(lambda mission: mission.module_report(report, now))

    def _attempt(self, msg: String, now: float) -> None:
        self.hub.update(lambda mission: mission.attempt(msg.data, now))

    def _result(self, msg: String, now: float) -> None:
        self.hub.update(lambda mission: mission.supervisor_result(msg.data, now))
        self.on_result()


def arguments_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="dashboard",
        description="Serve a read-only web page of the running mission: the plan as a Gantt chart, its "
        "Esterel graph, the knowledge base, the modules and the supervisor's attempts, updated live.",
    )
    parser.add_argument("--port", type=int, default=DEFAULT_PORT, help="TCP port (default: %(default)s)")
    parser.add_argument(
        "--bind",
        default=DEFAULT_BIND,
        metavar="ADDRESS",
        help="address to listen on (default: %(default)s, this computer only); another address lets "
        "everyone who reaches it see the plan, the knowledge base and the modules' record",
    )
    parser.add_argument(
        "--screenshot",
        type=Path,
        metavar="FILE.png",
        help="after each supervised run's result, write a picture of the page there (needs chromium)",
    )
    return parser


def serve(bind: str, ports: list[int], screenshot_path: Path | None = None) -> None:
    """Serves the page on the first of ``ports`` that is free, then follows the mission until shutdown."""
    hub = EventHub(Mission())
    server, failure = None, ""
    for port in ports:
        try:
            server = DashboardServer((bind, port), hub)
            break
        except OSError as error:
            failure = f"dashboard: cannot listen on {bind}:{port}: {error}; give another --port"
    if server is None:
        sys.exit(failure)
    rospy.init_node("plp_dashboard")
    if screenshot_path is None:
        DashboardNode(hub)
    else:
        screenshots = Screenshots(server.url, screenshot_path)
        DashboardNode(hub, screenshots.take)
        rospy.on_shutdown(screenshots.finish)
    server.serve_in_background()
    rospy.loginfo(f"dashboard: open {server.url} in a browser")
    print(f"dashboard: open {server.url} in a browser", flush=True)
    rospy.on_shutdown(server.stop)
    rospy.spin()


def main(argv: list[str] | None = None) -> None:
    options = arguments_parser().parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    if not 0 <= options.port <= 65535:
        sys.exit(f"dashboard: --port {options.port}: give a TCP port, 0-65535")
    serve(options.bind, [options.port], options.screenshot)


def plan_viewer_main(argv: list[str] | None = None) -> None:
    """ROSPlan's ``rosplan_rqt esterel_plan_viewer.py``: the dashboard on 127.0.0.1, on the default port
    or, when that is taken (a second viewer), on any free one.  rqt's own options mean nothing here and
    are ignored, saying so, so that launch files written for rqt start."""
    parser = arguments_parser()
    parser.prog = "esterel_plan_viewer.py"
    parser.description = (
        "ROSPlan's Esterel plan viewer as a web page: plp_rosplan's mission dashboard on 127.0.0.1 "
        "(the plan's Esterel graph with each node's state, the plan, the knowledge base); open the URL "
        "it prints."
    )
    options, ignored = parser.parse_known_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    if ignored:
        print(f"esterel_plan_viewer.py: ignoring rqt options {' '.join(ignored)}", file=sys.stderr)
    ports = [options.port] if options.port != DEFAULT_PORT else [DEFAULT_PORT, 0]
    serve(options.bind, ports)
