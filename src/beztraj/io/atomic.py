"""Atomic file writes: temporary files in the targets' folders, then renames.

An interrupted or failed write leaves no partial file behind, and an existing file
is replaced only by a complete one. :func:`write_files` writes several files all or
nothing: every temporary file is complete and synced before the first rename.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

from beztraj.errors import InputError

__all__ = ["write_file", "write_files"]


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_file(path: str | Path, data: bytes, field: str = "output") -> None:
    """Write ``data`` to ``path`` atomically (see :func:`write_files`)."""
    write_files([(path, data, field)])


def write_files(items: Sequence[tuple[str | Path, bytes, str]]) -> None:
    """Write every ``(path, data, field)`` atomically, all or nothing.

    Phase 1 writes each ``data`` to a temporary file beside its ``path``, syncs it
    and gives it the mode a plain ``open()`` would (mkstemp makes it 0600). Only
    when all are complete does phase 2 rename them onto their paths. A failure in
    phase 1 removes every temporary file and leaves the targets untouched.

    Raises
    ------
    InputError
        If a target's folder does not exist or cannot hold a new file (naming
        ``field``).
    OSError
        If writing fails (a full disk, say); nothing is left behind.
    """
    temps: list[tuple[str, Path]] = []
    try:
        mode = 0o666 & ~_current_umask()
        for path, data, field in items:
            target = Path(path)
            folder = target.parent if str(target.parent) else Path(".")
            if not folder.is_dir():
                raise InputError(f"{field}: folder does not exist: {str(folder)!r}")
            try:
                fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
            except OSError as err:
                raise InputError(
                    f"{field}: cannot write in {str(folder)!r}: {err.strerror}"
                ) from None
            temps.append((tmp, target))
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
                fh.flush()
                os.chmod(fh.fileno(), mode)
                os.fsync(fh.fileno())
    except BaseException:
        for tmp, _ in temps:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        raise
    for tmp, target in temps:
        os.replace(tmp, target)
