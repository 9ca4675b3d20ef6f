"""The plan supervisor's state file: where a supervisor that is started again (its process died, and
roslaunch's ``respawn`` started it again) finds the run it was in, to go on with it.

The file holds the run's progress (:class:`~plp_rosplan.planning.supervisor.RunProgress`), the modules
taken out of service and the locks removed for them (given back at the end of the run), whether the
run is still going on, its result once it ended, and the id of the launch that started the
supervisor: only a supervisor of the same launch goes on with a run, one started by a later launch
(after a reboot, or by the next ``plp run``) waits to be asked, as a fresh one does.

It is data, never code: JSON, each field checked for its type; a file that is not exactly what
:func:`write_state` writes is reported and ignored.  It is written atomically (a new file beside it,
flushed, then renamed over it), so a supervisor killed while writing leaves the previous state, and
created owner-only (0600); one that is not a regular file of this user, or that others may write,
is refused, since its contents decide which facts the supervisor writes into the KB at the end.
"""

from __future__ import annotations

import json
import os
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from plp_rosplan.compiler import naming
from plp_rosplan.kb.items import KnowledgeItem, fact
from plp_rosplan.planning.supervisor import RunProgress
from plp_rosplan.private_files import replace_whole

FORMAT = "plp_rosplan supervisor state 1"
MAX_BYTES = 1 << 20  # a run's state is a few kB; anything larger is not one


class StateFileError(ValueError):
    """The state file could not be read or written; the message names the file and why."""


@dataclass
class SupervisorState:
    launch_id: str
    running: bool  # a run was going on when this was written
    progress: RunProgress
    out_of_service: list[str] = field(default_factory=list)
    removed_locks: list[KnowledgeItem] = field(default_factory=list)
    result: dict[str, Any] | None = None  # how the run ended, SupervisionResult's JSON fields

    def to_json(self) -> str:
        return json.dumps(
            {
                "format": FORMAT,
                "launch_id": self.launch_id,
                "running": self.running,
                "attempts": self.progress.attempts,
                "failures": self.progress.failures,
                "learned": self.progress.learned,
                "why": self.progress.why,
                "out_of_service": self.out_of_service,
                "removed_locks": [
                    {"predicate": lock.attribute_name, "arguments": [list(pair) for pair in lock.values]}
                    for lock in self.removed_locks
                ],
                "result": self.result,
            },
            indent=1,
        )


def write_state(path: str, state: SupervisorState) -> None:
    """Replaces the file at ``path`` with ``state``, atomically, owner-only."""
    try:
        replace_whole(Path(path), state.to_json())
    except OSError as error:
        raise StateFileError(f"{path}: cannot write the supervisor's state: {error}") from error


def remove_state(path: str) -> bool:
    """Deletes the state file (a fresh run); whether there was one."""
    try:
        os.unlink(path)
    except FileNotFoundError:
        return False
    except OSError as error:
        raise StateFileError(f"{path}: cannot remove the supervisor's state: {error}") from error
    return True


def read_state(path: str) -> SupervisorState | None:
    """The state at ``path``; None when there is no file.  Raises ``StateFileError`` saying what is
    wrong with a file that is there but not a state this module wrote."""
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NOFOLLOW)
    except FileNotFoundError:
        return None
    except OSError as error:
        raise StateFileError(f"{path}: cannot open the supervisor's state: {error}") from error
    with os.fdopen(descriptor, "rb") as handle:
        info = os.fstat(handle.fileno())
        if not stat.S_ISREG(info.st_mode):
            raise StateFileError(f"{path}: not a regular file")
        if info.st_uid != os.getuid():
            raise StateFileError(f"{path}: owned by uid {info.st_uid}, not by this user ({os.getuid()})")
        if info.st_mode & 0o022:
            raise StateFileError(f"{path}: others may write it (mode {stat.S_IMODE(info.st_mode):o})")
        data = handle.read(MAX_BYTES + 1)
    if len(data) > MAX_BYTES:
        raise StateFileError(f"{path}: larger than {MAX_BYTES} bytes, not a supervisor's state")
    try:
        document = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise StateFileError(f"{path}: not JSON: {error}") from error
    return _state_of(path, document)


def _state_of(path: str, document: Any) -> SupervisorState:
    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise StateFileError(f'{path}: not a supervisor state ("format" is not "{FORMAT}")')

    def field_of(name: str, kind: type | tuple[type, ...]) -> Any:
        value = document.get(name)
        # bool is an int to isinstance: a count must be a real integer
        if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
            raise StateFileError(f'{path}: field "{name}" is missing or not of the right type')
        return value

    def strings(name: str) -> list[str]:
        values = field_of(name, list)
        if not all(isinstance(value, str) for value in values):
            raise StateFileError(f'{path}: field "{name}" must be a list of strings')
        return values

    attempts = field_of("attempts", int)
    if attempts < 0:
        raise StateFileError(f'{path}: field "attempts" is negative')
    result = document.get("result")
    if result is not None and not isinstance(result, dict):
        raise StateFileError(f'{path}: field "result" must be an object or null')
    return SupervisorState(
        launch_id=field_of("launch_id", str),
        running=field_of("running", bool),
        progress=RunProgress(attempts, strings("failures"), strings("learned"), field_of("why", str)),
        out_of_service=strings("out_of_service"),
        removed_locks=[_lock_of(path, lock) for lock in field_of("removed_locks", list)],
        result=result,
    )


def _lock_of(path: str, data: Any) -> KnowledgeItem:
    """A removed module lock: only ``idle_`` facts, the only ones the supervisor ever removes and
    so the only ones it may add back."""
    if not isinstance(data, dict) or not isinstance(data.get("predicate"), str):
        raise StateFileError(f'{path}: a "removed_locks" entry is not {{"predicate", "arguments"}}')
    predicate, arguments = data["predicate"], data.get("arguments")
    if not predicate.startswith(naming.IDLE_MODULE_PREFIX):
        raise StateFileError(
            f"{path}: removed lock '{predicate}' is not a module lock ({naming.IDLE_MODULE_PREFIX}...)"
        )
    if not isinstance(arguments, list) or not all(
        isinstance(pair, list) and len(pair) == 2 and all(isinstance(part, str) for part in pair)
        for pair in arguments
    ):
        raise StateFileError(
            f"{path}: the arguments of removed lock '{predicate}' are not [key, value] pairs"
        )
    return fact(predicate, *((key, value) for key, value in arguments))
