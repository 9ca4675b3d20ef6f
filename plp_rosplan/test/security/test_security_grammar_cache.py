"""The expression grammar's parser is kept, pickled, in ``$XDG_CACHE_HOME/plp_rosplan`` for the next
process.  Unpickling runs code, so a cache that someone else could have written (a shared or
world-writable folder, another user's file, a symlink) must never be read.  Each test plants a pickle
whose unpickling creates a marker file, then parses an expression in a fresh process."""

import os
import pickle
import re
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE = str(Path(__file__).resolve().parents[2] / "src")
OTHER_USER = 65534  # nobody
PARSE = "import plp_rosplan.plp.expressions as e; print(e.parse_expression('a.b + 1 > 2'))"
PARSED = "Compare(operator=<Comparison.GT"


class _Plant:
    """Unpickled, it creates the file at ``path``: what an attacker's code would do."""

    def __init__(self, path: Path):
        self.path = str(path)

    def __reduce__(self):
        return (open, (self.path, "w"))


def parse_in_fresh_process(cache_home: Path) -> str:
    environment = dict(os.environ, XDG_CACHE_HOME=str(cache_home))
    environment["PYTHONPATH"] = os.pathsep.join(p for p in (environment.get("PYTHONPATH"), SOURCE) if p)
    done = subprocess.run(
        [sys.executable, "-c", PARSE], env=environment, capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def cache_files(cache_home: Path) -> list[Path]:
    """The files the code keeps its parser in (made by a first run, so the test plants where it reads)."""
    assert PARSED in parse_in_fresh_process(cache_home)
    files = sorted(p for p in (cache_home / "plp_rosplan").iterdir() if not p.name.startswith("."))
    assert files, "no cache file was written: nothing to plant"
    return files


def plant(file: Path, marker: Path) -> None:
    """Overwrites ``file`` with a hostile pickle, keeping a leading digest line if the format has one."""
    header = file.read_bytes().split(b"\n", 1)[0]
    prefix = header + b"\n" if re.fullmatch(rb"[0-9a-f]{64}", header) else b""
    payload = prefix + pickle.dumps(_Plant(marker))
    file.write_bytes(payload)


@pytest.fixture
def home(tmp_path: Path) -> Path:
    return tmp_path / "cache"


def test_a_planted_cache_in_a_private_folder_is_read(home, tmp_path):
    """The control case: the test plants where the code reads, in the format it reads."""
    marker = tmp_path / "marker"
    for file in cache_files(home):
        plant(file, marker)
    parse_in_fresh_process(home)
    assert marker.exists()


def test_the_cache_folder_and_file_are_private(home):
    for file in cache_files(home):
        assert os.stat(file).st_mode & 0o777 == 0o600, file
    assert os.stat(home / "plp_rosplan").st_mode & 0o777 == 0o700


def test_a_world_writable_cache_folder_is_not_read(home, tmp_path):
    marker = tmp_path / "marker"
    for file in cache_files(home):
        plant(file, marker)
    os.chmod(home / "plp_rosplan", 0o777)
    assert PARSED in parse_in_fresh_process(home)
    assert not marker.exists()


def test_a_group_or_world_writable_cache_file_is_not_read(home, tmp_path):
    marker = tmp_path / "marker"
    for file in cache_files(home):
        plant(file, marker)
        os.chmod(file, 0o666)
    assert PARSED in parse_in_fresh_process(home)
    assert not marker.exists()


def test_a_cache_file_that_is_a_symlink_is_not_read(home, tmp_path):
    marker = tmp_path / "marker"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    for file in cache_files(home):
        target = elsewhere / file.name
        target.write_bytes(file.read_bytes())
        plant(target, marker)
        file.unlink()
        file.symlink_to(target)
    assert PARSED in parse_in_fresh_process(home)
    assert not marker.exists()


def test_a_cache_folder_that_is_a_symlink_is_not_read(home, tmp_path):
    marker = tmp_path / "marker"
    files = cache_files(home)
    for file in files:
        plant(file, marker)
    (home / "plp_rosplan").rename(tmp_path / "moved")
    (home / "plp_rosplan").symlink_to(tmp_path / "moved")
    assert PARSED in parse_in_fresh_process(home)
    assert not marker.exists()


needs_root = pytest.mark.skipif(os.geteuid() != 0, reason="giving a file to another user needs root")


@needs_root
def test_a_cache_folder_owned_by_another_user_is_not_read(home, tmp_path):
    marker = tmp_path / "marker"
    for file in cache_files(home):
        plant(file, marker)
        os.chown(file, OTHER_USER, OTHER_USER)
    os.chown(home / "plp_rosplan", OTHER_USER, OTHER_USER)
    assert PARSED in parse_in_fresh_process(home)
    assert not marker.exists()


@needs_root
def test_a_cache_file_owned_by_another_user_is_not_read(home, tmp_path):
    marker = tmp_path / "marker"
    for file in cache_files(home):
        plant(file, marker)
        os.chown(file, OTHER_USER, OTHER_USER)
    assert PARSED in parse_in_fresh_process(home)
    assert not marker.exists()
