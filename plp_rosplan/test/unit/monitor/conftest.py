"""The monitor's toy PLPs (test/fixtures/monitor/plps) and a seeded simulation of their modules.

The ``simulation`` fixture drives the pure :class:`Monitor` as the node would (trigger, inputs,
result) with modules whose real behaviour is given, and returns the log it wrote.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from plp_rosplan.monitor.log import ExecutionLog
from plp_rosplan.monitor.monitor import Monitor
from plp_rosplan.plp.library_loader import Library, load_library
from plp_rosplan.runs.truth import NoFacts

PLP_DIR = Path(__file__).resolve().parents[2] / "fixtures" / "monitor" / "plps"


@dataclass(frozen=True)
class Behaviour:
    """toy_place as it really is: success probability, gamma runtime of a success (shape, scale),
    exponential runtime of a failure (rate).  The PLP says 0.8, gamma(4, 0.5), exponential(1)."""

    success: float = 0.8
    shape: float = 4.0
    scale: float = 0.5
    failure_rate: float = 1.0


AS_DECLARED = Behaviour()
WORSE = Behaviour(success=0.5, shape=4.0, scale=1.0)


@pytest.fixture
def plp_dir() -> Path:
    return PLP_DIR


@pytest.fixture
def library() -> Library:
    return load_library(PLP_DIR)


class Simulation:
    as_declared = AS_DECLARED
    worse = WORSE

    def __init__(self, library: Library, folder: Path):
        self.library, self.folder = library, folder

    def place(self, behaviour: Behaviour, runs: int = 60, seed: int = 1, name: str = "place.jsonl") -> Path:
        return simulate_place(self.library, self.folder / name, behaviour, runs, seed)

    def fetch(
        self, runs: int = 80, seed: int = 2, light_success: float = 0.9, name: str = "fetch.jsonl"
    ) -> Path:
        return simulate_fetch(self.library, self.folder / name, runs, seed, light_success)


@pytest.fixture
def simulation(library: Library, tmp_path: Path) -> Simulation:
    return Simulation(library, tmp_path)


def simulate_place(library: Library, log_path: Path, behaviour: Behaviour, runs: int, seed: int) -> Path:
    rng = np.random.default_rng(seed)
    log = ExecutionLog(log_path)
    monitor = Monitor(library, NoFacts(), log.append)
    plp = library.plps["toy_place"]
    spot, result = plp.parameter("spot"), plp.parameter("result")
    now = 0.0
    for _ in range(runs):
        monitor.trigger("toy_place", {spot: "table"}, now, "simulation")
        succeeded = rng.random() < behaviour.success
        runtime = (
            rng.gamma(behaviour.shape, behaviour.scale)
            if succeeded
            else rng.exponential(1.0 / behaviour.failure_rate)
        )
        monitor.update("toy_place", result, "placed" if succeeded else "slipped", now + runtime)
        now += runtime + 1.0
    return log_path


def simulate_fetch(
    library: Library, log_path: Path, runs: int, seed: int, light_success: float = 0.9
) -> Path:
    """toy_fetch with loads drawn light or heavy at random; heavy loads behave as declared, light
    ones succeed with ``light_success`` (the PLP says 0.9)."""
    rng = np.random.default_rng(seed)
    log = ExecutionLog(log_path)
    monitor = Monitor(library, NoFacts(), log.append)
    plp = library.plps["toy_fetch"]
    target, load, result = (plp.parameter(n) for n in ("target", "load", "result"))
    now = 0.0
    for _ in range(runs):
        heavy = rng.random() < 0.5
        monitor.update("toy_fetch", load, 2.0 if heavy else 0.3, now)
        monitor.trigger("toy_fetch", {target: "cup"}, now, "simulation")
        success, dropped = (0.6, 0.3) if heavy else (light_success, (1 - light_success) / 2)
        draw = rng.random()
        outcome = "done" if draw < success else "dropped" if draw < success + dropped else "slipped"
        runtime = abs(rng.normal(1.0, 0.5)) if outcome == "done" else rng.uniform(0, 10)
        monitor.update("toy_fetch", result, outcome, now + runtime)
        now += runtime + 1.0
    return log_path
