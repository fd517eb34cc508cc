"""Atomic file writes: temporary files in the targets' folders, then renames.

An interrupted or failed write leaves no partial file behind, and an existing file
is replaced only by a complete one. :func:`write_files` writes several files all or
nothing: every temporary file is complete and synced before the first rename, and
if a rename fails, the targets already renamed are restored to what they were
(an earlier file back, a new file removed); no temporary file remains either way.

Names: a target's name may be up to :data:`NAME_MAX` bytes (longer is bad input);
temporary files have short names of their own (``.beztraj-XXXXXXXX.tmp``), so
they fit beside any valid target. Symbolic links are followed: when a target is a
link, the file it points to is replaced (atomically) and the link stays.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import BinaryIO

from beztraj.errors import InputError

__all__ = ["NAME_MAX", "Content", "check_target", "write_file", "write_files"]

#: Longest file name (one path component), bytes: the limit of every common file
#: system (ext4, XFS, btrfs, APFS, NTFS in UTF-16 units).
NAME_MAX = 255
#: Prefix and suffix of temporary and backup files: 21 bytes with mkstemp's 8
#: random characters, whatever the target's name.
_TMP_PREFIX = ".beztraj-"
_TMP_SUFFIX = ".tmp"

#: What :func:`write_files` writes: the bytes, or a function that writes them to
#: an open binary file (for outputs that stream).
Content = bytes | Callable[[BinaryIO], None]


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_target(path: str | Path, field: str) -> Path:
    """Validate an output path and return the file to write (a link's target).

    Raises
    ------
    InputError
        If the name is empty or longer than :data:`NAME_MAX` bytes, its folder does
        not exist, or it names a folder (naming ``field``).

    Examples
    --------
    >>> check_target("x" * 256 + ".csv", "--samples")
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: --samples: file name is 260 bytes, longer than the 255 allowed
    """
    given = Path(path)
    for name in (given.name, Path(os.path.realpath(given)).name):
        size = len(os.fsencode(name))
        if size > NAME_MAX:
            raise InputError(
                f"{field}: file name is {size} bytes, longer than the {NAME_MAX} allowed"
            )
    if not given.name:
        raise InputError(f"{field}: not a file name: {str(given)!r}")
    target = Path(os.path.realpath(given)) if given.is_symlink() else given
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"{field}: folder does not exist: {str(folder)!r}")
    if target.is_dir():
        raise InputError(f"{field}: is a folder: {str(given)!r}")
    return target


def write_file(path: str | Path, data: Content, field: str = "output") -> None:
    """Write ``data`` to ``path`` atomically (see :func:`write_files`)."""
    write_files([(path, data, field)])


def _temporary(folder: Path, field: str) -> tuple[int, str]:
    try:
        return tempfile.mkstemp(prefix=_TMP_PREFIX, suffix=_TMP_SUFFIX, dir=folder)
    except OSError as err:
        raise InputError(f"{field}: cannot write in {str(folder)!r}: {err.strerror}") from None


def _backup(target: Path, field: str) -> str | None:
    """A second name for an existing ``target`` (a hard link, else a copy), or ``None``."""
    if not target.exists():
        return None
    fd, backup = _temporary(target.parent if str(target.parent) else Path("."), field)
    os.close(fd)
    os.unlink(backup)
    try:
        os.link(target, backup)
    except OSError:
        shutil.copy2(target, backup)
    return backup


def write_files(items: Sequence[tuple[str | Path, Content, str]]) -> None:
    """Write every ``(path, data, field)`` atomically, all or nothing.

    Phase 1 writes each ``data`` (bytes, or a function writing to the open file)
    to a temporary file beside its target, syncs it and gives it the mode a plain
    ``open()`` would (mkstemp makes it 0600). Only when all are complete does
    phase 2 rename them onto their targets, after giving each existing target a
    second name (a hard link, or a copy where links are not possible). If a rename
    fails, every target renamed so far gets its earlier file back (or is removed if
    it did not exist). Every temporary and backup file is removed in all cases.

    Raises
    ------
    InputError
        If a target is not a valid output (see :func:`check_target`) or its folder
        cannot hold a new file (naming ``field``).
    OSError
        If writing or renaming fails (a full disk, an immutable file); the targets
        are then as they were before the call.
    """
    targets = [check_target(path, field) for path, _, field in items]
    temps: list[str] = []
    backups: list[str | None] = []
    try:
        mode = 0o666 & ~_current_umask()
        for target, (_, data, field) in zip(targets, items, strict=True):
            fd, tmp = _temporary(target.parent if str(target.parent) else Path("."), field)
            temps.append(tmp)
            with os.fdopen(fd, "wb") as fh:
                if isinstance(data, bytes):
                    fh.write(data)
                else:
                    data(fh)
                fh.flush()
                os.chmod(fh.fileno(), mode)
                os.fsync(fh.fileno())
        for target, (_, _, field) in zip(targets, items, strict=True):
            backups.append(_backup(target, field))
        done = 0
        try:
            for tmp, target in zip(temps, targets, strict=True):
                os.replace(tmp, target)
                done += 1
        except BaseException:
            for target, backup in zip(targets[:done], backups[:done], strict=True):
                if backup is None:
                    with contextlib.suppress(FileNotFoundError):
                        os.unlink(target)
                else:
                    os.replace(backup, target)
            raise
    finally:
        for leftover in temps + [b for b in backups if b is not None]:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(leftover)
