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

Every function but the two ``synchronized_*`` ones broadcasts its arguments (shape
``(...)``, e.g. one entry per joint or per problem of a batch); those take arrays
of one shape (``ValueError`` otherwise). All trust the values: limits finite and
``> 0``, distances finite and ``>= 0``. The closed forms run in the compiled kernel
(``csrc/bz_seven.c``); ``tests/test_optimal_segments.py`` checks their durations
against Ruckig's and their end states and certified peaks over twelve decades.

Rounding: the profile is planned against ``V`` and ``A`` times ``1 - LIMIT_MARGIN``
(16 ulps) and the peak velocity and acceleration it reports are the closed form's
times ``1 + PEAK_ROUNDING`` (8 ulps): the exact motion of the float segments stays a
few ulps from the closed form, so the reported peaks bound its suprema and never
exceed a limit. The duration is about 4e-15 (relative) longer than the exact
optimum's.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

import beztraj._ckernel as _ckernel
from beztraj._types import FloatArray

#: The velocity and acceleration limits are planned against times ``1 - LIMIT_MARGIN``.
LIMIT_MARGIN: float = _ckernel.SEVEN_LIMIT_MARGIN
#: Reported peak velocity and acceleration: the closed form's times ``1 + PEAK_ROUNDING``.
PEAK_ROUNDING: float = _ckernel.SEVEN_PEAK_ROUNDING

__all__ = [
    "LIMIT_MARGIN",
    "PEAK_ROUNDING",
    "SEGMENT_COUNT",
    "joint_timing",
    "seven_segment",
    "segments_from_timing",
    "synchronized_profile",
    "synchronized_timing",
    "time_optimal_timing",
    "timing_of_duration",
]

Timing = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]

#: Segments of the profile: pulse, plateau, pulse, cruise, pulse, plateau, pulse.
SEGMENT_COUNT = 7


def _flat_columns(*arrays: ArrayLike) -> tuple[tuple[int, ...], list[FloatArray]]:
    """The arrays broadcast together, as contiguous float64 columns; and their shape."""
    columns = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in arrays))
    shape = columns[0].shape
    return shape, [np.ascontiguousarray(x).reshape(-1) for x in columns]


def time_optimal_timing(
    distance: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    jerk_gain: ArrayLike,
) -> Timing:
    r"""Phase durations of the time-optimal symmetric S-curve, vectorized (compiled).

    A jerk pulse raises the acceleration to ``a_p = g t_j``, where ``g`` is the
    jerk gain (``J`` for constant jerk). Then ``v_p = a_p (t_j + t_a)`` and the
    acceleration phase covers ``v_p (2 t_j + t_a) / 2``. Three cases, in order: the
    velocity limit is reached (cruise ``t_c >= 0``); else the acceleration limit
    (``D = v_p (t_j + v_p / A)``, its stable root); else neither (``D = 2 g t_j^3``).
    Evaluated by the compiled kernel (``csrc/bz_seven.c``).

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
    >>> round(float(4 * t_j + 2 * t_a + t_c), 9), round(float(v_p), 12), round(float(a_p), 12)
    (0.926827957, 1.24, 6.0)
    """
    shape, (d, v, a, g) = _flat_columns(distance, max_velocity, max_acceleration, jerk_gain)
    out = np.empty((5, d.size))
    _ckernel.seven_segment_timing(d, v, a, g, None, out)
    t_j, t_a, t_c, v_p, a_p = (row.reshape(shape) for row in out)
    return t_j, t_a, t_c, v_p, a_p


def joint_timing(
    distance: float, max_velocity: float, max_acceleration: float, jerk_gain: float
) -> tuple[float, float, float, float, float]:
    """:func:`time_optimal_timing` of one joint, as floats (the same compiled closed form).

    Examples
    --------
    >>> [round(x, 9) for x in joint_timing(0.8, 1.24, 6.0, 80.0)]
    [0.075, 0.131666667, 0.363494624, 1.24, 6.0]
    """
    return _ckernel.seven_segment_timing_one(
        float(distance), float(max_velocity), float(max_acceleration), float(jerk_gain)
    )


def timing_of_duration(
    distance: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    duration: ArrayLike,
) -> Timing:
    r"""Phase durations of the 7-segment profile of a given duration ``T >= T_min`` (compiled).

    The profile keeps full jerk ``J`` and lowers the cruise velocity to the ``V'``
    whose time-optimal profile under ``(V', A, J)`` lasts ``T``:

    - ``V' >= A^2/J`` (acceleration plateau): ``T = D/V' + V'/A + A/J``, the smaller
      root of a quadratic;
    - ``V' < A^2/J``: ``T = D/V' + 2 sqrt(V'/J)``; with ``w = sqrt(V')`` the smaller
      positive root of :math:`w^3 - (T\sqrt J/2) w^2 + D\sqrt J/2`: with
      :math:`\beta = T\sqrt J/2` and :math:`u = 1/w`, the *largest* root of
      :math:`u^3 - (\beta/d) u + 1/d` by Viete's trigonometric form (no
      cancellation, from a tiny root to the double root :math:`2\beta/3`), then two
      Newton steps that are refused when they do not reduce the residual.

    ``T`` is decreasing in ``V' <= v_p``; at ``V' = A^2/J`` both forms give
    ``D J / A^2 + 2 A / J``. The cruise fills the rest of ``T``, so the durations sum
    to ``T``; the end position matches ``D`` to rounding. Where ``T`` is not above the
    time-optimal duration the time-optimal profile is returned.

    Parameters
    ----------
    distance : array_like
        ``|D| >= 0``.
    max_velocity, max_acceleration, max_jerk : array_like
        ``V, A, J > 0``.
    duration : array_like
        ``T``, s.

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
    shape, (d, v, a, j, big_t) = _flat_columns(
        distance, max_velocity, max_acceleration, max_jerk, duration
    )
    out = np.empty((5, d.size))
    _ckernel.seven_segment_timing(d, v, a, j, big_t, out)
    t_j, t_a, t_c, v_p, a_p = (row.reshape(shape) for row in out)
    return t_j, t_a, t_c, v_p, a_p


def synchronized_timing(
    distance: FloatArray,
    max_velocity: FloatArray,
    max_acceleration: FloatArray,
    max_jerk: FloatArray,
) -> tuple[Timing, FloatArray, FloatArray]:
    """Time-synchronized 7-segment timings of ``N`` problems of ``n`` joints (compiled).

    Each joint's time-optimal duration, each problem's common duration (the largest)
    and every joint's :func:`timing_of_duration` of it, in one pass.

    Parameters
    ----------
    distance, max_velocity, max_acceleration, max_jerk : ndarray, shape (N, n)
        ``|D| >= 0`` and the limits ``> 0``, all of one shape.

    Returns
    -------
    timing : tuple of ndarray, shape (N, n)
        ``t_j, t_a, t_c, v_p, a_p`` of the synchronized profiles.
    own_durations : ndarray, shape (N, n)
        Each joint's time-optimal duration, s.
    durations : ndarray, shape (N,)
        The common durations, s.

    Examples
    --------
    >>> timing, own, common = synchronized_timing(
    ...     np.array([[0.8, 0.4]]), np.full((1, 2), 1.24), np.full((1, 2), 6.0),
    ...     np.full((1, 2), 80.0))
    >>> round(float(common[0]), 9), round(float(4 * timing[0][0, 1] + 2 * timing[1][0, 1]
    ...     + timing[2][0, 1]), 9)
    (0.926827957, 0.926827957)
    """
    d, v, a, j = (
        np.ascontiguousarray(x, dtype=np.float64)
        for x in (distance, max_velocity, max_acceleration, max_jerk)
    )
    shape = d.shape
    out = np.empty((5, d.size))
    own = np.empty(shape)
    common = np.empty(shape[0])
    _ckernel.seven_segment_sync(d, v, a, j, out, own, common)
    t_j, t_a, t_c, v_p, a_p = (row.reshape(shape) for row in out)
    return (t_j, t_a, t_c, v_p, a_p), own, common


def synchronized_profile(
    distance: FloatArray,
    max_velocity: FloatArray,
    max_acceleration: FloatArray,
    max_jerk: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, float]:
    """One problem's time-synchronized 7-segment profiles (compiled, one pass).

    :func:`synchronized_timing` of one problem, written as its segments.

    Parameters
    ----------
    distance, max_velocity, max_acceleration, max_jerk : ndarray, shape (n,)
        ``|D| >= 0`` and the limits ``> 0``, float64, all of one shape.

    Returns
    -------
    h, jerk0 : ndarray, shape (n, 7)
        Segment durations (s) and jerks (units/s³), as :func:`segments_from_timing`.
    peaks : ndarray, shape (4, n)
        Certified suprema of ``|v|, |a|, |j|, |snap|`` (closed form).
    own_durations : ndarray, shape (n,)
        Each joint's time-optimal duration, s.
    duration : float
        The common duration, s.

    Examples
    --------
    >>> h, jerk0, peaks, own, common = synchronized_profile(
    ...     np.array([0.8, 0.4]), np.full(2, 1.24), np.full(2, 6.0), np.full(2, 80.0))
    >>> round(common, 9), [round(float(x), 9) for x in h.sum(axis=1)], float(peaks[0, 0]) < 1.24
    (0.926827957, [0.926827957, 0.926827957], True)
    """
    n = distance.size
    segments = np.empty((2, n, SEGMENT_COUNT))
    peaks = np.empty((4, n))
    own = np.empty(n)
    duration = _ckernel.seven_segment_plan(
        distance, max_velocity, max_acceleration, max_jerk, segments, peaks, own
    )
    return segments[0], segments[1], peaks, own, duration


def segments_from_timing(
    t_j: ArrayLike, t_a: ArrayLike, t_c: ArrayLike, max_jerk: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The seven segments of a symmetric S-curve, in the form of :mod:`~beztraj.optimal.segments`.

    Returns
    -------
    h, jerk0, snap : ndarray, shape (..., 7)
        Durations ``[t_j, t_a, t_j, t_c, t_j, t_a, t_j]`` (s), jerk ``J * [1, 0, -1,
        0, -1, 0, 1]`` (zero jerk where the move is zero) and zero snap; written by
        the compiled kernel, which writes a synchronized plan's segments the same way.

    Examples
    --------
    >>> h, jerk0, snap = segments_from_timing(0.1, 0.2, 0.3, 5.0)
    >>> h.tolist(), jerk0.tolist()
    ([0.1, 0.2, 0.1, 0.3, 0.1, 0.2, 0.1], [5.0, 0.0, -5.0, 0.0, -5.0, 0.0, 5.0])
    """
    shape, (tj, ta, tc, jm) = _flat_columns(t_j, t_a, t_c, max_jerk)
    segments = np.empty((2, tj.size, SEGMENT_COUNT))
    _ckernel.seven_segment_segments(tj, ta, tc, jm, segments)
    h, jerk0 = (x.reshape(shape + (SEGMENT_COUNT,)) for x in segments)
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
