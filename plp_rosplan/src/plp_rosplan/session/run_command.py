"""``plp run PLP_DIR --problem GOAL.pddl [--out DIR] [--timeout S] [--fresh] ...``.

Compiles the library, generates its dispatchers, starts the knowledge base, the planning system with
the plan supervisor, the dispatchers and the monitor (``plp_system.launch``) against the master of
``ROS_MASTER_URI`` (roslaunch starts one when none answers), asks the supervisor for the goal,
prints one line per attempt and per finished action, writes the execution log, the timeline, the
monitor's log and the summary to the output folder, and stops everything it started.  The user's
modules are not started: they run already, or come up while the dispatchers wait for them.  The exit
statuses are :class:`plp_rosplan.session.outcome.ExitStatus`'s.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from plp_rosplan.compiler.options import Mode, add_compile_arguments
from plp_rosplan.dashboard.http_server import DEFAULT_PORT as DASHBOARD_PORT
from plp_rosplan.session.outcome import ExitStatus
from plp_rosplan.session.preparation import RunFiles, system_arguments


def default_out_dir(environ: Mapping[str, str]) -> Path:
    """``$ROS_HOME/plp_rosplan/run`` (``~/.ros/plp_rosplan/run`` when ROS_HOME is unset): beside the
    logs and the planning system's data, where a ROS user looks for what a run left, whatever folder
    the command was typed in (a node that roslaunch starts runs in ROS_HOME)."""
    ros_home = environ.get("ROS_HOME") or str(Path(environ.get("HOME", "~")).expanduser() / ".ros")
    return Path(ros_home) / "plp_rosplan" / "run"


@dataclass(frozen=True)
class RunSettings:
    plp_dir: Path
    problem: Path
    out_dir: Path
    timeout: float | None  # s from asking for the goal to the supervisor's result; None: no limit
    fresh: bool
    shared_flags: tuple[str, ...]  # compile options, for plp compile and plp generate alike
    compile_flags: tuple[str, ...]
    generate_flags: tuple[str, ...]
    max_attempts: int
    planner_timeout: float
    service_wait: float
    monitor: bool
    dashboard: bool = False
    dashboard_port: int = DASHBOARD_PORT

    @property
    def files(self) -> RunFiles:
        return RunFiles(self.out_dir)

    def launch_arguments(self) -> list[str]:
        """``plp_system.launch``'s arguments for this run."""
        return [
            *system_arguments(self.files),
            f"monitor:={str(self.monitor).lower()}",
            f"max_attempts:={self.max_attempts}",
            f"planner_timeout:={self.planner_timeout:g}",
            f"service_wait:={self.service_wait:g}",
            f"dashboard:={str(self.dashboard).lower()}",
            f"dashboard_port:={self.dashboard_port}",
            "load_tables:=false",
        ]


def settings_of(arguments: argparse.Namespace, environ: Mapping[str, str]) -> RunSettings:
    """The run the command line asks for; ValueError saying which argument is wrong and why."""
    plp_dir, problem = Path(arguments.plp_dir).resolve(), Path(arguments.problem).resolve()
    if not plp_dir.is_dir():
        raise ValueError(f"PLP_DIR {arguments.plp_dir}: no such folder")
    if not problem.is_file():
        raise ValueError(f"--problem {arguments.problem}: no such file")
    for name in ("timeout", "planner_timeout", "service_wait"):
        value = getattr(arguments, name)
        if value is not None and not value > 0:
            raise ValueError(f"--{name.replace('_', '-')} {value:g}: give a positive number of seconds")
    if not 1 <= arguments.dashboard_port <= 65535:
        raise ValueError(f"--dashboard-port {arguments.dashboard_port}: give a TCP port, 1-65535")
    if arguments.max_attempts < 1:
        raise ValueError(f"--max-attempts {arguments.max_attempts}: give at least 1")
    po = arguments.mode == Mode.PO.value
    if arguments.assume and not po:
        raise ValueError("--assume is for --mode po")
    out_dir = Path(arguments.out).resolve() if arguments.out else default_out_dir(environ)
    files = RunFiles(out_dir)
    shared = [f"--mode={arguments.mode}", f"--domain-name={arguments.domain_name}"]
    shared += ["--classical"] * arguments.classical + ["--no-numeric"] * arguments.no_numeric
    return RunSettings(
        plp_dir,
        problem,
        out_dir,
        arguments.timeout,
        arguments.fresh,
        tuple(shared),
        tuple(f"--assume={assumption}" for assumption in arguments.assume),
        (f"--assumptions={files.assumptions}",) if po else (),
        arguments.max_attempts,
        arguments.planner_timeout,
        arguments.service_wait,
        not arguments.no_monitor,
        arguments.dashboard,
        arguments.dashboard_port,
    )


def run(arguments: argparse.Namespace) -> int:
    try:
        settings = settings_of(arguments, os.environ)
    except ValueError as error:
        print(f"plp run: {error}", file=sys.stderr)
        return ExitStatus.BAD_INPUT
    # Imported here: rospy and the messages, which the other plp subcommands do not need.
    from plp_rosplan.session.run_node import run_library

    return run_library(settings)


def add_command(subcommands: argparse._SubParsersAction) -> None:
    parser = subcommands.add_parser(
        "run",
        help="compile, generate, start the planning system and reach the problem's goal",
        description="Compile PLP_DIR, generate its dispatchers, start the knowledge base, the planning "
        "system with the plan supervisor, the dispatchers and the monitor on the master of "
        "ROS_MASTER_URI (starting one when none answers), reach the goal of the problem with your "
        "modules (started by you, before or after), print the story and write it to the output folder, "
        "then stop what it started. Exit status: 0 goal achieved, 1 the supervisor gave up, 2 bad input, "
        "3 the system did not come up, 4 timeout, 128+N interrupted by signal N.",
    )
    parser.add_argument("plp_dir", metavar="PLP_DIR", help="folder of PLP and glue files")
    parser.add_argument(
        "--problem", required=True, metavar="GOAL.pddl", help="your problem: objects, initial state, goal"
    )
    parser.add_argument(
        "--out",
        metavar="DIR",
        help="where the run writes the compiled PDDL, the dispatchers, the knowledge base's saved state "
        "and its report (default: $ROS_HOME/plp_rosplan/run, ~/.ros/plp_rosplan/run)",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        metavar="S",
        help="seconds from asking for the goal to the supervisor's result; then the running actions "
        "are cancelled and the run exits with status 4 (default: no limit)",
    )
    parser.add_argument(
        "--fresh",
        action="store_true",
        help="delete the knowledge base's saved state first and start from the problem (without it, "
        "a rerun resumes the state the last run left, and says so)",
    )
    add_compile_arguments(parser, "the kind of PDDL compiled, for plp compile and plp generate alike")
    parser.add_argument(
        "--assume",
        action="append",
        default=[],
        metavar="PREDICATE=true|false",
        help="PO mode: the value assumed for unstated facts of PREDICATE (plp compile --assume)",
    )
    parser.add_argument(
        "--max-attempts",
        type=int,
        default=10,
        metavar="N",
        help="planning attempts before the supervisor gives up (default: %(default)s)",
    )
    parser.add_argument(
        "--planner-timeout",
        type=float,
        default=60.0,
        metavar="S",
        help="seconds the planner may take for one attempt (default: %(default)g)",
    )
    parser.add_argument(
        "--service-wait",
        type=float,
        default=5.0,
        metavar="S",
        help="seconds a dispatcher waits for its module's service or action server at each action, "
        "e.g. more for modules still starting (default: %(default)g)",
    )
    parser.add_argument("--no-monitor", action="store_true", help="do not start plp_monitor")
    parser.add_argument(
        "--dashboard",
        action="store_true",
        help="also serve the live mission page (plan, knowledge base, modules) at "
        "http://127.0.0.1:PORT/, this computer only",
    )
    parser.add_argument(
        "--dashboard-port",
        type=int,
        default=DASHBOARD_PORT,
        metavar="PORT",
        help="with --dashboard, the page's TCP port (default: %(default)s)",
    )
    parser.set_defaults(run=run)
