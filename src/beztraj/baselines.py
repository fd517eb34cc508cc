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
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from beztraj import profile
from beztraj.errors import InputError
from beztraj.motion import Motion, WrappedMotion, frozen_array
from beztraj.optimal.seven_segment import joint_timing
from beztraj.problem import as_limit, as_vector, make_problem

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

FloatArray = NDArray[np.float64]

_CONSTANT = 0
_HALF_SINE = 1

#: Normalized peaks S1, S2, S3 of ``10t^3 - 15t^4 + 6t^5`` on [0, 1]:
#: ``s' = 30 w^2`` with ``w = t(1-t)`` peaks at t = 1/2 (15/8);
#: ``s'' = 60 w sqrt(1-4w)`` peaks at w = 1/6 (10/sqrt 3);
#: ``s''' = 60 (1 - 6w)`` peaks at w = 0 (60).
QUINTIC_PEAKS = (15.0 / 8.0, 10.0 / math.sqrt(3.0), 60.0)
#: Normalized peaks of ``35t^4 - 84t^5 + 70t^6 - 20t^7``: ``s' = 140 w^3`` (35/16 at
#: t = 1/2); ``s'' = 420 w^2 sqrt(1-4w)`` peaks at w = 1/5 (84/(5 sqrt 5));
#: ``s''' = 840 w (1 - 5w)`` has |.| largest at w = 1/4 (105/2; 42 at w = 1/10).
SEPTIC_PEAKS = (35.0 / 16.0, 84.0 / (5.0 * math.sqrt(5.0)), 52.5)
_QUINTIC = np.array([0.0, 0.0, 0.0, 10.0, -15.0, 6.0])
_SEPTIC = np.array([0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0])


class UnboundedJerkError(ArithmeticError):
    """The motion's jerk is impulsive (acceleration jumps): it has no finite peak."""


# ------------------------------------------------------------------ 1-D kernels


def s_curve_timing(
    distance: float, max_velocity: float, max_acceleration: float, jerk_gain: float
) -> tuple[float, float, float, float, float]:
    r"""Phase durations of the symmetric time-optimal S-curve for ``distance > 0``.

    The acceleration phase is a jerk pulse of length ``t_j``, a constant-acceleration
    plateau ``t_a`` and a mirrored pulse; then a cruise ``t_c`` and the mirrored
    deceleration. A pulse raises the acceleration to ``a_p = g t_j``, where ``g`` is
    the jerk gain: ``J`` for constant jerk, ``2J/pi`` for a half-sine pulse of
    amplitude ``J``. Then ``v_p = a_p (t_j + t_a)`` and the phase covers
    ``v_p (2 t_j + t_a) / 2`` (its acceleration is symmetric). The largest
    feasible ``v_p`` gives the minimal time. The closed form is the ``optimal``
    family's (:func:`beztraj.optimal.seven_segment.joint_timing`).

    Parameters
    ----------
    distance : float
        ``|D| > 0``, position units.
    max_velocity, max_acceleration : float
        Limits, units/s, units/s².
    jerk_gain : float
        ``g``, units/s³.

    Returns
    -------
    t_j, t_a, t_c, v_p, a_p : float
        Pulse, plateau and cruise durations (s), peak velocity and acceleration.
        The duration is ``4 t_j + 2 t_a + t_c``.

    Examples
    --------
    >>> t_j, t_a, t_c, v_p, a_p = s_curve_timing(0.8, 1.24, 6.0, 80.0)
    >>> round(4 * t_j + 2 * t_a + t_c, 6), v_p, a_p
    (0.926828, 1.24, 6.0)
    """
    return joint_timing(distance, max_velocity, max_acceleration, jerk_gain)


def _segment_state(
    kind: NDArray[np.intp],
    amplitude: FloatArray,
    length: FloatArray,
    tau: FloatArray,
    p0: FloatArray,
    v0: FloatArray,
    a0: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    r"""Position, velocity, acceleration, jerk at ``tau`` into jerk segments; all shape (n,).

    Constant kind: jerk ``amplitude``. Half-sine kind: jerk
    ``amplitude sin(k tau)``, :math:`k = \pi / \text{length}`, integrated in closed form.
    """
    sine = kind == _HALF_SINE
    k = np.where(sine & (length > 0.0), math.pi / np.where(length > 0.0, length, 1.0), 1.0)
    kt = k * tau
    j_const = amplitude * np.ones_like(tau)
    a_const = a0 + amplitude * tau
    v_const = v0 + a0 * tau + amplitude * tau**2 / 2.0
    p_const = p0 + v0 * tau + a0 * tau**2 / 2.0 + amplitude * tau**3 / 6.0
    one_minus_cos = 2.0 * np.sin(kt / 2.0) ** 2  # no cancellation near 0
    j_sine = amplitude * np.sin(kt)
    a_sine = a0 + amplitude * one_minus_cos / k
    v_sine = v0 + a0 * tau + amplitude * (tau - np.sin(kt) / k) / k
    p_sine = (
        p0 + v0 * tau + a0 * tau**2 / 2.0 + amplitude * (tau**2 / 2.0 - one_minus_cos / k**2) / k
    )
    return (
        np.where(sine, p_sine, p_const),
        np.where(sine, v_sine, v_const),
        np.where(sine, a_sine, a_const),
        np.where(sine, j_sine, j_const),
    )


@dataclass(frozen=True)
class _JointProfile:
    """One joint in its own minimal time: jerk segments or a polynomial.

    ``evaluate`` returns the displacement from the start and its derivatives.
    ``peaks`` are certified suprema of |qd|, |qdd|, |qddd| (jerk may be ``nan``
    only internally, for an impulsive profile; the Motion never returns it).
    """

    duration: float
    peaks: tuple[float, float, float]
    breakpoints: tuple[float, ...]
    # Jerk segments (empty for polynomials):
    starts: FloatArray
    lengths: FloatArray
    kinds: NDArray[np.intp]
    amplitudes: FloatArray
    p0: FloatArray
    v0: FloatArray
    a0: FloatArray
    # Polynomial: displacement * s(t / duration) with monomial coefficients of s.
    displacement: float
    coefficients: FloatArray

    def evaluate(self, tau: FloatArray) -> FloatArray:
        """Displacement and derivatives at own times ``tau`` in [0, duration]; (4, n)."""
        if self.duration <= 0.0:
            return np.zeros((4,) + tau.shape)
        if self.coefficients.size:
            poly = np.polynomial.Polynomial(self.coefficients)
            x = tau / self.duration
            rows = [poly.deriv(r)(x) * self.displacement / self.duration**r for r in range(4)]
            return np.stack(rows)
        i = np.clip(np.searchsorted(self.starts, tau, side="right") - 1, 0, self.starts.size - 1)
        local = tau - self.starts[i]
        return np.stack(
            _segment_state(
                self.kinds[i],
                self.amplitudes[i],
                self.lengths[i],
                local,
                self.p0[i],
                self.v0[i],
                self.a0[i],
            )
        )


def _from_segments(
    sign: float,
    lengths: list[float],
    kinds: list[int],
    amplitudes: list[float],
    accel_jumps: list[float],
    peaks: tuple[float, float, float],
) -> _JointProfile:
    """Chain jerk segments from rest, scaling by the move's ``sign``."""
    length = np.array(lengths)
    kind = np.array(kinds, dtype=np.intp)
    amp = sign * np.array(amplitudes)
    jumps = sign * np.array(accel_jumps)
    starts = np.concatenate([[0.0], np.cumsum(length)[:-1]])
    p0 = np.zeros(length.size)
    v0 = np.zeros(length.size)
    a0 = np.zeros(length.size)
    p, v, a = 0.0, 0.0, 0.0
    for i in range(length.size):
        p0[i], v0[i], a0[i] = p, v, a + jumps[i]
        end = _segment_state(
            kind[i : i + 1],
            amp[i : i + 1],
            length[i : i + 1],
            length[i : i + 1],
            p0[i : i + 1],
            v0[i : i + 1],
            a0[i : i + 1],
        )
        p, v, a = float(end[0][0]), float(end[1][0]), float(end[2][0])
    duration = float(length.sum())
    cuts = tuple(sorted({float(x) for x in np.concatenate([starts, [duration]])}))
    return _JointProfile(
        duration, peaks, cuts, starts, length, kind, amp, p0, v0, a0, 0.0, np.zeros(0)
    )


def _rest_profile() -> _JointProfile:
    empty = np.zeros(0)
    return _JointProfile(
        0.0,
        (0.0, 0.0, 0.0),
        (),
        empty,
        empty,
        np.zeros(0, dtype=np.intp),
        empty,
        empty,
        empty,
        empty,
        0.0,
        empty,
    )


def _s_curve_joint(d: float, v: float, a: float, j: float, *, sine: bool) -> _JointProfile:
    if d == 0.0:
        return _rest_profile()
    gain = 2.0 * j / math.pi if sine else j
    t_j, t_a, t_c, v_p, a_p = s_curve_timing(abs(d), v, a, gain)
    kind = _HALF_SINE if sine else _CONSTANT
    lengths = [t_j, t_a, t_j, t_c, t_j, t_a, t_j]
    kinds = [kind, _CONSTANT, kind, _CONSTANT, kind, _CONSTANT, kind]
    amplitudes = [j, 0.0, -j, 0.0, -j, 0.0, j]
    return _from_segments(
        math.copysign(1.0, d), lengths, kinds, amplitudes, [0.0] * 7, (v_p, a_p, j)
    )


def _trapezoid_joint(d: float, v: float, a: float) -> _JointProfile:
    if d == 0.0:
        return _rest_profile()
    dist = abs(d)
    v_p = min(v, math.sqrt(dist * a))
    t_a = v_p / a
    t_c = max(0.0, dist / v_p - t_a)
    return _from_segments(
        math.copysign(1.0, d),
        [t_a, t_c, t_a],
        [_CONSTANT] * 3,
        [0.0] * 3,
        [a, -a, -a],
        (v_p, a, math.nan),
    )


def _polynomial_joint(
    d: float,
    v: float,
    a: float,
    j: float,
    coefficients: FloatArray,
    peaks: tuple[float, float, float],
) -> _JointProfile:
    if d == 0.0:
        return _rest_profile()
    duration = float(profile.duration_from_peaks(np.array(peaks), d, v, a, j))
    scale = abs(d)
    joint_peaks = (
        scale * peaks[0] / duration,
        scale * peaks[1] / duration**2,
        scale * peaks[2] / duration**3,
    )
    empty = np.zeros(0)
    return _JointProfile(
        duration,
        joint_peaks,
        (0.0, duration),
        empty,
        empty,
        np.zeros(0, dtype=np.intp),
        empty,
        empty,
        empty,
        empty,
        d,
        np.asarray(coefficients, dtype=np.float64),
    )


# ------------------------------------------------------------------ the motions


class _SynchronizedBaseline(Motion):
    """Joints in their own minimal times, stretched to the slowest (eq 18-20)."""

    __slots__ = ("start", "goal", "joint_durations", "sync_factors", "_joints", "_duration")

    #: ``False`` only for profiles whose jerk is impulsive.
    jerk_is_bounded: bool = True
    #: Profile name used by the CLI and the JSON output.
    name: str = ""

    start: FloatArray
    goal: FloatArray
    joint_durations: FloatArray
    sync_factors: FloatArray
    _joints: tuple[_JointProfile, ...]
    _duration: float

    def _init(self, start: FloatArray, goal: FloatArray, joints: list[_JointProfile]) -> None:
        durations = np.array([jp.duration for jp in joints])
        duration = float(durations.max())
        factors = durations / duration if duration > 0.0 else np.zeros_like(durations)
        set_ = object.__setattr__
        set_(self, "start", frozen_array(start))
        set_(self, "goal", frozen_array(goal))
        set_(self, "joint_durations", frozen_array(durations))
        set_(self, "sync_factors", frozen_array(factors))
        set_(self, "_joints", tuple(joints))
        set_(self, "_duration", duration)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable; cannot set {name!r}")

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

    def _evaluate(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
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
            _s_curve_joint(float(d), float(v), float(a), float(j), sine=self._sine_jerk)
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
    >>> round(s.duration, 6), s.peak_velocity.tolist(), s.peak_jerk.tolist()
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
    >>> round(s.duration, 6), s.peak_acceleration.tolist(), s.peak_jerk.tolist()
    (0.969638, [6.0], [80.0])
    """

    __slots__ = ()
    name = "sine-jerk"
    _sine_jerk = True


class _PolynomialBaseline(_SynchronizedBaseline):
    __slots__ = ()
    _coefficients: FloatArray = _QUINTIC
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
            _polynomial_joint(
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
    _coefficients = _SEPTIC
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
    jerk_is_bounded = False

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
            _trapezoid_joint(float(d), float(v), float(a))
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
        inner_cuts = getattr(self.inner, "breakpoints", np.array([0.0, self.inner.duration]))
        return frozen_array(np.asarray(inner_cuts) / self.factor)

    def _evaluate(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        q, qd, qdd, qddd = self.inner._evaluate(t * self.factor)
        c = self.factor
        return q, qd * c, qdd * c * c, qddd * c**3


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
