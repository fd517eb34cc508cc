r"""Eq 14 in one place: the time scales of a joint move and its minimal duration.

A joint moving ``|D|`` under limits ``v, a, j`` with a shape of normalized peaks
``S_1, S_2, S_3`` needs

.. math:: T = \max\left(\frac{|D| S_1}{v},\ \sqrt{\frac{|D| S_2}{a}},\
          \sqrt[3]{\frac{|D| S_3}{j}}\right)
        = \max\left(c_1 S_1,\ c_2 S_2^{1/2},\ c_3 S_3^{1/3}\right),

with the time scales :math:`c_1 = |D|/v`, :math:`c_2 = \sqrt{|D|/a}`,
:math:`c_3 = \sqrt[3]{|D|/j}` (:func:`time_scales`). :class:`JointMoves` is the record
every shape solver takes: the distance of each joint and its three limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from beztraj import kernel
from beztraj._types import FloatArray

__all__ = [
    "DURATION_ROUND_UP",
    "JointMoves",
    "duration_from_peaks",
    "duration_from_terms",
    "limit_terms",
    "time_scales",
]

#: Durations are rounded up by this factor (about 45 ulp) so that peaks recomputed
#: from them, ``|D| S_r / T**r``, never exceed a limit through rounding alone. The
#: compiled kernel's constant (``1 + 1e-14``): it and this module round alike.
DURATION_ROUND_UP: float = kernel.DURATION_ROUND_UP


@dataclass(frozen=True, eq=False, slots=True)
class JointMoves:
    """What a shape solver needs of each joint's move, all shape (n,).

    Attributes
    ----------
    distance : ndarray
        ``|D| = |goal - start|`` (position units).
    max_velocity, max_acceleration, max_jerk : ndarray
        Limits, units/s, units/s², units/s³.
    """

    distance: FloatArray
    max_velocity: FloatArray
    max_acceleration: FloatArray
    max_jerk: FloatArray


def time_scales(
    distance: ArrayLike, max_velocity: ArrayLike, max_acceleration: ArrayLike, max_jerk: ArrayLike
) -> FloatArray:
    r"""The time scales :math:`(|D|/v, \sqrt{|D|/a}, \sqrt[3]{|D|/j})` of eq 14, s.

    Parameters
    ----------
    distance : array_like, shape (...)
        ``|D|`` (position units), ``>= 0``.
    max_velocity, max_acceleration, max_jerk : array_like, shape (...)
        Limits, ``> 0``.

    Returns
    -------
    ndarray, shape (3, ...)
        In seconds; the duration of a shape with peaks ``S`` is
        ``max(c_1 S_1, c_2 sqrt(S_2), c_3 cbrt(S_3))``.

    Examples
    --------
    >>> time_scales(8.0, 2.0, 2.0, 1.0).tolist()
    [4.0, 2.0, 2.0]
    """
    d = np.asarray(distance, dtype=np.float64)
    v, a, j = (np.asarray(x, dtype=np.float64) for x in (max_velocity, max_acceleration, max_jerk))
    # The cube root is the kernel's (beztraj.kernel.cbrt), as in every eq 14 term.
    out: FloatArray = np.stack([d / v, np.sqrt(d / a), kernel.cbrt(d / j)])
    return out


def limit_terms(
    peaks: ArrayLike,
    distance: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
) -> FloatArray:
    r"""The three terms of eq 14, :math:`(|D| S_1/v, \sqrt{|D| S_2/a}, \sqrt[3]{|D| S_3/j})`.

    Parameters
    ----------
    peaks : array_like, shape (3, ...)
        ``S_1, S_2, S_3`` (dimensionless).
    distance : array_like, shape (...)
        Displacement ``D`` (position units); its sign does not matter.
    max_velocity, max_acceleration, max_jerk : array_like, shape (...)
        Limits, units/s, units/s², units/s³, all ``> 0``.

    Returns
    -------
    ndarray, shape (3, ...)
        Seconds; the largest is the shape's minimal duration before the round-up.
    """
    # Computed by the compiled kernel, the one implementation every runtime path uses
    # (its cube root is exact under scaling by powers of 8; numpy's and the C
    # library's disagree in the last bit on about half of the inputs).
    return kernel.limit_terms(peaks, distance, max_velocity, max_acceleration, max_jerk)


def duration_from_peaks(
    peaks: ArrayLike,
    distance: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
) -> FloatArray:
    r"""Minimal feasible duration of a shape under velocity, acceleration, jerk limits (eq 14).

    .. math::
        T = \max\left(\frac{|D| S_1}{v_{max}},\ \sqrt{\frac{|D| S_2}{a_{max}}},\
        \sqrt[3]{\frac{|D| S_3}{j_{max}}}\right)

    Parameters
    ----------
    peaks : array_like, shape (3, ...)
        ``S_1, S_2, S_3`` from :func:`beztraj.bezier_profile.normalized_peaks`.
    distance : array_like, shape (...)
        Displacement ``D`` (position units); its sign does not matter.
    max_velocity, max_acceleration, max_jerk : array_like, shape (...)
        Limits, units/s, units/s², units/s³, all ``> 0``.

    Returns
    -------
    ndarray, shape (...)
        Duration, s; ``0`` where ``D == 0``. Rounded up by
        :data:`DURATION_ROUND_UP` so that the peaks recomputed from it stay within
        the limits exactly.

    Examples
    --------
    >>> round(float(duration_from_peaks([1.5, 6.0, 48.0], 2.0, 3.0, 12.0, 96.0)), 12)
    1.0
    """
    terms = limit_terms(peaks, distance, max_velocity, max_acceleration, max_jerk)
    return duration_from_terms(terms)


def duration_from_terms(terms: FloatArray) -> FloatArray:
    """The duration of eq 14 from its terms (:func:`limit_terms`): their maximum, rounded up.

    Parameters
    ----------
    terms : ndarray, shape (3, ...)
        Seconds.

    Returns
    -------
    ndarray, shape (...)
        ``max(terms) * DURATION_ROUND_UP``, s.
    """
    out: FloatArray = terms.max(axis=0) * DURATION_ROUND_UP
    return out
