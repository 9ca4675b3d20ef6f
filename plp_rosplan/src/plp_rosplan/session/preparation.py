"""A run's preparation, without ROS: where its files go, compiling the PLPs, generating their
dispatchers, and which dispatcher nodes the run then waits for.

Both steps go through the ``plp`` command line, the same contract a user has, so a run shows the
compiler's report and proves that the generated files run as written.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.plp.robot_scope import robot_parameter


class StepError(RuntimeError):
    """A preparation step failed; the message holds the command's own output."""


@dataclass(frozen=True)
class RunFiles:
    """Where one run keeps everything it makes."""

    out_dir: Path

    @property
    def pddl(self) -> Path:
        return self.out_dir / "pddl"

    @property
    def domain(self) -> Path:
        return self.pddl / "domain.pddl"

    @property
    def initial_problem(self) -> Path:
        """The user's problem completed by the compiler (resources, costs, metric): the KB loads it."""
        return self.pddl / "problem.pddl"

    @property
    def assumptions(self) -> Path:
        """PO mode: what the compiler assumed for unstated facts; the dispatchers revise it."""
        return self.pddl / "assumptions.json"

    @property
    def generated_problem(self) -> Path:
        """What the problem interface writes from the live KB before each planning attempt."""
        return self.pddl / "generated_problem.pddl"

    @property
    def dispatchers(self) -> Path:
        return self.out_dir / "dispatchers"

    @property
    def dispatchers_launch(self) -> Path:
        return self.dispatchers / "dispatchers.launch"

    @property
    def knowledge(self) -> Path:
        return self.out_dir / "knowledge.sqlite"

    @property
    def world_state(self) -> Path:
        """The simulated world's saved state, which a respawned world takes up."""
        return self.out_dir / "world_state.json"

    @property
    def journal(self) -> Path:
        return self.out_dir / "execution_log.jsonl"

    @property
    def timeline(self) -> Path:
        return self.out_dir / "timeline.png"

    @property
    def monitor_log(self) -> Path:
        return self.out_dir / "monitor_log.jsonl"

    @property
    def summary(self) -> Path:
        return self.out_dir / "summary.txt"

    @property
    def system_log(self) -> Path:
        return self.out_dir / "system.log"

    def clear(self) -> None:
        """Removes what an earlier run made here, except the knowledge base's saved state (whether
        a run resumes it is the caller's choice): a dispatcher left from a PLP since removed would
        be waited for, and a stale log would be read as this run's."""
        for folder in (self.pddl, self.dispatchers):
            if folder.exists():
                shutil.rmtree(folder)
        for made in (self.journal, self.timeline, self.monitor_log, self.summary, self.system_log):
            made.unlink(missing_ok=True)
        for saved in self.out_dir.glob(f"*{self.world_state.name}"):  # the fleet's robot1_... too
            saved.unlink()
        self.out_dir.mkdir(parents=True, exist_ok=True)


def run_plp(*arguments: str) -> str:
    """Runs ``plp ARGUMENTS`` with this interpreter; returns its output or raises StepError."""
    command = [sys.executable, "-m", "plp_rosplan.cli", *arguments]
    result = subprocess.run(command, capture_output=True, text=True)
    output = (result.stdout + result.stderr).strip()
    if result.returncode != 0:
        raise StepError(f"'plp {' '.join(arguments)}' failed (exit {result.returncode}):\n{output}")
    return output


def prepare(
    plp_dir: Path,
    problem: Path,
    files: RunFiles,
    shared_flags: Sequence[str] = (),
    compile_flags: Sequence[str] = (),
    generate_flags: Sequence[str] = (),
) -> list[str]:
    """Compiles (completing the user's problem) and generates, checking every object of the problem
    a dispatcher looks up; returns the commands' reports.  ``shared_flags`` (the compile options)
    go to both commands, since the dispatchers expect the domain's actions."""
    compiled = run_plp(
        "compile",
        str(plp_dir),
        "-o",
        str(files.pddl),
        "--problem",
        str(problem),
        *shared_flags,
        *compile_flags,
    )
    generated = run_plp(
        "generate",
        str(plp_dir),
        "-o",
        str(files.dispatchers),
        "--problem",
        str(problem),
        *shared_flags,
        *generate_flags,
    )
    return [compiled, generated]


def dispatcher_nodes(plp_dir: Path, dispatchers: Path, robots: list[str]) -> list[str]:
    """The ROS names of the generated dispatchers once they run: one per PLP of ``dispatchers``
    (``plp_<name>_dispatcher.py``), under each robot's namespace for a per-robot PLP of ``plp_dir``.
    """
    library = load_library(plp_dir)
    names: list[str] = []
    for script in sorted(dispatchers.glob("plp_*_dispatcher.py")):
        node = script.stem
        plp = library.plps.get(node.removeprefix("plp_").removesuffix("_dispatcher"))
        if plp is not None and robot_parameter(plp) is not None:
            names.extend(f"/{robot}/{node}" for robot in robots)
        else:
            names.append(f"/{node}")
    return names


def message_tables(plp_dir: Path) -> list[Path]:
    """The message tables the glues of the library in ``plp_dir`` name, each once."""
    return load_library(plp_dir).message_tables()


def system_arguments(files: RunFiles) -> list[str]:
    """The arguments of ``plp_system.launch`` that name a run's files."""
    return [
        f"domain_path:={files.domain}",
        f"problem_path:={files.initial_problem}",
        f"generated_problem_path:={files.generated_problem}",
        f"data_path:={files.pddl}/",
        f"persist_path:={files.knowledge}",
        f"dispatchers_launch:={files.dispatchers_launch}",
        f"monitor_log:={files.monitor_log}",
    ]
