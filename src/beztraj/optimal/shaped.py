r"""Shaped profiles in segment form: convolution with an impulse train or a moving average.

Both operations are convolutions with a non-negative kernel of unit mass, so they
never raise ``|v|``, ``|a|``, ``|j|`` (or ``|snap|``), keep the move rest to rest and
lengthen it by the kernel's length. They are exact on the segments of
:mod:`beztraj.optimal.segments`:

* an impulse train :math:`\sum_i A_i\,\delta(t - t_i)` (an input shaper, Singer &
  Seering 1990) gives :math:`j_s(t) = \sum_i A_i j(t - t_i)`, linear between the
  shifted knots;
* a moving average of length ``L`` of a bang-bang jerk gives the jerk
  :math:`(a(t) - a(t - L))/L` and the constant snap :math:`(j(t) - j(t - L))/L`
  between the shifted knots: the fourth stage of the moving-average cascade that
  makes the jerk continuous.

They build the vibration-constrained planner's always-feasible upper bound: the
7-segment profile (for a snap limit the cascade :func:`snap_cascade`: a 7-segment at
its best jerk, moving-averaged) convolved with a ZV shaper per nominal mode, and with
ZV shapers repeated until a band's residual bound holds.

Their float data leave the acceleration ``eps`` times its peak off zero where it
should be zero; through a cruise far longer than the ramps that never closes the
motion (1e-21 through 6e8 s: 1e-4 of position). :func:`close_cruises` cancels it,
and :func:`close_profile` scales a profile to its exact end position.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize_scalar

from beztraj._types import FloatArray, Profile
from beztraj.optimal.segments import knot_states
from beztraj.optimal.seven_segment import joint_timing, seven_segment

__all__ = [
    "base_profile",
    "cascade_jerk",
    "close_cruises",
    "close_profile",
    "convolve_impulses",
    "moving_average",
    "padded_profile",
    "snap_cascade",
    "zv_impulses",
]


def zv_impulses(natural_frequency: float, damping_ratio: float) -> tuple[FloatArray, FloatArray]:
    r"""The ZV shaper of a mode: amplitudes ``[1, K]/(1+K)`` at ``[0, pi/omega_d]``.

    :math:`K = \exp(-\xi\pi/\sqrt{1-\xi^2})` (Singer & Seering 1990); it cancels the
    mode's residual exactly, damped or not.

    Returns
    -------
    amplitudes, times : ndarray, shape (2,)
        Dimensionless (sum 1) and s.

    Examples
    --------
    >>> amp, times = zv_impulses(2 * np.pi, 0.0)
    >>> amp.tolist(), times.tolist()
    ([0.5, 0.5], [0.0, 0.5])
    """
    xi = damping_ratio
    k = np.exp(-xi * np.pi / np.sqrt(1.0 - xi * xi))
    amplitudes = np.array([1.0, k]) / (1.0 + k)
    wd = natural_frequency * np.sqrt(1.0 - xi * xi)
    return amplitudes, np.array([0.0, np.pi / wd])


def _as_integers(values: list[float]) -> tuple[list[int], int]:
    """Integers ``n_i`` and one exponent ``E`` with ``values[i] == n_i / 2**E`` exactly.

    Every finite float is an integer over a power of two, so sums and differences of
    the integers are exact; a quotient by ``2**E`` rounds correctly (Python's
    integer true division).
    """
    ratios = [x.as_integer_ratio() for x in values]
    exponent = max(d.bit_length() - 1 for _, d in ratios)
    return [n << (exponent - (d.bit_length() - 1)) for n, d in ratios], exponent


@dataclass(frozen=True)
class _Pieces:
    """The pieces between the shifted knots ``t_k + shift_m`` and where each copy is.

    Attributes
    ----------
    h : ndarray, shape (p,)
        Piece lengths, s, each the correctly rounded exact difference of two
        shifted knots (a piece of 1e-10 s at 1.5e11 s keeps its length; double-double
        absolute times lost 7e-12 of it).
    segment : ndarray of int, shape (m, p)
        For copy ``m``, the input segment at each piece (``-1`` before the start,
        ``n`` after the end).
    offset : ndarray, shape (m, p)
        Local time of each piece's start in that segment, s, correctly rounded (0
        outside the profile).
    remaining : ndarray, shape (m, p)
        Time from each piece's start to the end of that segment, s, correctly
        rounded (not ``h - offset``, which loses ``eps * h``: a window of 1.8e-9 s
        at the end of a 2 s segment lost 1e-7 of itself).
    """

    h: FloatArray
    segment: NDArray[np.intp]
    offset: FloatArray
    remaining: FloatArray


def _pieces(h: FloatArray, shifts: FloatArray) -> _Pieces:
    """Split the shifted copies of a profile into common pieces (see :class:`_Pieces`).

    The knot times and their shifts are exact integers (:func:`_as_integers`), so
    the events sort exactly and every length and local time is rounded once.
    """
    ints, exponent = _as_integers(h.tolist() + shifts.tolist())
    unit = 1 << exponent
    knots = list(itertools.accumulate(ints[: h.size], initial=0))
    shift_ints = ints[h.size :]
    events = sorted(k + m for m in shift_ints for k in knots)
    lengths = np.array([(b - a) / unit for a, b in itertools.pairwise(events)])
    n_pieces = len(events) - 1
    segment = np.empty((len(shift_ints), n_pieces), dtype=np.intp)
    offset = np.zeros((len(shift_ints), n_pieces))
    remaining = np.zeros((len(shift_ints), n_pieces))
    for m, shift in enumerate(shift_ints):
        for p in range(n_pieces):
            local = events[p] - shift
            k = bisect.bisect_right(knots, local) - 1
            # A piece lies in one segment (every shifted knot is an event); a piece
            # starting at the end knot is after the end.
            segment[m, p] = min(k, h.size)
            if 0 <= k < h.size:
                offset[m, p] = (local - knots[k]) / unit
                remaining[m, p] = (knots[k + 1] - local) / unit
    return _Pieces(lengths, segment, offset, remaining)


def _from_pieces(pieces: _Pieces, jerk0: FloatArray, snap: FloatArray) -> Profile:
    """Drop zero-length pieces (coincident shifted knots)."""
    keep = pieces.h > 0.0
    return pieces.h[keep], jerk0[keep] + 0.0, snap[keep] + 0.0


def _at_segment(values: FloatArray, segment: NDArray[np.intp]) -> FloatArray:
    """``values[segment]``, 0 before the start (``-1``) and after the end (``n``)."""
    return np.concatenate([[0.0], values, [0.0]])[segment + 1]


def convolve_impulses(
    h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike, amplitudes: ArrayLike, times: ArrayLike
) -> Profile:
    """Convolve one profile with the impulse train ``sum_i amplitudes[i] delta(t - times[i])``.

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (n,)
        The profile's segments.
    amplitudes, times : array_like, shape (m,)
        Impulse weights (``>= 0``, sum 1) and times (s, ``>= 0``).

    Returns
    -------
    h, jerk0, snap : ndarray, shape (n2,)
        The shaped profile, duration ``sum(h) + max(times)``.

    Examples
    --------
    >>> h, j, s = convolve_impulses([1.0, 1.0], [1.0, -1.0], [0.0, 0.0], [0.5, 0.5], [0.0, 0.5])
    >>> h.tolist(), j.tolist()
    ([0.5, 0.5, 0.5, 0.5, 0.5], [0.5, 1.0, 0.0, -1.0, -0.5])
    """
    length = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    amp = np.asarray(amplitudes, dtype=np.float64)
    shifts = np.asarray(times, dtype=np.float64)
    pieces = _pieces(length, shifts)
    seg_snap = _at_segment(s, pieces.segment)
    seg_jerk = _at_segment(j0, pieces.segment) + seg_snap * pieces.offset
    return _from_pieces(pieces, amp @ seg_jerk, amp @ seg_snap)


def moving_average(h: ArrayLike, jerk0: ArrayLike, length: float) -> Profile:
    """Moving average of length ``length`` s of a bang-bang jerk profile (``snap == 0``).

    Parameters
    ----------
    h, jerk0 : array_like, shape (n,)
        The profile's segments (piecewise-constant jerk).
    length : float
        ``L > 0``, s.

    Returns
    -------
    h, jerk0, snap : ndarray, shape (n2,)
        A profile with continuous, piecewise-linear jerk; duration ``sum(h) + L``.

    Examples
    --------
    >>> h, j, s = moving_average([1.0, 1.0], [1.0, -1.0], 0.5)
    >>> j.tolist(), s.tolist()
    ([0.0, 1.0, 1.0, -1.0, -1.0], [2.0, 0.0, -4.0, 0.0, 2.0])
    """
    seg = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    pieces = _pieces(seg, np.array([0.0, length]))
    (seg_now, seg_before), tau_now = pieces.segment, pieces.offset[0]
    level_now, level_before = _at_segment(j0, seg_now), _at_segment(j0, seg_before)
    # The jerk at a piece's start is the mean of the input jerk over the window
    # [t - L, t]: the partial segments at its ends and the whole ones between,
    # summed from segment lengths (a difference of accelerations would lose
    # ``eps * A / L`` to cancellation, and absolute times ``eps * T / L``).
    window = level_before * pieces.remaining[1] + level_now * tau_now
    for k in np.flatnonzero(seg_now - seg_before > 1):
        inner = slice(max(seg_before[k] + 1, 0), min(seg_now[k], seg.size))
        window[k] += math.fsum((j0[inner] * seg[inner]).tolist())
    jerk = np.where(seg_now == seg_before, level_now, window / length)
    return _from_pieces(pieces, jerk, (level_now - level_before) / length)


#: Jerks per decade of the grid :func:`cascade_jerk` starts from, and the decades it
#: spans below the smallest stationary point of the cascade's duration.
_CASCADE_GRID_PER_DECADE = 8
_CASCADE_GRID_MARGIN_DECADES = 1.0
#: Tolerance in ``log g`` of the bounded search that refines the best grid point.
_CASCADE_XATOL = 1e-12
#: The moving average's snap ``g / (g / S)`` may round a few ulps above ``S``; the
#: solver plans against limits ``1 - 1e-10`` below the given ones.
_SNAP_RTOL = 1e-12


def _cascade_timing(
    distance: float, max_velocity: float, max_acceleration: float, jerk: float, max_snap: float
) -> tuple[float, float]:
    """Duration and moving-average length of the cascade at 7-segment jerk ``jerk``.

    The moving average of length ``L`` of the 7-segment's jerk has the snap
    ``(j(t) - j(t - L)) / L``: at most ``g / L`` when every window of length ``L``
    meets jerks of one sign only, that is when the acceleration plateau ``t_a`` is at
    least ``L`` (``L = g / S``), else up to ``2 g / L`` (``L = 2 g / S``).
    """
    t_j, t_a, t_c, _, _ = joint_timing(distance, max_velocity, max_acceleration, jerk)
    length = jerk / max_snap if t_a >= jerk / max_snap else 2.0 * jerk / max_snap
    return 4.0 * t_j + 2.0 * t_a + t_c + length, length


def cascade_jerk(
    distance: float, max_velocity: float, max_acceleration: float, max_jerk: float, max_snap: float
) -> float:
    r"""The 7-segment jerk ``g <= J`` whose snap cascade is shortest.

    The cascade (:func:`snap_cascade`) lasts :math:`T_7(g) + L(g)` with ``L`` the
    moving average's length (``g / S`` or ``2 g / S``, see :func:`_cascade_timing`).
    At ``g = J`` it is the four-stage moving-average cascade; where ``J / S`` is long
    against the 7-segment (the jerk limit does not bind under a snap limit), a
    smaller ``g`` is far shorter (a move of 3e-5 m at ``J / S = 100`` s: 5.3 s instead
    of 101 s). The minimum over ``g`` is found on a logarithmic grid from below the
    duration's stationary points (``sqrt(A S)`` with an acceleration plateau,
    ``(S sqrt(V) / 2)^(2/3)`` with a cruise, ``(4 S^3 D / 27)^(1/4)`` with neither)
    up to ``J``, then refined by Brent's bounded search (scipy); ``J`` itself is always
    a candidate.

    Returns
    -------
    float
        ``0 < g <= J``, units/s³.

    Examples
    --------
    >>> cascade_jerk(0.8, 1.24, 6.0, 80.0, 5287.0)  # J / S = 15 ms is short
    80.0
    >>> bool(cascade_jerk(3e-5, 2e5, 0.53, 2.4e-3, 2.4e-5) < 2.4e-4)
    True
    """
    d, v, a, j, s = distance, max_velocity, max_acceleration, max_jerk, max_snap

    def duration(log_g: float) -> float:
        return _cascade_timing(d, v, a, math.exp(log_g), s)[0]

    stationary = (
        math.sqrt(a * s),
        (s * math.sqrt(v) / 2.0) ** (2.0 / 3.0),
        (4.0 * s**3 * d / 27.0) ** 0.25,
    )
    low = math.log(min(j, *stationary)) - _CASCADE_GRID_MARGIN_DECADES * math.log(10.0)
    high = math.log(j)
    count = max(2, math.ceil((high - low) / math.log(10.0) * _CASCADE_GRID_PER_DECADE) + 1)
    grid = [low + (high - low) * k / (count - 1) for k in range(count)]
    grid[-1] = high
    times = [duration(x) for x in grid]
    best = min(range(count), key=times.__getitem__)
    best_log, best_time = grid[best], times[best]
    # Brent's bounded search between the best grid point's neighbours (the duration
    # jumps where the plateau falls below L, so the grid's best is kept if better).
    left, right = grid[max(best - 1, 0)], grid[min(best + 1, count - 1)]
    if right > left:
        found = minimize_scalar(
            duration, bounds=(left, right), method="bounded", options={"xatol": _CASCADE_XATOL}
        )
        if float(found.fun) < best_time:
            best_log, best_time = float(found.x), float(found.fun)
    return j if best_log >= high else min(math.exp(best_log), j)


def snap_cascade(
    distance: float,
    max_velocity: float,
    max_acceleration: float,
    max_jerk: float,
    max_snap: float,
    duration: float | None = None,
) -> Profile:
    r"""A snap-limited rest-to-rest profile: the 7-segment at jerk ``g``, moving-averaged.

    ``g`` is :func:`cascade_jerk`; the moving average's length is ``g / S`` when that
    keeps the snap within ``S`` (an acceleration plateau of at least that length),
    else ``2 g / S``. Every peak is within its limit: the moving average never raises
    ``|v|``, ``|a|``, ``|j|``; its cruise is closed (:func:`close_cruises`). With
    ``duration`` (at least the cascade's own), the profile is time-scaled to it:
    :math:`t \to \lambda t` divides the jerk by :math:`\lambda^3` and the snap by
    :math:`\lambda^4`, and keeps the distance.

    Parameters
    ----------
    distance : float
        ``D > 0``, position units.
    max_velocity, max_acceleration, max_jerk, max_snap : float
        Limits ``> 0``, units/s ... units/s⁴.
    duration : float, optional
        s; ``None`` for the cascade's own duration.

    Returns
    -------
    h, jerk0, snap : ndarray, shape (n,)
        Continuous, piecewise-linear jerk.

    Raises
    ------
    ValueError
        If ``duration`` is below the cascade's own duration.

    Examples
    --------
    >>> h, j0, s = snap_cascade(0.8, 1.24, 6.0, 80.0, 5287.0)
    >>> round(float(h.sum()), 9), round(float(abs(s).max()), 6)
    (0.941959412, 5287.0)
    """
    d, v, a, s = distance, max_velocity, max_acceleration, max_snap
    g = cascade_jerk(d, v, a, max_jerk, s)
    h, j0, _ = seven_segment(d, v, a, g)
    keep = h > 0.0
    length = _cascade_timing(d, v, a, g, s)[1]
    profile = moving_average(h[keep], j0[keep], length)
    if float(np.max(np.abs(profile[2]))) > s * (1.0 + _SNAP_RTOL):  # pragma: no cover
        profile = moving_average(h[keep], j0[keep], 2.0 * g / s)  # rounding of t_a vs L
    if duration is not None:
        own = float(np.sum(profile[0]))
        if duration < own:
            raise ValueError(f"duration {duration!r} s is below the cascade's {own!r} s")
        scale = duration / own
        profile = profile[0] * scale, profile[1] / scale**3, profile[2] / scale**4
    return close_cruises(*profile)


#: A segment of zero jerk and snap whose acceleration is at most this fraction of the
#: profile's largest is a cruise meant at zero acceleration (a convolution's rounding
#: leaves ``eps`` times the peak there).
_CRUISE_RTOL = 1e-12


def close_cruises(h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike) -> Profile:
    r"""Cancel the rounding acceleration of each cruise: the profile then closes.

    A moving average or an impulse train leaves ``eps`` times the peak acceleration
    at the start of a cruise (the float data do not sum to zero exactly), and a
    cruise far longer than the ramps turns it into a velocity and a position that do
    not close (a residual of 1e-21 through 6e8 s: 1e-4 of position, 1e-8 of
    velocity at the end). Each such segment (zero jerk and snap, acceleration ``a``
    at its start within ``_CRUISE_RTOL`` of the peak) starts with a snap pulse
    :math:`\sigma, -\sigma` of two pieces of length ``q``, :math:`\sigma = -a /
    q^2`, which removes ``a`` to ``eps |a|``; ``q = min(h / 4, V / (2 A))`` with
    ``V``, ``A`` the peak velocity and acceleration before it (the jerk stays
    continuous and of order ``|a| / q``).

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (n,)
        One profile's segments.

    Returns
    -------
    h, jerk0, snap : ndarray, shape (n + 2 m,)
        ``m`` the cruises corrected.

    Examples
    --------
    A jerk pulse whose acceleration ends 5e-18 off zero, then a cruise of 1e6 s:

    >>> h, j, s = close_cruises([1.0, 1.0, 1e6], [1.0, -1.0, 0.0], [0.0, -1e-17, 0.0])
    >>> h.tolist(), float(knot_states(h, j, s)[2][-1])
    ([1.0, 1.0, 0.5, 0.5, 999999.0], 0.0)
    """
    seg = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    k = 0
    while k < seg.size:
        acc = knot_states(seg, j0, s)[2]
        peak = float(np.max(np.abs(acc)))
        cruise = (seg > 0.0) & (j0 == 0.0) & (s == 0.0) & (acc[:-1] != 0.0)
        cruise &= np.abs(acc[:-1]) <= _CRUISE_RTOL * peak
        cruise[:k] = False
        found = np.flatnonzero(cruise)
        if not found.size:
            break
        k = int(found[0])
        # Short against the cruise (the residual acts through the pulse) and no
        # shorter than the ramps' time scale ``V / A`` (the pulse's jerk is ``|a| /
        # quarter``): the velocity changes by ``|a| V / A``, ``eps`` of its peak.
        speed = float(np.max(np.abs(knot_states(seg[:k], j0[:k], s[:k])[1])))
        quarter = min(seg[k] / 4.0, 0.5 * speed / peak)
        sigma = -float(acc[k]) / quarter**2
        seg = np.concatenate([seg[:k], [quarter, quarter, seg[k] - 2.0 * quarter], seg[k + 1 :]])
        j0 = np.concatenate([j0[:k], [0.0, sigma * quarter, 0.0], j0[k + 1 :]])
        s = np.concatenate([s[:k], [sigma, -sigma, 0.0], s[k + 1 :]])
        k += 3
    return seg, j0, s


def close_profile(
    h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike, distance: float, rtol: float
) -> Profile | None:
    r"""A rest-to-rest profile scaled to end at ``distance``, its cruises closed.

    The switch-time recovery and the grid profile meet the end position to
    ``1e-12`` (seen up to 3.2e-12 of ``D`` on joints that time synchronization
    stretches far below their limits). Scaling jerk and snap by
    :math:`c = D / p(T)` (``p(T)`` from :func:`~beztraj.optimal.segments.knot_states`)
    scales every state, peak and modal residual by ``c`` (``|c - 1|`` a few
    ``1e-12``, inside the planner's margin of 1e-10 below the limits) and moves the
    end position to ``D``; :func:`close_cruises` then removes the rounding
    acceleration the scaling leaves on a cruise.

    Returns
    -------
    h, jerk0, snap : ndarray or None
        ``None`` when the profile already ends within ``rtol * D``, does not move
        forward, or the scaled one would not end nearer.

    Examples
    --------
    >>> h, j, s = close_profile([1.0, 1.0], [1.0, -1.0], [0.0, 0.0], 1.0 + 1e-12, 1e-14)
    >>> float(knot_states(h, j, s)[0][-1]) == 1.0 + 1e-12
    True
    """
    seg = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    end = float(knot_states(seg, j0, s)[0][-1])
    if abs(end - distance) <= rtol * distance or not end > 0.0:
        return None
    scale = distance / end
    closed = close_cruises(seg, j0 * scale, s * scale)
    # A joint that swings far beyond its distance has an end position that the
    # rounding of any scaled data moves by ``eps`` times the swing: keep the closer.
    if abs(float(knot_states(*closed)[0][-1]) - distance) >= abs(end - distance):
        return None
    return closed


def base_profile(distance: float, limits: Sequence[float], duration: float | None) -> Profile:
    """The 7-segment profile (``limits`` V, A, J), or with a snap S the :func:`snap_cascade`.

    The shaped fallback's base, of the minimal duration or of ``duration``.

    Examples
    --------
    >>> round(float(base_profile(0.8, (1.24, 6.0, 80.0), None)[0].sum()), 9)
    0.926827957
    """
    v_max, a_max, j_max = limits[:3]
    if len(limits) == 4:
        return snap_cascade(distance, v_max, a_max, j_max, limits[3], duration)
    h, j0, s = seven_segment(distance, v_max, a_max, j_max, duration)
    return h[h > 0.0], j0[h > 0.0], s[h > 0.0]


def padded_profile(profile: Profile, duration: float) -> Profile:
    """Rest before the rest-to-rest profile so that it lasts ``duration`` s.

    The rest comes first: the states are exactly zero there, and the profile then ends
    with its own end state and its own residual (a mode's state is zero until it moves).
    Resting *after* it would carry the end state's rounding over the rest: an end
    acceleration of 4e-16 units/s² over a 2348 s rest moved a joint 1e-9 off its goal
    (the long run's ``--family optimal-smooth --decades 2 --seed 54``).

    Examples
    --------
    >>> padded_profile((np.array([1.0]), np.array([1.0]), np.array([0.0])), 3.0)[0].tolist()
    [2.0, 1.0]
    """
    h, j0, s = profile
    rest = duration - float(np.sum(h))
    if rest <= 0.0:
        return profile
    return np.insert(h, 0, rest), np.insert(j0, 0, 0.0), np.insert(s, 0, 0.0)
