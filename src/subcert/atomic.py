"""Writing files atomically: a temporary file in the same folder, then a rename. Readers (and a crash) see
either the old file or the complete new one, never a half-written report."""

from __future__ import annotations

import os
import re
import tempfile


def safe_filename(name: str) -> str:
    """``name`` (a claim id, a scheme stem: data from a file) as a file name: ASCII letters, digits, '.', '_'
    and '-' only, every other character replaced by '_' (so no path separators, no leading '/')."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", name) or "_"


def write_text_atomic(path: str, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path``, creating its folder; atomic on POSIX file systems."""
    folder = os.path.dirname(path) or "."
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
