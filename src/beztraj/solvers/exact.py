r"""Exact, deterministic shape solver: the global minimum of eq 14 over the box.

For one joint the paper minimizes (eq 14)

.. math:: T(m_t, m_p) = \max\left(c_1 S_1,\ c_2 \sqrt{S_2},\ c_3 \sqrt[3]{S_3}\right),
          \qquad c_1 = \frac{|D|}{v},\ c_2 = \sqrt{\frac{|D|}{a}},\
          c_3 = \sqrt[3]{\frac{|D|}{j}},

over ``m_t in [0, 0.75]``, ``m_p in [0, 1.5]``. Dividing by :math:`c_1` gives
:math:`T v / |D| = \max(S_1, \sqrt{\lambda_a S_2}, \sqrt[3]{\lambda_j S_3})` with
:math:`\lambda_a = v^2 / (|D| a)`, :math:`\lambda_j = v^3 / (D^2 j)`: the optimum
depends on these two ratios only. Here the coefficients are divided by their
largest one instead, so that no ratio overflows for extreme inputs.

Each peak :math:`S_r` is the largest of the local maxima of :math:`|s^{(r)}|` in
time, each a smooth function of the shape; :math:`T` is therefore the maximum of a
few smooth pieces, and its minimum is a single-piece minimizer, a point where two
pieces are equal (a valley), or a point where three are (a vertex). The solver:

1. **Certificate of a single active limit.** The global minimizers of ``S_1``,
   ``S_2`` and ``S_3`` alone are solved once (cached). If, at the minimizer of term
   ``r``, the other two terms are not larger, that shape is the global optimum:
   :math:`T \ge c_r S_r^{1/r} \ge` its value everywhere. No search is needed.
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

The returned peaks are :func:`beztraj.profile.normalized_peaks` at the returned
shape, so the limits hold with certified suprema. Everything is deterministic.
"""

from __future__ import annotations

import functools
import math
from importlib import resources

import numpy as np
from numpy.typing import NDArray

from beztraj import profile
from beztraj.solvers.base import STATIONARY_SHAPE, JointLimits, ShapeSolution

__all__ = [
    "solve_exact",
    "shape_costs",
    "minimize_shapes",
    "table_coordinates",
    "table_node_coefficients",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_LOWER = np.array([profile.M_T_BOUNDS[0], profile.M_P_BOUNDS[0]])
_UPPER = np.array([profile.M_T_BOUNDS[1], profile.M_P_BOUNDS[1]])
_EXPONENTS = np.array([1.0, 0.5, 1.0 / 3.0])

#: Coarse shape grid (spacing 0.025 in both parameters): only the starting point of
#: the local search comes from it; the tests check the global optimum against a
#: grid 10x finer.
_GRID_SHAPE = (31, 61)
#: Trust radius at the start (a little over one grid cell) and the radius at which
#: the search stops: a valley's curvature error is then far below 1e-12 relative.
_RADIUS_START = 0.04
_RADIUS_STOP = 1e-9
#: SLP iterations; every problem of a batch runs the same count (converged ones
#: are masked), so results do not depend on the batch they are in.
_MAX_ITERATIONS = 200
#: Step of the central difference of a piece in the shape parameters; the
#: gradient error is ~ h^2 * (third derivative) + eps / h ~ 1e-10 relative.
_FD_STEP = 1e-6
#: Steps of the second-order stencil of a piece (:func:`_piece_hessians`): ``m_t``
#: by a central second difference (error ~ a^2 f^(4) / 12 + eps |f| / a^2 ~ 1e-8
#: relative); at a fixed time every piece is linear in ``m_p`` (the path's control
#: points are, eq 13), so its ``m_p`` differences are exact for any step.
_HESS_STEP_T = 1e-4
_HESS_STEP_P = 1e-2
#: Highest derivative order that is a piece (jerk); its stencil needs two more.
_MAX_PIECE_ORDER = 3
#: A piece binds at the LP's step when its linear model is this close (relative)
#: to the model's maximum there; one or two binding pieces get a Newton step.
_BINDING_RTOL = 1e-9
#: Local minima of the coarse grid used as starting points of the local search.
_BASIN_STARTS = 3
#: Problems solved per chunk: bounds the memory of the vertex enumeration.
_CHUNK = 512
#: Nodes of the shipped table of optimal shapes (see :func:`table_coordinates`):
#: ``x`` uniform in [0, 1], ``z = _TABLE_Z_MIN * u**2`` with ``u`` uniform in
#: [0, 1], so the nodes are densest at the jerk certificate (z = 0), where the
#: narrow acceleration+jerk band lies (|z| < 0.07).
_TABLE_SHAPE = (100, 100)
#: Lowest ``z`` of the table; below it (velocity+acceleration problems with a
#: negligible jerk limit) the direct solve runs.
_TABLE_Z_MIN = -1.5
_TABLE_FILE = "exact_table.npz"
#: Corners of a table cell closer than this in shape (``m_t``, ``m_p``) belong to
#: one basin and give one start; farther ones (a basin switch in the cell) each
#: give their own start. Within one basin neighbouring nodes differ by < 0.03
#: (the table's largest in-basin step); a basin switch jumps by > 0.05.
_SAME_BASIN = 0.05
#: Smallest trust radius at a table start (its estimated error, see
#: :func:`_minimize_from_table`); a radius too small only costs a few doublings.
_TABLE_RADIUS_MIN = 1e-4
#: Joints up to which :func:`solve_exact` first tries :func:`_certified_small`.
_SMALL_DOF = 32
#: :func:`_certified_small` takes a certificate decision only when it is clear by
#: this much (relative); closer calls go to the array path, whose products differ
#: from the float path's by a few ulp (it divides the coefficients by their largest).
_TIE_RTOL = 1e-12


def shape_costs(peaks: FloatArray, coeffs: FloatArray) -> FloatArray:
    r"""The three terms of eq 14, :math:`(c_1 S_1, c_2 S_2^{1/2}, c_3 S_3^{1/3})`.

    Parameters
    ----------
    peaks : ndarray, shape (3, ...)
        ``S_1, S_2, S_3`` (dimensionless).
    coeffs : ndarray, shape (3, ...)
        ``c_1, c_2, c_3 >= 0`` (s, when they are :math:`|D|/v`,
        :math:`\sqrt{|D|/a}`, :math:`\sqrt[3]{|D|/j}`).

    Returns
    -------
    ndarray, shape (3, ...)
        The terms, in the unit of ``coeffs``; their maximum is the duration.

    Examples
    --------
    >>> shape_costs(np.array([2.0, 9.0, 27.0]), np.array([1.0, 1.0, 1.0])).tolist()
    [2.0, 3.0, 3.0]
    """
    out: FloatArray = np.stack(
        [coeffs[0] * peaks[0], coeffs[1] * np.sqrt(peaks[1]), coeffs[2] * np.cbrt(peaks[2])]
    )
    return out


@functools.cache
def _shape_grid() -> tuple[FloatArray, FloatArray]:
    """The coarse grid of shapes, shape (G, 2), and its certified peaks, shape (3, G)."""
    mt = np.linspace(*profile.M_T_BOUNDS, _GRID_SHAPE[0])
    mp = np.linspace(*profile.M_P_BOUNDS, _GRID_SHAPE[1])
    grid = np.stack(np.meshgrid(mt, mp, indexing="ij"), axis=-1).reshape(-1, 2)
    peaks = profile.normalized_peaks(grid[:, 0], grid[:, 1])
    grid.setflags(write=False)
    peaks.setflags(write=False)
    return grid, peaks


def solve_single_term_minimizers() -> FloatArray:
    """Solve the global minimizers of ``S_1``, ``S_2``, ``S_3`` alone (multi-start).

    Returns
    -------
    ndarray, shape (3, 2)
        Row ``r``: the ``(m_t, m_p)`` minimizing ``S_{r+1}`` over the box. The
        build script ships them with the table; a test re-solves and compares.
    """
    shapes, _ = _minimize_direct(np.eye(3), starts=None)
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
    >>> shapes, peaks = single_term_minimizers()
    >>> bool(np.all(np.diag(peaks) <= _shape_grid()[1].min(axis=1)))
    True
    """
    shapes = np.array(_table_file()["single_shapes"], dtype=np.float64)
    if shapes.shape != (3, 2):
        raise RuntimeError(f"{_TABLE_FILE}: stale; run benchmarks/build_exact_table.py")
    peaks = profile.normalized_peaks(shapes[:, 0], shapes[:, 1])
    shapes.setflags(write=False)
    peaks.setflags(write=False)
    return shapes, peaks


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
    # terms[r, i]: term i at the minimizer of term r, shape (3, 3, M).
    terms = _single_term_powers()[:, :, None] * coeffs[None, :, :]
    own = terms[[0, 1, 2], [0, 1, 2]]  # (3, M): each term at its own minimizer
    # Certificate r: term r is active (positive) and no other term exceeds it there.
    ok = (terms <= own[:, None, :]).all(axis=1) & (coeffs > 0.0)
    first = np.argmax(ok, axis=0)  # the first certificate that holds
    shapes = single[first]
    peaks = single_peaks[:, first]
    rest = np.flatnonzero(~ok.any(axis=0))
    if table and rest.size:
        x, z = table_coordinates(coeffs[:, rest])
        inside = (z >= _TABLE_Z_MIN) & (z <= 0.0)  # z > 0 is the jerk certificate
        hit = rest[inside]
        for lo in range(0, hit.size, _CHUNK):
            sl = slice(lo, lo + _CHUNK)
            idx = hit[sl]
            shapes[idx], peaks[:, idx] = _minimize_from_table(
                coeffs[:, idx], x[inside][sl], z[inside][sl]
            )
        rest = rest[~inside]  # outside the table: never extrapolated
    for lo in range(0, rest.size, _CHUNK):
        idx = rest[lo : lo + _CHUNK]
        shapes[idx], peaks[:, idx] = _minimize_direct(coeffs[:, idx], starts=single)
    return shapes, peaks


def table_coordinates(coeffs: FloatArray) -> tuple[FloatArray, FloatArray]:
    r"""Coordinates ``(x, z)`` of problems in the table of optimal shapes.

    The optimum depends on the ratios of the coefficients only. The table uses

    .. math:: x = \frac{c_2}{c_1 + c_2},
              \qquad z = \log_{10} \frac{c_3}{H}, \quad
              H = \max(c_1 P_{31}, c_2 P_{32}) / P_{33},

    where :math:`P_{3i}` is term ``i`` (unit coefficient) at the minimizer of
    ``S_3``: ``z >= 0`` is exactly the jerk certificate, and the mixed regimes
    lie in ``z < 0``. ``x in [0, 1]`` covers every ratio of ``c_1`` to ``c_2``
    (:math:`x = 1/(1 + \lambda_a^{-1/2})`), so the arms of the mixed region,
    which reach ``c_1 -> 0`` or ``c_2 -> 0``, stay inside the table; only ``z``
    is cut, at ``_TABLE_Z_MIN``.

    Parameters
    ----------
    coeffs : ndarray, shape (3, M)
        Non-negative, ``c_1 + c_2 > 0`` (dimensionless or s: only ratios matter).

    Returns
    -------
    x, z : ndarray, shape (M,)
        Dimensionless; ``z = -inf`` when ``c_3 = 0``.

    Examples
    --------
    >>> x, z = table_coordinates(table_node_coefficients(np.array([0.25]), np.array([-0.5])))
    >>> [round(float(x[0]), 12), round(float(z[0]), 12)]
    [0.25, -0.5]
    """
    powers = _single_term_powers()[2]
    h = np.maximum(coeffs[0] * powers[0], coeffs[1] * powers[1]) / powers[2]
    with np.errstate(divide="ignore"):
        z = np.log10(coeffs[2] / h)
    x: FloatArray = coeffs[1] / (coeffs[0] + coeffs[1])
    return x, z


def table_node_coefficients(x: FloatArray, z: FloatArray) -> FloatArray:
    """Coefficients with the table coordinates ``(x, z)`` (inverse of the map).

    Parameters
    ----------
    x, z : ndarray, shape (M,)
        ``x in [0, 1]``, ``z`` finite.

    Returns
    -------
    ndarray, shape (3, M)
        ``c_1 = 1 - x``, ``c_2 = x``, ``c_3`` from ``z`` (dimensionless).
    """
    powers = _single_term_powers()[2]
    c1, c2 = 1.0 - x, x
    c3 = np.maximum(c1 * powers[0], c2 * powers[1]) / powers[2] * 10.0**z
    return np.stack([c1, c2, c3])


def table_nodes() -> tuple[FloatArray, FloatArray]:
    """The node coordinates of the table: ``x`` shape (nx,), ``z`` shape (nz,)."""
    x = np.linspace(0.0, 1.0, _TABLE_SHAPE[0])
    z = _TABLE_Z_MIN * np.linspace(1.0, 0.0, _TABLE_SHAPE[1]) ** 2  # increasing
    return x, z


@functools.cache
def _table_file() -> dict[str, FloatArray]:
    """Every array of the shipped table file, read once."""
    with resources.files("beztraj").joinpath("data").joinpath(_TABLE_FILE).open("rb") as f:
        with np.load(f) as data:
            return {key: np.array(data[key]) for key in data.files}


@functools.cache
def _table() -> FloatArray:
    """The shipped optimal shapes at :func:`table_nodes`, shape (nx, nz, 2)."""
    data = _table_file()
    shapes: FloatArray = np.array(data["shapes"], dtype=np.float64)
    x, z = data["x"], data["z"]
    nx, nz = table_nodes()
    if shapes.shape != (nx.size, nz.size, 2) or not (
        np.array_equal(x, nx) and np.array_equal(z, nz)
    ):
        raise RuntimeError(f"{_TABLE_FILE}: stale; run benchmarks/build_exact_table.py")
    shapes.setflags(write=False)
    return shapes


def _minimize_from_table(
    coeffs: FloatArray, x: FloatArray, z: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """SLP from the optimal shapes at the corners of each problem's table cell.

    Corners within ``_SAME_BASIN`` of an earlier corner join its group; each group
    starts once, from the bilinear interpolation of its corners. A cell crossed by a
    basin switch thus starts in every basin its corners hold. The best certified
    result wins (the first on ties). The trust radius of a start is its expected
    error: the cell's twist ``|S00 - S10 - S01 + S11|`` when one basin holds all
    four corners, otherwise the group's spread.
    """
    shapes = _table()
    nx, nz = table_nodes()
    i = np.clip(np.searchsorted(nx, x, side="right") - 1, 0, nx.size - 2)
    k = np.clip(np.searchsorted(nz, z, side="right") - 1, 0, nz.size - 2)
    fx = (x - nx[i]) / (nx[i + 1] - nx[i])
    fz = (z - nz[k]) / (nz[k + 1] - nz[k])
    corners = np.stack(
        [shapes[i, k], shapes[i + 1, k], shapes[i, k + 1], shapes[i + 1, k + 1]], axis=1
    )  # (M, 4, 2)
    weight = np.stack([(1 - fx) * (1 - fz), fx * (1 - fz), (1 - fx) * fz, fx * fz], axis=1)
    # group[:, q]: the first corner within _SAME_BASIN of corner q.
    dist = np.linalg.norm(corners[:, :, None] - corners[:, None, :], axis=-1)  # (M, 4, 4)
    group = np.argmax(dist < _SAME_BASIN, axis=2)
    x0, r0, owner = [], [], []
    for q in range(4):
        lead = np.flatnonzero(group[:, q] == q)  # problems where corner q leads a group
        member = group[lead] == q  # (L, 4)
        w = weight[lead] * member + 1e-300 * member  # every member counts, even at w = 0
        start = np.einsum("lq,lqd->ld", w, corners[lead]) / w.sum(axis=1)[:, None]
        c = corners[lead]
        spread = np.where(member, np.linalg.norm(c - start[:, None], axis=-1), 0.0).max(axis=1)
        # One basin at all four corners: the bilinear error is of the order of
        # the cell's twist; otherwise of the group's spread.
        twist = np.linalg.norm(c[:, 0] - c[:, 1] - c[:, 2] + c[:, 3], axis=-1)
        x0.append(start)
        r0.append(
            np.clip(np.where(member.all(axis=1), twist, spread), _TABLE_RADIUS_MIN, _RADIUS_START)
        )
        owner.append(lead)
    who = np.concatenate(owner)
    order = np.argsort(who, kind="stable")  # by problem, each one's groups in corner order
    who = who[order]
    xs, peaks = _slp(np.concatenate(x0)[order], coeffs[:, who], np.concatenate(r0)[order])
    total = shape_costs(peaks, coeffs[:, who]).max(axis=0)
    # First minimum of each problem's segment: the stable lexsort puts the lowest
    # cost first and, among equal costs, the earliest corner group.
    first = np.lexsort((total, who))
    pick = first[np.r_[0, np.flatnonzero(np.diff(who[first])) + 1]]
    return xs[pick], peaks[:, pick]


@functools.cache
def _single_term_powers() -> FloatArray:
    """``S_i ** (1/i)`` at the minimizer of term ``r``, as ``out[r, i]``, shape (3, 3)."""
    _, single_peaks = single_term_minimizers()
    out: FloatArray = (single_peaks ** _EXPONENTS[:, None]).T.copy()
    out.setflags(write=False)
    return out


def _minimize_direct(
    coeffs: FloatArray, starts: FloatArray | None
) -> tuple[FloatArray, FloatArray]:
    """Grid start plus SLP; with ``starts`` also from the best of those shapes."""
    grid, grid_peaks = _shape_grid()
    m = coeffs.shape[1]
    cost = shape_costs(grid_peaks[:, None, :], coeffs[:, :, None]).max(axis=0)  # (M, G)
    # Every basin deep enough to hold a grid local minimum gets a start: the best
    # _BASIN_STARTS of them (two basins can swap order between grid and optimum).
    box = cost.reshape((m,) + _GRID_SHAPE)
    padded = np.pad(box, ((0, 0), (1, 1), (1, 1)), constant_values=np.inf)
    minimum = np.ones(box.shape, dtype=bool)
    for di in (0, 1, 2):
        for dj in (0, 1, 2):
            if (di, dj) != (1, 1):
                minimum &= box <= padded[:, di : di + box.shape[1], dj : dj + box.shape[2]]
    ranked = np.argsort(np.where(minimum, box, np.inf).reshape(m, -1), axis=1, kind="stable")
    best = ranked[:, :_BASIN_STARTS]
    # Fewer local minima than starts: repeat the best one (same result, harmless).
    best = np.where(minimum.reshape(m, -1)[np.arange(m)[:, None], best], best, best[:, :1])
    x0 = [grid[best[:, k]] for k in range(_BASIN_STARTS)]
    if starts is not None:
        _, start_peaks = single_term_minimizers()
        own = shape_costs(start_peaks[:, None, :], coeffs[:, :, None]).max(axis=0)  # (M, 3)
        x0.append(starts[np.argmin(own, axis=1)])
    n_starts = len(x0)
    x, peaks = _slp(np.concatenate(x0), np.tile(coeffs, n_starts))
    total = shape_costs(peaks, np.tile(coeffs, n_starts)).max(axis=0).reshape(n_starts, m)
    # The first start wins ties: a deterministic choice.
    pick = np.argmin(total, axis=0) * m + np.arange(m)
    return x[pick], peaks[:, pick]


def _pieces(
    x: FloatArray, coeffs: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Certified cost and its smooth pieces, to second order, at shapes ``x`` (K, 2).

    Returns
    -------
    cost : ndarray, shape (K,)
        Certified duration (max of the three terms).
    peaks : ndarray, shape (3, K)
        Certified ``S_1, S_2, S_3``.
    value : ndarray, shape (K, P)
        Value of each piece (a term evaluated at one local maximum), ``-inf``
        padding.
    grad : ndarray, shape (K, P, 2)
        Its gradient in ``(m_t, m_p)``.
    hess : ndarray, shape (K, P, 2, 2)
        Its Hessian (:func:`_piece_hessians`, through the term's power).
    """
    k = x.shape[0]
    lm = profile.peaks_and_maxima(x[:, 0], x[:, 1])
    cost = shape_costs(lm.peaks, coeffs).max(axis=0)
    s, o, t = lm.shape_index, lm.order, lm.t_r
    # Envelope theorem: d|s^(r)(t*)|/dx = sign * ds^(r)/dx at the fixed t*.
    h = _FD_STEP
    mt = np.concatenate([x[s, 0] + h, x[s, 0] - h, x[s, 0], x[s, 0]])
    mp = np.concatenate([x[s, 1], x[s, 1], x[s, 1] + h, x[s, 1] - h])
    d = profile.shape_derivatives(mt, mp, np.tile(t, 4), max_order=3)
    at = d[np.tile(o, 4), np.arange(mt.size)].reshape(4, -1)
    sign = np.sign(at[0] + at[1])
    dval = np.stack([at[0] - at[1], at[2] - at[3]], axis=-1) * (sign / (2.0 * h))[:, None]
    hval = _piece_hessians(x[s, 0], x[s, 1], t, o, sign)
    # Through the term's power: d(c S^e) = c e S^(e - 1) dS, and
    # d2(c S^e) = c e S^(e - 1) d2S + c e (e - 1) S^(e - 2) dS dS^T.
    e = _EXPONENTS[o - 1]
    c = coeffs[o - 1, s]
    val = c * lm.value**e
    positive = lm.value > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(positive, c * e * lm.value ** (e - 1.0), 0.0)
        scale2 = np.where(positive, c * e * (e - 1.0) * lm.value ** (e - 2.0), 0.0)
    outer = dval[:, :, None] * dval[:, None, :]
    hval = hval * scale[:, None, None] + outer * scale2[:, None, None]
    # Pad into (K, P): stable sort by shape keeps each shape's pieces together.
    order = np.argsort(s, kind="stable")
    counts = np.bincount(s, minlength=k)
    p = max(int(counts.max()) if counts.size else 0, 1)
    slot = np.arange(s.size) - np.repeat(np.cumsum(counts) - counts, counts)
    value = np.full((k, p), -np.inf)
    grad = np.zeros((k, p, 2))
    hess = np.zeros((k, p, 2, 2))
    value[s[order], slot] = val[order]
    grad[s[order], slot] = dval[order] * scale[order, None]
    hess[s[order], slot] = hval[order]
    return cost, lm.peaks, value, grad, hess


def _piece_hessians(
    m_t: FloatArray, m_p: FloatArray, t: FloatArray, order: IntArray, sign: FloatArray
) -> FloatArray:
    r"""Hessians in ``(m_t, m_p)`` of pieces :math:`\phi(x) = \max_t \sigma s^{(r)}(t; x)`.

    The pieces are the local maxima behind the peaks :math:`S_r` of eq 14. With
    :math:`f = \sigma s^{(r)}` (eq 11) at its local maximum :math:`t^*(x)` in time,
    :math:`\nabla^2 \phi = f_{xx} - f_{xt} f_{tx} / f_{tt}`: the maximum moves with
    the shape (implicit differentiation of :math:`f_t(t^*(x), x) = 0`). All of it is
    read from one kernel call on a six-point stencil around each piece.

    Parameters
    ----------
    m_t, m_p, t, sign : ndarray, shape (M,)
        Shape, time of the local maximum and sign of :math:`s^{(r)}` there.
    order : ndarray of int, shape (M,)
        ``r`` in ``{1, 2, 3}``.

    Returns
    -------
    ndarray, shape (M, 2, 2)
        Dimensionless, like the peaks.
    """
    a, b = _HESS_STEP_T, _HESS_STEP_P
    m = order.size
    mt = np.concatenate([m_t, m_t + a, m_t - a, m_t, m_t + a, m_t - a])
    mp = np.concatenate([m_p, m_p, m_p, m_p + b, m_p + b, m_p + b])
    d = profile.shape_derivatives(mt, mp, np.tile(t, 6), max_order=_MAX_PIECE_ORDER + 2)
    cols = np.arange(6 * m)
    sign6 = np.tile(sign, 6)
    f = (sign6 * d[np.tile(order, 6), cols]).reshape(6, m)
    g = (sign6 * d[np.tile(order + 1, 6), cols]).reshape(6, m)  # f_t on the stencil
    f_tt = sign * d[order + 2, np.arange(m)]
    hess = np.zeros((m, 2, 2))
    hess[:, 0, 0] = (f[1] - 2.0 * f[0] + f[2]) / a**2
    hess[:, 0, 1] = hess[:, 1, 0] = ((f[4] - f[1]) - (f[5] - f[2])) / (2.0 * a * b)
    f_tx = np.stack([(g[1] - g[2]) / (2.0 * a), (g[3] - g[0]) / b], axis=-1)
    with np.errstate(divide="ignore"):
        inverse = np.where(f_tt < 0.0, 1.0 / f_tt, 0.0)  # 0: not a strict maximum in t
    out: FloatArray = hess - f_tx[:, :, None] * f_tx[:, None, :] * inverse[:, None, None]
    return out


def _newton_steps(
    value: FloatArray, grad: FloatArray, hess: FloatArray, binding: NDArray[np.bool_]
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Second-order step to the minimum of the max of the binding pieces of eq 14.

    One binding piece: Newton on its gradient. Two (a valley): Newton on the KKT
    conditions of ``min max(f_a, f_b)``, ``lam g_a + (1 - lam) g_b = 0`` and
    ``f_a = f_b``, with the Lagrangian's Hessian at the multiplier that best
    cancels the gradients. Three or more binding pieces are a vertex, which the
    LP step already solves.

    Parameters
    ----------
    value : ndarray, shape (K, P)
    grad : ndarray, shape (K, P, 2)
    hess : ndarray, shape (K, P, 2, 2)
    binding : ndarray of bool, shape (K, P)

    Returns
    -------
    step : ndarray, shape (K, 2)
        The step (0 where there is none).
    ok : ndarray of bool, shape (K,)
        Where a step exists: one or two binding pieces, a positive definite
        Hessian (one piece) or a positive curvature along the valley and
        ``0 <= lam <= 1`` (two), and a finite step no longer than ``_RADIUS_START``.
    """
    k = value.shape[0]
    rows = np.arange(k)
    # The same maximum can be a piece twice (the grid's largest value and its
    # refined bracket): a later binding piece equal to an earlier one is dropped.
    with np.errstate(invalid="ignore"):
        same = (
            np.abs(value[:, :, None] - value[:, None, :]) <= 1e-12 * np.abs(value[:, :, None])
        ) & (
            np.abs(grad[:, :, None] - grad[:, None, :]).max(axis=3)
            <= 1e-9 * np.abs(grad[:, :, None]).max(axis=3)
        )
    earlier = np.tril(np.ones(value.shape[1:] * 2, dtype=bool), -1)  # [j, i]: i < j
    binding = binding & ~(same.transpose(0, 2, 1) & earlier & binding[:, None, :]).any(axis=2)
    count = binding.sum(axis=1)
    first = np.argsort(~binding, axis=1, kind="stable")
    a = first[:, 0]
    b = first[:, 1] if value.shape[1] > 1 else first[:, 0]
    g_a, g_b = grad[rows, a], grad[rows, b]
    h_a, h_b = hess[rows, a], hess[rows, b]
    step = np.zeros((k, 2))
    ok = np.zeros(k, dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # One piece: d = -H^-1 g with H positive definite.
        det = h_a[:, 0, 0] * h_a[:, 1, 1] - h_a[:, 0, 1] * h_a[:, 1, 0]
        one = np.flatnonzero((count == 1) & (det > 0.0) & (h_a[:, 0, 0] > 0.0))
        ha, ga, dt = h_a[one], g_a[one], det[one]
        step[one, 0] = -(ha[:, 1, 1] * ga[:, 0] - ha[:, 0, 1] * ga[:, 1]) / dt
        step[one, 1] = -(ha[:, 0, 0] * ga[:, 1] - ha[:, 1, 0] * ga[:, 0]) / dt
        ok[one] = True
        # Two pieces: [[W, q], [q^T, 0]] [d; lam] = [-g_b; f_b - f_a], q = g_a - g_b.
        two = np.flatnonzero(count == 2)
        if two.size:
            q = g_a[two] - g_b[two]
            qq = np.einsum("kd,kd->k", q, q)
            lam0 = np.clip(-np.einsum("kd,kd->k", g_b[two], q) / qq, 0.0, 1.0)
            w = lam0[:, None, None] * h_a[two] + (1.0 - lam0)[:, None, None] * h_b[two]
            system = np.zeros((two.size, 3, 3))
            system[:, :2, :2] = w
            system[:, :2, 2] = q
            system[:, 2, :2] = q
            rhs = np.concatenate(
                [-g_b[two], (value[two, b[two]] - value[two, a[two]])[:, None]], axis=1
            )
            tangent = np.stack([-q[:, 1], q[:, 0]], axis=1)
            curvature = np.einsum("kd,kde,ke->k", tangent, w, tangent)
            det3 = np.linalg.det(system)
            good = np.isfinite(det3) & (det3 != 0.0) & (curvature > 0.0) & (qq > 0.0)
            sol = np.zeros((two.size, 3))
            if good.any():
                sol[good] = np.linalg.solve(system[good], rhs[good][:, :, None])[:, :, 0]
            good &= np.all(np.isfinite(sol), axis=1) & (sol[:, 2] >= 0.0) & (sol[:, 2] <= 1.0)
            step[two[good]] = sol[good, :2]
            ok[two[good]] = True
        ok &= np.all(np.isfinite(step), axis=1) & (np.abs(step).max(axis=1) <= _RADIUS_START)
    step[~ok] = 0.0
    return step, ok


@functools.cache
def _combinations(p: int) -> tuple[IntArray, IntArray]:
    """All pairs (n, 2) and triples (n, 3) of ``range(p)``."""
    i, j = np.triu_indices(p, 1)
    pairs = np.stack([i, j], axis=1)
    tri = [(a, b, c) for a in range(p) for b in range(a + 1, p) for c in range(b + 1, p)]
    triples = np.array(tri, dtype=np.intp).reshape(-1, 3)
    return pairs, triples


def _reachable_pieces(
    value: FloatArray, grad: FloatArray, reach: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Drop the pieces that cannot be the maximum anywhere in the trust box.

    Over a box of half-widths ``reach`` (K, 2) piece ``i`` stays within
    ``value_i +- |grad_i| . reach``; if its upper bound is below the largest lower
    bound, another piece is above it everywhere, so it never affects the model.
    The kept pieces come first (in their order) and the width shrinks to the
    largest count kept, which makes the vertex enumeration small once the trust
    radius is.

    Parameters
    ----------
    value : ndarray, shape (K, P)
    grad : ndarray, shape (K, P, 2)
    reach : ndarray, shape (K, 2)

    Returns
    -------
    value, grad : ndarray, shapes (K, P') and (K, P', 2), ``P' <= P``
        ``-inf`` padding, as the input.
    """
    bound = np.abs(grad) @ reach[:, :, None]  # (K, P, 1)
    with np.errstate(invalid="ignore"):  # -inf padding: -inf - 0
        upper = value + bound[..., 0]
        floor = (value - bound[..., 0]).max(axis=1, keepdims=True)
    keep = upper >= floor
    width = max(int(keep.sum(axis=1).max()) if keep.size else 0, 1)
    if width == value.shape[1]:
        return value, grad
    order = np.argsort(~keep, axis=1, kind="stable")[:, :width]
    rows = np.arange(value.shape[0])[:, None]
    kept_value = np.where(keep[rows, order], value[rows, order], -np.inf)
    return kept_value, grad[rows, order]


def _minimax_lp(
    value: FloatArray, grad: FloatArray, lo: FloatArray, hi: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Exact minimum of ``max_i value_i + grad_i . d`` over the box ``lo <= d <= hi``.

    A 2-D LP: the optimum is at a box corner, where two planes cross on a box edge,
    or where three planes meet; all of them are enumerated.

    Parameters
    ----------
    value : ndarray, shape (K, P)
    grad : ndarray, shape (K, P, 2)
    lo, hi : ndarray, shape (K, 2)

    Returns
    -------
    d : ndarray, shape (K, 2)
        Minimizing step.
    model : ndarray, shape (K,)
        The model's value there.
    """
    value, grad = _reachable_pieces(value, grad, np.maximum(-lo, hi))
    k, p = value.shape
    pairs, triples = _combinations(p)
    cands = [
        np.stack([lo, np.stack([lo[:, 0], hi[:, 1]], 1), np.stack([hi[:, 0], lo[:, 1]], 1), hi], 1)
    ]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if pairs.size:
            fi, fj = value[:, pairs[:, 0]], value[:, pairs[:, 1]]
            gi, gj = grad[:, pairs[:, 0]], grad[:, pairs[:, 1]]
            dg = gi - gj  # (K, n, 2): planes equal where dg . d = fj - fi
            df = fj - fi
            for axis in (0, 1):
                other = 1 - axis
                for bound in (lo, hi):
                    fixed = bound[:, axis, None]
                    free = (df - dg[..., axis] * fixed) / dg[..., other]
                    pt = np.empty(free.shape + (2,))
                    pt[..., axis] = fixed
                    pt[..., other] = free
                    cands.append(pt)
        if triples.size:
            a, b, c = (triples[:, n] for n in range(3))
            g1 = grad[:, a] - grad[:, b]
            g2 = grad[:, a] - grad[:, c]
            r1 = value[:, b] - value[:, a]
            r2 = value[:, c] - value[:, a]
            det = g1[..., 0] * g2[..., 1] - g1[..., 1] * g2[..., 0]
            pt = np.stack(
                [
                    (r1 * g2[..., 1] - r2 * g1[..., 1]) / det,
                    (g1[..., 0] * r2 - g2[..., 0] * r1) / det,
                ],
                axis=-1,
            )
            cands.append(pt)
        pts = np.concatenate(cands, axis=1)  # (K, C, 2)
        inside = np.all((pts >= lo[:, None]) & (pts <= hi[:, None]) & np.isfinite(pts), axis=2)
        pts = np.where(inside[..., None], pts, 0.0)
        model = (value[:, None, :] + np.einsum("kcd,kpd->kcp", pts, grad)).max(axis=2)
    model = np.where(inside, model, np.inf)
    best = np.argmin(model, axis=1)
    rows = np.arange(k)
    return pts[rows, best], model[rows, best]


def _slp(
    x: FloatArray, coeffs: FloatArray, radius: FloatArray | None = None
) -> tuple[FloatArray, FloatArray]:
    """Trust-region SLP on the pieces from shapes ``x`` (K, 2); returns shapes, peaks.

    ``radius`` (K,) is the initial trust radius of each start (``_RADIUS_START``
    by default); it never grows beyond ``_RADIUS_START``. Each iteration also tries
    a second-order step on the pieces that bind at the LP's step
    (:func:`_newton_steps`); of the two trial shapes the one with the lower
    *certified* duration is kept if it lowers the duration. Newton converges
    quadratically along a valley, where the LP alone zig-zags; after a Newton trial
    that lost, the next one is at most half as long. A full Newton step shorter
    than the stopping radius ends the search of that start.
    """
    x = np.clip(x, _LOWER, _UPPER)
    cost, peaks, value, grad, hess = _pieces(x, coeffs)
    cap = np.full(x.shape[0], np.inf)  # longest Newton step of the next iteration
    if radius is None:
        radius = np.full(x.shape[0], _RADIUS_START)
    else:
        radius = np.array(radius, dtype=np.float64)
    for _ in range(_MAX_ITERATIONS):
        active = np.flatnonzero(radius >= _RADIUS_STOP)
        if active.size == 0:
            break
        m = active.size
        xa = x[active]
        r = radius[active, None]
        lo = np.maximum(-r, _LOWER - xa)
        hi = np.minimum(r, _UPPER - xa)
        step, model = _minimax_lp(value[active], grad[active], lo, hi)
        with np.errstate(invalid="ignore"):  # -inf padding
            at_step = value[active] + np.einsum("kpd,kd->kp", grad[active], step)
        binding = at_step >= (model - _BINDING_RTOL * np.abs(model))[:, None]
        newton, has_newton = _newton_steps(value[active], grad[active], hess[active], binding)
        # Backtracking across iterations: after a Newton trial that lost, the next
        # one is at most half as long (a step that overshoots into a new piece is
        # often good shorter).
        length = np.abs(newton).max(axis=1)
        # (A zero step stays zero: no 0/0 when the cap is zero too.)
        scale = np.divide(cap[active], length, out=np.ones_like(length), where=length > 0.0)
        newton *= np.minimum(1.0, scale)[:, None]
        second = np.flatnonzero(has_newton)
        trials = np.clip(np.concatenate([xa + step, xa[second] + newton[second]]), _LOWER, _UPPER)
        t_cost, t_peaks, t_value, t_grad, t_hess = _pieces(
            trials, coeffs[:, np.concatenate([active, active[second]])]
        )
        predicted = cost[active] - model
        gain = cost[active] - t_cost[:m]
        accept = gain > 0.0
        radius[active] = _next_radius(r[:, 0], np.abs(step).max(axis=1), predicted, gain)
        # A model that predicts no decrease means a stationary point: stop there.
        radius[active[predicted <= 1e-15 * cost[active]]] = 0.0
        # Where the Newton trial is certified better than the LP's and than the
        # current shape, it wins; its step's length sets the next radius (the next
        # step is far shorter), and a step below the stopping radius ends the search.
        n_cost = t_cost[m:]
        wins = second[(n_cost < t_cost[second]) & (n_cost < cost[active[second]])]
        cap[active[second]] = 0.5 * np.abs(newton[second]).max(axis=1)
        cap[active[wins]] = np.inf
        pick = np.arange(m)
        pick[wins] = m + np.flatnonzero(np.isin(second, wins))
        accept[wins] = True
        # A winning step, however short (capped), never shrinks the LP's radius.
        radius[active[wins]] = np.minimum(
            np.maximum(2.0 * np.abs(newton[wins]).max(axis=1), radius[active[wins]]),
            _RADIUS_START,
        )
        # Converged: the binding pieces are the maximum here (their values are the
        # duration), their full Newton step is below the stopping radius (their KKT
        # conditions hold here) and the LP's step found no decrease. Done, whether
        # or not the tiny Newton step still lowered the duration by rounding.
        at_top = value[active] >= (cost[active] * (1.0 - _BINDING_RTOL))[:, None]
        converged = (
            has_newton & (length < _RADIUS_STOP) & np.all(~binding | at_top, axis=1) & (gain <= 0.0)
        )
        radius[active[converged]] = 0.0
        keep = active[accept]
        chosen = pick[accept]
        x[keep] = trials[chosen]
        cost[keep] = t_cost[chosen]
        peaks[:, keep] = t_peaks[:, chosen]
        width = max(value.shape[1], t_value.shape[1])
        value, grad, hess = _pad(value, grad, hess, width)
        t_value, t_grad, t_hess = _pad(t_value, t_grad, t_hess, width)
        value[keep] = t_value[chosen]
        grad[keep] = t_grad[chosen]
        hess[keep] = t_hess[chosen]
    return x, peaks


def _next_radius(
    radius: FloatArray, step: FloatArray, predicted: FloatArray, gain: FloatArray
) -> FloatArray:
    r"""Trust radius after a step, from a parabola along the step direction.

    Along the step :math:`\alpha d` (:math:`\alpha \in [0, 1]`) the cost is
    modelled as :math:`f_0 - \alpha p + \alpha^2 (p - g)` with ``p`` the
    predicted and ``g`` the actual decrease; the next radius is its minimizer
    :math:`\alpha^* = p / (2 (p - g))` times the step's length, kept within
    ``[0.1, 0.5]`` of the radius after a rejected step and ``[0.25, 2]`` after an
    accepted one. Halving or doubling blindly makes a linear model zig-zag across
    the minimum of a smooth piece or a valley; the parabola lands near it.

    Parameters
    ----------
    radius, step, predicted, gain : ndarray, shape (K,)
        Current radius and the step's max-norm (shape units); predicted and
        actual decrease of the cost (its unit).

    Returns
    -------
    ndarray, shape (K,)
        The new radius, at most ``_RADIUS_START``.
    """
    curvature = predicted - gain
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = np.where(curvature > 0.0, predicted / (2.0 * curvature), np.inf)
        target = np.where(step > 0.0, alpha * step, radius)
    accepted = np.clip(target, 0.25 * radius, 2.0 * radius)
    rejected = np.clip(target, 0.1 * radius, 0.5 * radius)
    out: FloatArray = np.minimum(np.where(gain > 0.0, accepted, rejected), _RADIUS_START)
    return out


def _pad(
    value: FloatArray, grad: FloatArray, hess: FloatArray, width: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Pad pieces to ``width`` columns (``-inf`` values, zero derivatives)."""
    extra = width - value.shape[1]
    if extra == 0:
        return value, grad, hess
    k = value.shape[0]
    return (
        np.concatenate([value, np.full((k, extra), -np.inf)], axis=1),
        np.concatenate([grad, np.zeros((k, extra, 2))], axis=1),
        np.concatenate([hess, np.zeros((k, extra, 2, 2))], axis=1),
    )


def joint_coefficients(limits: JointLimits) -> FloatArray:
    r"""Coefficients :math:`(|D|/v, \sqrt{|D|/a}, \sqrt[3]{|D|/j})` of eq 14, s.

    Parameters
    ----------
    limits : JointLimits
        Arrays of shape (n,).

    Returns
    -------
    ndarray, shape (3, n)
        In seconds; the duration of shape ``x`` is ``max(shape_costs(S(x), c))``.
    """
    d = limits.distance
    return np.stack(
        [
            d / limits.max_velocity,
            np.sqrt(d / limits.max_acceleration),
            np.cbrt(d / limits.max_jerk),
        ]
    )


@functools.cache
def _stationary_peaks() -> FloatArray:
    """Certified peaks of :data:`STATIONARY_SHAPE`, shape (3,)."""
    out: FloatArray = profile.normalized_peaks(*STATIONARY_SHAPE)
    out.setflags(write=False)
    return out


@functools.cache
def _certificates() -> tuple[
    FloatArray, tuple[tuple[float, ...], ...], tuple[tuple[float, ...], ...]
]:
    """The certificate shapes, and the terms of eq 14 at them for unit coefficients.

    Returns the rows ``(m_t, m_p, S_1, S_2, S_3)`` (rows 0-2 the single-term
    minimizers with their certified peaks, row 3 the stationary shape) as a
    read-only ``(4, 5)`` array and as tuples of floats; and
    :func:`_single_term_powers` as floats, with its jerk column divided by the
    jerk term at row 2 (so that ``terms[r][2] * T_3`` is row ``r``'s jerk term
    when ``T_3`` is row 2's).
    """
    single, single_peaks = single_term_minimizers()
    rows = np.vstack(
        [np.hstack([single, single_peaks.T]), np.hstack([STATIONARY_SHAPE, _stationary_peaks()])]
    )
    rows.setflags(write=False)
    terms = _single_term_powers().copy()
    terms[:, 2] /= terms[2, 2]
    return rows, tuple(map(tuple, rows.tolist())), tuple(map(tuple, terms.tolist()))


def _certified_small(limits: JointLimits) -> ShapeSolution | None:
    """Step 1 of :func:`solve_exact` for a few joints, in float arithmetic.

    The certificate of :func:`minimize_shapes` (the first single-term minimizer
    that no other term exceeds; near ties are left to it, so both decide alike)
    without its ~30 numpy calls. A certified joint's duration (eq 14) is its own
    term, computed as :func:`beztraj.profile.duration_from_peaks` computes it,
    operation by operation (one ``np.cbrt`` for all jerk terms), so it equals the
    array path's to the bit: the other two terms are smaller by at least
    ``_TIE_RTOL``, far more than the few ulp by which the terms of the decision
    differ. ``None`` when a joint needs the search (mixed regime): the array
    version then solves all joints.

    Parameters
    ----------
    limits : JointLimits
        Arrays of shape (n,).

    Returns
    -------
    ShapeSolution or None
        Read-only arrays of shape (n,) and (3, n).
    """
    rows, row_values, terms = _certificates()
    (p00, p01, p02), (p10, p11, p12), (p20, p21, _) = terms
    s1_velocity, s2_acceleration, s3_jerk = row_values[0][2], row_values[1][3], row_values[2][4]
    sqrt, round_up = math.sqrt, profile.DURATION_ROUND_UP
    below, above = 1.0 - _TIE_RTOL, 1.0 + _TIE_RTOL
    distance = limits.distance
    # The jerk term at the jerk minimizer, for all joints in one np.cbrt as in the
    # array path (math.cbrt differs from it in the last bit, and only np.cbrt is
    # exact under scaling by powers of 8: tests/test_scale_invariance).
    jerk_terms = np.cbrt(distance * s3_jerk / limits.max_jerk).tolist()
    picks, durations = [], []  # per joint: the row of rows, the duration
    for d, v, a, c3 in zip(
        distance.tolist(),
        limits.max_velocity.tolist(),
        limits.max_acceleration.tolist(),
        jerk_terms,
        strict=True,
    ):
        if d == 0.0:
            picks.append(3)
            durations.append(0.0)
            continue
        c1, c2 = d / v, sqrt(d / a)
        # Certificate r: at the minimizer of term r the other two terms are not
        # larger. minimize_shapes decides on coefficients divided by their largest,
        # which moves each term by an ulp or so; so only decisions clear by
        # _TIE_RTOL are taken here, and a near tie goes to the array path.
        own, x, y = p00 * c1, p01 * c2, p02 * c3
        if x <= own * below and y <= own * below:
            pick, duration = 0, d * s1_velocity / v
        elif x <= own * above and y <= own * above:
            return None  # a near tie
        else:
            own, x, y = p11 * c2, p10 * c1, p12 * c3
            if x <= own * below and y <= own * below:
                pick, duration = 1, sqrt(d * s2_acceleration / a)
            elif x <= own * above and y <= own * above:
                return None
            else:
                own, x, y = c3, p20 * c1, p21 * c2
                if x <= own * below and y <= own * below:
                    pick, duration = 2, c3
                else:
                    return None  # a near tie, or no certificate: the search
        if not 0.0 < own < math.inf:  # a zero or infinite term: the array path
            return None
        picks.append(pick)
        durations.append(duration * round_up)
    table = rows.take(picks, axis=0)  # (n, 5): m_t, m_p, S_1, S_2, S_3
    table.setflags(write=False)
    duration_array = np.array(durations)
    duration_array.setflags(write=False)
    columns = table.T  # read-only views of read-only data: the trajectory keeps them
    return ShapeSolution(columns[0], columns[1], duration_array[...], columns[2:], evaluations=0)


def solve_exact(limits: JointLimits) -> ShapeSolution:
    """Globally optimal shape of every joint (deterministic), with certified peaks.

    Parameters
    ----------
    limits : JointLimits
        ``|D|`` and limits, shape (n,).

    Returns
    -------
    ShapeSolution
        ``durations`` (s) from eq 14 at the certified peaks of the returned shapes.

    Examples
    --------
    >>> one = np.ones(1)
    >>> sol = solve_exact(JointLimits(one, one, 2 * one, 5 * one))
    >>> round(float(sol.durations[0]), 5)
    2.06948
    """
    if 0 < limits.distance.size <= _SMALL_DOF:
        small = _certified_small(limits)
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
        peaks[:, ~moving] = _stationary_peaks()[:, None]
        if moving.any():
            coeffs = joint_coefficients(limits)[:, moving]
            shapes, peaks[:, moving] = minimize_shapes(coeffs)
            m_t[moving], m_p[moving] = shapes[:, 0], shapes[:, 1]
    durations = profile.duration_from_peaks(
        peaks, limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk
    )
    return ShapeSolution(
        m_t=m_t,
        m_p=m_p,
        durations=np.where(moving, durations, 0.0),
        normalized_peaks=peaks,
        evaluations=0,
    )
