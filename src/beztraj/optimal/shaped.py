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
7-segment profile (with a moving average for a snap limit) convolved with a ZV
shaper per nominal mode, and with ZV shapers repeated until a band's residual bound
holds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from beztraj.double_double import two_sum

__all__ = ["convolve_impulses", "moving_average", "zv_impulses"]

FloatArray = NDArray[np.float64]
Profile = tuple[FloatArray, FloatArray, FloatArray]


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


def _knot_times_dd(h: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Knot times ``t_k = sum(h[:k])`` in double-double (high and low parts), shape (n + 1,).

    A difference of two knot times is then accurate relative to the difference
    itself, not to the move's length: a piece of 1e-21 s at 1e5 s keeps its length.
    """
    hi, lo = [0.0], [0.0]
    for length in h.tolist():
        total, error = two_sum(hi[-1], length)
        hi.append(total)
        lo.append(lo[-1] + error)
    return two_sum(np.array(hi), np.array(lo))


@dataclass(frozen=True)
class _Pieces:
    """The pieces between the shifted knots ``t_k + shift_m`` and where each copy is.

    Attributes
    ----------
    h : ndarray, shape (p,)
        Piece lengths, s, from double-double differences of the shifted knots (exact
        relative to the piece, so a short piece late in a long move keeps its length).
    segment : ndarray of int, shape (m, p)
        For copy ``m``, the input segment at each piece (``-1`` before the start,
        ``n`` after the end).
    offset : ndarray, shape (m, p)
        Local time of each piece's start in that segment, s, clipped to ``[0, h]``.
    remaining : ndarray, shape (m, p)
        Time from each piece's start to the end of that segment, s, clipped to
        ``[0, h]``: from the segment's end knot, exact relative to itself (not
        ``h - offset``, which loses ``eps * h``: a window of 1.8e-9 s at the end of a
        2 s segment lost 1e-7 of itself).
    """

    h: FloatArray
    segment: NDArray[np.intp]
    offset: FloatArray
    remaining: FloatArray


def _local_time(
    start_hi: FloatArray,
    start_lo: FloatArray,
    shifts: FloatArray,
    hi: FloatArray,
    lo: FloatArray,
    segment: NDArray[np.intp],
) -> FloatArray:
    """``(start - shift_m) - t_segment`` per copy and piece, shape (m, p), by error-free sums.

    Exact but for the final rounding: the knot difference and the shift cancel
    without losing the move's length (``start`` and ``t`` double-double).
    """
    knot_diff, knot_err = two_sum(np.broadcast_to(start_hi, segment.shape), -hi[segment])
    offset, shift_err = two_sum(knot_diff, -np.broadcast_to(shifts[:, None], segment.shape))
    return offset + ((knot_err + shift_err) + (start_lo[None, :] - lo[segment]))


def _pieces(h: FloatArray, shifts: FloatArray) -> _Pieces:
    """Split the shifted copies of a profile into common pieces (see :class:`_Pieces`)."""
    hi, lo = _knot_times_dd(h)
    ev_hi, ev_err = two_sum(hi[None, :], shifts[:, None])
    # Renormalized (|low| at most half an ulp of high) so that sorting by the high
    # parts first orders the sums themselves.
    ev_hi, ev_lo = two_sum(ev_hi, lo[None, :] + ev_err)
    order = np.lexsort((ev_lo.ravel(), ev_hi.ravel()))
    e_hi, e_lo = ev_hi.ravel()[order], ev_lo.ravel()[order]
    lengths = (e_hi[1:] - e_hi[:-1]) + (e_lo[1:] - e_lo[:-1])
    # Each copy's segment holds the piece's middle. A first guess from the high parts
    # can be off by a segment shorter than ``eps * T`` (a start minus a shift rounds);
    # the exact local time of the middle then moves it to the right one.
    middle = e_hi[:-1] + 0.5 * lengths
    segment = np.searchsorted(hi, middle[None, :] - shifts[:, None], side="right") - 1
    # Pieces of zero length are dropped later; a piece moves one way only (a centre
    # within rounding of a knot could otherwise flip between its two segments).
    movable = np.broadcast_to(lengths > 0.0, segment.shape)
    moved = np.zeros(segment.shape, dtype=np.intp)
    for _ in range(h.size + 2):
        inside = np.clip(segment, 0, h.size)
        offset = _local_time(e_hi[:-1], e_lo[:-1], shifts, hi, lo, inside)
        # Each side is judged from its own knot, where the local time is exact.
        ahead = _local_time(e_hi[:-1], e_lo[:-1], shifts, hi, lo, np.clip(segment + 1, 0, h.size))
        down = movable & (moved <= 0) & (segment >= 0) & (offset + 0.5 * lengths < 0.0)
        up = movable & (moved >= 0) & (segment < h.size) & (ahead + 0.5 * lengths >= 0.0)
        if not (down.any() or up.any()):
            break
        step = up.astype(np.intp) - down.astype(np.intp)
        segment = segment + step
        moved = moved + step
    seg_length = np.append(h, 0.0)[inside]
    offset = np.clip(offset, 0.0, seg_length)
    remaining = np.clip(-ahead, 0.0, seg_length)
    return _Pieces(np.maximum(lengths, 0.0), segment, offset, remaining)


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
