"""What every shape solver returns, and the per-joint objective they all minimize."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from beztraj import profile

__all__ = ["ShapeSolution", "JointLimits", "joint_durations", "STATIONARY_SHAPE"]

FloatArray = NDArray[np.float64]

#: Shape reported for a joint that does not move: any shape gives the same (zero)
#: motion, so the centre of the parameter box is reported.
STATIONARY_SHAPE = (
    0.5 * (profile.M_T_BOUNDS[0] + profile.M_T_BOUNDS[1]),
    0.5 * (profile.M_P_BOUNDS[0] + profile.M_P_BOUNDS[1]),
)


@dataclass(frozen=True, eq=False, slots=True)
class JointLimits:
    """Per-joint data a solver needs, all shape (n,): ``|D|`` and the three limits."""

    distance: FloatArray
    max_velocity: FloatArray
    max_acceleration: FloatArray
    max_jerk: FloatArray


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
    cost_history: FloatArray | None = None
    best_path: FloatArray | None = None


def joint_durations(m_t: FloatArray, m_p: FloatArray, limits: JointLimits) -> FloatArray:
    """Minimal duration of shapes ``(m_t, m_p)`` for each joint (eq 14).

    Parameters
    ----------
    m_t, m_p : ndarray, shape (n, ...)
        Shapes; the leading axis indexes joints.
    limits : JointLimits
        Arrays of shape (n,).

    Returns
    -------
    ndarray, shape (n, ...)
        Durations, s.
    """
    peaks = profile.normalized_peaks(m_t, m_p)
    extra = (1,) * (m_t.ndim - 1)
    return profile.duration_from_peaks(
        peaks,
        limits.distance.reshape(-1, *extra),
        limits.max_velocity.reshape(-1, *extra),
        limits.max_acceleration.reshape(-1, *extra),
        limits.max_jerk.reshape(-1, *extra),
    )
