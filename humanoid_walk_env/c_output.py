"""Keeps PyBullet's C-level chatter off the console, and nothing else.

pybullet 3.2.7 prints ``pybullet build time: ...`` (to stderr) when the module is imported and
``argv[0]=`` (to stdout) on every connect. Both come from C ``printf``, past Python's ``sys.stdout``,
so they can only be caught at the file-descriptor level: ``filtered_c_output`` points fds 1 and 2 at
temporary files for the duration of the block, then restores them and writes back everything
that was captured except those known lines. A real warning or error printed by the C library in
the block (a missing file, a failed connection) still reaches the console, on the fd it was
written to; Python exceptions raised in the block propagate unchanged.

Importing this module imports pybullet inside such a block; the package ``__init__`` imports it
before anything else, so the build-time line never shows once ``humanoid_walk_env`` is imported first.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import re
import sys
import tempfile
from collections.abc import Iterator, Sequence

#: Lines dropped from the captured output: PyBullet's import banner and its connect-time argv echo.
NOISE: tuple[re.Pattern[bytes], ...] = (
    re.compile(rb"^argv\[\d+\]=.*$"),
    re.compile(rb"^pybullet build time: .*$"),
)


def _c_fflush() -> None:
    """Flush C stdio's buffers: when stdout is a pipe or a file, printf's text waits in libc's buffer
    and would otherwise land on the restored fd after the block."""
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError, TypeError):  # no libc handle on this platform (e.g. Windows)
        pass


def _flush_python_streams() -> None:
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (AttributeError, ValueError, OSError):  # None, closed or detached streams
            pass


def _keep(captured: bytes, drop: Sequence[re.Pattern[bytes]]) -> bytes:
    lines = captured.splitlines(keepends=True)
    return b"".join(line for line in lines if not any(p.match(line.rstrip(b"\r\n")) for p in drop))


@contextlib.contextmanager
def filtered_c_output(drop: Sequence[re.Pattern[bytes]] = NOISE, fds: Sequence[int] = (1, 2)) -> Iterator[None]:
    """Capture what is written to ``fds`` inside the block and write it back afterwards without the
    lines matching ``drop``.

    :param drop: byte patterns of whole lines to leave out (default: PyBullet's two noise lines).
    :param fds: the file descriptors to filter (default stdout and stderr).
    """
    _flush_python_streams()
    _c_fflush()
    redirected: list[tuple[int, int, object]] = []
    try:
        for fd in fds:
            try:
                saved = os.dup(fd)
            except OSError:  # the fd is closed (e.g. a daemon without a console): nothing to filter
                continue
            tmp = tempfile.TemporaryFile()
            os.dup2(tmp.fileno(), fd)
            redirected.append((fd, saved, tmp))
        yield
    finally:
        _flush_python_streams()
        _c_fflush()
        for fd, saved, tmp in redirected:
            os.dup2(saved, fd)
            os.close(saved)
            tmp.seek(0)
            kept = _keep(tmp.read(), drop)
            tmp.close()
            if kept:
                os.write(fd, kept)


with filtered_c_output():
    import pybullet  # noqa: F401  (the import prints the build-time banner from C)
