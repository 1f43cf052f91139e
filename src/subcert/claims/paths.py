"""Files a claims file names, confined to its proofs tree and read with a size cap.

The rule (docs/claims-format.md): a claims file's *proofs tree* is the folder that contains the claims file's
folder (for proofs/he2025/claims.toml it is proofs/, so a paper may cite the literature corpus beside it), or
that folder itself when it lies directly under the file system's root. Every
file a claims file names is a relative path whose real location -- every symbolic link resolved -- lies inside
the proofs tree, is a regular file (no FIFO, device or folder) and has at most the cap in bytes.

Guarantees: :func:`confined` returns a real path inside the root or raises InputError. The files are read with
:func:`subcert.atomic.read_input` (regular files only, never blocking on a FIFO, at most ``cap + 1`` bytes).
"""

from __future__ import annotations

import os

from ..errors import InputError


def proofs_root(claims_path: str) -> str:
    """The real path of the proofs tree of the claims file at ``claims_path``: the parent of its folder, or the
    folder itself when that parent is the file system's root (a tree is never the whole file system)."""
    folder = os.path.dirname(os.path.realpath(claims_path))
    parent = os.path.dirname(folder)
    return folder if os.path.dirname(parent) == parent else parent


def confined(name: str, claims_path: str, *, file: str | None, key: str) -> str:
    """The real path of ``name`` (relative to the claims file's folder), checked to lie in the proofs tree."""
    if not isinstance(name, str) or not name or "\x00" in name or len(name) > 4096:
        raise InputError("must be a non-empty relative path", file=file, key=key)
    if os.path.isabs(name):
        raise InputError("a file named by a claims file must be a relative path inside the proofs tree (the "
                         "folder that contains the claims file's folder)", file=file, key=key)
    base = os.path.dirname(os.path.realpath(claims_path))
    root = proofs_root(claims_path)
    real = os.path.realpath(os.path.join(base, name))
    if os.path.commonpath([root, real]) != root or real == root:
        raise InputError("a file named by a claims file must be a relative path inside the proofs tree (the "
                         "folder that contains the claims file's folder); this one resolves outside it",
                         file=file, key=key)
    return real
