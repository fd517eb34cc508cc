r"""Vibration-suppressing input shaping of any motion (beyond Han et al. 2026).

A ZV or ZVD shaper (Singer & Seering 1990, "Preshaping command inputs to reduce
system vibration", J. Dyn. Sys. Meas. Control 112(1):76-82) for a mode
:math:`(\omega_n, \xi)` is a train of impulses with positive amplitudes summing
to 1 at multiples of half the damped period :math:`T_d/2 = \pi/\omega_d`. With
:math:`K = \exp(-\xi\pi/\sqrt{1-\xi^2})`:

* ZV: amplitudes :math:`[1, K]/(1+K)` at :math:`[0, T_d/2]`;
* ZVD: amplitudes :math:`[1, 2K, K^2]/(1+K)^2` at :math:`[0, T_d/2, T_d]`.

:class:`ShapedTrajectory` is the convolution :math:`q_s(t) = \sum_i A_i q(t - t_i)`.
Because the amplitudes are positive and sum to 1, every derivative of the shaped
motion is a convex combination of shifted copies, so its peaks never exceed the
unshaped ones and it starts and ends at rest; the duration grows by the last
impulse time. A convex combination of motions that each move monotonically from
start to goal moves monotonically too, so a shaped beztraj motion never leaves
``[min(start, goal), max(start, goal)]`` (:attr:`ShapedTrajectory.position_extremes`).

Its peaks are certified. Between the known breakpoints ``t_i`` and ``t_i + T``
the shaped motion of a Bezier motion is a sum of shifted polynomial pieces, so
:func:`unit_shaped_peaks` brackets the maxima of each piece on a grid and refines
them by Newton's method, as :func:`beztraj.profile.normalized_peaks` does for one
shape. Any other inner motion is sampled on each smooth piece and every sampled
local maximum is refined by golden-section search (:func:`certified_suprema`).

:func:`plan_shaped` re-optimizes the Bezier shape of the paper (eq 8-14) for the
*shaped* duration: the shaped peaks are lower than the unshaped ones, so the
unshaped motion may be faster than eq 14 allows before shaping. It minimizes
``T_u + t_last`` over ``(m_t, m_p, T_u)`` subject to the shaped peaks being within
the limits, then certifies the synchronized result by a final correction that
converges whichever limit binds (:func:`_certified_shaped`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from beztraj import profile
from beztraj.errors import InputError
from beztraj.motion import Motion, WrappedMotion, frozen_array
from beztraj.problem import make_problem
from beztraj.trajectory import BezierMotion
from beztraj.vibration import PiecewiseSmooth

__all__ = [
    "SHAPER_NAMES",
    "BezierMotion",
    "ShapedTrajectory",
    "Shaper",
    "make_shaper",
    "plan_shaped",
    "shaped_peaks",
    "unit_shaped_peaks",
]

FloatArray = NDArray[np.float64]

SHAPER_NAMES = ("zv", "zvd")
#: Samples per smooth piece when locating the maxima of a shaped derivative. A
#: piece is at most one unshaped duration long; the Bezier jerk has < 10 extrema
#: there, so neighbouring maxima are separated by many samples.
_SAMPLES_PER_PIECE = 257
#: Golden-section iterations: the bracket shrinks by 0.618^80 < 1e-16.
_GOLDEN_STEPS = 80
#: Samples of the normalized shaped motion in :func:`shaped_peaks` (a sampled,
#: uncertified estimate kept for comparison; the planner uses :func:`unit_shaped_peaks`).
_SEARCH_SAMPLES = 1500
#: Bracketing cells per unit of normalized time in :func:`unit_shaped_peaks`: the
#: density of the certified kernel of :mod:`beztraj.profile` (32 cells on ``[0, 1/2]``).
_CELLS_PER_UNIT = 64
#: Fewest bracketing cells on one piece of a shaped motion (short overlap pieces).
_MIN_CELLS = 8
#: The duration search stops when its feasible/infeasible bracket is this tight
#: (relative): far below the 6 digits any table prints.
_SEARCH_RTOL = 1e-12
#: Root-stretch and secant steps of the duration search before it only bisects.
_FIXED_POINT_STEPS = 20
#: Bisection steps after that: each halves the bracket in log T.
_BISECTION_STEPS = 80
#: The derivative order of each peak row (velocity 1, acceleration 2, jerk 3).
_ORDERS = np.array([1.0, 2.0, 3.0])
_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


@dataclass(frozen=True)
class Shaper:
    """An input shaper: positive impulse amplitudes summing to 1 at given times.

    Attributes
    ----------
    name : str
        ``"zv"`` or ``"zvd"``.
    amplitudes : tuple of float
        Impulse amplitudes, dimensionless, each > 0, sum 1.
    times : tuple of float
        Impulse times, s, starting at 0, increasing.
    natural_frequency : float
        Mode's undamped angular frequency, rad/s.
    damping_ratio : float
        Mode's damping ratio.
    """

    name: str
    amplitudes: tuple[float, ...]
    times: tuple[float, ...]
    natural_frequency: float
    damping_ratio: float

    @property
    def delay(self) -> float:
        """Duration added to the motion, s (the last impulse time)."""
        return self.times[-1]


def make_shaper(name: str, natural_frequency: float, damping_ratio: float = 0.0) -> Shaper:
    r"""Build the ZV or ZVD shaper for the mode :math:`(\omega_n, \xi)` (Singer & Seering 1990).

    Parameters
    ----------
    name : {"zv", "zvd"}
        Shaper type.
    natural_frequency : float
        :math:`\omega_n`, rad/s, in
        :data:`beztraj.vibration.NATURAL_FREQUENCY_RANGE` (``[1e-30, 1e30]``).
    damping_ratio : float
        :math:`\xi`, ``0 <= xi <= 0.99`` (:data:`beztraj.vibration.DAMPING_RATIO_MAX`).

    Returns
    -------
    Shaper

    Examples
    --------
    >>> s = make_shaper("zv", 2 * math.pi, 0.0)      # 1 Hz, undamped
    >>> s.amplitudes, s.times
    ((0.5, 0.5), (0.0, 0.5))
    >>> sum(make_shaper("zvd", 150.8, 0.03).amplitudes)
    1.0
    """
    from beztraj.vibration import BaseModel  # noqa: PLC0415 - validation only

    if name not in SHAPER_NAMES:
        raise InputError(f"shaper: must be one of {', '.join(SHAPER_NAMES)}, got {name!r}")
    mode = BaseModel(1.0, natural_frequency, damping_ratio)  # validates both numbers
    xi = mode.damping_ratio
    k = math.exp(-xi * math.pi / math.sqrt(1.0 - xi * xi))
    half = mode.damped_period / 2.0
    if name == "zv":
        raw = [1.0, k]
    else:
        raw = [1.0, 2.0 * k, k * k]
    total = math.fsum(raw)
    amplitudes = [r / total for r in raw]
    amplitudes[0] = 1.0 - math.fsum(amplitudes[1:])  # sum exactly 1 in floating point
    times = tuple(i * half for i in range(len(raw)))
    return Shaper(name, tuple(amplitudes), times, mode.natural_frequency, xi)


def _breakpoints(motion: Motion) -> FloatArray:
    if isinstance(motion, PiecewiseSmooth):
        return np.asarray(motion.breakpoints, dtype=np.float64)
    return np.array([0.0, motion.duration])


def _golden_max(func: object, lo: FloatArray, hi: FloatArray) -> FloatArray:
    """Vectorized golden-section maximization of unimodal ``func`` on brackets; returns max."""
    f = func  # callable: (n,) -> (n,)
    c = hi - _GOLDEN * (hi - lo)
    d = lo + _GOLDEN * (hi - lo)
    fc, fd = f(c), f(d)  # type: ignore[operator]
    best = np.maximum(fc, fd)
    for _ in range(_GOLDEN_STEPS):
        left = fc > fd  # maximum lies in [lo, d]
        hi = np.where(left, d, hi)
        lo = np.where(left, lo, c)
        new_c = hi - _GOLDEN * (hi - lo)
        new_d = lo + _GOLDEN * (hi - lo)
        c, d = new_c, new_d
        fc, fd = f(c), f(d)  # type: ignore[operator]
        best = np.maximum(best, np.maximum(fc, fd))
    out: FloatArray = best
    return out


def certified_suprema(motion: Motion, cuts: FloatArray) -> FloatArray:
    """Suprema of ``|qd|, |qdd|, |qddd|`` per joint of a piecewise-smooth motion.

    Parameters
    ----------
    motion : Motion
        Smooth between consecutive ``cuts``.
    cuts : ndarray, shape (k,)
        Sorted times, s, including 0 and the duration.

    Returns
    -------
    ndarray, shape (3, n_dof)
        Velocity, acceleration, jerk suprema (units/s, /s², /s³). Every value is
        attained (a lower bound of the supremum) and equals it to rounding once the
        sampling separates the local maxima; piece ends are evaluated as one-sided
        limits.
    """
    edges = np.unique(np.clip(cuts, 0.0, motion.duration))
    lo_edge, hi_edge = edges[:-1], edges[1:]
    keep = hi_edge > lo_edge
    lo_edge, hi_edge = lo_edge[keep], hi_edge[keep]
    n_dof = motion.n_dof
    if lo_edge.size == 0:
        return np.zeros((3, n_dof))
    u = np.linspace(0.0, 1.0, _SAMPLES_PER_PIECE)
    t = lo_edge[:, None] + (hi_edge - lo_edge)[:, None] * u[None, :]
    t[:, 0] = np.nextafter(lo_edge, np.inf)
    t[:, -1] = np.nextafter(hi_edge, -np.inf)
    _, qd, qdd, qddd = motion._evaluate(t)
    values = np.abs(np.stack([qd, qdd, qddd]))  # (3, pieces, samples, n_dof)
    best = values.max(axis=(1, 2))
    mid = values[:, :, 1:-1, :]
    is_max = (mid >= values[:, :, :-2, :]) & (mid >= values[:, :, 2:, :]) & (mid > 0.0)
    order, piece, sample, joint = np.nonzero(is_max)
    if order.size:
        lo = t[piece, sample]
        hi = t[piece, sample + 2]

        def abs_derivative(x: FloatArray) -> FloatArray:
            q = motion._evaluate(x)
            rows = np.stack(q[1:])  # (3, m, n_dof)
            out: FloatArray = np.abs(rows[order, np.arange(order.size), joint])
            return out

        refined = _golden_max(abs_derivative, lo, hi)
        np.maximum.at(best, (order, joint), refined)
    out: FloatArray = np.asarray(best, dtype=np.float64)
    return out


def _bezier_shaped_peaks(inner: BezierMotion, shaper: Shaper) -> FloatArray:
    """Certified shaped peaks of a Bezier motion, joint by joint; shape (3, n_dof)."""
    dist = np.abs(inner.goal - inner.start)
    peaks = np.zeros((3, inner.n_dof))
    if inner.duration <= 0.0:
        return peaks
    for k in np.flatnonzero(dist > 0.0):
        unit = unit_shaped_peaks(
            float(inner.m_t[k]),
            float(inner.m_p[k]),
            inner.duration,
            shaper,
            inner.normalized_peaks[:, k],
        )
        peaks[:, k] = dist[k] * unit
    return peaks


class ShapedTrajectory(WrappedMotion):
    """A motion convolved with an input shaper: ``q_s(t) = sum_i A_i q(t - t_i)``.

    Parameters
    ----------
    inner : Motion
        The unshaped motion (any beztraj motion).
    shaper : Shaper
        From :func:`make_shaper`.

    Attributes
    ----------
    inner : Motion
    shaper : Shaper
    duration : float
        ``inner.duration + shaper.delay``, s.

    Examples
    --------
    >>> from beztraj.baselines import SCurve
    >>> move = SCurve([0.0], [0.8], [1.24], [6.0], [80.0])
    >>> shaped = ShapedTrajectory(move, make_shaper("zv", 150.8, 0.03))
    >>> round(shaped.duration - move.duration, 6)
    0.020842
    >>> bool(shaped.peak_jerk[0] <= move.peak_jerk[0])
    True
    """

    __slots__ = ("shaper", "_peaks")

    shaper: Shaper
    _peaks: FloatArray

    def __init__(self, inner: Motion, shaper: Shaper) -> None:
        if not isinstance(inner, Motion):
            raise InputError(f"inner: must be a beztraj Motion, got {type(inner).__name__}")
        if not isinstance(shaper, Shaper):
            raise InputError(f"shaper: must be a Shaper, got {type(shaper).__name__}")
        object.__setattr__(self, "inner", inner)
        object.__setattr__(self, "shaper", shaper)
        if isinstance(inner, BezierMotion):
            peaks = _bezier_shaped_peaks(inner, shaper)
        else:
            peaks = certified_suprema(self, self.breakpoints)
        object.__setattr__(self, "_peaks", frozen_array(peaks))

    def __repr__(self) -> str:
        return (
            f"ShapedTrajectory(shaper={self.shaper.name!r}, n_dof={self.n_dof}, "
            f"duration={self.duration:.6g} s)"
        )

    @property
    def duration(self) -> float:
        """Shaped duration, s: ``inner.duration + shaper.delay``, rounded up.

        Never below the exact sum, so the last copy has come to rest by then even
        when the delay is so much longer than the move that the sum rounds down.
        """
        inner, delay = self.inner.duration, self.shaper.delay
        total = inner + delay
        while math.fsum([total, -inner, -delay]) < 0.0:  # the exact sign of the error
            total = math.nextafter(total, math.inf)
        return total

    @property
    def breakpoints(self) -> FloatArray:
        """Inner breakpoints shifted by every impulse time, s; shape (k,)."""
        inner_cuts = np.union1d(_breakpoints(self.inner), [0.0, self.inner.duration])
        cuts = (inner_cuts[None, :] + np.array(self.shaper.times)[:, None]).ravel()
        return frozen_array(np.unique(cuts))

    @property
    def position_extremes(self) -> FloatArray:
        """Certified smallest and largest position per joint, shape (2, n_dof).

        ``[min(start, goal), max(start, goal)]``: every beztraj motion moves
        monotonically from start to goal, and the shaped one is a convex
        combination of shifted copies, so it does too; its computed positions are
        kept inside these bounds to the bit.
        """
        start, _, _, _ = self.inner._evaluate(np.zeros(1))
        goal, _, _, _ = self.inner._evaluate(np.full(1, self.inner.duration + 1.0))
        return frozen_array(
            np.stack([np.minimum(start[0], goal[0]), np.maximum(start[0], goal[0])])
        )

    @property
    def certified_peaks(self) -> FloatArray:
        """Certified peaks of ``|qd|, |qdd|, |qddd|`` per joint, shape (3, n_dof)."""
        return frozen_array(self._peaks)

    @property
    def peak_velocity(self) -> FloatArray:
        """Certified peak ``|qd|`` per joint, units/s, shape (n_dof,)."""
        return frozen_array(self._peaks[0])

    @property
    def peak_acceleration(self) -> FloatArray:
        """Certified peak ``|qdd|`` per joint, units/s², shape (n_dof,)."""
        return frozen_array(self._peaks[1])

    @property
    def peak_jerk(self) -> FloatArray:
        """Certified peak ``|qddd|`` per joint, units/s³, shape (n_dof,)."""
        if not self.jerk_is_bounded:
            return self.inner.peak_jerk  # raises for impulsive jerk
        return frozen_array(self._peaks[2])

    def _evaluate(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        out = None
        for amp, shift in zip(self.shaper.amplitudes, self.shaper.times, strict=True):
            parts = self.inner._evaluate(t - shift)
            out = (
                [amp * p for p in parts]
                if out is None
                else [o + amp * p for o, p in zip(out, parts, strict=True)]
            )
        assert out is not None  # noqa: S101 - a shaper has at least one impulse
        q, qd, qdd, qddd = out
        # Exact rest values at and beyond the ends (the sum of amplitudes is 1 only
        # to rounding).
        start, _, _, _ = self.inner._evaluate(np.zeros(1))
        goal, _, _, _ = self.inner._evaluate(np.full(1, self.inner.duration + 1.0))
        before = (t <= 0.0)[..., None]
        after = (t >= self.duration)[..., None]
        q = np.where(before, start[0], np.where(after, goal[0], q))
        # The sum of positive multiples of positions between start and goal is
        # between them in exact arithmetic; clipping removes the rounding.
        q = np.clip(q, np.minimum(start[0], goal[0]), np.maximum(start[0], goal[0]))
        zero = before | after
        return q, np.where(zero, 0.0, qd), np.where(zero, 0.0, qdd), np.where(zero, 0.0, qddd)


# ----------------------------------------------------------------- re-optimization


def shaped_peaks(
    m_t: float, m_p: float, duration: float, shaper: Shaper, n_samples: int = _SEARCH_SAMPLES
) -> FloatArray:
    """Sampled peaks of the shaped normalized shape, for ``D = 1`` (search objective only).

    Parameters
    ----------
    m_t, m_p : float
        Shape.
    duration : float
        Unshaped duration ``T_u``, s.
    shaper : Shaper
        The shaper.
    n_samples : int
        Samples over the shaped motion.

    Returns
    -------
    ndarray, shape (3,)
        Sampled maxima of ``|qd|, |qdd|, |qddd|`` of the shaped unit move (1/s,
        1/s², 1/s³). Not certified (a lower bound); :class:`ShapedTrajectory` certifies.

    Examples
    --------
    >>> zv = make_shaper("zv", 150.8, 0.03)
    >>> p = shaped_peaks(0.3, 0.4, 1.0, zv)
    >>> bool(np.all(p <= profile.normalized_peaks(0.3, 0.4)))
    True
    """
    t = np.linspace(0.0, duration + shaper.delay, n_samples)
    total = np.zeros((3, n_samples))
    for amp, shift in zip(shaper.amplitudes, shaper.times, strict=True):
        t_r = (t - shift) / duration
        inside = (t_r > 0.0) & (t_r < 1.0)
        d = profile.shape_derivatives(m_t, m_p, np.clip(t_r, 0.0, 1.0), max_order=3)[1:]
        total += amp * np.where(inside, d, 0.0)
    scale = duration ** -np.arange(1.0, 4.0)
    out: FloatArray = np.abs(total).max(axis=1) * scale
    return out


def unit_shaped_peaks(
    m_t: float,
    m_p: float,
    duration: float,
    shaper: Shaper,
    normalized: FloatArray | None = None,
    refine: bool = True,
) -> FloatArray:
    r"""Certified peaks of a shaped unit Bezier move (``D = 1``), per smooth piece.

    The shaped motion :math:`\sum_i A_i\, s((t - t_i)/T)` is, between the known
    breakpoints :math:`t_i` and :math:`t_i + T`, a sum of the shifted copies whose
    impulses are active there: a polynomial on each piece. In normalized time
    :math:`x = t / T` each piece gets a bracketing grid of ``_CELLS_PER_UNIT`` cells
    per unit (the density of :func:`beztraj.profile.normalized_peaks`), every local
    maximum of :math:`|f^{(r)}|` bracketed there is refined by the same safeguarded
    Newton iteration (:func:`beztraj.profile.refine_maxima`), and the supremum is the
    largest refined or grid value; piece ends are evaluated as one-sided limits.
    When the impulses are at least ``T`` apart the copies do not overlap, and the
    peaks are :math:`\max_i A_i\, S_r / T^r` exactly.

    Parameters
    ----------
    m_t, m_p : float
        Shape, inside :data:`beztraj.profile.M_T_BOUNDS`, ``M_P_BOUNDS``.
    duration : float
        Unshaped duration ``T``, s, ``> 0``.
    shaper : Shaper
        The shaper.
    normalized : ndarray, shape (3,), optional
        :func:`beztraj.profile.normalized_peaks` of the shape, if known.
    refine : bool
        ``True`` (default): refine every bracketed maximum to machine precision
        (certified). ``False``: one Newton step from each bracket's secant estimate
        of the maximum (a lower bound, close to the supremum: the search objective,
        which the final correction of :func:`plan_shaped` certifies).

    Returns
    -------
    ndarray, shape (3,)
        Suprema of ``|qd|, |qdd|, |qddd|`` of the shaped unit move (1/s, 1/s², 1/s³).

    Examples
    --------
    >>> zv = make_shaper("zv", 150.8, 0.03)
    >>> p = unit_shaped_peaks(0.3, 0.4, 1.0, zv)
    >>> bool(np.all(p <= profile.normalized_peaks(0.3, 0.4)))
    True
    >>> bool(np.all(p >= shaped_peaks(0.3, 0.4, 1.0, zv)))   # never below a sample
    True
    """
    amps = np.array(shaper.amplitudes)
    times = np.array(shaper.times)
    scale = duration**-_ORDERS
    if amps.size == 1 or float(np.min(np.diff(times))) >= duration:
        # Separate copies: the largest impulse sets every peak.
        if normalized is None:
            normalized = profile.normalized_peaks(m_t, m_p)
        out: FloatArray = float(amps.max()) * np.asarray(normalized) * scale
        return out
    delays = times / duration
    edges = np.unique(np.concatenate([delays, delays + 1.0]))
    lo_edge, widths = edges[:-1], np.diff(edges)
    keep = widths > 0.0
    lo_edge, widths = lo_edge[keep], widths[keep]
    # active[k, i]: impulse i's copy is moving on piece k.
    active = (delays[None, :] <= lo_edge[:, None]) & (
        delays[None, :] + 1.0 >= (lo_edge + widths)[:, None]
    )
    weights = np.where(active, amps[None, :], 0.0)  # (pieces, impulses)
    cells = np.maximum(_MIN_CELLS, np.ceil(_CELLS_PER_UNIT * widths)).astype(np.intp)
    piece = np.repeat(np.arange(lo_edge.size), cells + 1)
    step = np.concatenate([np.arange(c + 1) / c for c in cells])
    x = lo_edge[piece] + widths[piece] * step

    def evaluate_on(pieces: NDArray[np.intp]) -> Callable[[FloatArray, int], FloatArray]:
        def evaluate(at: FloatArray, max_order: int) -> FloatArray:
            args = np.clip(at[None, :] - delays[:, None], 0.0, 1.0)  # (impulses, M)
            d = profile.shape_derivatives(m_t, m_p, args, max_order)  # (R+1, impulses, M)
            out_: FloatArray = np.einsum("rim,mi->rm", d, weights[pieces])
            return out_

        return evaluate

    d = evaluate_on(piece)(x, 4)
    peaks = np.abs(d[1:4]).max(axis=1)
    slope_of_abs = np.where(d[1:4] < 0.0, -d[2:5], d[2:5])  # (3, points)
    same_piece = piece[:-1] == piece[1:]
    order, cell = np.nonzero(
        (slope_of_abs[:, :-1] > 0.0) & (slope_of_abs[:, 1:] <= 0.0) & same_piece[None, :]
    )
    if order.size:
        lo, hi = x[cell], x[cell + 1]
        slope_lo = slope_of_abs[order, cell]
        slope_hi = slope_of_abs[order, cell + 1]
        secant = slope_lo / (slope_lo - slope_hi)
        start = lo + (hi - lo) * np.clip(secant, 0.05, 0.95)
        if refine:
            refined, _ = profile.refine_maxima(evaluate_on(piece[cell]), lo, hi, start, order + 1)
        else:
            # One Newton step from the secant estimate (quadratic convergence).
            evaluate = evaluate_on(piece[cell])
            cols = np.arange(order.size)
            d_start = evaluate(start, 5)
            f, g, dg = d_start[order + 1, cols], d_start[order + 2, cols], d_start[order + 3, cols]
            with np.errstate(divide="ignore", invalid="ignore"):
                newton = np.clip(start - g / dg, lo, hi)
            newton = np.where(np.isfinite(newton), newton, start)
            refined = np.maximum(np.abs(f), np.abs(evaluate(newton, 3)[order + 1, cols]))
        np.maximum.at(peaks, order, refined)
    result: FloatArray = peaks * scale
    return result


def _shortest_feasible(
    ratios: Callable[[float], FloatArray], lo: float, hi: float, first: float
) -> float:
    """Shrink a bracket ``(lo, hi]`` of durations onto the shortest feasible one met.

    ``ratios(T)`` gives peak / limit, shape (3, ...), rows for velocity,
    acceleration and jerk; ``T`` is feasible when every ratio is ``<= 1``. On entry
    ``hi`` is feasible and ``lo`` (``>= 0``) is infeasible or not of interest;
    ``first`` is the first duration tried. Each later trial is a secant step on
    ``phi(ln T) = ln max_r ratio_r**(1/r)`` through the last two trials, or, with
    one trial, the root stretch ``T * exp(phi)``: the exact answer when the shaped
    peaks scale like the unshaped ones (``T**-r``; velocity-limited shaped moves do
    not, as the impulses spread a longer move less). A trial outside the bracket
    is replaced by its geometric middle, and after ``_FIXED_POINT_STEPS`` trials
    only the middle is taken, so the bracket always shrinks. Returns ``hi`` once
    it is within ``_SEARCH_RTOL`` of ``lo``: feasible, and no more than that above
    an infeasible duration.
    """
    duration = first
    previous: tuple[float, float] | None = None
    for step in range(_FIXED_POINT_STEPS + _BISECTION_STEPS):
        ratio = ratios(duration)
        if float(ratio.max()) <= 1.0:
            hi = duration
        else:
            lo = duration
        if lo > 0.0 and hi <= lo * (1.0 + _SEARCH_RTOL):
            break
        x = math.log(duration)
        phi = math.log(
            float(np.max(ratio ** (1.0 / _ORDERS.reshape((3,) + (1,) * (ratio.ndim - 1)))))
        )
        if previous is not None and phi != previous[1]:
            proposal = math.exp(x - phi * (x - previous[0]) / (phi - previous[1]))
        else:
            proposal = duration * math.exp(phi)
        previous = (x, phi)
        if step >= _FIXED_POINT_STEPS or not lo < proposal < hi:
            proposal = math.sqrt(lo * hi) if lo > 0.0 else 0.5 * hi
        # Never closer than the tolerance to a bracket end, so the bracket shrinks.
        duration = min(
            max(proposal, lo * (1.0 + 0.5 * _SEARCH_RTOL)), hi * (1.0 - 0.5 * _SEARCH_RTOL)
        )
    return hi


def _optimize_joint(
    distance: float,
    limits: FloatArray,
    shaper: Shaper,
    start_shape: tuple[float, float],
    upper: float,
) -> tuple[float, float, float]:
    """Search ``(m_t, m_p)`` minimizing the shaped duration of one joint.

    The objective is the smallest unshaped duration whose shaped peaks
    (:func:`unit_shaped_peaks` without the final refinement) are within the limits
    (:func:`_shortest_feasible`); :func:`_certified_shaped` certifies the result.
    """
    dist = abs(distance)

    def unshaped_duration(x: FloatArray) -> float:
        m_t = float(np.clip(x[0], *profile.M_T_BOUNDS))
        m_p = float(np.clip(x[1], *profile.M_P_BOUNDS))
        normalized = profile.normalized_peaks(m_t, m_p)
        plain = float(profile.duration_from_peaks(normalized, dist, *limits))

        def ratios(duration: float) -> FloatArray:
            unit = unit_shaped_peaks(m_t, m_p, duration, shaper, normalized, refine=False)
            out: FloatArray = dist * unit / limits
            return out

        # Neighbouring shapes have nearly the same answer: start from the last one.
        first = min(last[0], plain) if last else plain
        found = _shortest_feasible(ratios, 0.0, plain, first)
        last[:] = [found]
        return found

    last: list[float] = []

    # A coarse grid of shapes plus the plain optimum picks the basin; Nelder-Mead
    # polishes the best two (the objective is continuous but not smooth).
    candidates = [np.array(start_shape)] + [
        np.array([m_t, m_p]) for m_t in np.linspace(0.1, 0.6, 4) for m_p in np.linspace(0.1, 0.9, 5)
    ]
    scores = [unshaped_duration(x) for x in candidates]
    order = np.argsort(scores)
    best_x, best_t = candidates[int(order[0])], float(scores[int(order[0])])
    from scipy.optimize import minimize  # here: plain plans need no scipy.optimize

    # The optimum often sits on a kink where two limits bind; a restart from the
    # best point (a fresh simplex) gets Nelder-Mead off a premature stop there.
    starts = [candidates[int(i)] for i in order[:2]]
    for restart in range(len(starts) + 1):
        x0 = starts[restart] if restart < len(starts) else best_x
        res = minimize(
            unshaped_duration,
            x0,
            method="Nelder-Mead",
            options={"xatol": 1e-7, "fatol": 1e-11, "maxiter": 300},
        )
        if res.fun < best_t:
            best_x, best_t = res.x, float(res.fun)
    m_t = float(np.clip(best_x[0], *profile.M_T_BOUNDS))
    m_p = float(np.clip(best_x[1], *profile.M_P_BOUNDS))
    return m_t, m_p, min(best_t, upper)


def _certified_shaped(
    start: FloatArray,
    goal: FloatArray,
    m_t: FloatArray,
    m_p: FloatArray,
    duration: float,
    feasible: float,
    shaper: Shaper,
    limits: FloatArray,
) -> ShapedTrajectory:
    """The shaped motion at the shortest certified duration ``>= duration``.

    The final correction: the certified peaks of the motion with the common
    duration are checked against the limits; on an excess the duration is searched
    in ``[duration, feasible]`` by :func:`_shortest_feasible` (root stretch and
    secant steps on the binding ratio, bisection as the safeguard), where
    ``feasible`` is the largest plain eq-14 duration of the joints' shapes: there
    every shaped peak is within its limit, as shaping never raises a peak (a convex
    combination). So it converges whichever limit binds.
    """
    motions: dict[float, ShapedTrajectory] = {}

    def ratios(trial: float) -> FloatArray:
        motion = ShapedTrajectory(BezierMotion(start, goal, m_t, m_p, trial), shaper)
        motions[trial] = motion
        out: FloatArray = motion.certified_peaks / limits
        return out

    best = _shortest_feasible(ratios, duration / (1.0 + _SEARCH_RTOL), feasible, duration)
    if best not in motions:
        ratios(best)
    if float(ratios(best).max()) > 1.0:  # pragma: no cover - feasible is feasible
        raise RuntimeError("plan_shaped: could not certify the shaped peaks")
    return motions[best]


def plan_shaped(
    start: ArrayLike,
    goal: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    *,
    shaper: str,
    natural_frequency: float,
    damping_ratio: float = 0.0,
    reoptimize: bool = True,
) -> ShapedTrajectory:
    r"""Plan a Bezier motion shaped for one vibration mode, minimal in shaped time.

    Parameters
    ----------
    start, goal : array_like, shape (n_dof,)
        Positions.
    max_velocity, max_acceleration, max_jerk : array_like, shape (n_dof,)
        Limits > 0, units/s, units/s², units/s³; they bind the *shaped* motion.
    shaper : {"zv", "zvd"}
        Shaper type (Singer & Seering 1990).
    natural_frequency : float
        Mode's :math:`\omega_n`, rad/s, ``> 0``.
    damping_ratio : float
        Mode's :math:`\xi`, ``0 <= xi <= 0.99``.
    reoptimize : bool
        ``True`` (default): choose ``(m_t, m_p)`` and the unshaped duration to
        minimize the shaped duration. ``False``: shape the plain time-optimal
        Bezier motion of :func:`beztraj.plan` (duration grows by the shaper delay).

    Returns
    -------
    ShapedTrajectory
        Its ``inner`` is a :class:`BezierMotion`; its certified peaks are within
        the limits. A move with every displacement zero stays at rest for the
        shaper delay.

    Examples
    --------
    >>> m = plan_shaped([0.0], [0.8], [1.24], [6.0], [80.0], shaper="zv",
    ...                 natural_frequency=150.8, damping_ratio=0.03, reoptimize=False)
    >>> bool(m.peak_jerk[0] <= 80.0), round(m.duration - m.inner.duration, 6)
    (True, 0.020842)
    """
    from beztraj.planner import plan_problem  # noqa: PLC0415 - avoid an import cycle

    problem = make_problem(start, goal, max_velocity, max_acceleration, max_jerk)
    if not isinstance(reoptimize, bool):
        raise InputError(f"reoptimize: must be True or False, got {reoptimize!r}")
    impulses = make_shaper(shaper, natural_frequency, damping_ratio)
    plain = plan_problem(problem)
    m_t = np.array(plain.m_t, dtype=np.float64)
    m_p = np.array(plain.m_p, dtype=np.float64)
    limits = np.stack([problem.max_velocity, problem.max_acceleration, problem.max_jerk])
    dist = problem.displacement
    if not reoptimize or plain.duration <= 0.0:
        return ShapedTrajectory(
            BezierMotion(problem.start, problem.goal, m_t, m_p, plain.duration), impulses
        )
    durations = np.zeros(problem.n_dof)
    for k in range(problem.n_dof):
        if dist[k] == 0.0:
            continue
        m_t[k], m_p[k], durations[k] = _optimize_joint(
            float(dist[k]),
            limits[:, k],
            impulses,
            (float(m_t[k]), float(m_p[k])),
            float(plain.joint_durations[k]),
        )
    duration = float(durations.max())
    # Every shaped peak is within its limit at the plain eq-14 duration of the
    # shapes chosen (shaping never raises a peak): the correction's last resort.
    plain_durations = profile.duration_from_peaks(profile.normalized_peaks(m_t, m_p), dist, *limits)
    feasible = max(float(plain_durations.max()), duration)
    return _certified_shaped(
        problem.start, problem.goal, m_t, m_p, duration, feasible, impulses, limits
    )
