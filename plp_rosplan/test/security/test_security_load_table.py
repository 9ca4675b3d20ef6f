"""Hostile or broken input files: a message table (``plp load-table``) with a code-running YAML tag,
bytes that are not UTF-8, values of the wrong type, or far too large; a PLP or glue file far too
large to be real.  Each must give one ``file:line: error: ...`` line and exit status 1, never a
traceback, never run anything, and never take the time and memory of parsing the whole file."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("genpy")  # the table's messages are genpy classes: the ROS environment is needed

from plp_rosplan.kb.table_messages import table_messages
from plp_rosplan.plp.library_loader import check_glue, check_plp
from plp_rosplan.plp.message_table import MAX_TABLE_BYTES, read_table
from plp_rosplan.plp.xmlio import MAX_PLP_FILE_BYTES

ROOT = Path(__file__).resolve().parents[2]
GOOD = ROOT / "test" / "fixtures" / "plp" / "good"
POSE = "type: geometry_msgs/Pose2D\nmessages:\n"


def plp_command(*arguments: str) -> subprocess.CompletedProcess:
    environment = dict(os.environ)
    environment["PYTHONPATH"] = os.pathsep.join(
        p for p in (environment.get("PYTHONPATH"), str(ROOT / "src")) if p
    )
    # Nothing listens there: a command that reaches for a master before checking its files hangs.
    environment["ROS_MASTER_URI"] = "http://127.0.0.1:1"
    code = "from plp_rosplan.cli import main; main()"
    return subprocess.run(
        [sys.executable, "-c", code, *arguments], env=environment, capture_output=True, timeout=60
    )


def assert_one_error_line(done: subprocess.CompletedProcess, path: Path, line: int, *words: str) -> str:
    errors = done.stderr.decode("utf-8", "replace")
    assert "Traceback" not in errors, errors
    assert done.returncode == 1, errors
    lines = [text for text in errors.splitlines() if text.strip()]
    assert len(lines) == 1, errors
    assert lines[0].startswith(f"{path}:{line}: error: "), errors
    for word in words:
        assert word in lines[0], errors
    return lines[0]


HOSTILE_TABLES = [
    # (file body, line of the error, words the message must have)
    (POSE + "  wp1: !!python/object/apply:os.system ['touch {marker}']\n", 3, ("wp1", "python/object")),
    (POSE + "  wp1: !!python/name:os.system\n", 3, ("wp1",)),
    (POSE + "  wp1: {x: 'far', y: 2.0, theta: 0}\n", 3, ("wp1", "x", "float")),
    (POSE + "  wp1:\n    x: 1.0\n    y: [1, 2]\n", 5, ("wp1", "y")),
    (POSE + "  wp1: {x: {a: 1}}\n", 3, ("wp1", "x")),
    (POSE + "  wp1: {x: " + "9" * 400 + "}\n", 3, ("wp1", "x")),
    ("type: std_msgs/UInt8\nmessages:\n  wp1: {data: 300}\n", 3, ("wp1", "data")),
    (POSE + "  - wp1\n  - wp2\n", 3, ("messages", "mapping")),
    (POSE + "  wp1: [1, 2, 3]\n", 3, ("wp1", "mapping")),
    (POSE + "  wp1: null\n", 3, ("wp1",)),
    ("type: geometry_msgs/Pose2D\nmessages: null\n", 2, ("messages",)),
    ("type: [geometry_msgs, Pose2D]\nmessages:\n  wp1: {x: 1}\n", 1, ("type",)),
    (POSE + "  wp1: {type: geometry_msgs/Point, fields: [1, 2]}\n", 3, ("wp1", "fields")),
    (POSE + "  wp1: {type: [1], fields: {x: 1}}\n", 3, ("wp1", "type")),
    (POSE + "  [a, b]: {x: 1}\n", 3, ("name",)),
    ("[type]: geometry_msgs/Pose2D\nmessages:\n  wp1: {x: 1}\n", 1, ("key",)),
    ("type: geometry_msgs/Pose\nmessages:\n  wp1: {position: here}\n", 3, ("wp1", "position")),
    (POSE + "  wp1: " + "[" * 5000 + "]" * 5000 + "\n", 3, ("nested",)),
    ("- 1\n- 2\n", 1, ("mapping",)),
]


@pytest.mark.parametrize("body, line, words", HOSTILE_TABLES)
def test_a_bad_table_gives_one_error_line_and_runs_nothing(tmp_path, body, line, words):
    marker = tmp_path / "marker"
    table = tmp_path / "table.yaml"
    table.write_text(body.replace("{marker}", str(marker)))
    assert_one_error_line(plp_command("load-table", str(table)), table, line, *words)
    assert not marker.exists()


def test_a_table_that_is_not_utf8_names_its_line(tmp_path):
    table = tmp_path / "table.yaml"
    table.write_bytes(POSE.encode() + b"  wp1: {x: 1.0}\n  caf\xe9: {x: 2.0}\n")
    assert_one_error_line(plp_command("load-table", str(table)), table, 4, "UTF-8")


def test_a_table_larger_than_the_bound_is_refused_before_it_is_parsed(tmp_path):
    table = tmp_path / "table.yaml"
    entries = "".join(f"  wp{i}: {{x: {i}.0, y: 0.0, theta: 0.0}}\n" for i in range(MAX_TABLE_BYTES // 30))
    table.write_text(POSE + entries)
    assert table.stat().st_size > MAX_TABLE_BYTES
    text = assert_one_error_line(plp_command("load-table", str(table)), table, 1, "MB", "limit")
    assert f"the limit is {MAX_TABLE_BYTES / 2**20:g} MB" in text


def test_a_missing_table_is_one_error_line(tmp_path):
    table = tmp_path / "none.yaml"
    assert_one_error_line(plp_command("load-table", str(table)), table, 1, "cannot read")


def test_no_table_is_a_usage_error():
    done = plp_command("load-table")
    assert done.returncode == 2 and b"Traceback" not in done.stderr


def oversized_copy(tmp_path: Path, name: str) -> Path:
    """A real PLP or glue file padded with a comment beyond the bound: well-formed, valid, too big."""
    copy = tmp_path / name
    text = (GOOD / name).read_text(encoding="utf-8")
    copy.write_text(text + "<!-- " + "x" * MAX_PLP_FILE_BYTES + " -->\n", encoding="utf-8")
    return copy


def test_a_plp_larger_than_the_bound_is_refused_by_every_loader(tmp_path):
    plp_file = oversized_copy(tmp_path, "navigate.xml")
    plp, diagnostics = check_plp(plp_file)
    assert plp is None
    assert [str(d) for d in diagnostics] == [
        f"{plp_file}:1: error: PLP file is {plp_file.stat().st_size / 2**20:.1f} MB; the limit is "
        f"{MAX_PLP_FILE_BYTES / 2**20:g} MB (real PLP and glue files are a few kB): check that this is "
        "the right file"
    ]
    glue_file = oversized_copy(tmp_path, "navigate_glue.xml")
    glue, diagnostics = check_glue(glue_file)
    assert glue is None and len(diagnostics) == 1 and "the limit is" in str(diagnostics[0])


def test_plp_validate_refuses_a_file_or_a_folder_holding_one_larger_than_the_bound(tmp_path):
    library = tmp_path / "library"
    library.mkdir()
    for name in ("plan_path.xml", "plan_path_glue.xml"):
        shutil.copy(GOOD / name, library / name)
    big = oversized_copy(library, "navigate.xml")
    for target in (big, library):
        done = plp_command("validate", str(target))
        assert done.returncode == 1
        assert f"{big}:1: error: PLP file is " in done.stdout.decode() + done.stderr.decode()
        assert b"Traceback" not in done.stderr


def test_files_within_the_bounds_load_as_before(tmp_path):
    plp, _ = check_plp(GOOD / "navigate.xml")
    assert plp is not None
    table = tmp_path / "table.yaml"
    table.write_text(POSE + "  wp1: {x: 1.0, y: 0.5, theta: 0.0}\n")
    assert [name for name, _ in table_messages(read_table(table))] == ["wp1"]
