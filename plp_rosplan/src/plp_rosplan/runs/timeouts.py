"""How long a run may take before the dispatcher ends it as failed (the policy only; the quantile
itself is computed by :func:`plp_rosplan.runs.termination.timeout`)."""

from __future__ import annotations

from dataclasses import dataclass

# Dispatchers and monitors watch real modules over ROS: the margin they add to a profile's runtimes.
ROS_LATENCY_MARGIN = 2.0


@dataclass(frozen=True)
class TimeoutPolicy:
    """``quantile`` of the runtime distributions plus ``margin`` seconds, never less than ``floor``
    seconds; ``default`` when the PLP gives no distribution or its parameters cannot be evaluated.

    The margin covers what a profile's runtimes do not include: the ROS round trips between the
    dispatcher and the module, and a loaded machine's scheduling delays."""

    quantile: float = 0.99
    floor: float = 1.0
    default: float = 120.0
    margin: float = 0.0
