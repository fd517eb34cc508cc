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
them by Newton's method, as :func:`beztraj.bezier_profile.normalized_peaks` does for one
shape. Any other inner motion is sampled on each smooth piece and every sampled
local maximum is refined by golden-section search (:func:`certified_suprema`).

:func:`plan_shaped` re-optimizes the Bezier shape of the paper (eq 8-14) for the
*shaped* duration: the shaped peaks are lower than the unshaped ones, so the
unshaped motion may be faster than eq 14 allows before shaping. It minimizes
``T_u + t_last`` over ``(m_t, m_p, T_u)`` subject to the shaped peaks being within
the limits, then certifies the synchronized result by a final correction that
converges whichever limit binds (:func:`_certified_shaped`). The shaped peaks, the
duration search and the shape search (a grid and Nelder-Mead) are compiled
(:mod:`beztraj.kernel`, ``csrc/bz_shaped.c``): a 2-joint shaped plan takes tens of
milliseconds (``benchmarks/bench_shaped.py``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from beztraj import bezier_profile, kernel
from beztraj._types import BoolArray, FloatArray
from beztraj.errors import InputError
from beztraj.motion import Motion, WrappedMotion, frozen_array
from beztraj.planner import plan_validated
from beztraj.problem import Problem, make_problem
from beztraj.shapers import (
    SHAPER_NAMES,
    Shaper,
    certified_suprema,
    make_shaper,
    shaped_peaks,
    unit_shaped_peaks,
)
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
    "unit_shaped_peaks",
]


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
    problem : Problem, optional
        The planned problem, for ``joint_names`` and ``limits`` (set by
        :func:`plan_shaped`).

    Attributes
    ----------
    inner : Motion
    shaper : Shaper
    duration : float
        ``inner.duration + shaper.delay``, s.
    joint_names : tuple of str
        The problem's names, else ``j1 .. jN``.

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

    __slots__ = ("shaper", "_peaks", "_problem")

    shaper: Shaper
    _peaks: FloatArray
    _problem: Problem | None

    def __init__(self, inner: Motion, shaper: Shaper, problem: Problem | None = None) -> None:
        if not isinstance(inner, Motion):
            raise InputError(f"inner: must be a beztraj Motion, got {type(inner).__name__}")
        if not isinstance(shaper, Shaper):
            raise InputError(f"shaper: must be a Shaper, got {type(shaper).__name__}")
        object.__setattr__(self, "inner", inner)
        object.__setattr__(self, "shaper", shaper)
        object.__setattr__(self, "_problem", problem)
        if isinstance(inner, BezierMotion):
            peaks = _bezier_shaped_peaks(inner, shaper)
        else:
            peaks = certified_suprema(self, self.breakpoints)
        object.__setattr__(self, "_peaks", frozen_array(peaks))

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, length n_dof (the problem's, else ``j1 .. jN``)."""
        if self._problem is not None:
            return self._problem.joint_names
        return tuple(f"j{k + 1}" for k in range(self.n_dof))

    @property
    def limits(self) -> FloatArray | None:
        """The limits the plan kept, shape (3, n_dof), when planned by :func:`plan_shaped`."""
        p = self._problem
        if p is None:
            return None
        return frozen_array([p.max_velocity, p.max_acceleration, p.max_jerk])

    def plot(self, path: str | None = None, **kwargs: Any) -> Any:
        """Plot as :meth:`beztraj.trajectory.Trajectory.plot` does (needs the ``plot`` extra)."""
        import importlib

        # Imported here so that matplotlib stays out of the core.
        plots = importlib.import_module("beztraj.plots")
        return plots.plot_trajectory(self, path=path, **kwargs)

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
        inner = np.asarray(self.inner.breakpoints, dtype=np.float64)
        inner_cuts = np.union1d(inner, [0.0, self.inner.duration])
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
        start, _, _, _ = self.inner.evaluate_unchecked(np.zeros(1))
        goal, _, _, _ = self.inner.evaluate_unchecked(np.full(1, self.inner.duration + 1.0))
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

    def evaluate_unchecked(
        self, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """q, qd, qdd, qddd at trusted times ``t`` (:meth:`Motion.evaluate_unchecked`)."""
        q, *rates = self._sum(t, self.inner.evaluate_unchecked)
        lo, hi = self.position_extremes
        start, _, _, _ = self.inner.evaluate_unchecked(np.zeros(1))
        goal, _, _, _ = self.inner.evaluate_unchecked(np.full(1, self.inner.duration + 1.0))
        # Exact rest values at and beyond the ends (the sum of amplitudes is 1 only
        # to rounding); the sum of positive multiples of positions between start and
        # goal is between them in exact arithmetic, and clipping removes the rounding.
        q = np.where((t <= 0.0)[..., None], start[0], np.where(self._after(t), goal[0], q))
        qd, qdd, qddd = self._at_rest(t, rates)
        return np.clip(q, lo, hi), qd, qdd, qddd

    def rates_unchecked(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """qd, qdd, qddd at trusted times ``t`` (:meth:`Motion.rates_unchecked`)."""
        return self._at_rest(t, self._sum(t, self.inner.rates_unchecked))

    def _at_rest(
        self, t: FloatArray, rates: list[FloatArray]
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Exact zeros at and beyond both ends."""
        zero = (t <= 0.0)[..., None] | self._after(t)
        qd, qdd, qddd = (np.where(zero, 0.0, x) for x in rates)
        return qd, qdd, qddd

    def _after(self, t: FloatArray) -> BoolArray:
        out: BoolArray = (t >= self.duration)[..., None]
        return out

    def _sum(
        self, t: FloatArray, parts_at: Callable[[FloatArray], tuple[FloatArray, ...]]
    ) -> list[FloatArray]:
        """``sum_i A_i f(t - t_i)`` of every array ``parts_at`` gives, in impulse order."""
        out: list[FloatArray] = []
        for amp, shift in zip(self.shaper.amplitudes, self.shaper.times, strict=True):
            parts = parts_at(t - shift)
            out = (
                [amp * p for p in parts]
                if not out
                else [o + amp * p for o, p in zip(out, parts, strict=True)]
            )
        return out


# ----------------------------------------------------------------- re-optimization

#: The duration search stops when its feasible/infeasible bracket is this tight
#: (relative): far below the 6 digits any table prints.
_SEARCH_RTOL = kernel.SHAPED_SEARCH_RTOL
#: Nelder-Mead's stop: the simplex within this of its best shape (m_t, m_p) ...
_NM_XATOL = 1e-7
#: ... and of its best unshaped duration, s; or after this many iterations.
_NM_FATOL = 1e-11
_NM_MAXITER = 300


def _optimize_joint(
    distance: float,
    limits: FloatArray,
    shaper: Shaper,
    start_shape: tuple[float, float],
    upper: float,
) -> tuple[float, float, float]:
    """Search ``(m_t, m_p)`` minimizing the shaped duration of one joint.

    The objective (:func:`beztraj.kernel.shaped_objective`, compiled) is the smallest
    unshaped duration whose shaped peaks (:func:`unit_shaped_peaks` without the
    final refinement) are within the limits
    (:func:`beztraj.kernel.shortest_shaped_duration`), minimized by a coarse grid
    of shapes and three compiled Nelder-Mead runs; :func:`_certified_shaped`
    certifies the result.
    """
    unshaped_duration = kernel.shaped_objective(
        abs(distance),
        limits,
        shaper.amplitudes,
        shaper.times,
        (bezier_profile.M_T_BOUNDS, bezier_profile.M_P_BOUNDS),
    )

    # A coarse grid of shapes plus the plain optimum picks the basin; Nelder-Mead
    # polishes the best two (the objective is continuous but not smooth).
    candidates = [np.array(start_shape)] + [
        np.array([m_t, m_p]) for m_t in np.linspace(0.1, 0.6, 4) for m_p in np.linspace(0.1, 0.9, 5)
    ]
    scores = [unshaped_duration(x) for x in candidates]
    order = np.argsort(scores)
    best_x, best_t = candidates[int(order[0])], float(scores[int(order[0])])
    # The optimum often sits on a kink where two limits bind; a restart from the
    # best point (a fresh simplex) gets Nelder-Mead off a premature stop there.
    # (Compiled: scipy.optimize.minimize(method="Nelder-Mead") step for step.)
    starts = [candidates[int(i)] for i in order[:2]]
    for restart in range(len(starts) + 1):
        x0 = starts[restart] if restart < len(starts) else best_x
        x, value, _ = unshaped_duration.minimize(x0, _NM_XATOL, _NM_FATOL, _NM_MAXITER)
        if value < best_t:
            best_x, best_t = np.array(x), value
    m_t = float(np.clip(best_x[0], *bezier_profile.M_T_BOUNDS))
    m_p = float(np.clip(best_x[1], *bezier_profile.M_P_BOUNDS))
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
    problem: Problem | None = None,
) -> ShapedTrajectory:
    """The shaped motion at the shortest certified duration ``>= duration``.

    The final correction: the certified peaks of the motion with the common
    duration are checked against the limits; on an excess the duration is searched
    in ``[duration, feasible]`` by :func:`beztraj.kernel.shortest_shaped_duration`
    (root stretch and secant steps on the binding ratio, bisection as the
    safeguard) over the certified shaped peaks of every joint, where ``feasible``
    is the largest plain eq-14 duration of the joints' shapes: there every shaped
    peak is within its limit, as shaping never raises a peak (a convex
    combination). So it converges whichever limit binds. The motion returned
    certifies its own peaks again, with the same compiled kernel.
    """
    best, _ = kernel.shortest_shaped_duration(
        m_t,
        m_p,
        np.abs(goal - start),
        limits,
        shaper.amplitudes,
        shaper.times,
        (duration / (1.0 + _SEARCH_RTOL), feasible),
        duration,
        refine=True,
    )
    motion = ShapedTrajectory(BezierMotion(start, goal, m_t, m_p, best), shaper, problem)
    if float(np.max(motion.certified_peaks / limits)) > 1.0:  # pragma: no cover
        raise RuntimeError("plan_shaped: could not certify the shaped peaks")
    return motion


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
    joint_names: Sequence[str] | None = None,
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
    joint_names : sequence of str, optional
        Names of the result's joints; default ``j1 .. jN``.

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
    problem = make_problem(start, goal, max_velocity, max_acceleration, max_jerk, joint_names)
    if not isinstance(reoptimize, bool):
        raise InputError(f"reoptimize: must be True or False, got {reoptimize!r}")
    impulses = make_shaper(shaper, natural_frequency, damping_ratio)
    plain = plan_validated(problem)
    m_t = np.array(plain.m_t, dtype=np.float64)
    m_p = np.array(plain.m_p, dtype=np.float64)
    limits = np.stack([problem.max_velocity, problem.max_acceleration, problem.max_jerk])
    dist = problem.displacement
    if not reoptimize or plain.duration <= 0.0:
        return ShapedTrajectory(
            BezierMotion(problem.start, problem.goal, m_t, m_p, plain.duration), impulses, problem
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
    plain_durations = duration_from_peaks(kernel.normalized_peaks(m_t, m_p), dist, *limits)
    feasible = max(float(plain_durations.max()), duration)
    return _certified_shaped(
        problem.start, problem.goal, m_t, m_p, duration, feasible, impulses, limits, problem
    )
