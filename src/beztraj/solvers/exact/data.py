"""The shipped table of optimal shapes (``data/exact_table.npz``): its loader and its nodes.

The file is rebuilt by ``benchmarks/build_exact_table.py``; at run time it is only read.
"""

from __future__ import annotations

import functools

import numpy as np

from beztraj import bezier_profile
from beztraj._types import FloatArray
from beztraj.solvers.exact.pieces import EXPONENTS

__all__ = [
    "TABLE_FILE",
    "TABLE_SHAPE",
    "TABLE_Z_MIN",
    "single_term_minimizers",
    "single_term_powers",
    "table_file",
    "table_nodes",
    "table_shapes",
]

#: Nodes of the shipped table of optimal shapes (see :func:`table_coordinates`):
#: ``x`` uniform in [0, 1], ``z = TABLE_Z_MIN * u**2`` with ``u`` uniform in
#: [0, 1], so the nodes are densest at the jerk certificate (z = 0), where the
#: narrow acceleration+jerk band lies (|z| < 0.07).
TABLE_SHAPE = (100, 100)

#: Lowest ``z`` of the table; below it (velocity+acceleration problems with a
#: negligible jerk limit) the direct solve runs.
TABLE_Z_MIN = -1.5

TABLE_FILE = "exact_table.npz"


@functools.cache
def table_file() -> dict[str, FloatArray]:
    """Every array of the shipped table file, read once."""
    from importlib import resources  # lazy: ~7 ms of import, needed on the first plan only

    with resources.files("beztraj").joinpath("data").joinpath(TABLE_FILE).open("rb") as f:
        with np.load(f) as data:
            return {key: np.array(data[key]) for key in data.files}


def table_nodes() -> tuple[FloatArray, FloatArray]:
    """The node coordinates of the table: ``x`` shape (nx,), ``z`` shape (nz,)."""
    x = np.linspace(0.0, 1.0, TABLE_SHAPE[0])
    z = TABLE_Z_MIN * np.linspace(1.0, 0.0, TABLE_SHAPE[1]) ** 2  # increasing
    return x, z


@functools.cache
def table_shapes() -> FloatArray:
    """The shipped optimal shapes at :func:`table_nodes`, shape (nx, nz, 2)."""
    data = table_file()
    shapes: FloatArray = np.array(data["shapes"], dtype=np.float64)
    x, z = data["x"], data["z"]
    nx, nz = table_nodes()
    if shapes.shape != (nx.size, nz.size, 2) or not (
        np.array_equal(x, nx) and np.array_equal(z, nz)
    ):
        raise RuntimeError(f"{TABLE_FILE}: stale; run benchmarks/build_exact_table.py")
    shapes.setflags(write=False)
    return shapes


@functools.cache
def single_term_minimizers() -> tuple[FloatArray, FloatArray]:
    """Global minimizers of ``S_1``, ``S_2``, ``S_3`` alone, with certified peaks.

    The shapes are read from the shipped table file (solving them costs about
    0.3 s, which every process would otherwise pay on its first plan); the peaks
    are recomputed here, so they are the certified peaks of the current kernel.

    Returns
    -------
    shapes : ndarray, shape (3, 2)
        Row ``r``: the ``(m_t, m_p)`` minimizing ``S_{r+1}`` over the box.
    peaks : ndarray, shape (3, 3)
        Column ``r``: the certified ``S_1, S_2, S_3`` at that shape.

    Examples
    --------
    >>> from beztraj.solvers.exact.search import shape_grid
    >>> shapes, peaks = single_term_minimizers()
    >>> bool(np.all(np.diag(peaks) <= shape_grid()[1].min(axis=1)))
    True
    """
    shapes = np.array(table_file()["single_shapes"], dtype=np.float64)
    if shapes.shape != (3, 2):
        raise RuntimeError(f"{TABLE_FILE}: stale; run benchmarks/build_exact_table.py")
    peaks = bezier_profile.normalized_peaks(shapes[:, 0], shapes[:, 1])
    shapes.setflags(write=False)
    peaks.setflags(write=False)
    return shapes, peaks


@functools.cache
def single_term_powers() -> FloatArray:
    """``S_i ** (1/i)`` at the minimizer of term ``r``, as ``out[r, i]``, shape (3, 3)."""
    _, single_peaks = single_term_minimizers()
    out: FloatArray = (single_peaks ** EXPONENTS[:, None]).T.copy()
    out.setflags(write=False)
    return out
