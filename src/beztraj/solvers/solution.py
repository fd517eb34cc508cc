"""What every shape solver returns, and the per-joint objective they all minimize."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from beztraj import bezier_profile, kernel
from beztraj._types import FloatArray
from beztraj.timing import JointMoves, duration_from_peaks

__all__ = [
    "REACHED_RTOL",
    "Regime",
    "ShapeSolution",
    "joint_durations",
    "regimes_from_terms",
    "STATIONARY_SHAPE",
]

RegimeArray = NDArray[np.int8]

#: A limit counts as reached when its term of eq 14 is within this (relative) of
#: the joint's duration: the search converges the equal terms of a valley far
#: closer (to about 1e-9), and a term farther below leaves its limit unreached.
REACHED_RTOL = 1e-6


class Regime(enum.IntEnum):
    """Which limits a joint reaches at its optimal shape (ruckig's ``ReachedLimits``).

    The value of a single-limit regime is the index ``r - 1`` of its term in eq 14.
    """

    VELOCITY = 0
    ACCELERATION = 1
    JERK = 2
    #: Two or three limits at once.
    MIXED = 3
    #: The joint does not move: no limit is reached.
    NONE = 4

    @property
    def label(self) -> str:
        """Lower-case name, as in ``beztraj plan --json``.

        >>> Regime.JERK.label
        'jerk'
        """
        return self.name.lower()


#: Shape reported for a joint that does not move: any shape gives the same (zero)
#: motion, so the centre of the parameter box is reported.
STATIONARY_SHAPE = (
    0.5 * (bezier_profile.M_T_BOUNDS[0] + bezier_profile.M_T_BOUNDS[1]),
    0.5 * (bezier_profile.M_P_BOUNDS[0] + bezier_profile.M_P_BOUNDS[1]),
)


@dataclass(frozen=True, eq=False, slots=True)
class ShapeSolution:
    """Optimal shape of each joint, before synchronization.

    Attributes
    ----------
    m_t, m_p : ndarray, shape (n,)
        Shape parameters (eq 9, 13).
    durations : ndarray, shape (n,)
        Minimal duration of each joint alone, s (eq 14); 0 for a stationary joint.
    normalized_peaks : ndarray, shape (3, n)
        Certified ``S_1, S_2, S_3`` at the returned shapes.
    evaluations : int
        Shape evaluations per joint that the solver spent.
    regimes : ndarray of int8, shape (n,) or None
        :class:`Regime` of each joint (which limits its shape reaches); ``None``
        when the solution's maker did not classify them.
    cost_history : ndarray, shape (k, n) or None
        Best duration after each iteration (iterative solvers), s.
    best_path : ndarray, shape (k, n, 2) or None
        Best ``(m_t, m_p)`` after each iteration.
    """

    m_t: FloatArray
    m_p: FloatArray
    durations: FloatArray
    normalized_peaks: FloatArray
    evaluations: int
    regimes: RegimeArray | None = None
    cost_history: FloatArray | None = None
    best_path: FloatArray | None = None


def joint_durations(m_t: FloatArray, m_p: FloatArray, limits: JointMoves) -> FloatArray:
    """Minimal duration of shapes ``(m_t, m_p)`` for each joint (eq 14).

    Parameters
    ----------
    m_t, m_p : ndarray, shape (n, ...)
        Shapes; the leading axis indexes joints.
    limits : JointMoves
        Arrays of shape (n,).

    Returns
    -------
    ndarray, shape (n, ...)
        Durations, s.
    """
    peaks = kernel.normalized_peaks(m_t, m_p)
    extra = (1,) * (m_t.ndim - 1)
    return duration_from_peaks(
        peaks,
        limits.distance.reshape(-1, *extra),
        limits.max_velocity.reshape(-1, *extra),
        limits.max_acceleration.reshape(-1, *extra),
        limits.max_jerk.reshape(-1, *extra),
    )


def regimes_from_terms(terms: FloatArray) -> RegimeArray:
    """The :class:`Regime` of each joint from its three terms of eq 14.

    Parameters
    ----------
    terms : ndarray, shape (3, n)
        ``|D| S_1 / v``, ``sqrt(|D| S_2 / a)``, ``cbrt(|D| S_3 / j)`` (s).

    Returns
    -------
    ndarray of int8, shape (n,)
        A term within :data:`REACHED_RTOL` of the largest reaches its limit; one
        such term gives its limit's regime, several give ``MIXED``, all zero ``NONE``.

    Examples
    --------
    >>> regimes_from_terms(np.array([[1.0, 1.0, 0.0], [0.5, 1.0, 0.0], [0.2, 0.3, 0.0]])).tolist()
    [0, 3, 4]
    """
    top = terms.max(axis=0)
    reached = terms >= top * (1.0 - REACHED_RTOL)
    single = reached.sum(axis=0) == 1
    codes = np.where(single, np.argmax(reached, axis=0), int(Regime.MIXED))
    out: RegimeArray = np.where(top > 0.0, codes, int(Regime.NONE)).astype(np.int8)
    out.setflags(write=False)
    return out
