"""Files a node keeps for the one started after it: written whole or not at all, owner-only.

A node killed while it writes leaves the previous file in place, never half of a new one: the text
goes to a temporary file beside the target (mode 600, a name no one else can take in advance) that
then replaces it in one rename.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def replace_whole(path: Path, text: str, durable: bool = True) -> None:
    """Replaces ``path`` with ``text`` (UTF-8).  ``durable``: on disk before the rename, so that a
    power cut keeps one of the two versions too; a file rewritten many times a second leaves that
    to the system.  Raises OSError, leaving no temporary file behind."""
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as out:
            out.write(text)
            if durable:
                out.flush()
                os.fsync(out.fileno())
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise
