"""The dispatcher host's journal of the actions it accepted and has not finished.

A dispatcher killed outright (SIGKILL, a crash) sends no feedback for the action it was running, and
the plan dispatcher would wait for it forever.  So a host writes each action down when it enables it
and crosses it out just before its final feedback goes out; a host started again (roslaunch respawns
it) fails each action still written down, with the reason :data:`RESTARTED_REASON`, so that the plan
dispatcher moves on and the supervisor replans.  Crossing out comes before the feedback: a host
killed in between loses that one feedback, where the other order could report a succeeded action
failed.

The plan dispatcher latches its last dispatch, so a host started again receives that message once
more as it subscribes.  The journal also keeps the last action each dispatcher finished: a latched
dispatch that is that action, or one written down as unfinished, was handled by the killed host and
is not run again (:meth:`RestartJournal.handled`); any other one never reached it and is run.

The file is JSON data, never code: one object with the ROS session's ``run_id`` (entries of another
session are someone else's actions, and plan ids start again in each), the entries and the last
finished action of each dispatcher.  It is
written whole to a temporary file in the same folder and renamed over the old one, so a reader sees
the old or the new journal, never half of one.  Its folder is made owner-only (mode 700) and checked;
the file is mode 600.  A journal that cannot be read is reported and ignored: nothing in it is acted
on, and the next write replaces it.
"""

from __future__ import annotations

import json
import os
import stat
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from plp_rosplan.plans.plan_model import FeedbackStatus, PlanAction
from plp_rosplan.plp_dispatcher.runtime import PlannerPort
from plp_rosplan.private_files import replace_whole

RESTARTED_REASON = "the dispatcher was restarted"
RESTARTED_MODE = "restarted"  # the failure mode in the feedback's information
FORMAT_VERSION = 1
_FINAL = (FeedbackStatus.SUCCEEDED, FeedbackStatus.FAILED, FeedbackStatus.PRECONDITION_FALSE)


class JournalError(OSError):
    """The journal's folder or file cannot be used (the message says which and why)."""


@dataclass(frozen=True)
class Entry:
    """An action a dispatcher of the host enabled and had not finished."""

    dispatcher: str
    action: PlanAction


@dataclass(frozen=True)
class Loaded:
    """What a start finds: this session's unfinished actions, and why anything else was dropped;
    ``finished``: the last action each dispatcher finished."""

    entries: tuple[Entry, ...]
    problems: tuple[str, ...]
    finished: tuple[Entry, ...] = ()


def private_folder(folder: Path) -> None:
    """Makes ``folder`` (mode 700) if missing; raises :class:`JournalError` unless it is a real
    folder of this user that no one else may enter."""
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        found = os.lstat(folder)
    except OSError as error:
        raise JournalError(f"cannot make the journal folder {folder}: {error.strerror}") from None
    if not stat.S_ISDIR(found.st_mode):
        raise JournalError(f"the journal folder {folder} is not a folder (a link or a file)")
    if found.st_uid != os.getuid():
        raise JournalError(f"the journal folder {folder} belongs to another user (uid {found.st_uid})")
    if found.st_mode & 0o077:
        raise JournalError(
            f"the journal folder {folder} may be read or entered by others "
            f"(mode {stat.S_IMODE(found.st_mode):o}); make it mode 700"
        )


def _entry_of(data: object, where: str) -> Entry:
    if not isinstance(data, dict):
        raise ValueError(f"{where} is not an object")
    dispatcher, name = data.get("dispatcher"), data.get("name")
    action_id, plan_id = data.get("action_id"), data.get("plan_id")
    parameters = data.get("parameters")
    if not isinstance(dispatcher, str) or not dispatcher:
        raise ValueError(f"{where}: 'dispatcher' is not a non-empty text")
    if not isinstance(name, str) or not name:
        raise ValueError(f"{where}: 'name' is not a non-empty text")
    for field, value in (("action_id", action_id), ("plan_id", plan_id)):
        if not isinstance(value, int) or isinstance(value, bool):
            raise ValueError(f"{where}: '{field}' is not an integer")
    if not isinstance(parameters, list) or not all(
        isinstance(p, list) and len(p) == 2 and all(isinstance(t, str) for t in p) for p in parameters
    ):
        raise ValueError(f"{where}: 'parameters' is not a list of [key, value] texts")
    action = PlanAction(
        int(action_id),  # type: ignore[arg-type]
        name,
        tuple((k, v) for k, v in parameters),
        plan_id=int(plan_id),  # type: ignore[arg-type]
    )
    return Entry(dispatcher, action)


def parse(text: str, run_id: str, source: str) -> Loaded:
    """The entries of a journal's ``text`` that belong to the session ``run_id``."""
    try:
        data = json.loads(text)
    except ValueError as error:
        return Loaded((), (f"{source} is not JSON ({error}): ignored, nothing in it is acted on",))
    try:
        if not isinstance(data, dict) or data.get("version") != FORMAT_VERSION:
            raise ValueError(f"it is not a version-{FORMAT_VERSION} journal object")
        if not isinstance(data.get("run_id"), str):
            raise ValueError("'run_id' is not a text")
        listed = data.get("entries")
        if not isinstance(listed, list):
            raise ValueError("'entries' is not a list")
        entries = tuple(_entry_of(item, f"entry {index + 1}") for index, item in enumerate(listed))
        last = data.get("finished", [])
        if not isinstance(last, list):
            raise ValueError("'finished' is not a list")
        finished = tuple(_entry_of(item, f"finished action {index + 1}") for index, item in enumerate(last))
    except ValueError as error:
        return Loaded((), (f"{source}: {error}: ignored, nothing in it is acted on",))
    if data["run_id"] != run_id:
        dropped = (
            (f"{source}: {len(entries)} unfinished action(s) of another ROS session dropped",)
            if entries
            else ()
        )
        return Loaded((), dropped)
    return Loaded(entries, (), finished)


def _as_data(entry: Entry) -> dict:
    action = entry.action
    return {
        "dispatcher": entry.dispatcher,
        "action_id": action.action_id,
        "plan_id": action.plan_id,
        "name": action.name,
        "parameters": [list(p) for p in action.parameters],
    }


class RestartJournal:
    """The host's journal file ``path`` for the session ``run_id``; every method may be called
    from any thread.  A write that fails is given to ``report`` and the host goes on."""

    def __init__(self, path: Path, run_id: str, report: Callable[[str], None]):
        self.path, self.run_id, self.report = path, run_id, report
        self._lock = threading.Lock()
        self._entries: list[Entry] = []
        self._finished: dict[str, Entry] = {}
        self._handled: tuple[Entry, ...] = ()
        private_folder(path.parent)

    def load(self) -> Loaded:
        """Reads what a killed predecessor left; those entries stay written down until each is
        crossed out, so a host killed again before it reported them reports them next time."""
        try:
            text = self.path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return Loaded((), ())
        except (OSError, UnicodeDecodeError) as error:
            loaded = Loaded((), (f"cannot read {self.path} ({error}): ignored",))
        else:
            loaded = parse(text, self.run_id, str(self.path))
        with self._lock:
            self._entries = list(loaded.entries)
            self._finished = {e.dispatcher: e for e in loaded.finished}
            self._handled = loaded.entries + loaded.finished
            self._write()
        return loaded

    def handled(self, dispatcher: str, action: PlanAction) -> bool:
        """Whether the killed host this one replaces had enabled ``action`` (the same message:
        ids, name and parameters): a latched dispatch of it is not to be run again."""
        return any(
            e.dispatcher == dispatcher
            and e.action.name == action.name
            and _same(e, dispatcher, action)
            and e.action.parameters == action.parameters
            for e in self._handled
        )

    def add(self, dispatcher: str, action: PlanAction) -> None:
        with self._lock:
            self._entries = [e for e in self._entries if not _same(e, dispatcher, action)]
            self._entries.append(Entry(dispatcher, action))
            self._write()

    def remove(self, dispatcher: str, action: PlanAction) -> None:
        with self._lock:
            self._entries = [e for e in self._entries if not _same(e, dispatcher, action)]
            self._finished[dispatcher] = Entry(dispatcher, action)
            self._write()

    @property
    def entries(self) -> tuple[Entry, ...]:
        with self._lock:
            return tuple(self._entries)

    def _write(self) -> None:
        text = json.dumps(
            {
                "version": FORMAT_VERSION,
                "run_id": self.run_id,
                "entries": [_as_data(e) for e in self._entries],
                "finished": [_as_data(e) for e in self._finished.values()],
            }
        )
        try:
            replace_whole(self.path, text)
        except OSError as error:
            self.report(f"cannot write the restart journal {self.path}: {error}")


def _same(entry: Entry, dispatcher: str, action: PlanAction) -> bool:
    return (
        entry.dispatcher == dispatcher
        and entry.action.action_id == action.action_id
        and entry.action.plan_id == action.plan_id
    )


class JournalingPlanner:
    """A dispatcher's planner port that writes its enabled actions down and crosses them out
    before their final feedback goes out."""

    def __init__(self, planner: PlannerPort, journal: RestartJournal, dispatcher: str):
        self.planner, self.journal, self.dispatcher = planner, journal, dispatcher

    def feedback(self, action: PlanAction, status: int, information: Sequence[tuple[str, str]]) -> None:
        if status == FeedbackStatus.ENABLED:
            self.journal.add(self.dispatcher, action)
        elif status in _FINAL:
            self.journal.remove(self.dispatcher, action)
        self.planner.feedback(action, status, information)

    def request_replan(self, reason: str) -> tuple[bool, str]:
        return self.planner.request_replan(reason)
