"""The expression parser, kept in the user's cache folder for the next process.

Analysing the grammar costs every process that parses an expression some 30 ms of CPU; reading the
analysis back, some 4 ms.  The analysis is a pickle, and unpickling runs whatever code the file
names, so a file is read only when nobody but this user could have written it: the folder
(``$XDG_CACHE_HOME/plp_rosplan`` or ``~/.cache/plp_rosplan``) and the file must be this user's, not
symbolic links, and writable by nobody else.  Both are checked on the opened descriptors, so nothing
can be swapped in between the check and the read.  Folders this module creates are private (0700)
and files are written to a private temporary file (0600), then renamed into place.  A cache that
fails a check is left alone and the grammar is analysed again: slower, never unsafe.

Lark is never given a path of its own (its ``cache=`` option reads and writes the file by name,
following links, with the default permissions, and ``cache=True`` uses the shared temporary folder).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import stat
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from lark import Lark

_FORMAT = "lark-save-1"  # changes when what the file holds changes, so an old file is never read as new
_OTHERS_WRITE = stat.S_IWGRP | stat.S_IWOTH


def cached_parser(grammar: str, lark_version: str, build: Callable[[], Lark]) -> Lark:
    """The parser ``build`` makes for ``grammar``, read from the cache when a safe copy is there."""
    folder = _open_cache_folder()
    if folder is None:
        return build()
    try:
        key = f"{_FORMAT}{grammar}{lark_version}{sys.version_info[:2]}".encode()
        name = f"expression_parser_{hashlib.sha256(key).hexdigest()[:16]}.pickle"
        parser = _read(folder, name)
        if parser is None:
            parser = build()
            _write(folder, name, parser)
        return parser
    finally:
        os.close(folder)


def cache_folder() -> Path:
    """``$XDG_CACHE_HOME/plp_rosplan``; ``~/.cache/plp_rosplan`` when it is unset or not absolute."""
    home = os.environ.get("XDG_CACHE_HOME", "")
    base = Path(home) if os.path.isabs(home) else Path.home() / ".cache"
    return base / "plp_rosplan"


def _private(status: os.stat_result) -> bool:
    """Only this user could have written it."""
    return status.st_uid == os.geteuid() and not status.st_mode & _OTHERS_WRITE


def _open_cache_folder() -> int | None:
    """A descriptor of the cache folder (created private with any missing parent), None when there is
    none or it fails the checks."""
    try:
        folder = cache_folder()
        missing = []
        for path in (folder, *folder.parents):
            if os.path.lexists(path):
                break
            missing.append(path)
        for path in reversed(missing):
            with contextlib.suppress(FileExistsError):
                os.mkdir(path, 0o700)
        descriptor = os.open(folder, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW)
    except (OSError, RuntimeError):  # no home folder, a file in the way, a symbolic link, no permission
        return None
    if not _private(os.fstat(descriptor)):
        os.close(descriptor)
        return None
    return descriptor


def _read(folder: int, name: str) -> Lark | None:
    from lark import Lark

    try:
        descriptor = os.open(name, os.O_RDONLY | os.O_NOFOLLOW, dir_fd=folder)
    except OSError:  # not there yet, or a symbolic link
        return None
    with os.fdopen(descriptor, "rb") as file:
        status = os.fstat(file.fileno())
        if not stat.S_ISREG(status.st_mode) or not _private(status):
            return None
        try:
            return Lark.load(file)
        except Exception:  # a truncated or damaged file of this user's: analysed again and rewritten
            return None


def _write(folder: int, name: str, parser: Lark) -> None:
    temporary = f".{name}.{os.getpid()}"
    try:
        descriptor = os.open(
            temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o600, dir_fd=folder
        )
        with os.fdopen(descriptor, "wb") as file:
            parser.save(file)
        os.replace(temporary, name, src_dir_fd=folder, dst_dir_fd=folder)
    except OSError:  # a full disk or a read-only folder: the next process analyses the grammar again
        with contextlib.suppress(OSError):
            os.unlink(temporary, dir_fd=folder)
