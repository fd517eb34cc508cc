r"""ZV and ZVD input shapers and the certified peaks of shaped motions (beyond Han et al. 2026).

A ZV or ZVD shaper (Singer & Seering 1990, "Preshaping command inputs to reduce
system vibration", J. Dyn. Sys. Meas. Control 112(1):76-82) for a mode
:math:`(\omega_n, \xi)` is a train of impulses with positive amplitudes summing
to 1 at multiples of half the damped period :math:`T_d/2 = \pi/\omega_d`. With
:math:`K = \exp(-\xi\pi/\sqrt{1-\xi^2})`:

* ZV: amplitudes :math:`[1, K]/(1+K)` at :math:`[0, T_d/2]`;
* ZVD: amplitudes :math:`[1, 2K, K^2]/(1+K)^2` at :math:`[0, T_d/2, T_d]`.

The peaks of a shaped motion :math:`\sum_i A_i q(t - t_i)` are certified here:
:func:`unit_shaped_peaks` for a Bezier motion (per smooth piece, grid and Newton),
:func:`certified_suprema` for any other motion (samples and golden section).
:mod:`beztraj.shaping` builds the shaped motions and plans them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from beztraj import bezier_profile, kernel
from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.modes import Mode
from beztraj.motion import Motion

__all__ = [
    "DERIVATIVE_ORDERS",
    "SHAPER_NAMES",
    "Shaper",
    "certified_suprema",
    "make_shaper",
    "reference_unit_shaped_peaks",
    "shaped_peaks",
    "unit_shaped_peaks",
]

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
#: density of the certified kernel of :mod:`beztraj.bezier_profile` (32 cells on ``[0, 1/2]``).
_CELLS_PER_UNIT = 64
#: Fewest bracketing cells on one piece of a shaped motion (short overlap pieces).
_MIN_CELLS = 8
#: The derivative order of each peak row (velocity 1, acceleration 2, jerk 3).
DERIVATIVE_ORDERS = np.array([1.0, 2.0, 3.0])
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

    def __post_init__(self) -> None:
        """Refuse impulses the certified kernels cannot take (one line naming the field).

        The peaks are certified for a convex combination of shifted copies: amplitudes
        finite and ``> 0`` summing to 1 (to 1e-12), times finite, from 0, increasing.
        """
        amps, times = tuple(self.amplitudes), tuple(self.times)
        if not amps or len(amps) != len(times):
            raise InputError("shaper: amplitudes and times must be non-empty and of one length")
        if not all(isinstance(a, (int, float)) and math.isfinite(a) and a > 0.0 for a in amps):
            raise InputError(f"shaper: amplitudes must be finite and > 0, got {amps!r}")
        if abs(math.fsum(amps) - 1.0) > 1e-12:
            raise InputError(f"shaper: amplitudes must sum to 1, got {math.fsum(amps)!r}")
        if not all(isinstance(t, (int, float)) and math.isfinite(t) for t in times):
            raise InputError(f"shaper: times must be finite, got {times!r}")
        if times[0] != 0.0 or any(b <= a for a, b in zip(times[:-1], times[1:], strict=True)):
            raise InputError(f"shaper: times must start at 0 and increase, got {times!r}")

    @property
    def mode(self) -> Mode:
        """The nominal mode the shaper is designed for."""
        return Mode(self.natural_frequency, self.damping_ratio)

    @property
    def delay(self) -> float:
        """Duration added to the motion, s (the last impulse time)."""
        return self.times[-1]


def make_shaper(
    name: str, natural_frequency: float | Mode, damping_ratio: float | None = None
) -> Shaper:
    r"""Build the ZV or ZVD shaper for the mode :math:`(\omega_n, \xi)` (Singer & Seering 1990).

    Parameters
    ----------
    name : {"zv", "zvd"}
        Shaper type.
    natural_frequency : Mode or float
        The mode (a nominal :class:`~beztraj.modes.Mode`: tolerance 0, every joint),
        or its :math:`\omega_n`, rad/s: the number form builds
        ``Mode(natural_frequency, damping_ratio)``, whose validation (one range for
        every use of a mode, docs/numerical_range.md) applies either way:
        :math:`\omega_n` in ``[1e-30, 1e30]`` rad/s, :math:`\xi` in ``[0, 0.99]``.
    damping_ratio : float, optional
        :math:`\xi` with a number ``natural_frequency`` (default 0); not with a Mode.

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
    >>> make_shaper("zvd", Mode(150.8, 0.03)) == make_shaper("zvd", 150.8, 0.03)
    True
    """
    if name not in SHAPER_NAMES:
        raise InputError(f"shaper: must be one of {', '.join(SHAPER_NAMES)}, got {name!r}")
    if isinstance(natural_frequency, Mode):
        mode = natural_frequency
        if damping_ratio is not None:
            raise InputError("damping_ratio: give the mode once (a Mode or the two numbers)")
        if not mode.is_nominal or mode.joints is not None:
            raise InputError(
                "mode: a ZV/ZVD shaper takes a nominal mode for every joint "
                "(no tolerance, no joints)"
            )
    else:
        mode = Mode(natural_frequency, 0.0 if damping_ratio is None else damping_ratio)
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
    qd, qdd, qddd = motion.rates_unchecked(t)
    values = np.abs(np.stack([qd, qdd, qddd]))  # (3, pieces, samples, n_dof)
    best = values.max(axis=(1, 2))
    mid = values[:, :, 1:-1, :]
    left, right = values[:, :, :-2, :], values[:, :, 2:, :]
    # A sample equal to both neighbours lies on a plateau (a piece where the
    # derivative is constant, as the jerk of an S-curve): its value is attained and
    # sampled already, so only the plateau's ends are refined.
    is_max = (mid >= left) & (mid >= right) & ((mid > left) | (mid > right)) & (mid > 0.0)
    order, piece, sample, joint = np.nonzero(is_max)
    if order.size:
        lo = t[piece, sample]
        hi = t[piece, sample + 2]

        def abs_derivative(x: FloatArray) -> FloatArray:
            rows = np.stack(motion.rates_unchecked(x))  # (3, m, n_dof)
            out: FloatArray = np.abs(rows[order, np.arange(order.size), joint])
            return out

        refined = _golden_max(abs_derivative, lo, hi)
        np.maximum.at(best, (order, joint), refined)
    out: FloatArray = np.asarray(best, dtype=np.float64)
    return out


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
    >>> bool(np.all(p <= bezier_profile.normalized_peaks(0.3, 0.4)))
    True
    """
    # Compiled: samples t_k = linspace(0, T + delay, n), the impulses' sum of the
    # shape's derivatives at (t_k - t_i) / T where inside (0, 1), maxima times T^-r.
    return kernel.shaped_peaks(
        m_t, m_p, duration, shaper.amplitudes, shaper.times, duration + shaper.delay, n_samples
    )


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
    per unit (the density of :func:`beztraj.bezier_profile.normalized_peaks`), every local
    maximum of :math:`|f^{(r)}|` bracketed there is refined by the same safeguarded
    Newton iteration (:func:`beztraj.bezier_profile.refine_maxima`), and the supremum is the
    largest refined or grid value; piece ends are evaluated as one-sided limits.
    When the impulses are at least ``T`` apart the copies do not overlap, and the
    peaks are :math:`\max_i A_i\, S_r / T^r` exactly.

    Compiled (:func:`beztraj.kernel.unit_shaped_peaks`); :func:`reference_unit_shaped_peaks`
    is the numpy reference the tests compare it with.

    Parameters
    ----------
    m_t, m_p : float
        Shape, inside :data:`beztraj.bezier_profile.M_T_BOUNDS`, ``M_P_BOUNDS``.
    duration : float
        Unshaped duration ``T``, s, ``> 0``.
    shaper : Shaper
        The shaper (at most ``kernel``'s 16 impulses).
    normalized : ndarray, shape (3,), optional
        :func:`beztraj.bezier_profile.normalized_peaks` of the shape, if known.
    refine : bool
        ``True`` (default): refine every bracketed maximum to machine precision
        (certified). ``False``: one Newton step from each bracket's secant estimate
        of the maximum (a lower bound, close to the supremum: the search objective,
        which the final correction of :func:`beztraj.shaping.plan_shaped` certifies).

    Returns
    -------
    ndarray, shape (3,)
        Suprema of ``|qd|, |qdd|, |qddd|`` of the shaped unit move (1/s, 1/s², 1/s³).

    Examples
    --------
    >>> zv = make_shaper("zv", 150.8, 0.03)
    >>> p = unit_shaped_peaks(0.3, 0.4, 1.0, zv)
    >>> bool(np.all(p <= bezier_profile.normalized_peaks(0.3, 0.4)))
    True
    >>> bool(np.all(p >= shaped_peaks(0.3, 0.4, 1.0, zv)))   # never below a sample
    True
    """
    if not (math.isfinite(duration) and duration > 0.0):
        raise InputError(f"duration: must be a finite number > 0, got {duration!r}")
    lo_t, hi_t = bezier_profile.M_T_BOUNDS
    lo_p, hi_p = bezier_profile.M_P_BOUNDS
    if not (lo_t <= m_t <= hi_t and lo_p <= m_p <= hi_p):
        raise InputError(f"shape: (m_t, m_p) = ({m_t!r}, {m_p!r}) is outside the shape box")
    return kernel.unit_shaped_peaks(
        m_t, m_p, duration, shaper.amplitudes, shaper.times, normalized, refine
    )


def reference_unit_shaped_peaks(
    m_t: float,
    m_p: float,
    duration: float,
    shaper: Shaper,
    normalized: FloatArray | None = None,
    refine: bool = True,
) -> FloatArray:
    r"""The numpy reference of :func:`unit_shaped_peaks` (the tests compare the two).

    Not a runtime path: the planner and :class:`beztraj.shaping.ShapedTrajectory` use
    the compiled :func:`unit_shaped_peaks`. The same algorithm (described there), in
    numpy.

    Parameters and returns as :func:`unit_shaped_peaks`: the shape ``(m_t, m_p)``,
    the unshaped duration ``T`` (s, ``> 0``), the shaper; an array of shape (3,), the
    suprema of ``|qd|, |qdd|, |qddd|`` of the shaped unit move (1/s, 1/s², 1/s³).

    Examples
    --------
    >>> zv = make_shaper("zv", 150.8, 0.03)
    >>> p = reference_unit_shaped_peaks(0.3, 0.4, 1.0, zv)
    >>> bool(np.allclose(p, unit_shaped_peaks(0.3, 0.4, 1.0, zv), rtol=1e-12, atol=0.0))
    True
    """
    amps = np.array(shaper.amplitudes)
    times = np.array(shaper.times)
    scale = duration**-DERIVATIVE_ORDERS
    if amps.size == 1 or float(np.min(np.diff(times))) >= duration:
        # Separate copies: the largest impulse sets every peak.
        if normalized is None:
            normalized = kernel.normalized_peaks(m_t, m_p)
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
            d = bezier_profile.shape_derivatives(m_t, m_p, args, max_order)  # (R+1, impulses, M)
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
            refined, _ = bezier_profile.refine_maxima(
                evaluate_on(piece[cell]), lo, hi, start, order + 1
            )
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
