"""Reading and writing the files a user names, safely: the one writer and the one reader of the project.

Writing: a regular file (or a path that does not exist yet) is replaced atomically: a temporary file in the
same folder, then a rename, so readers (and a crash) see either the old file or the complete new one, never
a half-written report; through a symbolic link the target is replaced, not the link. A device, a FIFO, a
file under /dev, /proc or /sys is written to directly (renaming over ``/dev/null`` would replace the device
with a regular file); ``-``, ``/dev/stdout`` and ``/dev/stderr`` go through Python's own streams, in order
with the rest of the output. A directory is refused. Missing parent folders are created. Every OSError
becomes an :class:`~subcert.errors.OutputError` naming the path and the reason.

Reading: :func:`read_input` refuses special files (devices, FIFOs, sockets: reading them hangs or never
ends), null bytes and empty paths, and reads at most ``cap + 1`` bytes, so the size limit holds whatever the
file system reports (``/dev/zero`` and ``/proc`` files report a size of 0).
"""

from __future__ import annotations

import errno
import os
import re
import stat
import sys

from .errors import InputError, OutputError


def safe_filename(name: str, *, dots: bool = True) -> str:
    """``name`` (a claim id, a scheme stem: data from a file) as a file name: ASCII letters, digits, '_'
    and '-' (and '.', unless ``dots`` is False: a stem that must not look like it has an extension) only,
    every other character replaced by '_' (so no path separators, no leading '/'); never empty."""
    return re.sub(r"[^A-Za-z0-9._-]" if dots else r"[^A-Za-z0-9_-]", "_", name) or "_"


def check_path(path, *, key: str | None = None, file: str | None = None) -> str:
    """``path`` as a str after checking it can name a file: a non-empty string without null bytes.
    Raises InputError (located at ``file``/``key``) otherwise."""
    if not isinstance(path, str):
        raise InputError(f"expected a path, got {type(path).__name__}", file=file, key=key)
    if not path:
        raise InputError("empty path", file=file, key=key)
    if "\0" in path:  # shown as a repr: a null byte must not reach the terminal
        shown = repr(path if len(path) <= 60 else path[:59] + "…")
        raise InputError(f"the path {shown} contains a null byte", file=file, key=key)
    return path


def _why(e: OSError) -> str:
    if isinstance(e, (FileExistsError, NotADirectoryError)):
        return "a file is in the way"
    return e.strerror or type(e).__name__


def write_bytes(path: str, data: bytes, *, key: str | None = None) -> str:
    """Write ``data`` to ``path`` (see the module docstring: atomic for regular files, direct for devices,
    FIFOs and ``-``); return ``path``. Raises OutputError naming ``path`` (and ``key``, the option or key
    that named it, when given) for any failure; on failure nothing is left behind but the old file."""
    check_path(path, key=key)
    stream = _STREAMS.get(path)
    if stream is not None:
        _write_stream(getattr(sys, stream), data, path, key)
        return path
    # a symbolic link: replace its target, never the link (nor /dev/stdout, a link into /proc)
    real = os.path.realpath(path)
    try:
        st = os.stat(real)
    except FileNotFoundError:
        st = None
    except OSError as e:
        raise OutputError(f"cannot write: {_why(e)}", file=path, key=key) from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise OutputError("cannot write: is a directory", file=path, key=key)
    if (st is not None and not stat.S_ISREG(st.st_mode)) or real.startswith(("/dev/", "/proc/", "/sys/")):
        _write_direct(real, data, key, shown=path)
        return path
    folder = os.path.dirname(real) or "."
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as e:
        raise OutputError(f"cannot create the folder {folder!r}: {_why(e)}", file=path, key=key) from None
    import tempfile  # here, not at the top: a command that writes no file does not pay for it

    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".", suffix=".tmp")
        # mkstemp makes the file private (0600); the result gets the mode a plain open() would give it: the
        # replaced file's mode, or 0666 less the umask for a new file
        os.chmod(tmp, stat.S_IMODE(st.st_mode) if st is not None else 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())  # on disk before the rename makes it visible: a crash leaves old or new
        os.replace(tmp, real)
        tmp = None
    except OSError as e:
        raise OutputError(f"cannot write: {_why(e)}", file=path, key=key) from None
    finally:
        if tmp is not None and os.path.lexists(tmp):
            os.unlink(tmp)
    return path


def _umask() -> int:
    """The process's umask (read by setting it and putting it back: the only portable way)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_STREAMS = {"-": "stdout", "/dev/stdout": "stdout", "/dev/fd/1": "stdout", "/proc/self/fd/1": "stdout",
            "/dev/stderr": "stderr", "/dev/fd/2": "stderr", "/proc/self/fd/2": "stderr"}


def _write_stream(stream, data: bytes, path: str, key: str | None) -> None:
    """Through Python's own stream, so the bytes and the rest of the output keep their order."""
    try:
        stream.flush()
        if hasattr(stream, "buffer"):
            stream.buffer.write(data)
        else:
            stream.write(data.decode("utf-8"))
        stream.flush()
    except BrokenPipeError:
        raise
    except OSError as e:
        raise OutputError(f"cannot write: {_why(e)}", file=path, key=key) from None


def _write_direct(path: str, data: bytes, key: str | None, shown: str | None = None) -> None:
    """A device or FIFO (or a file under /dev, /proc, /sys): open without creating, never replace.
    O_NONBLOCK so that a FIFO without a reader is an error (ENXIO) instead of a hang; blocking again once
    open, so a slow reader gets every byte."""
    shown = shown or path
    try:
        fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
    except OSError as e:
        why = "a FIFO without a reader" if e.errno == errno.ENXIO else _why(e)
        raise OutputError(f"cannot write: {why}", file=shown, key=key) from None
    try:
        os.set_blocking(fd, True)
        view = memoryview(data)
        while view:
            n = os.write(fd, view)
            view = view[n:]
    except BrokenPipeError:
        raise OutputError("cannot write: the reader closed the FIFO", file=shown, key=key) from None
    except OSError as e:
        raise OutputError(f"cannot write: {_why(e)}", file=shown, key=key) from None
    finally:
        os.close(fd)


def write_text(path: str, text: str, *, key: str | None = None) -> str:
    """:func:`write_bytes` of ``text`` encoded as UTF-8; returns ``path``."""
    return write_bytes(path, text.encode("utf-8"), key=key)


def write_text_atomic(path: str, text: str) -> None:
    """The name the project's writers have used since the start: :func:`write_text`."""
    write_text(path, text)


def write_figure(fig, path: str, *, key: str | None = None, **savefig) -> str:
    """Render the matplotlib figure ``fig`` in memory (the format from ``path``'s extension) and write it with
    :func:`write_bytes`: a figure is never half-written, and a bad path is an OutputError, not an OSError
    from deep inside matplotlib. Returns ``path``."""
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format=os.path.splitext(path)[1][1:] or "png", **savefig)
    return write_bytes(path, buf.getvalue(), key=key)


def make_folder(path: str, *, key: str | None = None) -> str:
    """Create the folder ``path`` (and its parents) if missing; OutputError naming it when impossible (a file
    is in the way, no permission)."""
    check_path(path, key=key)
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as e:
        raise OutputError(f"cannot create the folder: {_why(e)}", file=path, key=key) from None
    if not os.path.isdir(path):
        raise OutputError("cannot create the folder: not a directory", file=path, key=key)
    return path


def read_input(path, *, cap: int, root: str | None = None, key: str | None = None,
               file: str | None = None) -> bytes:
    """The bytes of the regular file ``path``, at most ``cap`` of them.

    Guarantees: never blocks on a FIFO, never reads more than ``cap + 1`` bytes, never follows ``path`` out
    of ``root`` (when given: the real path, symbolic links resolved, must lie inside the real path of
    ``root``). Raises InputError, located at ``file``/``key`` if given (else at ``path``), for an empty path,
    a null byte, a missing or unreadable file, a directory or special file, a file larger than ``cap``
    bytes, or a path outside ``root``.
    """
    check_path(path, key=key, file=file)
    where = {"file": file or path, "key": key}
    if root is not None:
        real, base = os.path.realpath(path), os.path.realpath(root)
        if os.path.commonpath([real, base]) != base:
            raise InputError(f"{path!r} lies outside {root!r} (symbolic links resolved)", **where)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
    except OSError as e:
        raise InputError(f"cannot read file: {_why(e)}", **where) from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise InputError("cannot read file: is a directory", **where)
        if not stat.S_ISREG(st.st_mode):
            raise InputError("cannot read file: not a regular file (a device, FIFO or socket)", **where)
        chunks, n = [], 0
        while n <= cap:
            chunk = os.read(fd, min(1 << 20, cap + 1 - n))
            if not chunk:
                break
            chunks.append(chunk)
            n += len(chunk)
    except OSError as e:
        raise InputError(f"cannot read file: {_why(e)}", **where) from None
    finally:
        os.close(fd)
    if n > cap:
        raise InputError(f"file larger than {cap} bytes", **where)
    return b"".join(chunks)
