"""The exact shape solver, compiled (the search in C, ``csrc/bz_solver.c``).

:func:`solve_compiled` has the contract of :func:`beztraj.solvers.exact.solve_exact`.

The C solver runs the algorithm of :mod:`beztraj.solvers.exact` joint by joint: the
single-limit certificate, the SLP from the shipped table's cell corners (one start
per basin they hold) with Newton/KKT steps on the binding pieces, and the direct
multi-start outside the table. Its data (certificate shapes, table, coarse grid)
are the numpy solver's; only the peaks are recomputed by the compiled kernel. Each
joint is solved alone, so the result of a joint never depends on the batch or on
the number of threads. A joint the compiled search cannot certify (an evaluation
that is not finite, more local maxima than the kernel holds, the iteration cap)
goes to the numpy solver; :attr:`CompiledSolution.fallbacks` counts them.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

import beztraj._ckernel as _ckernel
from beztraj import bezier_profile, kernel
from beztraj._types import FloatArray
from beztraj.solvers.exact.data import TABLE_Z_MIN, table_file, table_nodes, table_shapes
from beztraj.solvers.exact.search import GRID_SHAPE
from beztraj.solvers.solution import STATIONARY_SHAPE, ShapeSolution, regimes_from_terms
from beztraj.timing import JointMoves, duration_from_terms, limit_terms, time_scales

__all__ = ["CompiledSolution", "solve_compiled"]

#: The numpy solver's entry the fallback calls: coefficients (3, M) -> shapes (M, 2)
#: and certified peaks (3, M) (:func:`beztraj.solvers.exact.minimize_shapes`).
Minimizer = Callable[[FloatArray], tuple[FloatArray, FloatArray]]

#: Joints per thread below which extra threads cost more than they save (a thread
#: start is ~50 us, a mixed joint ~10 us).
_MIN_JOINTS_PER_THREAD = 2048


@dataclass(frozen=True, eq=False, slots=True)
class CompiledSolution(ShapeSolution):
    """A :class:`~beztraj.solvers.base.ShapeSolution` with the fallback count.

    Attributes
    ----------
    fallbacks : int
        Joints the compiled search could not certify, solved by the numpy solver.
    """

    fallbacks: int = 0


@functools.cache
def _solver() -> _ckernel.ExactSolver:
    """The C solver's read-only data, built once (about 10 ms: the grid's peaks)."""
    data = table_file()
    single = np.ascontiguousarray(data["single_shapes"], dtype=np.float64)
    single_peaks = np.ascontiguousarray(kernel.normalized_peaks(single[:, 0], single[:, 1]).T)
    exponents = np.array([1.0, 0.5, 1.0 / 3.0])
    powers = np.ascontiguousarray(single_peaks**exponents)  # [r, i] = S_i(r)^(1/i)
    stationary = np.array(STATIONARY_SHAPE, dtype=np.float64)
    stationary_peaks = np.ascontiguousarray(kernel.normalized_peaks(*stationary))
    table_x, table_z = table_nodes()
    shapes = np.ascontiguousarray(table_shapes(), dtype=np.float64)
    nt, n_p = GRID_SHAPE
    mt = np.linspace(*bezier_profile.M_T_BOUNDS, nt)
    mp = np.linspace(*bezier_profile.M_P_BOUNDS, n_p)
    grid = np.ascontiguousarray(
        np.stack(np.meshgrid(mt, mp, indexing="ij"), axis=-1).reshape(-1, 2)
    )
    grid_peaks = kernel.normalized_peaks(grid[:, 0], grid[:, 1])
    grid_terms = np.ascontiguousarray(
        np.stack([grid_peaks[0], np.sqrt(grid_peaks[1]), kernel.cbrt(grid_peaks[2])], axis=1)
    )
    return _ckernel.ExactSolver(
        single,
        single_peaks,
        powers,
        stationary,
        stationary_peaks,
        np.ascontiguousarray(table_x),
        np.ascontiguousarray(table_z),
        shapes,
        TABLE_Z_MIN,
        grid,
        grid_terms,
        nt,
        n_p,
    )


def solve_compiled(limits: JointMoves, fallback: Minimizer, threads: int = 1) -> CompiledSolution:
    """Globally optimal shape of every joint (deterministic), with certified peaks.

    Parameters
    ----------
    limits : JointMoves
        ``|D|`` and limits, shape (n,).
    fallback : callable
        The numpy minimizer for joints the compiled search cannot certify
        (:func:`beztraj.solvers.exact.minimize_shapes`; passed in, as the package
        that holds it imports this module).
    threads : int, optional
        Threads the C loop runs on (the GIL is released); the result does not
        depend on it.

    Returns
    -------
    CompiledSolution
        ``durations`` (s) from eq 14 (:func:`beztraj.kernel.duration_from_peaks`) at
        the certified peaks of the returned shapes; ``fallbacks`` counts the joints
        the numpy solver solved.

    Examples
    --------
    >>> from beztraj.solvers.exact import minimize_shapes
    >>> one = np.ones(1)
    >>> sol = solve_compiled(JointMoves(one, one, 2 * one, 5 * one), minimize_shapes)
    >>> round(float(sol.durations[0]), 5), sol.fallbacks
    (2.06948, 0)
    """
    d, v, a, j = (
        np.ascontiguousarray(x, dtype=np.float64)
        for x in (limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk)
    )
    n = d.size
    out = np.empty((7, n))  # rows: m_t, m_p, T, S_1, S_2, S_3, regime (-1: not certified)
    solver = _solver()

    def solve_range(lo: int, hi: int) -> int:
        return solver.solve(d, v, a, j, out, lo, hi)

    chunks = max(1, min(threads, n // _MIN_JOINTS_PER_THREAD))
    if chunks == 1:
        failed = solve_range(0, n)
    else:
        # Imported here: only a large batch with threads needs the pool (its import
        # costs a few ms of every `import beztraj` otherwise).
        from concurrent.futures import ThreadPoolExecutor

        bounds = np.linspace(0, n, chunks + 1).astype(int).tolist()
        with ThreadPoolExecutor(chunks) as pool:
            failed = sum(pool.map(solve_range, bounds[:-1], bounds[1:]))
    if failed:
        _fall_back(limits, out, np.flatnonzero(out[6] < 0.0), fallback)
    out.setflags(write=False)  # the rows below are read-only views of it
    regimes = out[6].astype(np.int8)
    regimes.setflags(write=False)
    return CompiledSolution(
        m_t=out[0],
        m_p=out[1],
        durations=out[2],
        normalized_peaks=out[3:6],
        evaluations=0,
        regimes=regimes,
        fallbacks=int(failed),
    )


def _fall_back(
    limits: JointMoves, out: FloatArray, index: NDArray[np.intp], minimize: Minimizer
) -> None:
    """Solve the joints ``index`` with the numpy minimizer into ``out`` (7, n)."""
    d, v, a, j = (
        x[index]
        for x in (limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk)
    )
    shapes, peaks = minimize(time_scales(d, v, a, j))
    terms = limit_terms(peaks, d, v, a, j)
    out[0, index] = shapes[:, 0]
    out[1, index] = shapes[:, 1]
    out[2, index] = duration_from_terms(terms)
    out[3:6, index] = peaks
    out[6, index] = regimes_from_terms(terms)
