r"""The time-optimal 7-segment (bang-bang jerk) rest-to-rest profile, in closed form, vectorized.

For a rest-to-rest move of ``D >= 0`` under ``|v| <= V``, ``|a| <= A``,
``|j| <= J`` the time-optimal motion is symmetric: a jerk pulse ``+J`` of length
``t_j``, an acceleration plateau ``t_a``, a pulse ``-J``, a cruise ``t_c`` and the
mirror image. It is a cascade of three moving averages of lengths ``D/V``,
``V/A``, ``A/J`` when those are ordered (the shorter stages shrink otherwise);
the duration is ``4 t_j + 2 t_a + t_c``. This is the profile Ruckig returns for
one joint at rest.

:func:`timing_of_duration` gives the profile of a *given* duration
``T >= T_min`` under the same limits, for time synchronization: the same shape
with a lower cruise velocity ``V' <= V`` chosen so that the duration is ``T``
(full jerk, the acceleration plateau only while ``V' >= A^2/J``).

Every function broadcasts its arguments (shape ``(...)``, e.g. one entry per
joint or per problem of a batch) and trusts them: limits finite and ``> 0``,
distances finite and ``>= 0``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from beztraj._compat import cbrt
from beztraj._types import FloatArray

__all__ = [
    "SEGMENT_COUNT",
    "joint_timing",
    "joint_timing_of_duration",
    "seven_segment",
    "segments_from_timing",
    "time_optimal_timing",
    "timing_of_duration",
]

Timing = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]

#: Segments of the profile: pulse, plateau, pulse, cruise, pulse, plateau, pulse.
SEGMENT_COUNT = 7
#: Jerk sign of each segment (times ``J``); plateaus and cruise have zero jerk.
_JERK_SIGNS = np.array([1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 1.0])
#: Newton steps that polish the closed-form cubic root of :func:`timing_of_duration`
#: (the trigonometric formula is accurate to a few ulp away from a double root;
#: two steps take it to rounding).
_NEWTON_POLISH = 2


def time_optimal_timing(
    distance: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    jerk_gain: ArrayLike,
) -> Timing:
    r"""Phase durations of the time-optimal symmetric S-curve, vectorized.

    A jerk pulse raises the acceleration to ``a_p = g t_j``, where ``g`` is the
    jerk gain (``J`` for constant jerk; :mod:`beztraj.baselines` also uses ``2J/pi``
    for half-sine pulses of amplitude ``J``). Then ``v_p = a_p (t_j + t_a)`` and the
    acceleration phase covers ``v_p (2 t_j + t_a) / 2``. Three cases, in order: the
    velocity limit is reached (cruise ``t_c >= 0``); else the acceleration limit
    (``D = v_p (t_j + v_p / A)``); else neither (``D = 2 g t_j^3``).

    Parameters
    ----------
    distance : array_like
        ``|D| >= 0``, position units.
    max_velocity, max_acceleration, jerk_gain : array_like
        ``V``, ``A`` (units/s, units/s²) and ``g`` (units/s³), ``> 0``.

    Returns
    -------
    t_j, t_a, t_c, v_p, a_p : ndarray
        Pulse, plateau and cruise durations (s), peak velocity and acceleration;
        the broadcast shape of the inputs. All zero where ``distance == 0``.

    Examples
    --------
    The Table 4 stage (0.8 m; 1.24 m/s, 6 m/s², 80 m/s³):

    >>> t_j, t_a, t_c, v_p, a_p = time_optimal_timing(0.8, 1.24, 6.0, 80.0)
    >>> round(float(4 * t_j + 2 * t_a + t_c), 9), float(v_p), float(a_p)
    (0.926827957, 1.24, 6.0)
    """
    d, v, a, g = np.broadcast_arrays(
        *(
            np.asarray(x, dtype=np.float64)
            for x in (distance, max_velocity, max_acceleration, jerk_gain)
        )
    )
    # Velocity reached: the pulse and plateau that reach V under A and g.
    plateau = v * g >= a * a
    t_j1 = np.where(plateau, a / g, np.sqrt(v / g))
    t_a1 = np.where(plateau, v / a - a / g, 0.0)
    a_p1 = g * t_j1
    accel_distance = v * (2.0 * t_j1 + t_a1) / 2.0
    cruise = 2.0 * accel_distance <= d
    with np.errstate(divide="ignore", invalid="ignore"):
        t_c1 = (d - 2.0 * accel_distance) / v
        # Acceleration reached, no cruise: v_p^2 / A + t_j v_p - D = 0 (stable root).
        t_j2 = a / g
        v_p2 = 2.0 * d / (t_j2 + np.sqrt(t_j2 * t_j2 + 4.0 * d / a))
        t_a2 = v_p2 / a - t_j2
    accel = ~cruise & (t_a2 >= 0.0)
    # Neither: D = 2 g t_j^3.
    t_j3 = np.cbrt(d / (2.0 * g))
    t_j = np.where(cruise, t_j1, np.where(accel, t_j2, t_j3))
    t_a = np.where(cruise, t_a1, np.where(accel, t_a2, 0.0))
    t_c = np.where(cruise, t_c1, 0.0)
    v_p = np.where(cruise, v, np.where(accel, v_p2, g * t_j3 * t_j3))
    a_p = np.where(cruise, a_p1, np.where(accel, a, g * t_j3))
    rest = d <= 0.0
    zero = np.zeros_like(d)
    return (
        np.where(rest, zero, t_j),
        np.where(rest, zero, np.maximum(t_a, 0.0)),
        np.where(rest, zero, np.maximum(t_c, 0.0)),
        np.where(rest, zero, v_p),
        np.where(rest, zero, a_p),
    )


def _smaller_cubic_root(b: FloatArray, d: FloatArray) -> FloatArray:
    r"""The smaller positive root of :math:`x^3 + b x^2 + d` for ``b < 0 < d`` (when real).

    With :math:`\beta = -b` and :math:`u = 1/x` the cubic becomes
    :math:`u^3 - (\beta/d) u + 1/d = 0`, whose *largest* root the trigonometric form
    gives without cancellation (Viete):

    .. math::

        x = \frac{\sqrt{3d/\beta}}{2\cos(\varphi/3)},\qquad
        \cos\varphi = -\frac{3}{2\beta}\sqrt{3d/\beta},

    accurate from a tiny root :math:`\sqrt{d/\beta}` (a very long duration) to the
    double root :math:`2\beta/3`; where rounding puts :math:`\cos\varphi` below
    -1 the double root is returned. Newton steps that do not reduce the residual are
    refused.
    """
    beta = -b
    scale = np.sqrt(3.0 * d / beta)
    phi = np.arccos(np.clip(-1.5 * scale / beta, -1.0, 1.0))
    root = scale / (2.0 * np.cos(phi / 3.0))
    residual = root * root * (root - beta) + d
    for _ in range(_NEWTON_POLISH):
        slope = root * (3.0 * root - 2.0 * beta)
        with np.errstate(divide="ignore", invalid="ignore"):
            trial = root - residual / slope
        trial_residual = trial * trial * (trial - beta) + d
        better = np.isfinite(trial) & (np.abs(trial_residual) < np.abs(residual))
        root = np.where(better, trial, root)
        residual = np.where(better, trial_residual, residual)
    return root


def timing_of_duration(
    distance: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    duration: ArrayLike,
    own: Timing | None = None,
) -> Timing:
    r"""Phase durations of the 7-segment profile of a given duration ``T >= T_min``.

    The profile keeps full jerk ``J`` and lowers the cruise velocity to the ``V'``
    whose time-optimal profile under ``(V', A, J)`` lasts ``T``:

    - ``V' >= A^2/J`` (acceleration plateau): ``T = D/V' + V'/A + A/J``, the smaller
      root of a quadratic;
    - ``V' < A^2/J``: ``T = D/V' + 2 sqrt(V'/J)``; with ``w = sqrt(V')`` the smaller
      positive root of :math:`w^3 - (T\sqrt J/2) w^2 + D\sqrt J/2`.

    The cruise fills the rest of ``T``, so the durations sum to ``T``; the end
    position matches ``D`` to rounding. Where ``T`` is below the time-optimal
    duration the time-optimal profile is returned.

    Parameters
    ----------
    distance : array_like
        ``|D| >= 0``.
    max_velocity, max_acceleration, max_jerk : array_like
        ``V, A, J > 0``.
    duration : array_like
        ``T``, s.
    own : tuple of ndarray, optional
        :func:`time_optimal_timing` of the same joints, if the caller has it.

    Returns
    -------
    t_j, t_a, t_c, v_p, a_p : ndarray
        As :func:`time_optimal_timing`.

    Examples
    --------
    >>> t_j, t_a, t_c, v_p, a_p = timing_of_duration(0.8, 1.24, 6.0, 80.0, 1.2)
    >>> round(float(4 * t_j + 2 * t_a + t_c), 12), round(float(v_p), 6)
    (1.2, 0.807779)
    """
    d, v, a, j, duration_t = np.broadcast_arrays(
        *(
            np.asarray(x, dtype=np.float64)
            for x in (distance, max_velocity, max_acceleration, max_jerk, duration)
        )
    )
    if own is None:
        own = time_optimal_timing(d, v, a, j)
    own_duration = 4.0 * own[0] + 2.0 * own[1] + own[2]
    slower = (duration_t > own_duration) & (d > 0.0)
    span = duration_t - a / j
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = np.maximum(span * span - 4.0 * d / a, 0.0)
        v_plateau = 2.0 * d / (span + np.sqrt(disc))
        root_j = np.sqrt(j)
        w = _smaller_cubic_root(-duration_t * root_j / 2.0, d * root_j / 2.0)
    # T is decreasing in V' <= v_p; at V' = A^2/J both forms give D J / A^2 + 2 A / J
    # (a plateau is possible only if the time-optimal profile reaches A^2/J).
    use_plateau = (own[3] >= a * a / j) & (duration_t < d * j / (a * a) + 2.0 * a / j)
    v_new = np.where(use_plateau, v_plateau, w * w)
    v_new = np.minimum(np.where(np.isfinite(v_new) & (v_new > 0.0), v_new, own[3]), own[3])
    t_j = np.where(use_plateau, a / j, np.sqrt(v_new / j))
    t_a = np.where(use_plateau, v_new / a - a / j, 0.0)
    t_c = np.maximum(duration_t - 4.0 * t_j - 2.0 * t_a, 0.0)
    a_p = j * t_j
    return (
        np.where(slower, t_j, own[0]),
        np.where(slower, np.maximum(t_a, 0.0), own[1]),
        np.where(slower, t_c, own[2]),
        np.where(slower, v_new, own[3]),
        np.where(slower, a_p, own[4]),
    )


def joint_timing(
    distance: float, max_velocity: float, max_acceleration: float, jerk_gain: float
) -> tuple[float, float, float, float, float]:
    """:func:`time_optimal_timing` for one joint in float arithmetic (the few-joint path).

    The same closed form, case by case, without array overhead; it agrees with
    the array function to an ulp (the cube root is the C library's).

    Examples
    --------
    >>> [round(x, 9) for x in joint_timing(0.8, 1.24, 6.0, 80.0)]
    [0.075, 0.131666667, 0.363494624, 1.24, 6.0]
    """
    d, v, a, g = distance, max_velocity, max_acceleration, jerk_gain
    if d <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    if v * g >= a * a:
        t_j, t_a = a / g, v / a - a / g
    else:
        t_j, t_a = math.sqrt(v / g), 0.0
    accel_distance = v * (2.0 * t_j + t_a) / 2.0
    if 2.0 * accel_distance <= d:
        return t_j, max(t_a, 0.0), max((d - 2.0 * accel_distance) / v, 0.0), v, g * t_j
    t_j = a / g
    v_p = 2.0 * d / (t_j + math.sqrt(t_j * t_j + 4.0 * d / a))
    t_a = v_p / a - t_j
    if t_a >= 0.0:
        return t_j, t_a, 0.0, v_p, a
    t_j = cbrt(d / (2.0 * g))
    return t_j, 0.0, 0.0, g * t_j * t_j, g * t_j


def joint_timing_of_duration(
    distance: float,
    max_velocity: float,
    max_acceleration: float,
    max_jerk: float,
    duration: float,
    own: tuple[float, float, float, float, float] | None = None,
) -> tuple[float, float, float, float, float]:
    """:func:`timing_of_duration` for one joint in float arithmetic (the few-joint path).

    Examples
    --------
    >>> t_j, t_a, t_c, v_p, a_p = joint_timing_of_duration(0.8, 1.24, 6.0, 80.0, 1.2)
    >>> round(4 * t_j + 2 * t_a + t_c, 12), round(v_p, 6)
    (1.2, 0.807779)
    """
    d, v, a, j, big_t = distance, max_velocity, max_acceleration, max_jerk, duration
    if own is None:
        own = joint_timing(d, v, a, j)
    if d <= 0.0 or big_t <= 4.0 * own[0] + 2.0 * own[1] + own[2]:
        return own
    use_plateau = own[3] >= a * a / j and big_t < d * j / (a * a) + 2.0 * a / j
    if use_plateau:
        span = big_t - a / j
        v_new = 2.0 * d / (span + math.sqrt(max(span * span - 4.0 * d / a, 0.0)))
    else:
        root_j = math.sqrt(j)
        w = _smaller_cubic_root_one(-big_t * root_j / 2.0, d * root_j / 2.0)
        v_new = w * w
    if not (math.isfinite(v_new) and v_new > 0.0):
        v_new = own[3]
    v_new = min(v_new, own[3])
    t_j = a / j if use_plateau else math.sqrt(v_new / j)
    t_a = v_new / a - a / j if use_plateau else 0.0
    return t_j, max(t_a, 0.0), max(big_t - 4.0 * t_j - 2.0 * t_a, 0.0), v_new, j * t_j


def _smaller_cubic_root_one(b: float, d: float) -> float:
    """:func:`_smaller_cubic_root` of floats (the few-joint path)."""
    beta = -b
    scale = math.sqrt(3.0 * d / beta)
    phi = math.acos(min(max(-1.5 * scale / beta, -1.0), 1.0))
    root = scale / (2.0 * math.cos(phi / 3.0))
    residual = root * root * (root - beta) + d
    for _ in range(_NEWTON_POLISH):
        slope = root * (3.0 * root - 2.0 * beta)
        if slope == 0.0:
            break
        trial = root - residual / slope
        trial_residual = trial * trial * (trial - beta) + d
        if not (math.isfinite(trial) and abs(trial_residual) < abs(residual)):
            break
        root, residual = trial, trial_residual
    return root


def segments_from_timing(
    t_j: ArrayLike, t_a: ArrayLike, t_c: ArrayLike, max_jerk: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The seven segments of a symmetric S-curve, in the form of :mod:`~beztraj.optimal.segments`.

    Returns
    -------
    h, jerk0, snap : ndarray, shape (..., 7)
        Durations ``[t_j, t_a, t_j, t_c, t_j, t_a, t_j]`` (s), jerk ``J * [1, 0, -1,
        0, -1, 0, 1]`` (zero jerk where the move is zero) and zero snap.

    Examples
    --------
    >>> h, jerk0, snap = segments_from_timing(0.1, 0.2, 0.3, 5.0)
    >>> h.tolist(), jerk0.tolist()
    ([0.1, 0.2, 0.1, 0.3, 0.1, 0.2, 0.1], [5.0, 0.0, -5.0, 0.0, -5.0, 0.0, 5.0])
    """
    tj, ta, tc, jm = np.broadcast_arrays(
        *(np.asarray(x, dtype=np.float64) for x in (t_j, t_a, t_c, max_jerk))
    )
    h = np.stack([tj, ta, tj, tc, tj, ta, tj], axis=-1)
    moving = (tj > 0.0)[..., None]
    jerk0 = np.where(moving, jm[..., None] * _JERK_SIGNS, 0.0) + 0.0
    return h, jerk0, np.zeros_like(h)


def seven_segment(
    distance: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    duration: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The 7-segment profile's segments: time-optimal, or of a given ``duration``.

    Parameters
    ----------
    distance : array_like
        ``|D| >= 0``, position units.
    max_velocity, max_acceleration, max_jerk : array_like
        Limits ``> 0``.
    duration : array_like, optional
        ``T`` s; ``None`` for the time-optimal profile (see :func:`timing_of_duration`).

    Returns
    -------
    h, jerk0, snap : ndarray, shape (..., 7)
        See :func:`segments_from_timing`.

    Examples
    --------
    >>> h, jerk0, snap = seven_segment([0.8, 0.0], 1.24, 6.0, 80.0)
    >>> [round(float(x), 9) for x in h.sum(axis=-1)]
    [0.926827957, 0.0]
    """
    if duration is None:
        t_j, t_a, t_c, _, _ = time_optimal_timing(
            distance, max_velocity, max_acceleration, max_jerk
        )
    else:
        t_j, t_a, t_c, _, _ = timing_of_duration(
            distance, max_velocity, max_acceleration, max_jerk, duration
        )
    return segments_from_timing(t_j, t_a, t_c, max_jerk)
