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


def check(settings: Any) -> dict[str, Any]:
    """``settings`` as :func:`read` gives them; raises ValueError naming the first field that is not."""

    def integers(value: Any, count: int | None, field: str) -> list[int]:
        if not isinstance(value, list) or (count is not None and len(value) != count):
            raise ValueError(f"process setting {field!r}: expected a list of {count or 'some'} integers")
        if not all(isinstance(v, int) and not isinstance(v, bool) for v in value):
            raise ValueError(f"process setting {field!r}: expected integers, got {value!r}")
        return value

    if not isinstance(settings, dict):
        raise ValueError(f"process settings: expected an object, got {type(settings).__name__}")
    for field in ("umask", "nice"):
        value = settings.get(field)
        if not isinstance(value, int) or isinstance(value, bool):
            raise ValueError(f"process setting {field!r}: expected an integer, got {value!r}")
    integers(settings.get("affinity"), None, "affinity")
    integers(settings.get("policy"), 2, "policy")
    limits = settings.get("limits")
    if not isinstance(limits, dict):
        raise ValueError(f"process setting 'limits': expected an object, got {limits!r}")
    for name, value in limits.items():
        if name not in _LIMITS:
            raise ValueError(f"process setting 'limits': unknown limit {name!r}")
        integers(value, 2, f"limits.{name}")
    return settings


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
