r"""Time synchronization of joints (Han et al. 2026, eq 18-20).

All joints start and stop together: the common duration is the slowest joint's,
:math:`T_{sync} = \max_k T_k` (eq 18), and each joint keeps its own shape, stretched
in time by :math:`c_k = T_k / T_{sync} \le 1` (eq 19), which scales its velocity by
:math:`c_k`, acceleration by :math:`c_k^2` and jerk by :math:`c_k^3` (eq 20).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["time_synchronize"]

FloatArray = NDArray[np.float64]


def time_synchronize(joint_durations: ArrayLike) -> tuple[float, FloatArray]:
    """Common duration and per-joint stretch factors (eq 18, 19).

    Parameters
    ----------
    joint_durations : array_like, shape (n,)
        Minimal duration of each joint alone, s (0 for a stationary joint).

    Returns
    -------
    duration : float
        ``max(joint_durations)``, s.
    sync_factors : ndarray, shape (n,)
        ``c_k = T_k / T_sync`` in ``[0, 1]``; 0 for a stationary joint, and all 0
        when no joint moves.

    Examples
    --------
    >>> T, c = time_synchronize([1.0, 2.0, 0.0])
    >>> T, c.tolist()
    (2.0, [0.5, 1.0, 0.0])
    """
    durations = np.asarray(joint_durations, dtype=np.float64)
    duration = float(durations.max())
    if duration <= 0.0:
        return 0.0, np.zeros_like(durations)
    factors: FloatArray = durations / duration
    return duration, factors
