r"""Exact, deterministic shape solver: the global minimum of eq 14 over the box.

For one joint the paper minimizes (eq 14)

.. math:: T(m_t, m_p) = \\max\\left(c_1 S_1,\\ c_2 \\sqrt{S_2},\\ c_3 \\sqrt[3]{S_3}\right),
          \\qquad c_1 = \frac{|D|}{v},\\ c_2 = \\sqrt{\frac{|D|}{a}},\
          c_3 = \\sqrt[3]{\frac{|D|}{j}},

over ``m_t in [0, 0.75]``, ``m_p in [0, 1.5]``. Dividing by :math:`c_1` gives
:math:`T v / |D| = \\max(S_1, \\sqrt{\\lambda_a S_2}, \\sqrt[3]{\\lambda_j S_3})` with
:math:`\\lambda_a = v^2 / (|D| a)`, :math:`\\lambda_j = v^3 / (D^2 j)`: the optimum
depends on these two ratios only. Here the coefficients are divided by their
largest one instead, so that no ratio overflows for extreme inputs.

Each peak :math:`S_r` is the largest of the local maxima of :math:`|s^{(r)}|` in
time, each a smooth function of the shape; :math:`T` is therefore the maximum of a
few smooth pieces, and its minimum is a single-piece minimizer, a point where two
pieces are equal (a valley), or a point where three are (a vertex). The solver:

1. **Certificate of a single active limit.** The global minimizers of ``S_1``,
   ``S_2`` and ``S_3`` alone are solved once (cached). If, at the minimizer of term
   ``r``, the other two terms are not larger, that shape is the global optimum:
   :math:`T \\ge c_r S_r^{1/r} \\ge` its value everywhere. No search is needed.
2. **Otherwise, a direct global solve.** Start from the best local minima of a
   coarse shape grid (the grid's peaks do not depend on the limits, so they are
   computed once) and from the best single-term minimizer, then run a trust-region
   sequential linear programme on the pieces: each piece is linearized (its
   gradient by the envelope theorem, a central difference in the shape at the
   piece's fixed time), the 2-D minimax LP is solved exactly by enumerating its
   vertices, and a step is kept only if the *certified* duration decreases. The
   LP resolves kinks to first order, but along a curved valley (two pieces equal)
   or in a smooth minimum it zig-zags; so each iteration also tries a Newton step
   on the KKT conditions of the one or two pieces that bind at the LP's step, with
   the pieces' Hessians from a six-point stencil (the moving maximum in time
   included). The better of the two certified trials is kept: a valley converges
   in 2-3 iterations instead of about 18.
3. **Table starts (the fast path of 2).** The optimal shapes of the direct solve
   are shipped on a 100 x 100 table over two coordinates of the coefficient ratios
   (:func:`table_coordinates`; ``data/exact_table.npz``, rebuilt by
   ``benchmarks/build_exact_table.py``). A mixed-regime problem inside the table
   starts the same SLP from the interpolated shapes of its cell's corners, one
   start per basin they hold, with a trust radius of the interpolation's expected
   error; outside the table the direct solve of 2 runs (no extrapolation). The
   tests check the two paths agree to 1e-9 in duration, also in cells crossed by a
   basin switch.

The returned peaks are :func:`beztraj.bezier_profile.normalized_peaks` at the returned
shape, so the limits hold with certified suprema. Everything is deterministic.

At run time :func:`solve_exact` runs all of this compiled (:mod:`.compiled`, C99 in
``csrc/bz_solver.c``), joint by joint; the numpy functions of this package are the
reference the tests compare it against (:func:`solve_exact_reference`) and the
fallback for a joint the compiled search cannot certify (counted).

The package is split by stage: :mod:`.certificate` (step 1), :mod:`.search` with
:mod:`.steps` and :mod:`.pieces` (step 2), :mod:`.table` with its loader
:mod:`.data` (step 3). Names inside the package are public to each other.
"""

from __future__ import annotations

import numpy as np

from beztraj._types import FloatArray
from beztraj.solvers.exact.certificate import SMALL_DOF, certified_small, certify, stationary_peaks
from beztraj.solvers.exact.compiled import CompiledSolution, solve_compiled
from beztraj.solvers.exact.data import TABLE_Z_MIN, single_term_minimizers, table_nodes
from beztraj.solvers.exact.pieces import shape_costs
from beztraj.solvers.exact.search import minimize_direct
from beztraj.solvers.exact.table import (
    minimize_from_table,
    table_coordinates,
    table_node_coefficients,
)
from beztraj.solvers.solution import STATIONARY_SHAPE, ShapeSolution, regimes_from_terms
from beztraj.timing import JointMoves, duration_from_terms, limit_terms, time_scales

__all__ = [
    "joint_coefficients",
    "minimize_shapes",
    "shape_costs",
    "single_term_minimizers",
    "solve_exact",
    "solve_exact_reference",
    "table_coordinates",
    "table_node_coefficients",
    "table_nodes",
]


#: Problems solved per chunk: bounds the memory of the vertex enumeration.
CHUNK = 512


def minimize_shapes(coeffs: FloatArray, table: bool = True) -> tuple[FloatArray, FloatArray]:
    r"""Global minimizers of :math:`\max(c_1 S_1, c_2 S_2^{1/2}, c_3 S_3^{1/3})`.

    Parameters
    ----------
    coeffs : ndarray, shape (3, M)
        Non-negative coefficients of each problem, at least one ``> 0`` per column;
        only their ratios matter.
    table : bool, optional
        Start the local search of a mixed-regime problem from the shipped table of
        optimal shapes (:func:`table_coordinates`) when the problem lies inside it;
        ``False`` runs the multi-start direct solve for every mixed problem (this
        is how the table itself is built).

    Returns
    -------
    shapes : ndarray, shape (M, 2)
        Optimal ``(m_t, m_p)``.
    peaks : ndarray, shape (3, M)
        Certified ``S_1, S_2, S_3`` at the returned shapes.

    Examples
    --------
    >>> shapes, peaks = minimize_shapes(np.array([[1.0], [0.0], [0.0]]))
    >>> bool(np.allclose(shapes, single_term_minimizers()[0][:1]))
    True
    """
    coeffs = coeffs / coeffs.max(axis=0)
    single, single_peaks = single_term_minimizers()
    ok, first = certify(coeffs)
    shapes = single[first]
    peaks = single_peaks[:, first]
    rest = np.flatnonzero(~ok)
    if table and rest.size:
        x, z = table_coordinates(coeffs[:, rest])
        inside = (z >= TABLE_Z_MIN) & (z <= 0.0)  # z > 0 is the jerk certificate
        hit = rest[inside]
        for lo in range(0, hit.size, CHUNK):
            sl = slice(lo, lo + CHUNK)
            idx = hit[sl]
            shapes[idx], peaks[:, idx] = minimize_from_table(
                coeffs[:, idx], x[inside][sl], z[inside][sl]
            )
        rest = rest[~inside]  # outside the table: never extrapolated
    for lo in range(0, rest.size, CHUNK):
        idx = rest[lo : lo + CHUNK]
        shapes[idx], peaks[:, idx] = minimize_direct(coeffs[:, idx], starts=single)
    return shapes, peaks


def joint_coefficients(limits: JointMoves) -> FloatArray:
    """Time scales of eq 14 (:func:`beztraj.timing.time_scales`) of each joint, (3, n), s."""
    return time_scales(
        limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk
    )


def solve_exact(limits: JointMoves, threads: int = 1) -> CompiledSolution:
    """Globally optimal shape of every joint (deterministic), with certified peaks.

    The compiled solver (:mod:`.compiled`, the algorithm of this package in C); a
    joint it cannot certify is solved by :func:`minimize_shapes` and counted in
    ``fallbacks``. The numpy solver, :func:`solve_exact_reference`, is the
    reference the tests compare it against.

    Parameters
    ----------
    limits : JointMoves
        ``|D|`` and limits, shape (n,).
    threads : int, optional
        Threads the compiled loop runs on (the GIL is released); the result does
        not depend on it.

    Returns
    -------
    CompiledSolution
        A :class:`~beztraj.solvers.solution.ShapeSolution`: ``durations`` (s) from
        eq 14 at the certified peaks of the returned shapes, and ``fallbacks``.

    Examples
    --------
    >>> one = np.ones(1)
    >>> sol = solve_exact(JointMoves(one, one, 2 * one, 5 * one))
    >>> round(float(sol.durations[0]), 5), sol.fallbacks
    (2.06948, 0)
    """
    return solve_compiled(limits, minimize_shapes, threads)


def solve_exact_reference(limits: JointMoves) -> ShapeSolution:
    """:func:`solve_exact` in numpy: the reference the compiled solver is tested against.

    Parameters
    ----------
    limits : JointMoves
        ``|D|`` and limits, shape (n,).

    Returns
    -------
    ShapeSolution
        ``durations`` (s) from eq 14 at the certified peaks of the returned shapes.

    Examples
    --------
    >>> one = np.ones(1)
    >>> sol = solve_exact_reference(JointMoves(one, one, 2 * one, 5 * one))
    >>> round(float(sol.durations[0]), 5)
    2.06948
    """
    if 0 < limits.distance.size <= SMALL_DOF:
        small = certified_small(limits)
        if small is not None:
            return small
    moving = limits.distance > 0.0
    if moving.all():  # the common case, without the index bookkeeping
        shapes, peaks = minimize_shapes(joint_coefficients(limits))
        m_t, m_p = shapes[:, 0].copy(), shapes[:, 1].copy()
    else:
        n = moving.size
        m_t = np.full(n, STATIONARY_SHAPE[0])
        m_p = np.full(n, STATIONARY_SHAPE[1])
        peaks = np.empty((3, n))
        peaks[:, ~moving] = stationary_peaks()[:, None]
        if moving.any():
            coeffs = joint_coefficients(limits)[:, moving]
            shapes, peaks[:, moving] = minimize_shapes(coeffs)
            m_t[moving], m_p[moving] = shapes[:, 0], shapes[:, 1]
    terms = limit_terms(
        peaks, limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk
    )
    durations = duration_from_terms(terms)
    return ShapeSolution(
        m_t=m_t,
        m_p=m_p,
        durations=np.where(moving, durations, 0.0),
        normalized_peaks=peaks,
        evaluations=0,
        regimes=regimes_from_terms(terms),
    )
