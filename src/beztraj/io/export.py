"""Write sampled trajectories to files controllers read, and read them back.

One sampling routine (:func:`sample_motion`) serves every format; the format is
chosen by the file's extension:

``.csv``
    Header ``t`` then, per joint ``N``, ``N_pos,N_vel,N_acc,N_jerk``; one row per
    sample from ``t = 0`` to exactly ``t = duration``.
``.json``
    One object: ``joint_names``, ``dt`` and ``duration`` (s), then the arrays
    ``t`` (n,) and ``position``, ``velocity``, ``acceleration``, ``jerk``, each
    time × joint, (n, n_dof).
``.npz``
    The same keys as the JSON file, as numpy arrays (``numpy.load`` with the
    default ``allow_pickle=False`` reads it).

Values keep full float64 precision (CSV and JSON write ``repr``, 17 significant
digits), so every format round-trips to the same floats. Every write is atomic.
CSV and JSON files stream: the motion is sampled chunk by chunk while the file is
written (:func:`samples_content`), so their size is bounded only by
:data:`beztraj.motion.MAX_SAMPLES`, not by memory.
"""

from __future__ import annotations

import csv
import io
import json
import zipfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.io.atomic import Content, check_target, write_file
from beztraj.motion import Motion, check_dt, sample_chunks, sample_count

__all__ = [
    "SAMPLE_SUFFIXES",
    "Samples",
    "check_output_path",
    "encode_samples",
    "read_samples",
    "sample_motion",
    "samples_content",
    "write_samples",
]


#: File types ``--samples`` writes, by extension.
SAMPLE_SUFFIXES = (".csv", ".json", ".npz")

#: The four sampled quantities, in file order, with their CSV column suffixes.
_QUANTITIES = (("position", "pos"), ("velocity", "vel"), ("acceleration", "acc"), ("jerk", "jerk"))

#: Largest file :func:`read_samples` opens, bytes: an hour at 1 ms of a 7-joint arm
#: in CSV is about 2 GB, so this is a bound against mistakes, not a format limit.
_MAX_READ_BYTES = 1 << 31


@dataclass(frozen=True, eq=False)
class Samples:
    """A motion sampled on a controller clock.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Times, s; ``t[0] == 0`` and ``t[-1] == duration`` exactly.
    position, velocity, acceleration, jerk : ndarray, shape (n, n_dof)
        Units, units/s, units/s², units/s³.
    joint_names : tuple of str, length n_dof
        Column names.
    dt : float
        Sample period, s (the last interval may be shorter).
    """

    t: FloatArray
    position: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    jerk: FloatArray
    joint_names: tuple[str, ...]
    dt: float

    @property
    def duration(self) -> float:
        """Last sample time, s."""
        return float(self.t[-1])


def sample_motion(motion: Motion, dt: float, joint_names: tuple[str, ...]) -> Samples:
    """Sample ``motion`` every ``dt`` s (see :func:`beztraj.motion.sample_times`).

    Parameters
    ----------
    motion : Motion
        Any rest-to-rest motion of ``n_dof`` joints.
    dt : float
        Sample period, s, > 0.
    joint_names : tuple of str, length n_dof
        Names written to the file.

    Returns
    -------
    Samples
        ``n = ceil(duration / dt) + 1`` samples (fewer rounding aside).

    Raises
    ------
    InputError
        For a bad ``dt`` or a name count that does not match ``n_dof``.
    """
    if len(joint_names) != motion.n_dof:
        raise InputError(f"joint_names: has {len(joint_names)} entries, expected {motion.n_dof}")
    t, q, qd, qdd, qddd = motion.sample(dt)
    return Samples(t, q, qd, qdd, qddd, tuple(joint_names), float(dt))


def check_output_path(path: str | Path, suffixes: tuple[str, ...], field: str) -> str:
    """Check an output file name before any work is done; returns its lower-case suffix.

    Raises
    ------
    InputError
        If the extension is not one of ``suffixes``, the name is longer than
        :data:`beztraj.io.atomic.NAME_MAX` bytes, the folder does not exist, or the
        name is an existing folder. A symbolic link is followed (its target is
        written).
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in suffixes:
        raise InputError(
            f"{field}: unknown file type {suffix or p.name!r}; use {', '.join(suffixes)}"
        )
    check_target(p, field)
    return suffix


Chunk = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]


def _chunks_of(samples: Samples) -> Callable[[], Iterator[Chunk]]:
    def chunks() -> Iterator[Chunk]:
        yield samples.t, samples.position, samples.velocity, samples.acceleration, samples.jerk

    return chunks


def _chunks_of_motion(motion: Motion, dt: float) -> Callable[[], Iterator[Chunk]]:
    def chunks() -> Iterator[Chunk]:
        return sample_chunks(motion, dt)

    return chunks


def _write_csv(fh: BinaryIO, names: tuple[str, ...], chunks: Callable[[], Iterator[Chunk]]) -> None:
    """CSV: the header, then one row per sample, written chunk by chunk."""
    header = ["t"]
    for name in names:
        header += [f"{name}_{short}" for _, short in _QUANTITIES]
    n_dof = len(names)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    fh.write(buf.getvalue().encode("utf-8"))
    for t, *quantities in chunks():
        table = np.empty((t.size, 1 + 4 * n_dof))
        table[:, 0] = t
        for i, values in enumerate(quantities):
            table[:, 1 + i :: 4] = values
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerows([[repr(x) for x in row] for row in table.tolist()])
        fh.write(buf.getvalue().encode("utf-8"))


def _write_json(
    fh: BinaryIO,
    names: tuple[str, ...],
    dt: float,
    duration: float,
    chunks: Callable[[], Iterator[Chunk]],
) -> None:
    """JSON: the document of the module docstring, one array at a time, chunk by chunk.

    The bytes equal ``json.dumps(document)`` and a newline; each array takes one pass over
    the chunks, so no array of all samples is ever held.
    """
    head = {"joint_names": list(names), "dt": dt, "duration": duration}
    fh.write(json.dumps(head, allow_nan=False)[:-1].encode("utf-8"))
    for key, index in (("t", 0), *((attr, 1 + i) for i, (attr, _) in enumerate(_QUANTITIES))):
        fh.write(f", {json.dumps(key)}: [".encode())
        first = True
        for chunk in chunks():
            values = chunk[index]
            if values.size == 0:
                continue
            text = json.dumps(values.tolist(), allow_nan=False)[1:-1]
            fh.write(((", " if not first else "") + text).encode("utf-8"))
            first = False
        fh.write(b"]")
    fh.write(b"}\n")


def _npz_bytes(samples: Samples) -> bytes:
    buf = io.BytesIO()
    arrays: dict[str, Any] = {
        "joint_names": np.array(samples.joint_names, dtype=np.str_),
        "dt": np.float64(samples.dt),
        "duration": np.float64(samples.duration),
        "t": samples.t,
    }
    for attr, _ in _QUANTITIES:
        arrays[attr] = getattr(samples, attr)
    np.savez(buf, **arrays)
    return buf.getvalue()


def encode_samples(samples: Samples, suffix: str, field: str = "suffix") -> bytes:
    """The file content for ``suffix`` (one of :data:`SAMPLE_SUFFIXES`), as bytes.

    ``field`` names the input in the error for another suffix.
    """
    if suffix == ".npz":
        return _npz_bytes(samples)
    if suffix not in (".csv", ".json"):
        raise InputError(f"{field}: unknown file type {suffix!r}; use {', '.join(SAMPLE_SUFFIXES)}")
    buf = io.BytesIO()
    if suffix == ".csv":
        _write_csv(buf, samples.joint_names, _chunks_of(samples))
    else:
        _write_json(buf, samples.joint_names, samples.dt, samples.duration, _chunks_of(samples))
    return buf.getvalue()


def samples_content(
    motion: Motion, dt: float, joint_names: tuple[str, ...], suffix: str, field: str = "suffix"
) -> Content:
    """What :func:`beztraj.io.atomic.write_files` writes for a samples file.

    ``.csv`` and ``.json`` stream: a function that samples ``motion`` chunk by chunk
    (:func:`beztraj.motion.sample_chunks`) while it writes, so a long move's file
    needs no array of all samples. ``.npz`` needs the arrays: their size is checked
    first (:data:`beztraj.motion.MAX_SAMPLE_BYTES`). ``field`` names ``suffix`` in
    the error for another suffix.

    Raises
    ------
    InputError
        For a bad ``dt``, too many samples, a name count that does not match, or an
        unknown suffix.
    """
    if len(joint_names) != motion.n_dof:
        raise InputError(f"joint_names: has {len(joint_names)} entries, expected {motion.n_dof}")
    dt = check_dt(dt)
    sample_count(motion.duration, dt)  # refuses too many samples now, not mid-write
    names = tuple(joint_names)
    chunks = _chunks_of_motion(motion, dt)
    if suffix == ".csv":
        return lambda fh: _write_csv(fh, names, chunks)
    if suffix == ".json":
        return lambda fh: _write_json(fh, names, dt, motion.duration, chunks)
    return encode_samples(sample_motion(motion, dt, names), suffix, field)


def write_samples(
    path: str | Path,
    motion: Motion,
    dt: float,
    joint_names: tuple[str, ...],
    field: str = "path",
) -> int:
    """Sample ``motion`` every ``dt`` s and write ``path`` (.csv, .json or .npz).

    ``field`` names ``path`` in error messages. CSV and JSON stream (see
    :func:`samples_content`).

    Returns
    -------
    int
        The number of samples written.
    """
    suffix = check_output_path(path, SAMPLE_SUFFIXES, field)
    write_file(path, samples_content(motion, dt, joint_names, suffix, field), field)
    return sample_count(motion.duration, dt)


def _as_table(name: str, value: Any, n: int, n_dof: int) -> FloatArray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{name}: must be a table of numbers") from None
    if arr.shape != (n, n_dof):
        raise InputError(f"{name}: has shape {arr.shape}, expected {(n, n_dof)}")
    return arr


def _read_bytes(path: Path) -> bytes:
    try:
        if path.stat().st_size > _MAX_READ_BYTES:
            raise InputError(f"samples: file larger than {_MAX_READ_BYTES} bytes: {str(path)!r}")
        return path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"samples: no such file: {str(path)!r}") from None
    except OSError as err:
        raise InputError(f"samples: cannot read {str(path)!r}: {err.strerror}") from None


def _read_text(path: Path) -> str:
    try:
        return _read_bytes(path).decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"samples: not UTF-8 text: {str(path)!r}") from None


def _read_csv(path: Path) -> Samples:
    rows = list(csv.reader(io.StringIO(_read_text(path))))
    if not rows or len(rows[0]) < 5 or rows[0][0] != "t" or (len(rows[0]) - 1) % 4:
        raise InputError(f"samples: {str(path)!r} has no 't, N_pos, N_vel, N_acc, N_jerk' header")
    header = rows[0]
    names = tuple(h[: -len("_pos")] for h in header[1::4])
    try:
        table = np.array(rows[1:], dtype=np.float64)
    except ValueError:
        raise InputError(f"samples: {str(path)!r} holds a non-number or a short row") from None
    if table.ndim != 2 or table.shape[0] == 0:
        raise InputError(f"samples: {str(path)!r} has no rows")
    t = table[:, 0]
    q, qd, qdd, qddd = (table[:, 1 + i :: 4] for i in range(4))
    dt = float(t[1] - t[0]) if t.size > 1 else 0.0
    return Samples(t, q, qd, qdd, qddd, names, dt)


def _from_mapping(doc: Any, path: Path) -> Samples:
    missing = [k for k in ("joint_names", "dt", "t", *(a for a, _ in _QUANTITIES)) if k not in doc]
    if missing:
        raise InputError(f"samples: {str(path)!r} has no key {missing[0]!r}")
    names = tuple(str(x) for x in np.asarray(doc["joint_names"]).reshape(-1).tolist())
    t = np.asarray(doc["t"], dtype=np.float64).reshape(-1)
    q, qd, qdd, qddd = (_as_table(a, doc[a], t.size, len(names)) for a, _ in _QUANTITIES)
    return Samples(t, q, qd, qdd, qddd, names, float(doc["dt"]))


def read_samples(path: str | Path) -> Samples:
    """Read a file written by :func:`write_samples` (format chosen by extension).

    Raises
    ------
    InputError
        For an unknown extension, an unreadable or malformed file.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix == ".csv":
        return _read_csv(p)
    if suffix == ".json":
        try:
            doc = json.loads(_read_text(p))
        except json.JSONDecodeError as err:
            raise InputError(f"samples: invalid JSON: {err.msg} at line {err.lineno}") from None
        if not isinstance(doc, dict):
            raise InputError("samples: top level must be an object")
        return _from_mapping(doc, p)
    if suffix == ".npz":
        raw = _read_bytes(p)
        try:
            with np.load(io.BytesIO(raw), allow_pickle=False) as data:
                doc = {k: data[k] for k in data.files}
        except (OSError, ValueError, EOFError, zipfile.BadZipFile) as err:
            raise InputError(f"samples: cannot read {str(p)!r} as .npz: {err}") from None
        return _from_mapping(doc, p)
    raise InputError(f"samples: unknown file type {suffix!r}; use {', '.join(SAMPLE_SUFFIXES)}")
