"""The demo's preparation steps, without ROS: compile the PLPs, generate their dispatchers.

Both go through the ``plp`` command line, the same contract a user has, so the demo shows the
compiler's report and proves that the generated files run as written.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.plp.robot_scope import robot_parameter


class StepError(RuntimeError):
    """A preparation step failed; the message holds the command's own output."""


@dataclass(frozen=True)
class DemoFiles:
    """Where one demo run keeps everything it makes."""

    out_dir: Path

    @property
    def domain(self) -> Path:
        return self.out_dir / "pddl" / "domain.pddl"

    @property
    def initial_problem(self) -> Path:
        """The user's problem completed by the compiler (resources, costs, metric): the KB loads it."""
        return self.out_dir / "pddl" / "problem.pddl"

    @property
    def generated_problem(self) -> Path:
        """What the problem interface writes from the live KB before each planning attempt."""
        return self.out_dir / "pddl" / "generated_problem.pddl"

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


def fresh(files: DemoFiles) -> None:
    """Removes what an earlier run left, so that the durable KB starts from the problem file."""
    if files.out_dir.exists():
        shutil.rmtree(files.out_dir)
    files.out_dir.mkdir(parents=True)


def run_plp(*arguments: str) -> str:
    """Runs ``plp ARGUMENTS`` with this interpreter; returns its output or raises StepError."""
    command = [sys.executable, "-m", "plp_rosplan.cli", *arguments]
    result = subprocess.run(command, capture_output=True, text=True)
    output = (result.stdout + result.stderr).strip()
    if result.returncode != 0:
        raise StepError(f"'plp {' '.join(arguments)}' failed (exit {result.returncode}):\n{output}")
    return output


def prepare(plp_dir: Path, problem: Path, files: DemoFiles) -> list[str]:
    """Compiles (completing the user's problem) and generates; returns the commands' reports."""
    fresh(files)
    compiled = run_plp("compile", str(plp_dir), "-o", str(files.domain.parent), "--problem", str(problem))
    generated = run_plp("generate", str(plp_dir), "-o", str(files.dispatchers))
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
