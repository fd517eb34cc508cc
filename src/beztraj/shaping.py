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
impulse time. Its peaks are certified: each smooth piece between the shifted
breakpoints is sampled, every sampled local maximum of ``|q_s^{(r)}|`` is refined
by golden-section search, and the supremum is the largest refined value.

:func:`plan_shaped` re-optimizes the Bezier shape of the paper (eq 8-14) for the
*shaped* duration: the shaped peaks are lower than the unshaped ones, so the
unshaped motion may be faster than eq 14 allows before shaping. It minimizes
``T_u + t_last`` over ``(m_t, m_p, T_u)`` subject to the certified shaped peaks
being within the limits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from beztraj import bezier_profile
from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.motion import Motion, WrappedMotion, frozen_array
from beztraj.planner import plan_problem
from beztraj.problem import make_problem
from beztraj.timing import duration_from_peaks
from beztraj.trajectory import BezierMotion

__all__ = [
    "SHAPER_NAMES",
    "BezierMotion",
    "ShapedTrajectory",
    "Shaper",
    "make_shaper",
    "plan_shaped",
    "shaped_peaks",
]


SHAPER_NAMES = ("zv", "zvd")
#: Samples per smooth piece when locating the maxima of a shaped derivative. A
#: piece is at most one unshaped duration long; the Bezier jerk has < 10 extrema
#: there, so neighbouring maxima are separated by many samples.
_SAMPLES_PER_PIECE = 257
#: Golden-section iterations: the bracket shrinks by 0.618^80 < 1e-16.
_GOLDEN_STEPS = 80
#: Relative margin added when the certified check stretches a searched duration.
_PEAK_RTOL = 1e-9
#: Samples of the normalized shaped motion in the (uncertified) search objective.
_SEARCH_SAMPLES = 1500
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
        :math:`\omega_n`, rad/s, ``> 0``.
    damping_ratio : float
        :math:`\xi`, ``0 <= xi < 1``.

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
    from beztraj.vibration import FlexibleBase  # validation only

    if name not in SHAPER_NAMES:
        raise InputError(f"shaper: must be one of {', '.join(SHAPER_NAMES)}, got {name!r}")
    mode = FlexibleBase(1.0, natural_frequency, damping_ratio)  # validates both numbers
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
    _, qd, qdd, qddd = motion.evaluate_unchecked(t)
    values = np.abs(np.stack([qd, qdd, qddd]))  # (3, pieces, samples, n_dof)
    best = values.max(axis=(1, 2))
    mid = values[:, :, 1:-1, :]
    is_max = (mid >= values[:, :, :-2, :]) & (mid >= values[:, :, 2:, :]) & (mid > 0.0)
    order, piece, sample, joint = np.nonzero(is_max)
    if order.size:
        lo = t[piece, sample]
        hi = t[piece, sample + 2]

        def abs_derivative(x: FloatArray) -> FloatArray:
            q = motion.evaluate_unchecked(x)
            rows = np.stack(q[1:])  # (3, m, n_dof)
            out: FloatArray = np.abs(rows[order, np.arange(order.size), joint])
            return out

        refined = _golden_max(abs_derivative, lo, hi)
        np.maximum.at(best, (order, joint), refined)
    out: FloatArray = np.asarray(best, dtype=np.float64)
    return out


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
        object.__setattr__(self, "_peaks", frozen_array(certified_suprema(self, self.breakpoints)))

    def __repr__(self) -> str:
        return (
            f"ShapedTrajectory(shaper={self.shaper.name!r}, n_dof={self.n_dof}, "
            f"duration={self.duration:.6g} s)"
        )

    @property
    def duration(self) -> float:
        """Shaped duration, s."""
        return self.inner.duration + self.shaper.delay

    @property
    def breakpoints(self) -> FloatArray:
        """Inner breakpoints shifted by every impulse time, s; shape (k,)."""
        inner = np.asarray(self.inner.breakpoints, dtype=np.float64)
        inner_cuts = np.union1d(inner, [0.0, self.inner.duration])
        cuts = (inner_cuts[None, :] + np.array(self.shaper.times)[:, None]).ravel()
        return frozen_array(np.unique(cuts))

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

    def evaluate_unchecked(
        self, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """q, qd, qdd, qddd at trusted times ``t`` (:meth:`Motion.evaluate_unchecked`)."""
        out = None
        for amp, shift in zip(self.shaper.amplitudes, self.shaper.times, strict=True):
            parts = self.inner.evaluate_unchecked(t - shift)
            out = (
                [amp * p for p in parts]
                if out is None
                else [o + amp * p for o, p in zip(out, parts, strict=True)]
            )
        assert out is not None  # a shaper has at least one impulse
        q, qd, qdd, qddd = out
        # Exact rest values at and beyond the ends (the sum of amplitudes is 1 only
        # to rounding).
        start, _, _, _ = self.inner.evaluate_unchecked(np.zeros(1))
        goal, _, _, _ = self.inner.evaluate_unchecked(np.full(1, self.inner.duration + 1.0))
        before = (t <= 0.0)[..., None]
        after = (t >= self.duration)[..., None]
        q = np.where(before, start[0], np.where(after, goal[0], q))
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
    >>> bool(np.all(p <= bezier_profile.normalized_peaks(0.3, 0.4)))
    True
    """
    t = np.linspace(0.0, duration + shaper.delay, n_samples)
    total = np.zeros((3, n_samples))
    for amp, shift in zip(shaper.amplitudes, shaper.times, strict=True):
        t_r = (t - shift) / duration
        inside = (t_r > 0.0) & (t_r < 1.0)
        d = bezier_profile.shape_derivatives(m_t, m_p, np.clip(t_r, 0.0, 1.0), max_order=3)[1:]
        total += amp * np.where(inside, d, 0.0)
    scale = duration ** -np.arange(1.0, 4.0)
    out: FloatArray = np.abs(total).max(axis=1) * scale
    return out


def _min_unshaped_duration(violation: object, upper: float) -> float:
    """Smallest ``T`` in ``(0, upper]`` with ``violation(T) <= 0``, by bisection-safe brentq.

    ``violation(upper) <= 0`` on entry. Returns a feasible ``T`` (``violation <= 0``).
    """
    g = violation
    lower = upper
    for _ in range(60):
        lower *= 0.8
        if g(lower) > 0.0:  # type: ignore[operator]
            break
    else:
        return lower
    from scipy.optimize import brentq  # here: plain plans need no scipy.optimize

    root = float(brentq(g, lower, upper, xtol=1e-13, rtol=4 * np.finfo(float).eps))
    step = max(abs(root), 1.0) * 1e-12
    while g(root) > 0.0:  # type: ignore[operator]
        root += step
        step *= 2.0
    return root


def _limits_violation(peaks: FloatArray, limits: FloatArray) -> float:
    return float(np.max(peaks / limits) - 1.0)


def _optimize_joint(
    distance: float,
    limits: FloatArray,
    shaper: Shaper,
    start_shape: tuple[float, float],
    upper: float,
) -> tuple[float, float, float]:
    """Search ``(m_t, m_p)`` minimizing the shaped duration of one joint (sampled peaks)."""
    dist = abs(distance)

    def unshaped_duration(x: FloatArray) -> float:
        m_t = float(np.clip(x[0], *bezier_profile.M_T_BOUNDS))
        m_p = float(np.clip(x[1], *bezier_profile.M_P_BOUNDS))
        s = bezier_profile.normalized_peaks(m_t, m_p)
        plain = float(duration_from_peaks(s, dist, *limits))

        def g(duration: float) -> float:
            return _limits_violation(dist * shaped_peaks(m_t, m_p, duration, shaper), limits)

        return _min_unshaped_duration(g, plain)

    # A coarse grid of shapes plus the plain optimum picks the basin; Nelder-Mead
    # polishes the best two (the objective is continuous but not smooth).
    candidates = [np.array(start_shape)] + [
        np.array([m_t, m_p]) for m_t in np.linspace(0.1, 0.6, 4) for m_p in np.linspace(0.1, 0.9, 5)
    ]
    scores = [unshaped_duration(x) for x in candidates]
    order = np.argsort(scores)
    best_x, best_t = candidates[int(order[0])], float(scores[int(order[0])])
    from scipy.optimize import minimize  # here: plain plans need no scipy.optimize

    for i in order[:2]:
        res = minimize(
            unshaped_duration,
            candidates[int(i)],
            method="Nelder-Mead",
            options={"xatol": 1e-6, "fatol": 1e-10, "maxiter": 300},
        )
        if res.fun < best_t:
            best_x, best_t = res.x, float(res.fun)
    m_t = float(np.clip(best_x[0], *bezier_profile.M_T_BOUNDS))
    m_p = float(np.clip(best_x[1], *bezier_profile.M_P_BOUNDS))
    return m_t, m_p, min(best_t, upper)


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
        Mode's :math:`\xi`, ``0 <= xi < 1``.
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
    # Certify: the shaped peaks of the final motion must be within the limits.
    for _ in range(20):
        shaped = ShapedTrajectory(
            BezierMotion(problem.start, problem.goal, m_t, m_p, duration), impulses
        )
        peaks = np.stack([shaped.peak_velocity, shaped.peak_acceleration, shaped.peak_jerk])
        ratio = float(np.max(peaks / limits))
        if ratio <= 1.0:
            return shaped
        # Sampled search peaks were slightly low: stretch by the excess and recheck.
        duration *= ratio ** (1.0 / 3.0) * (1.0 + _PEAK_RTOL)
    raise RuntimeError("plan_shaped: could not certify the shaped peaks")  # pragma: no cover
