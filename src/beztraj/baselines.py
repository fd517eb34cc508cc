r"""Baseline rest-to-rest profiles to compare the Bezier trajectory with.

Every class is a :class:`~beztraj.motion.Motion` that computes its own minimal
duration under per-joint velocity, acceleration and jerk limits, then synchronizes
the joints as the paper does (Han et al. 2026, eq 18-20): each joint is stretched in
time to the slowest one, ``q_k(t) = q_k^{own}(c_k t)`` with ``c_k = T_k / T``, so its
velocity, acceleration and jerk scale by ``c_k``, ``c_k^2``, ``c_k^3``.

* :class:`SCurve` -- the 7-segment constant-jerk S-curve, time-optimal for
  rest-to-rest moves under v/a/j limits (the profile Ruckig produces for one joint).
* :class:`SineJerkSCurve` -- symmetric S-curve whose jerk pulses are half sines
  ``J sin(pi t / T_j)``, with constant-acceleration and cruise phases as required.
* :class:`QuinticPolynomial`, :class:`SepticPolynomial` -- the rest-to-rest
  polynomials ``10t^3 - 15t^4 + 6t^5`` and ``35t^4 - 84t^5 + 70t^6 - 20t^7``
  time-scaled by eq 14 with closed-form peak coefficients.
* :class:`TrapezoidalVelocity` -- constant acceleration and cruise, no jerk limit.

Peaks are certified: they are closed-form suprema of the continuous motion.

The trapezoid's acceleration jumps, so its jerk is impulsive (Dirac pulses of
weight ``+-a_max``) and has no finite supremum. Its ``peak_jerk`` therefore raises
:class:`UnboundedJerkError` instead of returning a sentinel or ``inf``;
``jerk_is_bounded`` is ``False`` for it and ``True`` for every other profile, and
``at_time`` reports the regular part of its jerk (zero between the switches).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.baseline_joints import (
    QUINTIC,
    QUINTIC_PEAKS,
    SEPTIC,
    SEPTIC_PEAKS,
    JointProfile,
    polynomial_joint,
    s_curve_joint,
    trapezoid_joint,
)
from beztraj.errors import InputError
from beztraj.motion import Immutable, Motion, WrappedMotion, frozen_array
from beztraj.problem import as_limit, as_vector, make_problem
from beztraj.sync import time_synchronize

__all__ = [
    "BASELINE_NAMES",
    "make_baseline",
    "QuinticPolynomial",
    "SCurve",
    "SepticPolynomial",
    "SineJerkSCurve",
    "TimeScaled",
    "TrapezoidalVelocity",
    "UnboundedJerkError",
    "QUINTIC_PEAKS",
    "SEPTIC_PEAKS",
]


class UnboundedJerkError(ArithmeticError):
    """The motion's jerk is impulsive (acceleration jumps): it has no finite peak."""


# ------------------------------------------------------------------ the motions


class _SynchronizedBaseline(Immutable, Motion):
    """Joints in their own minimal times, stretched to the slowest (eq 18-20)."""

    __slots__ = ("start", "goal", "joint_durations", "sync_factors", "_joints", "_duration")

    #: Profile name used by the CLI and the JSON output.
    name: str = ""

    start: FloatArray
    goal: FloatArray
    joint_durations: FloatArray
    sync_factors: FloatArray
    _joints: tuple[JointProfile, ...]
    _duration: float

    def _init(self, start: FloatArray, goal: FloatArray, joints: list[JointProfile]) -> None:
        durations = np.array([jp.duration for jp in joints])
        duration, factors = time_synchronize(durations)
        set_ = object.__setattr__
        set_(self, "start", frozen_array(start))
        set_(self, "goal", frozen_array(goal))
        set_(self, "joint_durations", frozen_array(durations))
        set_(self, "sync_factors", frozen_array(factors))
        set_(self, "_joints", tuple(joints))
        set_(self, "_duration", float(duration))

    def __repr__(self) -> str:
        return f"{type(self).__name__}(n_dof={self.n_dof}, duration={self.duration:.6g} s)"

    @property
    def duration(self) -> float:
        """Synchronized duration ``T = max_k T_k``, s (eq 18)."""
        return self._duration

    @property
    def n_dof(self) -> int:
        """Number of joints."""
        return int(self.start.shape[0])

    def _peak(self, order: int) -> FloatArray:
        own = np.array([jp.peaks[order - 1] for jp in self._joints])
        return frozen_array(own * self.sync_factors**order)

    @property
    def peak_velocity(self) -> FloatArray:
        """Certified peak ``|qd|`` per joint after synchronization, units/s, shape (n_dof,)."""
        return self._peak(1)

    @property
    def peak_acceleration(self) -> FloatArray:
        """Certified peak ``|qdd|`` per joint, units/s², shape (n_dof,)."""
        return self._peak(2)

    @property
    def peak_jerk(self) -> FloatArray:
        """Certified peak ``|qddd|`` per joint, units/s³, shape (n_dof,)."""
        return self._peak(3)

    @property
    def breakpoints(self) -> FloatArray:
        """Times where some joint's jerk (or acceleration) is not smooth, s; shape (k,)."""
        cuts = [0.0, self.duration]
        for jp, c in zip(self._joints, self.sync_factors, strict=False):
            if c > 0.0:
                cuts.extend(x / c for x in jp.breakpoints)
        return frozen_array(np.unique(np.clip(cuts, 0.0, self.duration)))

    def evaluate_unchecked(
        self, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """q, qd, qdd, qddd at trusted times ``t`` (:meth:`Motion.evaluate_unchecked`)."""
        flat = t.ravel()
        out = np.zeros((4, flat.size, self.n_dof))
        moving = (flat >= 0.0) & (flat < self.duration)
        for k, (jp, c) in enumerate(zip(self._joints, self.sync_factors, strict=False)):
            if c <= 0.0:
                continue
            own = jp.evaluate(np.clip(flat * c, 0.0, jp.duration))
            scale = np.array([1.0, c, c * c, c**3])[:, None]
            out[:, :, k] = np.where(moving, own * scale, 0.0)
        dist = self.goal - self.start
        q = np.where(
            moving[:, None],
            self.start + out[0],
            np.where(flat[:, None] < 0.0, self.start, self.goal),
        )
        # A zero displacement stays exactly at the start.
        q = np.where(dist == 0.0, self.start, q)
        shape = t.shape + (self.n_dof,)
        return (
            q.reshape(shape),
            out[1].reshape(shape) + 0.0,
            out[2].reshape(shape) + 0.0,
            out[3].reshape(shape) + 0.0,
        )


class _SCurveFamily(_SynchronizedBaseline):
    """S-curves built phase by phase: constant jerk, or half-sine jerk pulses."""

    __slots__ = ()
    _sine_jerk: bool

    def __init__(
        self,
        start: ArrayLike,
        goal: ArrayLike,
        max_velocity: ArrayLike,
        max_acceleration: ArrayLike,
        max_jerk: ArrayLike,
    ) -> None:
        p = make_problem(start, goal, max_velocity, max_acceleration, max_jerk)
        joints = [
            s_curve_joint(float(d), float(v), float(a), float(j), sine=self._sine_jerk)
            for d, v, a, j in zip(
                p.displacement, p.max_velocity, p.max_acceleration, p.max_jerk, strict=False
            )
        ]
        self._init(p.start, p.goal, joints)


class SCurve(_SCurveFamily):
    """7-segment constant-jerk S-curve: time-optimal rest to rest under v/a/j limits.

    Parameters
    ----------
    start, goal : array_like, shape (n_dof,)
        Positions (rad, m, ...).
    max_velocity, max_acceleration, max_jerk : array_like, shape (n_dof,)
        Limits > 0, units/s, units/s², units/s³.

    Examples
    --------
    >>> s = SCurve([0.0], [0.8], [1.24], [6.0], [80.0])
    >>> round(s.duration, 6), s.peak_velocity.round(12).tolist(), s.peak_jerk.tolist()
    (0.926828, [1.24], [80.0])
    """

    __slots__ = ()
    name = "scurve"
    _sine_jerk = False


class SineJerkSCurve(_SCurveFamily):
    r"""Symmetric S-curve with half-sine jerk pulses :math:`J\sin(\pi t / T_j)`.

    Each pulse raises the acceleration by :math:`2 J T_j / \pi`; plateau and cruise
    phases appear when the acceleration or velocity limit is reached. The peak jerk
    is the jerk limit; the peak acceleration and velocity equal their limits when
    those limits are hit.

    Parameters
    ----------
    start, goal : array_like, shape (n_dof,)
        Positions.
    max_velocity, max_acceleration, max_jerk : array_like, shape (n_dof,)
        Limits > 0, units/s, units/s², units/s³.

    Examples
    --------
    >>> s = SineJerkSCurve([0.0], [0.8], [1.24], [6.0], [80.0])
    >>> round(s.duration, 6), s.peak_acceleration.round(12).tolist(), s.peak_jerk.tolist()
    (0.969638, [6.0], [80.0])
    """

    __slots__ = ()
    name = "sine-jerk"
    _sine_jerk = True


class _PolynomialBaseline(_SynchronizedBaseline):
    __slots__ = ()
    _coefficients: FloatArray = QUINTIC
    _peaks: tuple[float, float, float] = QUINTIC_PEAKS

    def __init__(
        self,
        start: ArrayLike,
        goal: ArrayLike,
        max_velocity: ArrayLike,
        max_acceleration: ArrayLike,
        max_jerk: ArrayLike,
    ) -> None:
        p = make_problem(start, goal, max_velocity, max_acceleration, max_jerk)
        joints = [
            polynomial_joint(
                float(d), float(v), float(a), float(j), self._coefficients, self._peaks
            )
            for d, v, a, j in zip(
                p.displacement, p.max_velocity, p.max_acceleration, p.max_jerk, strict=False
            )
        ]
        self._init(p.start, p.goal, joints)


class QuinticPolynomial(_PolynomialBaseline):
    r"""Rest-to-rest quintic :math:`10\tau^3 - 15\tau^4 + 6\tau^5`, time-scaled by eq 14.

    Zero velocity and acceleration at both ends; the jerk jumps from 0 to
    :math:`60 D/T^3` at the start (its peak). Normalized peaks: :data:`QUINTIC_PEAKS`.

    Examples
    --------
    >>> m = QuinticPolynomial([0.0], [0.8], [1.24], [6.0], [80.0])
    >>> round(m.duration, 6), round(float(m.peak_velocity[0]), 12)
    (1.209677, 1.24)
    """

    __slots__ = ()
    name = "quintic"


class SepticPolynomial(_PolynomialBaseline):
    r"""Rest-to-rest septic :math:`35\tau^4 - 84\tau^5 + 70\tau^6 - 20\tau^7`, time-scaled.

    Zero velocity, acceleration and jerk at both ends. Normalized peaks:
    :data:`SEPTIC_PEAKS`.

    Examples
    --------
    >>> m = SepticPolynomial([0.0], [0.8], [1.24], [6.0], [80.0])
    >>> round(m.duration, 6)
    1.41129
    """

    __slots__ = ()
    name = "septic"
    _coefficients = SEPTIC
    _peaks = SEPTIC_PEAKS


class TrapezoidalVelocity(_SynchronizedBaseline):
    """Trapezoidal velocity (bang-coast-bang acceleration): no jerk limit.

    Its acceleration jumps between ``0`` and ``+-a_max``, so the jerk is impulsive:
    :attr:`peak_jerk` raises :class:`UnboundedJerkError` and ``jerk_is_bounded`` is
    ``False``. ``at_time`` returns the jerk between the switches (zero).

    Parameters
    ----------
    start, goal : array_like, shape (n_dof,)
        Positions.
    max_velocity, max_acceleration : array_like, shape (n_dof,)
        Limits > 0, units/s, units/s².

    Examples
    --------
    >>> m = TrapezoidalVelocity([0.0], [0.8], [1.24], [6.0])
    >>> round(m.duration, 6), m.jerk_is_bounded
    (0.851828, False)
    """

    __slots__ = ()
    name = "trapezoid"

    @property
    def jerk_is_bounded(self) -> bool:
        """``False``: the acceleration jumps, so the jerk is impulsive."""
        return False

    def __init__(
        self,
        start: ArrayLike,
        goal: ArrayLike,
        max_velocity: ArrayLike,
        max_acceleration: ArrayLike,
    ) -> None:
        start_v = as_vector("start", start)
        n = start_v.shape[0]
        goal_v = as_vector("goal", goal, n)
        limits = [
            as_limit("max_velocity", max_velocity, n),
            as_limit("max_acceleration", max_acceleration, n),
        ]
        joints = [
            trapezoid_joint(float(d), float(v), float(a))
            for d, v, a in zip(goal_v - start_v, limits[0], limits[1], strict=False)
        ]
        self._init(start_v, goal_v, joints)

    @property
    def peak_jerk(self) -> FloatArray:
        """Not defined: the jerk is impulsive. Always raises :class:`UnboundedJerkError`."""
        raise UnboundedJerkError(
            "trapezoidal velocity has impulsive jerk (acceleration steps); no finite peak"
        )


class TimeScaled(WrappedMotion):
    """Any motion replayed uniformly faster or slower to a new duration.

    ``q(t) = inner.q(c t)`` with ``c = inner.duration / duration``: velocity scales by
    ``c``, acceleration by ``c^2``, jerk by ``c^3`` (eq 20). Used to compare profiles
    at a common duration (the paper's 1 s, §4.2); the limits are not re-checked.

    Parameters
    ----------
    inner : Motion
        Motion to replay, with ``duration > 0``.
    duration : float
        New duration, s, ``> 0``.

    Examples
    --------
    >>> m = TimeScaled(SCurve([0.0], [0.8], [1.24], [6.0], [80.0]), 1.0)
    >>> m.duration, round(float(m.peak_velocity[0]), 6)
    (1.0, 1.149267)
    """

    __slots__ = ("_duration", "factor")

    _duration: float
    factor: float

    def __init__(self, inner: Motion, duration: float) -> None:
        if not isinstance(inner, Motion) or inner.duration <= 0.0:
            raise InputError("inner: must be a Motion with duration > 0")
        if (
            isinstance(duration, bool)
            or not isinstance(duration, (int, float, np.floating))
            or not math.isfinite(float(duration))
            or float(duration) <= 0.0
        ):
            raise InputError(f"duration: must be a finite number > 0, got {duration!r}")
        object.__setattr__(self, "inner", inner)
        object.__setattr__(self, "_duration", float(duration))
        object.__setattr__(self, "factor", inner.duration / float(duration))

    @property
    def duration(self) -> float:
        """New duration, s."""
        return self._duration

    @property
    def peak_velocity(self) -> FloatArray:
        """Certified peak ``|qd|``, units/s, shape (n_dof,)."""
        return frozen_array(self.inner.peak_velocity * self.factor)

    @property
    def peak_acceleration(self) -> FloatArray:
        """Certified peak ``|qdd|``, units/s², shape (n_dof,)."""
        return frozen_array(self.inner.peak_acceleration * self.factor**2)

    @property
    def peak_jerk(self) -> FloatArray:
        """Certified peak ``|qddd|``, units/s³, shape (n_dof,)."""
        return frozen_array(self.inner.peak_jerk * self.factor**3)

    @property
    def breakpoints(self) -> FloatArray:
        """Breakpoints of the inner motion, rescaled, s."""
        return frozen_array(np.asarray(self.inner.breakpoints) / self.factor)

    def evaluate_unchecked(
        self, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """q, qd, qdd, qddd at trusted times ``t`` (:meth:`Motion.evaluate_unchecked`)."""
        q, qd, qdd, qddd = self.inner.evaluate_unchecked(t * self.factor)
        c = self.factor
        return q, qd * c, qdd * c * c, qddd * c**3

    def rates_unchecked(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """qd, qdd, qddd at trusted times ``t`` (:meth:`Motion.rates_unchecked`)."""
        qd, qdd, qddd = self.inner.rates_unchecked(t * self.factor)
        c = self.factor
        return qd * c, qdd * c * c, qddd * c**3


#: Profile names, in the order tables list them.
BASELINE_NAMES = ("scurve", "sine-jerk", "quintic", "septic", "trapezoid")


def make_baseline(
    name: str,
    start: ArrayLike,
    goal: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
) -> Motion:
    """Build the baseline called ``name`` (one of :data:`BASELINE_NAMES`).

    ``max_jerk`` is validated but not used by ``"trapezoid"``.

    Examples
    --------
    >>> make_baseline("septic", [0.0], [1.0], [1.0], [1.0], [1.0]).n_dof
    1
    """
    problem = make_problem(start, goal, max_velocity, max_acceleration, max_jerk)
    args = (problem.start, problem.goal, problem.max_velocity, problem.max_acceleration)
    if name == "trapezoid":
        return TrapezoidalVelocity(*args)
    classes: dict[str, type[SCurve | SineJerkSCurve | _PolynomialBaseline]] = {
        "scurve": SCurve,
        "sine-jerk": SineJerkSCurve,
        "quintic": QuinticPolynomial,
        "septic": SepticPolynomial,
    }
    if name not in classes:
        raise InputError(f"name: must be one of {', '.join(BASELINE_NAMES)}, got {name!r}")
    return classes[name](*args, problem.max_jerk)
