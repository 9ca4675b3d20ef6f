"""The PLP dispatcher node: a generated file run alone, or several hosted in one node.

A generated file runs as one node (``plp_dispatcher FILE.py``), or several run in one node
(``plp_dispatchers FILE.py...``, what the generated launch file starts): the host loads and
compiles the PLP library once for all its dispatchers, where a node per dispatcher does it once
each, which on a small computer delays the first plan.  Each dispatcher is connected to ROS through
the ports of :mod:`plp_rosplan.plp_dispatcher.ros_ports`.

Node parameters (private; the launch file of ``plp generate`` sets them):
``~knowledge_base`` (rosplan_knowledge_base), ``~action_dispatch_topic`` and
``~action_feedback_topic`` (/rosplan_plan_dispatcher/action_dispatch, .../action_feedback),
``~replan_service`` (/rosplan_plan_supervisor/request_replan), ``~plan_topic``
(/rosplan_parsing_interface/complete_plan, EsterelPlan or CompletePlan), ``~tick_rate`` (10 Hz),
``~service_wait`` (5 s to wait for a module's service or action server before failing),
``~timeout_quantile``, ``~timeout_floor``, ``~default_timeout`` (override the generated file),
``~robot`` (the robot whose per-robot PLPs the dispatchers drive), ``~journal`` (the restart
journal of the actions the node enabled and has not finished,
:mod:`~plp_rosplan.plp_dispatcher.restart_journal`; default
``$ROS_HOME/plp_dispatchers/NODE.json``, with the node's full name; empty: none).

A node started again after it was killed (roslaunch respawns it) reports each action its journal
holds ACTION_FAILED, "the dispatcher was restarted", once something other than the PLP monitor
listens for the feedback, so that the plan dispatcher moves on and the supervisor replans.
"""

from __future__ import annotations

import functools
import runpy
import sys
import threading
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import genpy
import rospkg
import rospy
from rosplan_dispatch_msgs.msg import ActionDispatch

from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE
from plp_rosplan.planning.nodes.message_conversion import action_of
from plp_rosplan.plans.plan_model import CANCEL_ACTION, PlanAction
from plp_rosplan.plp.glue import Channel, MessagePart
from plp_rosplan.plp_dispatcher.configure import (
    CONFIGURATION_ERRORS,
    Configuration,
    ConfigurationError,
    DispatcherFile,
    configure,
    configure_all,
    read_dispatcher_file,
)
from plp_rosplan.plp_dispatcher.fleet_dispatch import OutOfServiceOnTimeout, serves
from plp_rosplan.plp_dispatcher.restart_journal import (
    RESTARTED_MODE,
    RESTARTED_REASON,
    JournalError,
    JournalingPlanner,
    Loaded,
    RestartJournal,
)
from plp_rosplan.plp_dispatcher.ros_ports import (
    Events,
    RosClock,
    RosKnowledgeBase,
    RosLog,
    RosLookups,
    RosMessageStore,
    RosModule,
    RosPlanner,
    feedback_listeners,
    plan_actions,
)
from plp_rosplan.plp_dispatcher.runtime import DispatcherRuntime, PlannerPort
from plp_rosplan.ros_node_support import (
    ACTION_DISPATCH_TOPIC,
    ACTION_FEEDBACK_TOPIC,
    PLAN_TOPIC,
    REQUEST_REPLAN_SERVICE,
    private_name,
)


def _node_parameters() -> dict[str, Any]:
    """The node's private parameters, read in one call: a host asks for each of them once per
    dispatcher it starts, which would be a master round trip each."""
    found = rospy.get_param("~", {})
    return found if isinstance(found, dict) else {}


class _Ticker:
    """One timer (``~tick_rate``) for every dispatcher of the node, queueing a tick for each that
    has a run: ten hosted dispatchers each with a timer at 10 Hz, their workers woken for ticks
    that find nothing to do, cost a few percent of a core while the node waits for its first
    action."""

    def __init__(self, parameters: Mapping[str, Any]):
        self._ticked: list[tuple[Events, DispatcherRuntime]] = []
        rospy.Timer(rospy.Duration(1.0 / float(parameters.get("tick_rate", 10.0))), self._tick)

    def add(self, events: Events, runtime: DispatcherRuntime) -> None:
        self._ticked.append((events, runtime))

    def _tick(self, _event: rospy.timer.TimerEvent) -> None:
        for events, runtime in self._ticked:
            if runtime.has_run:
                events.put(runtime.tick)


class _Hosted:
    """A started dispatcher: its name in the journal, its queue, its runtime and its feedback."""

    def __init__(self, name: str, events: Events, runtime: DispatcherRuntime, feedback: RosPlanner):
        self.name, self.events, self.runtime, self.feedback = name, events, runtime, feedback


def _open_journal(parameters: Mapping[str, Any]) -> tuple[RestartJournal | None, Loaded]:
    """The node's restart journal and what a killed predecessor left in it, read before the node
    subscribes to anything, so that a latched dispatch is recognised from its first message."""
    name = rospy.get_name().strip("/").replace("/", "__") + ".json"
    path = str(parameters.get("journal", Path(rospkg.get_ros_home()) / "plp_dispatchers" / name))
    if not path:
        return None, Loaded((), ())
    try:
        journal = RestartJournal(Path(path), str(rospy.get_param("/run_id", "")), rospy.logerr)
    except JournalError as error:
        rospy.logerr(f"{rospy.get_name()}: {error}; running without a restart journal")
        return None, Loaded((), ())
    loaded = journal.load()
    for problem in loaded.problems:
        rospy.logerr(f"{rospy.get_name()}: restart journal: {problem}")
    return journal, loaded


def _start(
    name: str,
    config: Configuration,
    parameters: Mapping[str, Any],
    ticker: _Ticker,
    journal: RestartJournal | None,
) -> _Hosted:
    """Connects one configured dispatcher; ``parameters``: the node's private parameters."""
    events = Events()
    client = KnowledgeBaseClient(str(parameters.get("knowledge_base", KNOWLEDGE_BASE_NODE)))
    sent = [t.channel for t in config.wiring.triggers] + (
        [config.wiring.stop.channel] if config.wiring.stop is not None else []
    )
    module = RosModule(sent, dict(config.types), events, float(parameters.get("service_wait", 5.0)))
    feedback = RosPlanner(
        private_name(str(parameters.get("action_feedback_topic", ACTION_FEEDBACK_TOPIC))),
        str(parameters.get("replan_service", REQUEST_REPLAN_SERVICE)),
    )
    planner: PlannerPort = feedback if journal is None else JournalingPlanner(feedback, journal, name)
    kb, store = RosKnowledgeBase(client), RosMessageStore(client)
    robot = config.robot
    if robot:
        planner = OutOfServiceOnTimeout(planner, kb, config.plp, robot, rospy.logwarn)
    runtime = DispatcherRuntime(
        config.plp,
        config.glue,
        config.wiring,
        config.binding,
        config.types,
        config.unavailable,
        module,
        planner,
        kb,
        store,
        RosClock(),
        RosLog(),
        config.options,
        config.assumptions,
        RosLookups(kb, store),
    )
    module.runtime = runtime

    def cancelled(action: PlanAction) -> None:
        runtime.on_dispatch(action)
        running = runtime.running
        if journal is not None and (
            running is None or (running.action_id, running.plan_id) != (action.action_id, action.plan_id)
        ):
            journal.remove(name, action)  # a cancelled run ends without feedback

    connections: set[int] = set()

    def dispatched(message: ActionDispatch) -> None:
        action = action_of(message)
        header = getattr(message, "_connection_header", None) or {}
        first_on_connection = id(header) not in connections
        connections.add(id(header))
        if (
            journal is not None
            and first_on_connection
            and header.get("latching") == "1"
            and journal.handled(name, action)
        ):
            rospy.loginfo(
                f"{name}: action {action.action_id} {action}, latched, was handled before the restart: "
                "not run again"
            )
            return
        if action.name == CANCEL_ACTION:
            events.put(lambda: cancelled(action))
        elif serves(config.plp, config.binding.action, config.binding.pddl_keys, robot, action):
            events.put(lambda: runtime.on_dispatch(action))

    rospy.Subscriber(
        private_name(str(parameters.get("action_dispatch_topic", ACTION_DISPATCH_TOPIC))),
        ActionDispatch,
        dispatched,
        queue_size=1000,
    )

    def planned(message: rospy.AnyMsg) -> None:
        try:
            actions = plan_actions(message)
        except (ValueError, genpy.DeserializationError) as error:
            rospy.logwarn(f"ignoring a plan on {message._connection_header.get('topic')}: {error}")
            return
        events.put(lambda: runtime.on_plan(actions))

    rospy.Subscriber(
        private_name(str(parameters.get("plan_topic", PLAN_TOPIC))), rospy.AnyMsg, planned, queue_size=2
    )
    for channel in config.wiring.subscriptions:
        if channel not in config.types:
            continue

        def received(message: Any, channel: Channel = channel) -> None:
            events.put(lambda: runtime.on_message(channel, MessagePart.MESSAGE, message))

        rospy.Subscriber(channel.name, config.types[channel].handle, received, queue_size=10)
    ticker.add(events, runtime)
    return _Hosted(name, events, runtime, feedback)


def _fail_interrupted(runtime: DispatcherRuntime, action: PlanAction) -> None:
    runtime.fail_interrupted(action, RESTARTED_REASON, RESTARTED_MODE)


def _report_interrupted(journal: RestartJournal | None, loaded: Loaded, hosted: list[_Hosted]) -> None:
    """Fails the actions a killed predecessor of this node left unfinished, once something other
    than the PLP monitor listens for feedback (the plan dispatcher may be starting too)."""
    if journal is None or not loaded.entries:
        return
    by_name = {h.name: h for h in hosted}
    for entry in loaded.entries:
        if entry.dispatcher not in by_name:
            rospy.logerr(
                f"{rospy.get_name()}: the journal names action {entry.action.action_id} {entry.action} "
                f"of {entry.dispatcher}, which this node no longer runs: not reported"
            )
            journal.remove(entry.dispatcher, entry.action)

    def report() -> None:
        while not rospy.is_shutdown() and not any(feedback_listeners(h.feedback.publisher) for h in hosted):
            rospy.sleep(0.1)
        for entry in loaded.entries:
            target = by_name.get(entry.dispatcher)
            if target is not None:
                target.events.put(functools.partial(_fail_interrupted, target.runtime, entry.action))

    threading.Thread(target=report, name="plp_dispatcher_restart", daemon=True).start()


def _announce(label: str, config: Configuration) -> None:
    for reason in config.unavailable.values():
        rospy.logerr(f"{label}: {reason}; actions that need it fail with this reason")
    rospy.loginfo(
        f"{label}: dispatching action '{config.binding.action}' to the module of "
        f"{config.plp.name} ({config.plp.kind.value} PLP)"
    )


def run_dispatcher(dispatcher: DispatcherFile) -> None:
    """A generated file run alone: one node, ``plp_<plp>_dispatcher``.  Exits with status 1 and
    the reason when the PLP library or the settings cannot be used."""
    rospy.init_node(dispatcher.node_name)
    node = rospy.get_name()
    parameters = _node_parameters()
    try:
        config = configure(dispatcher.settings(parameters.get, str(parameters.get("robot", ""))))
    except CONFIGURATION_ERRORS as error:
        rospy.logfatal(f"{node}: cannot start the dispatcher of {dispatcher.plp}:\n{error}")
        sys.exit(1)
    journal, loaded = _open_journal(parameters)
    hosted = _start(dispatcher.node_name, config, parameters, _Ticker(parameters), journal)
    _announce(node, config)
    _report_interrupted(journal, loaded, [hosted])
    rospy.spin()


def run_generated_file() -> None:
    """``plp_dispatcher FILE.py``: runs a file written by ``plp generate`` as a node, so that a
    launch file outside any package can start it (``pkg="plp_rosplan" type="plp_dispatcher"``)."""
    arguments = rospy.myargv(sys.argv)[1:]
    if len(arguments) != 1:
        sys.stderr.write("usage: plp_dispatcher GENERATED_DISPATCHER.py\n")
        sys.exit(2)
    runpy.run_path(arguments[0], run_name="__main__")


def run_hosted_files() -> None:
    """``plp_dispatchers FILE.py...``: the dispatchers of several generated files in one node
    (``plp_dispatchers``).  Each PLP library is loaded and compiled once; each dispatcher keeps
    its own event queue, so a slow module or KB call of one never delays another.  The node's
    parameters apply to every dispatcher it hosts.  A dispatcher that cannot start is logged with
    its reason and left out; ``~dispatchers`` lists the ones running once all of them listen.
    Exits with status 1 when none can start."""
    rospy.init_node("plp_dispatchers")
    node = rospy.get_name()
    paths = rospy.myargv(sys.argv)[1:]
    if not paths:
        rospy.logfatal(f"{node}: usage: plp_dispatchers GENERATED_DISPATCHER.py...")
        sys.exit(2)
    parameters = _node_parameters()
    robot = str(parameters.get("robot", ""))
    files: list[DispatcherFile] = []
    for path in paths:
        try:
            files.append(read_dispatcher_file(path))
        except ConfigurationError as error:
            rospy.logfatal(f"{node}: {error}")
    configurations = configure_all([f.settings(parameters.get, robot) for f in files])
    running: list[str] = []
    hosted: list[_Hosted] = []
    ticker = _Ticker(parameters)
    journal, loaded = _open_journal(parameters)
    for dispatcher, config in zip(files, configurations):
        label = f"{node}/{dispatcher.node_name}"
        if isinstance(config, Exception):
            rospy.logfatal(f"{label}: cannot start the dispatcher of {dispatcher.plp}:\n{config}")
            continue
        hosted.append(_start(dispatcher.node_name, config, parameters, ticker, journal))
        _announce(label, config)
        running.append(dispatcher.node_name)
    if not running:
        sys.exit(1)
    _report_interrupted(journal, loaded, hosted)
    rospy.set_param("~dispatchers", running)
    rospy.spin()
