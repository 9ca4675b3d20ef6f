"""``rosrun plp_rosplan plp_monitor PLP_DIR``: watches the modules of a PLP library and reports on
every execution (``plp_rosplan/PLPExecutionReport``), appending each ended one to a JSON lines log.

It listens to the modules' own glue channels (:mod:`plp_rosplan.monitor.watch` says which and what
cannot be seen: service calls), so it works whether a planner or a script drives them, and to the
plan dispatcher's ``action_dispatch``/``action_feedback`` topics, for modules started through a
service and for the verdict of a dispatcher when the monitor cannot decide the end itself (it has no
knowledge base: predicate conditions are undecided here).

Parameters (private): ``~plp_dir`` (if no argument is given), ``~log`` (default
``$ROS_HOME/plp_monitor.jsonl``), ``~report_topic`` (``reports``, i.e. ``/plp_monitor/reports``),
``~warn_quantiles`` ([0.9, 0.99]), ``~timeout_quantile`` (0.99), ``~timeout_margin`` (2 s, as the
generated dispatchers), ``~default_timeout`` (120 s, for a PLP without runtimes), ``~rate`` (10 Hz: time
checks), ``~action_dispatch_topic`` and
``~action_feedback_topic`` (``/rosplan_plan_dispatcher/action_dispatch``, ``.../action_feedback``),
``~robots`` (the robots' objects, separated by spaces: each per-robot module whose glue places it in
its robot's namespace is followed once per robot, in that namespace, as ``grasp_cup@robot1``).

Started again on the same log (roslaunch respawns it), it reads the log first and goes on numbering
each module's executions after the last one logged (:meth:`ExecutionLog.resume`).
"""

from __future__ import annotations

import os
import sys
import threading
from collections import OrderedDict
from collections.abc import Callable
from typing import Any

import rospkg
import rospy
from actionlib_msgs.msg import GoalID, GoalStatus
from diagnostic_msgs.msg import KeyValue
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback

from plp_rosplan.compiler.compilation import compile_library
from plp_rosplan.compiler.mapping import mappings
from plp_rosplan.monitor.execution_report import Report, ReportEvent, report_fields
from plp_rosplan.monitor.log import ExecutionLog, ExecutionRecord, LogSummary
from plp_rosplan.monitor.monitor import Monitor, robot_module
from plp_rosplan.monitor.tracker import Outcome, TrackerSettings
from plp_rosplan.monitor.watch import Watch, arguments, dispatched_arguments, is_stop, robot_watches
from plp_rosplan.msg import PLPExecutionReport
from plp_rosplan.plans.plan_model import FAILURE_MODE, FAILURE_REASON, UNCONFIRMED
from plp_rosplan.plp.diagnostics import PLPError
from plp_rosplan.plp.glue import Channel, ChannelKind, MessagePart
from plp_rosplan.plp.library_loader import Library, load_library
from plp_rosplan.plp.robot_scope import dispatched_robot
from plp_rosplan.ros_node_support import ACTION_DISPATCH_TOPIC, ACTION_FEEDBACK_TOPIC, param, private_name
from plp_rosplan.runs.message_types import MessageTypeError
from plp_rosplan.runs.termination import TimeoutPolicy
from plp_rosplan.runs.timeouts import ROS_LATENCY_MARGIN
from plp_rosplan.runs.transports import channel_types
from plp_rosplan.runs.truth import NoFacts
from plp_rosplan.runs.wiring import Route, Trigger

_DISPATCHES_KEPT = 1000
_PREEMPTED_STATES = (GoalStatus.PREEMPTED, GoalStatus.RECALLED)


class MonitorNode:
    def __init__(self, library: Library, log: ExecutionLog, settings: TrackerSettings):
        self.lock = threading.RLock()
        self.log = log
        self.monitor = Monitor(library, NoFacts(), self._record, settings)
        self.publisher = rospy.Publisher(
            private_name(param("report_topic", "reports")), PLPExecutionReport, queue_size=100
        )
        self.watches = self._robot_watches(library, robots_parameter())
        self.pending: dict[str, dict] = {}
        self.goal_ids: dict[str, str] = {}
        self.dispatched: OrderedDict[int, tuple[str, dict[str, str]]] = OrderedDict()
        self.subscribers: list[rospy.Subscriber] = []
        self.actions = self._action_names(library)
        for name, watched in self.watches.items():
            self._subscribe(name, watched)
        dispatch = param("action_dispatch_topic", ACTION_DISPATCH_TOPIC)
        feedback = param("action_feedback_topic", ACTION_FEEDBACK_TOPIC)
        self._listen(dispatch, ActionDispatch, "action dispatch", self._on_dispatch)
        self._listen(feedback, ActionFeedback, "action feedback", self._on_feedback)
        self.timer = rospy.Timer(
            rospy.Duration(1.0 / float(param("rate", 10.0))),
            self._guarded("clock", lambda _event: self._publish(self.monitor.tick(rospy.get_time()))),
        )
        rospy.on_shutdown(self._on_shutdown)

    # ------------------------------------------------------------ wiring

    def _robot_watches(self, library: Library, robots: list[str]) -> dict[str, Watch]:
        """The watches by the name the monitor follows each module under (``grasp_cup@robot1``
        for a robot's module)."""
        watches = {}
        for name, robot, watched in robot_watches(library, robots):
            watches[self.monitor.follow_robot(name, robot) if robot else name] = watched
        return watches

    def _followed(self, name: str, dispatch: dict[str, str], pddl_parameters: dict[str, str]) -> str:
        """The module a dispatched action runs: its robot's when the monitor follows robots."""
        pddl_keys = {plp_name: pddl_name for pddl_name, plp_name in pddl_parameters.items()}
        robot = dispatched_robot(self.monitor.plp(name), pddl_keys, dispatch)
        key = robot_module(name, robot) if robot else name
        return key if key in self.watches else name

    @staticmethod
    def _action_names(library: Library) -> dict[str, tuple[str, dict[str, str]]]:
        """PDDL action name -> (PLP name, PDDL parameter -> PLP parameter), as compiled."""
        try:
            compiled = mappings(compile_library(library))
        except Exception as error:  # the monitor still watches the modules' own channels
            rospy.logwarn(
                f"plp_monitor: the PLPs do not compile ({error}); dispatcher notices are not followed"
            )
            return {}
        return {
            m.action_name: (m.plp_name, {p.name: p.plp_name for p in m.parameters}) for m in compiled.values()
        }

    def _guarded(self, what: str, handle: Callable[[Any], object]) -> Callable[[Any], None]:
        def callback(message: Any) -> None:
            with self.lock:
                try:
                    handle(message)
                except Exception as error:  # one bad message must not stop the monitor
                    rospy.logerr(f"plp_monitor: {what}: {type(error).__name__}: {error}")

        return callback

    def _listen(self, topic: str, message_type: type, what: str, handle: Callable[[Any], object]) -> None:
        self.subscribers.append(
            rospy.Subscriber(topic, message_type, self._guarded(f"{what} on {topic}", handle), queue_size=100)
        )

    def _types(self, name: str, channel: Channel):
        try:
            glue = self.monitor.library.glue_for(self.monitor.plp(name).name)
            return channel_types(glue, channel) if glue is not None else None
        except MessageTypeError as error:
            rospy.logwarn(f"plp_monitor: {name}: {channel.name} is not watched: {error}")
            return None

    def _subscribe(self, name: str, watched: Watch) -> None:
        wiring = watched.wiring
        watchers = {ChannelKind.TOPIC: self._subscribe_topic, ChannelKind.ACTION: self._subscribe_action}
        for trigger in watched.seen_triggers:
            types = self._types(name, trigger.channel)
            if types is not None:
                watchers[trigger.channel.kind](name, trigger, types.handle)
        if watched.seen_only_through_dispatcher:
            rospy.loginfo(
                f"plp_monitor: {name} is started by the service "
                f"{watched.unseen_triggers[0].channel.name}; ROS 1 shows no service call "
                "to a third node, so its runs are seen only when a dispatcher drives it"
            )
        for channel in wiring.subscriptions:
            types = self._types(name, channel)
            if types is not None:
                self._listen_readings(
                    name, channel, types.handle, wiring.readings_from(channel, MessagePart.MESSAGE)
                )
        stop = watched.stop
        if stop is not None and stop.channel not in [t.channel for t in watched.seen_triggers]:
            types = self._types(name, stop.channel)
            if types is not None:
                self._listen(
                    stop.channel.name,
                    types.handle,
                    f"{name} stop",
                    lambda m: self._on_stop(name, stop.channel, m),
                )

    def _listen_readings(self, name: str, channel: Channel, handle: type, routes: tuple[Route, ...]) -> None:
        self._listen(channel.name, handle, f"{name} input", lambda m: self._on_reading(name, routes, m))

    def _subscribe_topic(self, name: str, trigger: Trigger, handle: type) -> None:
        self._listen(
            trigger.channel.name,
            handle,
            f"{name} trigger",
            lambda m: self._on_trigger(name, trigger, m, f"topic {trigger.channel.name}"),
        )

    def _subscribe_action(self, name: str, trigger: Trigger, handle: type) -> None:
        channel, wiring, action = trigger.channel, self.watches[name].wiring, handle()
        base = channel.name.rstrip("/")
        self._listen(
            f"{base}/goal",
            type(action.action_goal),
            f"{name} goal",
            lambda m: self._on_goal(name, trigger, m),
        )
        self._listen(
            f"{base}/result",
            type(action.action_result),
            f"{name} result",
            lambda m: self._on_result(name, channel, m),
        )
        feedback = wiring.readings_from(channel, MessagePart.FEEDBACK)
        self._listen(
            f"{base}/feedback",
            type(action.action_feedback),
            f"{name} feedback",
            lambda m: self._on_reading(name, feedback, m.feedback),
        )
        self._listen(f"{base}/cancel", GoalID, f"{name} cancel", lambda m: self._on_cancel(name, m))

    # ------------------------------------------------------------ module channels

    def _on_stop(self, name: str, channel: Channel, message: Any) -> bool:
        """Ends the run if ``message`` is the module's stop message; says whether it was."""
        if not is_stop(self.watches[name].stop, channel, message):
            return False
        self._publish(
            self.monitor.end(name, Outcome.PREEMPTED, rospy.get_time(), f"stopped through {channel.name}")
        )
        return True

    def _on_trigger(self, name: str, trigger, message: Any, source: str) -> None:
        if self._on_stop(name, trigger.channel, message):
            return
        values, problems = arguments(trigger.writings, message)
        for problem in problems:
            rospy.logwarn(f"plp_monitor: {name}: {problem}")
        pending = self.pending.setdefault(name, {})
        pending.update(values)
        if self.watches[name].triggered_parameters <= pending.keys():
            self.pending[name] = {}
            self._publish(self.monitor.trigger(name, pending, rospy.get_time(), source))

    def _on_goal(self, name: str, trigger, message: Any) -> None:
        self.goal_ids[name] = message.goal_id.id
        self._on_trigger(name, trigger, message.goal, f"action goal {trigger.channel.name}")

    def _on_result(self, name: str, channel: Channel, message: Any) -> None:
        if message.status.goal_id.id != self.goal_ids.get(name):
            return
        now = rospy.get_time()
        routes = self.watches[name].wiring.readings_from(channel, MessagePart.RESULT)
        self._on_reading(name, routes, message.result)
        status, text = message.status.status, message.status.text
        if status in _PREEMPTED_STATES:
            self._publish(
                self.monitor.end(name, Outcome.PREEMPTED, now, f"action goal preempted {text}".strip())
            )
        else:
            succeeded = status == GoalStatus.SUCCEEDED
            self._publish(
                self.monitor.module_end(
                    name,
                    succeeded,
                    f"the action {'succeeded' if succeeded else 'failed'} "
                    f"(status {status}{': ' + text if text else ''})",
                    now,
                )
            )

    def _on_cancel(self, name: str, message: GoalID) -> None:
        if message.id in ("", self.goal_ids.get(name)):
            self._publish(
                self.monitor.end(name, Outcome.PREEMPTED, rospy.get_time(), "the action goal was cancelled")
            )

    def _on_reading(self, name: str, routes, message: Any) -> None:
        reports, problems = self.monitor.read(name, routes, message, rospy.get_time())
        for problem in problems:
            rospy.logwarn_throttle(10.0, f"plp_monitor: {name}: {problem}")
        self._publish(reports)

    # ------------------------------------------------------------ dispatcher notices

    def _on_dispatch(self, message: ActionDispatch) -> None:
        if message.name in self.actions:
            self.dispatched[message.action_id] = (
                message.name,
                {kv.key: kv.value for kv in message.parameters},
            )
            while len(self.dispatched) > _DISPATCHES_KEPT:
                self.dispatched.popitem(last=False)

    def _on_feedback(self, message: ActionFeedback) -> None:
        entry = self.dispatched.get(message.action_id)
        if entry is None:
            return
        action, dispatch = entry
        plp_name, pddl_parameters = self.actions[action]
        name = self._followed(plp_name, dispatch, pddl_parameters)
        info = {kv.key: kv.value for kv in message.information}
        now, source = rospy.get_time(), f"dispatcher action {message.action_id}"
        if message.status == ActionFeedback.ACTION_ENABLED:
            if self.watches[name].seen_only_through_dispatcher:
                plp = self.monitor.plp(name)
                self._publish(
                    self.monitor.trigger(
                        name, dispatched_arguments(plp, pddl_parameters, dispatch), now, source
                    )
                )
        elif message.status == ActionFeedback.ACTION_SUCCEEDED_TO_GOAL_STATE:
            unconfirmed = f" (unconfirmed: {info[UNCONFIRMED]})" if info.get(UNCONFIRMED) else ""
            self._publish(
                self.monitor.end(
                    name,
                    Outcome.SUCCESS,
                    now,
                    f"{source} succeeded: {info.get(FAILURE_REASON, '')}{unconfirmed}",
                )
            )
        elif message.status == ActionFeedback.ACTION_FAILED:
            self._publish(
                self.monitor.end(
                    name,
                    Outcome.FAILURE,
                    now,
                    f"{source} failed: {info.get(FAILURE_REASON, '')}",
                    info.get(FAILURE_MODE),
                )
            )

    # ------------------------------------------------------------ output

    def _record(self, record: ExecutionRecord) -> None:
        try:
            self.log.append(record)
        except (OSError, ValueError) as error:
            rospy.logerr(f"plp_monitor: cannot log {record.execution} to {self.log.path}: {error}")

    def _publish(self, reports: list[Report]) -> None:
        for report in reports:
            fields = report_fields(report)
            fields["parameters"] = [KeyValue(k, v) for k, v in fields["parameters"]]
            message = PLPExecutionReport(stamp=rospy.Time.from_sec(report.time), **fields)
            (rospy.logwarn if report.event == ReportEvent.WARNING else rospy.loginfo)(
                f"plp_monitor: {fields['message']}"
            )
            self.publisher.publish(message)

    def _on_shutdown(self) -> None:
        with self.lock:
            self.monitor.stop(rospy.get_time())


def robots_parameter() -> list[str]:
    """``~robots``: the robots' objects (a list, or names separated by spaces or commas)."""
    value = param("robots", "")
    names = value if isinstance(value, list) else str(value).replace(",", " ").split()
    return [str(name) for name in names]


def settings_from_parameters() -> TrackerSettings:
    defaults = TimeoutPolicy()
    return TrackerSettings(
        tuple(float(q) for q in param("warn_quantiles", [0.9, 0.99])),
        TimeoutPolicy(
            quantile=float(param("timeout_quantile", defaults.quantile)),
            floor=defaults.floor,
            default=float(param("default_timeout", defaults.default)),
            margin=float(param("timeout_margin", ROS_LATENCY_MARGIN)),
        ),
    )


def main(argv: list[str] | None = None) -> None:
    rospy.init_node("plp_monitor")
    given = rospy.myargv(argv if argv is not None else sys.argv)[1:]
    plp_dir = given[0] if given else str(param("plp_dir", ""))
    if not plp_dir:
        rospy.logfatal("plp_monitor: no PLP folder: rosrun plp_rosplan plp_monitor PLP_DIR (or set ~plp_dir)")
        sys.exit(2)
    try:
        library = load_library(plp_dir)
    except PLPError as error:
        rospy.logfatal(f"plp_monitor: the PLPs in {plp_dir} do not load:\n{error}")
        sys.exit(1)
    log = ExecutionLog(param("log", os.path.join(rospkg.get_ros_home(), "plp_monitor.jsonl")))
    try:
        summary = log.resume()
    except OSError as error:
        rospy.logerr(f"plp_monitor: cannot read the log {log.path} ({error.strerror}): numbering from 1")
        summary = LogSummary()
    for problem in summary.problems:
        rospy.logwarn(f"plp_monitor: {problem}")
    node = MonitorNode(library, log, settings_from_parameters())
    node.monitor.resume(summary)
    rospy.loginfo(
        f"plp_monitor: watching {', '.join(sorted(library.plps))}; log {log.path} ({summary.describe()})"
    )
    rospy.spin()
