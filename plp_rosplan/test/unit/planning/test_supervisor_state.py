"""The supervisor's state file: written atomically and owner-only, read back exactly, and anything
else in its place reported and ignored, never acted on."""

import json
import os
import stat

import pytest

from plp_rosplan.kb.items import fact
from plp_rosplan.planning.supervisor import RunProgress
from plp_rosplan.planning.supervisor_state import (
    StateFileError,
    SupervisorState,
    read_state,
    remove_state,
    write_state,
)

LOCK = fact("idle_grasp_cup", ("r", "robot1"))


def a_state(**changes) -> SupervisorState:
    fields = {
        "launch_id": "launch_host_123_456",
        "running": True,
        "progress": RunProgress(2, ["dispatch failed: cup slipped"], ["attempt 2: z"], "going on"),
        "out_of_service": ["(grasp_cup robot1 cup_1) failed 2 times in a row with 'slipped'"],
        "removed_locks": [LOCK],
    }
    return SupervisorState(**{**fields, **changes})


def test_what_is_written_is_read_back(tmp_path):
    path = str(tmp_path / "knowledge.sqlite.supervisor.json")
    write_state(path, a_state())
    assert read_state(path) == a_state()
    done = a_state(running=False, removed_locks=[], result={"goal_achieved": True, "attempts": 3})
    write_state(path, done)
    assert read_state(path) == done
    assert os.listdir(tmp_path) == ["knowledge.sqlite.supervisor.json"]  # no temporary file left


def test_the_file_is_owner_only(tmp_path):
    path = tmp_path / "state.json"
    write_state(str(path), a_state())
    assert stat.S_IMODE(path.stat().st_mode) == 0o600


def test_no_file_is_no_saved_run_and_removing_says_whether_there_was_one(tmp_path):
    path = str(tmp_path / "state.json")
    assert read_state(path) is None
    assert remove_state(path) is False
    write_state(path, a_state())
    assert remove_state(path) is True and read_state(path) is None


def written(tmp_path, content: str | bytes, mode: int = 0o600) -> str:
    path = tmp_path / "state.json"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    path.chmod(mode)
    return str(path)


def document(**changes) -> str:
    data = json.loads(a_state().to_json())
    data.update(changes)
    return json.dumps(data)


@pytest.mark.parametrize(
    ("content", "says"),
    [
        ("{not json", "not JSON"),
        (b"\xff\xfe", "not JSON"),
        ("[]", "not a supervisor state"),
        (document(format="something else"), "not a supervisor state"),
        (document(attempts="2"), 'field "attempts" is missing or not of the right type'),
        (document(attempts=True), 'field "attempts" is missing or not of the right type'),
        (document(attempts=-1), 'field "attempts" is negative'),
        (document(running="yes"), 'field "running"'),
        (document(failures=[1, 2]), 'field "failures" must be a list of strings'),
        (document(result="done"), 'field "result" must be an object or null'),
        (document(removed_locks=[{"predicate": 3}]), 'a "removed_locks" entry is not'),
        (
            document(removed_locks=[{"predicate": "robot_at", "arguments": [["r", "robot1"]]}]),
            "removed lock 'robot_at' is not a module lock (idle_...)",
        ),
        (
            document(removed_locks=[{"predicate": "idle_grasp_cup", "arguments": ["robot1"]}]),
            "are not [key, value] pairs",
        ),
    ],
)
def test_a_file_that_is_not_a_state_is_refused_saying_why(tmp_path, content, says):
    path = written(tmp_path, content)
    with pytest.raises(StateFileError) as error:
        read_state(path)
    assert str(error.value).startswith(path + ": ") and says in str(error.value)


def test_a_file_others_may_write_is_refused(tmp_path):
    path = written(tmp_path, a_state().to_json(), mode=0o622)
    with pytest.raises(StateFileError, match="others may write it"):
        read_state(path)


def test_a_symbolic_link_is_not_followed(tmp_path):
    target = written(tmp_path, a_state().to_json())
    link = tmp_path / "link.json"
    link.symlink_to(target)
    with pytest.raises(StateFileError, match="cannot open"):
        read_state(str(link))


def test_a_huge_file_is_refused_without_reading_it_all(tmp_path):
    path = written(tmp_path, " " * (2 << 20))
    with pytest.raises(StateFileError, match="larger than"):
        read_state(path)


def test_an_unwritable_folder_is_an_error_naming_the_file(tmp_path):
    path = str(tmp_path / "missing" / "state.json")
    with pytest.raises(StateFileError, match="cannot write the supervisor's state"):
        write_state(path, a_state())
