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

import numpy as np
from numpy.typing import ArrayLike, NDArray

from beztraj.optimal.segments import evaluate, knot_times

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


def _merged_knots(h: FloatArray, shifts: FloatArray) -> FloatArray:
    knots = knot_times(h)
    return np.unique((knots[None, :] + shifts[:, None]).ravel())


def _from_knots(knots: FloatArray, jerk0: FloatArray, snap: FloatArray) -> Profile:
    """Drop zero-length pieces (coincident shifted knots)."""
    h = np.diff(knots)
    keep = h > 0.0
    return h[keep], jerk0[keep] + 0.0, snap[keep] + 0.0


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
    knots = _merged_knots(length, shifts)
    starts = knots[:-1]
    # The shifted copies' jerk and snap at each new piece's middle: a start minus a
    # shift can round to just before an original knot and pick the wrong segment.
    mid = 0.5 * (starts + knots[1:])
    local = evaluate(length, j0, s, mid[None, :] - shifts[:, None])
    snap_piece = amp @ local[4]
    jerk_start = amp @ local[3] - snap_piece * (mid - starts)
    return _from_knots(knots, jerk_start, snap_piece)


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
    zero = np.zeros_like(seg)
    knots = _merged_knots(seg, np.array([0.0, length]))
    starts = knots[:-1]
    # The acceleration is continuous: its values at the starts give the new jerk; the
    # jerk is sampled at the pieces' middles (a start minus ``length`` can round to
    # just before an original knot).
    now = evaluate(seg, j0, zero, starts)
    before = evaluate(seg, j0, zero, starts - length)
    mid = 0.5 * (starts + knots[1:])
    snap = (evaluate(seg, j0, zero, mid)[3] - evaluate(seg, j0, zero, mid - length)[3]) / length
    return _from_knots(knots, (now[2] - before[2]) / length, snap)
