"""A run's ROS side, shared by ``plp run`` and the demo: the launched system, the recorder that
turns the plan's traffic into the journal and the printed story, the request for the goal, and the
files written at the end.

The system is started by ``roslaunch`` in a session of its own, so a Ctrl-C at the terminal reaches
this process only, which then stops the system in order.  roslaunch starts a master when none
answers at ``ROS_MASTER_URI`` and stops the master at the end only when it started it.
"""

from __future__ import annotations

import json
import signal
import subprocess
import threading
import time
from pathlib import Path

import rosgraph
import rospy
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from rosplan_dispatch_msgs.srv import DispatchService
from rosplan_knowledge_msgs.msg import StatusUpdate
from std_msgs.msg import String
from std_srvs.srv import Empty

from plp_rosplan.kb.kb_client import ROS_RETRY
from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE, Failure, kb_path
from plp_rosplan.plp_dispatcher.dispatchers_client import listening_dispatchers
from plp_rosplan.report.journal import Journal
from plp_rosplan.report.timeline import draw_timeline
from plp_rosplan.ros_node_support import (
    ACTION_DISPATCH_TOPIC,
    ACTION_FEEDBACK_TOPIC,
    PLAN_SUPERVISOR,
    PLANNER_INTERFACE,
)
from plp_rosplan.session.preparation import RunFiles

CANCEL_DISPATCH_SERVICE = "/rosplan_plan_dispatcher/cancel_dispatch"
STOP_WAIT = 20.0  # s for a launch to stop its nodes after SIGINT before it is killed
CANCEL_WAIT = 3.0  # s for the running actions to end after a cancel, before the system stops
RESULT_AFTER_ANSWER = 2.0  # s for the latched result to follow the supervise service's answer
# s for a supervisor that died to be started again (roslaunch's respawn) and answer
SUPERVISOR_RESTART_WAIT = 30.0


class Recorder:
    """Turns the plan's ROS traffic into journal events and prints each attempt, the planner's line
    and each finished action."""

    def __init__(self, journal: Journal, started: float) -> None:
        self.journal = journal
        self.started = started
        self.result: dict | None = None
        self._subscribers = [
            rospy.Subscriber(ACTION_DISPATCH_TOPIC, ActionDispatch, self._on_dispatch, queue_size=100),
            rospy.Subscriber(ACTION_FEEDBACK_TOPIC, ActionFeedback, self._on_feedback, queue_size=100),
            rospy.Subscriber(
                kb_path(KNOWLEDGE_BASE_NODE, "status/update"),
                StatusUpdate,
                self._on_kb_change,
                queue_size=100,
            ),
            rospy.Subscriber(PLAN_SUPERVISOR + "/attempts", String, self._on_attempt, queue_size=10),
            rospy.Subscriber(
                PLANNER_INTERFACE + "/planning_outcome", String, self._on_planning, queue_size=10
            ),
            rospy.Subscriber(PLAN_SUPERVISOR + "/result", String, self._on_result, queue_size=1),
        ]

    def now(self) -> float:
        return time.monotonic() - self.started

    def stop(self) -> None:
        """Records nothing more: the journal's file is about to close, and a message still arriving
        (a late feedback, another node's line) must not write to it."""
        for subscriber in self._subscribers:
            subscriber.unregister()
        self._subscribers = []

    def running_actions(self) -> int:
        return sum(1 for run in self.journal.runs if run.end is None)

    def _on_dispatch(self, msg: ActionDispatch) -> None:
        self.journal.record(
            self.now(),
            "dispatch",
            plan_id=msg.plan_id,
            action_id=msg.action_id,
            name=msg.name,
            arguments=[kv.value for kv in msg.parameters],
            duration=round(msg.duration, 3),
        )

    def _on_feedback(self, msg: ActionFeedback) -> None:
        reason = "; ".join(f"{kv.key}: {kv.value}" for kv in msg.information)
        run = self.journal.record(
            self.now(),
            "feedback",
            plan_id=msg.plan_id,
            action_id=msg.action_id,
            status=msg.status,
            reason=reason,
        )
        if run is not None:
            print(Journal.progress_line(run), flush=True)

    def _on_kb_change(self, msg: StatusUpdate) -> None:
        self.journal.record(self.now(), "kb_change", client=msg.last_update_client)

    def _on_attempt(self, msg: String) -> None:
        text = msg.data
        number = int(text.split()[1].split("/")[0]) if text.startswith("attempt ") else 0
        self.journal.record(self.now(), "attempt", attempt=number, reason=text)
        print(f"[{self.now():7.2f} s] {text}", flush=True)

    def _on_planning(self, msg: String) -> None:
        """The planner's line for each attempt: which engine answered, and in how long."""
        self.journal.record(self.now(), "planning", outcome=msg.data)
        print(f"[{self.now():7.2f} s]   planner: {msg.data}", flush=True)

    def _on_result(self, msg: String) -> None:
        self.result = json.loads(msg.data)
        self.journal.record(self.now(), "goal", **self.result)


def start_launch(launch_file: str, arguments: list[str], log: Path) -> subprocess.Popen:
    """``roslaunch plp_rosplan LAUNCH_FILE ARGUMENTS``, its output in ``log``, in a session of its own."""
    # The launch writes this file for as long as it runs, past this function.
    output = open(log, "w")  # noqa: SIM115
    return subprocess.Popen(
        ["roslaunch", "--skip-log-check", "plp_rosplan", launch_file, *arguments],
        stdout=output,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )


def stop_launch(process: subprocess.Popen | None) -> None:
    """Stops a launch as Ctrl-C would (its nodes, and its master if it started one)."""
    if process is not None and process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=STOP_WAIT)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def master_online() -> bool:
    return bool(rosgraph.is_master_online())


def wait_for_master(launch: subprocess.Popen, timeout: float) -> str | None:
    """Waits until the master answers; None, or why it does not (the launch ended, or the time ran out)."""
    deadline = time.monotonic() + timeout
    master = rosgraph.get_master_uri()
    while not master_online():
        if launch.poll() is not None:
            return f"roslaunch ended (exit {launch.returncode}) before the master at {master} answered"
        if time.monotonic() > deadline:
            return f"the master at {master} did not answer within {timeout:g} s"
        time.sleep(0.1)
    return None


def missing_dispatchers(nodes: list[str], timeout: float) -> list[str]:
    """Waits until every dispatcher of ``nodes`` listens to the action dispatch topic; returns those
    that did not within ``timeout`` s.  An action dispatched before its dispatcher listens is lost,
    and a plan is found in about two seconds, sooner than a robot's dispatchers come up."""
    deadline = time.monotonic() + timeout
    while True:
        listening = listening_dispatchers(ACTION_DISPATCH_TOPIC, rospy.get_name())
        missing = [node for node in nodes if node not in listening]
        if not missing or time.monotonic() > deadline or rospy.is_shutdown():
            return missing
        rospy.sleep(0.05)


class GoalRequest:
    """Asks the supervisor to reach the goals, in a thread of its own: the service answers only when
    the supervised run ends, and the caller keeps its own deadline and stays interruptible.

    A supervisor that dies during the run is started again by roslaunch and goes on with the run:
    the call, whose connection broke, is made again once the supervisor answers (up to
    ``SUPERVISOR_RESTART_WAIT`` s), and the new call answers the outcome of that run; meanwhile the
    resumed run's latched result may come first."""

    def __init__(self, recorder: Recorder) -> None:
        self.recorder = recorder
        self.error = ""
        self.answered = threading.Event()
        self._thread = threading.Thread(target=self._call, daemon=True)
        self._thread.start()

    def _call(self) -> None:
        supervise = rospy.ServiceProxy(PLAN_SUPERVISOR + "/supervise", DispatchService)
        gone_since: float | None = None
        while True:
            try:
                supervise()
                break
            except rospy.ROSInterruptException as error:
                self.error = str(error)
                break
            except (rospy.ROSException, rospy.ServiceException) as error:
                if ROS_RETRY.classify(error) is not Failure.TRANSIENT:
                    self.error = str(error)  # the supervisor answered with a failure
                    break
                now = time.monotonic()
                if gone_since is None:
                    gone_since = now
                    print(
                        f"[{self.recorder.now():7.2f} s] the supervisor does not answer ({error}); "
                        f"waiting up to {SUPERVISOR_RESTART_WAIT:g} s for it to come back to its run",
                        flush=True,
                    )
                elif now - gone_since > SUPERVISOR_RESTART_WAIT or rospy.is_shutdown():
                    self.error = f"it did not come back within {SUPERVISOR_RESTART_WAIT:g} s: {error}"
                    break
                time.sleep(0.25)
        self.answered.set()

    def wait(self, timeout: float | None) -> dict | None:
        """The supervisor's result; None when none came within ``timeout`` s (None: no limit).
        A failed call becomes a result that says why."""
        deadline = None if timeout is None else time.monotonic() + timeout
        answered_at = None
        while self.recorder.result is None and not rospy.is_shutdown():
            if self.answered.is_set():
                if self.error:
                    return {"goal_achieved": False, "description": f"the supervisor failed: {self.error}"}
                answered_at = answered_at or time.monotonic()
                if time.monotonic() - answered_at > RESULT_AFTER_ANSWER:
                    return {"goal_achieved": False, "description": "the supervisor published no result"}
            if deadline is not None and time.monotonic() > deadline:
                return None
            time.sleep(0.05)
        return self.recorder.result


def cancel_running_actions(recorder: Recorder) -> None:
    """Cancels the dispatch so that the dispatchers stop their modules (a module whose client just
    disappears would go on moving the robot), and waits a little for the actions to end."""
    if not recorder.running_actions():
        return
    try:
        rospy.wait_for_service(CANCEL_DISPATCH_SERVICE, 1.0)
        rospy.ServiceProxy(CANCEL_DISPATCH_SERVICE, Empty)()
    except (rospy.ROSException, rospy.ServiceException) as error:
        print(f"could not cancel the running actions: {error}", flush=True)
        return
    deadline = time.monotonic() + CANCEL_WAIT
    while recorder.running_actions() and time.monotonic() < deadline:
        time.sleep(0.05)


def write_report(
    journal: Journal, files: RunFiles, achieved: bool, verdict: str, total: float, title: str
) -> str:
    """Writes the summary and the timeline; returns what to print: the summary and where the files are."""
    summary = journal.summary(goal_achieved=achieved, total_time=total) + "\n" + verdict
    files.summary.write_text(summary + "\n")
    draw_timeline(journal, files.timeline, title=title)
    return (
        f"\n{summary}\n\nexecution log: {files.journal}\ntimeline:      {files.timeline}\n"
        f"monitor log:   {files.monitor_log}\nsummary:       {files.summary}"
    )
