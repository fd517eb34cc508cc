r"""One joint of a baseline profile in its own minimal time (the 1-D kernels of :mod:`.baselines`).

Closed forms: the S-curve's phase durations (:func:`s_curve_timing`), its jerk
segments and their states, the trapezoid, and the rest-to-rest polynomials
time-scaled by eq 14. Every peak is a certified (closed-form) supremum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from beztraj._types import FloatArray
from beztraj.optimal.seven_segment import joint_timing
from beztraj.timing import duration_from_peaks

__all__ = [
    "CONSTANT_JERK",
    "HALF_SINE_JERK",
    "JointProfile",
    "QUINTIC",
    "QUINTIC_PEAKS",
    "SEPTIC",
    "SEPTIC_PEAKS",
    "polynomial_joint",
    "rest_profile",
    "s_curve_joint",
    "s_curve_timing",
    "trapezoid_joint",
]

CONSTANT_JERK = 0
HALF_SINE_JERK = 1

#: Normalized peaks S1, S2, S3 of ``10t^3 - 15t^4 + 6t^5`` on [0, 1]:
#: ``s' = 30 w^2`` with ``w = t(1-t)`` peaks at t = 1/2 (15/8);
#: ``s'' = 60 w sqrt(1-4w)`` peaks at w = 1/6 (10/sqrt 3);
#: ``s''' = 60 (1 - 6w)`` peaks at w = 0 (60).
QUINTIC_PEAKS = (15.0 / 8.0, 10.0 / math.sqrt(3.0), 60.0)
#: Normalized peaks of ``35t^4 - 84t^5 + 70t^6 - 20t^7``: ``s' = 140 w^3`` (35/16 at
#: t = 1/2); ``s'' = 420 w^2 sqrt(1-4w)`` peaks at w = 1/5 (84/(5 sqrt 5));
#: ``s''' = 840 w (1 - 5w)`` has |.| largest at w = 1/4 (105/2; 42 at w = 1/10).
SEPTIC_PEAKS = (35.0 / 16.0, 84.0 / (5.0 * math.sqrt(5.0)), 52.5)
QUINTIC = np.array([0.0, 0.0, 0.0, 10.0, -15.0, 6.0])
SEPTIC = np.array([0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0])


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
    >>> round(4 * t_j + 2 * t_a + t_c, 6), round(v_p, 12), round(a_p, 12)
    (0.926828, 1.24, 6.0)
    """
    return joint_timing(distance, max_velocity, max_acceleration, jerk_gain)


def segment_state(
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
    sine = kind == HALF_SINE_JERK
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
class JointProfile:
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
            segment_state(
                self.kinds[i],
                self.amplitudes[i],
                self.lengths[i],
                local,
                self.p0[i],
                self.v0[i],
                self.a0[i],
            )
        )


def from_segments(
    sign: float,
    lengths: list[float],
    kinds: list[int],
    amplitudes: list[float],
    accel_jumps: list[float],
    peaks: tuple[float, float, float],
) -> JointProfile:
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
        end = segment_state(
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
    return JointProfile(
        duration, peaks, cuts, starts, length, kind, amp, p0, v0, a0, 0.0, np.zeros(0)
    )


def rest_profile() -> JointProfile:
    """A joint that does not move: zero duration, zero peaks."""
    empty = np.zeros(0)
    return JointProfile(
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


def s_curve_joint(d: float, v: float, a: float, j: float, *, sine: bool) -> JointProfile:
    """The 7-segment S-curve of displacement ``d`` (constant or half-sine jerk pulses)."""
    if d == 0.0:
        return rest_profile()
    gain = 2.0 * j / math.pi if sine else j
    t_j, t_a, t_c, v_p, a_p = s_curve_timing(abs(d), v, a, gain)
    kind = HALF_SINE_JERK if sine else CONSTANT_JERK
    lengths = [t_j, t_a, t_j, t_c, t_j, t_a, t_j]
    kinds = [kind, CONSTANT_JERK, kind, CONSTANT_JERK, kind, CONSTANT_JERK, kind]
    amplitudes = [j, 0.0, -j, 0.0, -j, 0.0, j]
    return from_segments(
        math.copysign(1.0, d), lengths, kinds, amplitudes, [0.0] * 7, (v_p, a_p, j)
    )


def trapezoid_joint(d: float, v: float, a: float) -> JointProfile:
    """The trapezoidal velocity profile of displacement ``d`` (no jerk limit)."""
    if d == 0.0:
        return rest_profile()
    dist = abs(d)
    v_p = min(v, math.sqrt(dist * a))
    t_a = v_p / a
    t_c = max(0.0, dist / v_p - t_a)
    return from_segments(
        math.copysign(1.0, d),
        [t_a, t_c, t_a],
        [CONSTANT_JERK] * 3,
        [0.0] * 3,
        [a, -a, -a],
        (v_p, a, math.nan),
    )


def polynomial_joint(
    d: float,
    v: float,
    a: float,
    j: float,
    coefficients: FloatArray,
    peaks: tuple[float, float, float],
) -> JointProfile:
    """A rest-to-rest polynomial of displacement ``d``, time-scaled by eq 14."""
    if d == 0.0:
        return rest_profile()
    duration = float(duration_from_peaks(np.array(peaks), d, v, a, j))
    scale = abs(d)
    joint_peaks = (
        scale * peaks[0] / duration,
        scale * peaks[1] / duration**2,
        scale * peaks[2] / duration**3,
    )
    empty = np.zeros(0)
    return JointProfile(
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
