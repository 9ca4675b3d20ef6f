"""``plp run``'s node: prepares the library, starts the system, asks for the goal, tells the story,
writes the report and stops what it started, also when SIGINT or SIGTERM comes first."""

from __future__ import annotations

import signal
import subprocess
import time
from pathlib import Path
from types import FrameType

import rospy

from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE
from plp_rosplan.kb.store import StoreError, domain_digest, remove_database, saved_state
from plp_rosplan.kb.table_loader_client import LoadError, store_tables
from plp_rosplan.kb.table_messages import table_messages
from plp_rosplan.plp.message_table import TableError, read_table
from plp_rosplan.report.journal import Journal
from plp_rosplan.ros_node_support import PLAN_SUPERVISOR, wait_for_services
from plp_rosplan.session.outcome import (
    ExitStatus,
    RunOutcome,
    interrupted_status,
    state_line,
    supervisor_outcome,
)
from plp_rosplan.session.preparation import RunFiles, StepError, dispatcher_nodes, message_tables, prepare
from plp_rosplan.session.ros_session import (
    GoalRequest,
    Recorder,
    cancel_running_actions,
    master_online,
    missing_dispatchers,
    start_launch,
    stop_launch,
    wait_for_master,
    write_report,
)
from plp_rosplan.session.run_command import RunSettings

NODE_NAME = "plp_run"
MASTER_WAIT = 30.0  # s for a master roslaunch starts to answer
SYSTEM_WAIT = 60.0  # s for the supervisor and the dispatchers to come up


class Interrupted(Exception):
    def __init__(self, signal_number: int) -> None:
        super().__init__(signal.Signals(signal_number).name)
        self.signal_number = signal_number


class SignalGuard:
    """Turns the first SIGINT or SIGTERM into :class:`Interrupted` where the run is, so that its
    cleanup runs; once the cleanup has begun, signals are ignored until it is done."""

    def __init__(self) -> None:
        self.armed = True
        for number in (signal.SIGINT, signal.SIGTERM):
            signal.signal(number, self._handle)

    def _handle(self, number: int, _frame: FrameType | None) -> None:
        if self.armed:
            self.armed = False
            raise Interrupted(number)


def say(line: str) -> None:
    print(line, flush=True)


def run_library(settings: RunSettings) -> int:
    files = settings.files
    guard = SignalGuard()
    try:
        say(f"plp run: {settings.plp_dir} with {settings.problem}, files in {files.out_dir}")
        failed = _prepare(settings, files)
        tables: list[tuple[Path, list]] = []
        if failed is None:
            tables, failed = _read_tables(settings)
        if failed is not None:
            say(f"plp run: {failed.verdict()}; nothing was started")
            return failed.status
        run = SystemRun(settings, files, tables)
    except Interrupted as interrupted:
        say(f"plp run: interrupted by {interrupted} while preparing; nothing was started")
        return interrupted_status(interrupted.signal_number)
    try:
        outcome = run.reach_goal()
    except Interrupted as interrupted:
        outcome = RunOutcome(interrupted_status(interrupted.signal_number), f"interrupted by {interrupted}")
    guard.armed = False
    run.stop(outcome)
    say(run.report(outcome))
    return outcome.status


def _prepare(settings: RunSettings, files: RunFiles) -> RunOutcome | None:
    """Compiles, generates and readies the KB's saved state; the outcome when that failed."""
    try:
        files.clear()
        for report in prepare(
            settings.plp_dir,
            settings.problem,
            files,
            settings.shared_flags,
            settings.compile_flags,
            settings.generate_flags,
        ):
            say(report)
        knowledge = str(files.knowledge)
        saved = saved_state(knowledge)
        removed = bool(remove_database(knowledge)) if settings.fresh else False
    except (StepError, StoreError, OSError) as error:
        return RunOutcome(ExitStatus.BAD_INPUT, str(error))
    digest = domain_digest(files.domain.read_text(encoding="utf-8-sig"))
    say(state_line(files.knowledge, settings.problem, saved, settings.fresh, removed, digest))
    return None


def _read_tables(settings: RunSettings) -> tuple[list[tuple[Path, list]], RunOutcome | None]:
    """The messages of every table the glues name, read and checked before anything starts."""
    try:
        return [(path, table_messages(read_table(path))) for path in message_tables(settings.plp_dir)], None
    except TableError as error:
        return [], RunOutcome(ExitStatus.BAD_INPUT, str(error))


class SystemRun:
    """The launched system and what it tells, from its start to its report."""

    def __init__(self, settings: RunSettings, files: RunFiles, tables: list[tuple[Path, list]]) -> None:
        self.settings = settings
        self.files = files
        # Stored by the run itself, not by the dispatchers' loader node, whose end nothing waits
        # for: the first action would read the store before the loader had filled it.
        self.tables = tables
        self.launch: subprocess.Popen | None = None
        self.recorder: Recorder | None = None
        self.started = time.monotonic()
        # Closed by stop(): the journal is written until the system stops.
        self.journal_file = open(files.journal, "w", encoding="utf-8")  # noqa: SIM115
        self.journal = Journal(self.journal_file)
        if settings.monitor:
            # The monitor appends a line per execution: a run without one leaves an empty log.
            files.monitor_log.touch()

    def _not_up(self, reason: str) -> RunOutcome:
        return RunOutcome(ExitStatus.SYSTEM_NOT_UP, f"{reason} (log {self.files.system_log})")

    def reach_goal(self) -> RunOutcome:
        had_master = master_online()
        self.launch = start_launch(
            "plp_system.launch", self.settings.launch_arguments(), self.files.system_log
        )
        say(
            "plp run: system starting on "
            + ("the running master" if had_master else "a master roslaunch starts, and stops at the end")
            + f" (log {self.files.system_log})"
        )
        no_master = wait_for_master(self.launch, MASTER_WAIT)
        if no_master is not None:
            return self._not_up(no_master)
        rospy.init_node(NODE_NAME, disable_signals=True)
        self.recorder = Recorder(self.journal, self.started)
        try:
            wait_for_services([PLAN_SUPERVISOR + "/supervise"], SYSTEM_WAIT)
        except rospy.ROSException as error:
            return self._not_up(f"the plan supervisor did not come up: {error}")
        nodes = dispatcher_nodes(self.settings.plp_dir, self.files.dispatchers, [])
        missing = missing_dispatchers(nodes, SYSTEM_WAIT)
        if missing:
            return self._not_up(f"these dispatchers do not listen for actions: {', '.join(missing)}")
        if self.tables:
            try:
                for line in store_tables(self.tables, KNOWLEDGE_BASE_NODE, SYSTEM_WAIT):
                    say(f"plp run: {line}")
            except LoadError as error:
                return self._not_up(f"the message tables could not be stored: {error}")
        timeout = self.settings.timeout
        say(
            f"plp run: {len(nodes)} dispatcher(s) listen; asking the supervisor for the goal"
            + (f" (timeout {timeout:g} s)" if timeout is not None else "")
        )
        result = GoalRequest(self.recorder).wait(timeout)
        return supervisor_outcome(result, timeout)

    def stop(self, outcome: RunOutcome) -> None:
        """Stops the running actions (unless the goal was reached) and everything launched."""
        if self.recorder is not None:
            if not outcome.achieved:
                cancel_running_actions(self.recorder)
            rospy.signal_shutdown(f"plp run: {outcome.verdict()}")
        stop_launch(self.launch)
        if self.recorder is not None:
            self.recorder.stop()
        self.journal_file.close()

    def report(self, outcome: RunOutcome) -> str:
        return write_report(
            self.journal,
            self.files,
            outcome.achieved,
            f"plp run: {outcome.verdict()}",
            time.monotonic() - self.started,
            title=f"plp run: {self.settings.plp_dir.name} with {self.settings.problem.name}",
        )
