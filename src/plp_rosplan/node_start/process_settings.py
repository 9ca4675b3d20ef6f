"""What a process inherits from the one that started it besides its environment: file mode mask,
priority, CPU affinity, scheduling policy and resource limits.

A launch file's ``launch-prefix="nice -n 10"`` or ``"taskset -c 1"``, or a ``ulimit`` in the shell,
sets them on the script; a forked node takes them from the script, not from the server.  Where it
cannot (a higher priority or a raised hard limit needs privileges the server does not have), the
script runs the node itself instead.
"""

from __future__ import annotations

import os
import resource
from typing import Any

_LIMITS = sorted(name for name in dir(resource) if name.startswith("RLIMIT_") and name != "RLIMIT_OFILE")


def read() -> dict[str, Any]:
    """This process's settings, as JSON values."""
    mask = os.umask(0)
    os.umask(mask)
    return {
        "umask": mask,
        "nice": os.getpriority(os.PRIO_PROCESS, 0),
        "affinity": sorted(os.sched_getaffinity(0)),
        "policy": [os.sched_getscheduler(0), os.sched_getparam(0).sched_priority],
        "limits": {name: list(resource.getrlimit(getattr(resource, name))) for name in _LIMITS},
    }


def take(settings: dict[str, Any]) -> str | None:
    """Give this process ``settings``; what it could not take, or None."""
    os.umask(int(settings["umask"]))
    try:
        if os.getpriority(os.PRIO_PROCESS, 0) != settings["nice"]:
            os.setpriority(os.PRIO_PROCESS, 0, int(settings["nice"]))
        policy, priority = settings["policy"]
        if [os.sched_getscheduler(0), os.sched_getparam(0).sched_priority] != [policy, priority]:
            os.sched_setscheduler(0, int(policy), os.sched_param(int(priority)))
        if sorted(os.sched_getaffinity(0)) != settings["affinity"]:
            os.sched_setaffinity(0, settings["affinity"])
    except OSError as error:
        return f"its priority, scheduling or CPU affinity ({error})"
    for name, (soft, hard) in settings["limits"].items():
        number = getattr(resource, name, None)
        if number is not None and list(resource.getrlimit(number)) != [soft, hard]:
            try:
                resource.setrlimit(number, (int(soft), int(hard)))
            except (OSError, ValueError) as error:
                return f"its limit {name} {soft}/{hard} ({error})"
    return None
