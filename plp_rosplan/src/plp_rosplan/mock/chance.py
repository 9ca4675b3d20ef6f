"""Seeded chance for the simulated modules: each module draws from its own stream, so one seed
replays a whole run and adding a draw in one module does not change what another one does."""

from __future__ import annotations

import random


def module_random(seed: int | str, module: str) -> random.Random:
    """The random stream of ``module`` for the run seeded with ``seed``."""
    return random.Random(f"{seed}/{module}")


def happens(rng: random.Random, probability: float) -> bool:
    return rng.random() < probability
