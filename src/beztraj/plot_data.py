"""What :func:`beztraj.plots.plot_trajectory` draws, computed without matplotlib.

The samples of a motion (raw or as fractions of each joint's limit), the names
and limits to show, and the dash pattern that keeps a limit visible for every
joint when several joints share it. Pure functions, tested on their own; the
plots module only draws them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.motion import Motion

__all__ = ["DASH", "TrajectoryPanels", "limit_dashes", "trajectory_panels"]

#: Dash length of a limit line, points; joints sharing a limit take turns.
DASH = 4.0
#: Samples per plotted motion when no ``dt`` is given.
_SAMPLES = 2000


@dataclass(frozen=True, eq=False)
class TrajectoryPanels:
    """The four panels of a trajectory plot.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sample times, s.
    values : list of 4 ndarrays, shape (n, n_dof)
        Position, velocity, acceleration, jerk; the last three divided by each
        joint's limit when ``normalized`` (0 where a joint has no limit).
    names : list of str
        One per joint.
    bounds : ndarray, shape (3, n_dof), or None
        Velocity, acceleration, jerk limits (``inf``: none).
    normalized : bool
    """

    t: FloatArray
    values: list[FloatArray]
    names: list[str]
    bounds: FloatArray | None
    normalized: bool


def trajectory_panels(
    traj: Motion,
    joint_names: Sequence[str] | None,
    limit_values: Any,
    normalized: bool,
    dt: float | None,
) -> TrajectoryPanels:
    """Validate the arguments of ``plot_trajectory`` and sample the motion.

    Raises
    ------
    InputError
        For a non-motion, a wrong name count, limits of the wrong shape, or
        ``normalized`` without limits.

    Examples
    --------
    >>> import beztraj
    >>> panels = trajectory_panels(beztraj.plan([0.0], [1.0], 1.0, 2.0, 5.0), None, None,
    ...                            True, 0.01)
    >>> panels.names, bool(abs(panels.values[3]).max() <= 1.0)
    (['j1'], True)
    """
    if not isinstance(traj, Motion):
        raise InputError(f"traj: must be a beztraj Motion, got {type(traj).__name__}")
    names = list(joint_names or getattr(traj, "joint_names", None) or [])
    names = names or [f"j{k + 1}" for k in range(traj.n_dof)]
    if len(names) != traj.n_dof:
        raise InputError(f"joint_names: has {len(names)} entries, expected {traj.n_dof}")
    if limit_values is None:
        limit_values = getattr(traj, "limits", None)
    bounds = None if limit_values is None else np.asarray(limit_values, dtype=np.float64)
    if bounds is not None and bounds.shape != (3, traj.n_dof):
        raise InputError(f"limit_values: must have shape (3, {traj.n_dof}), got {bounds.shape}")
    if normalized and bounds is None:
        raise InputError("normalized: needs the limits (limit_values or a planned trajectory)")
    step = dt if dt is not None else max(traj.duration, 1e-9) / _SAMPLES
    t, *values = traj.sample(step)
    if normalized and bounds is not None:
        # inf (no limit) gives 0: such a joint is drawn flat at 0 in that panel.
        values = [values[0]] + [values[r] / bounds[r - 1] for r in (1, 2, 3)]
    return TrajectoryPanels(t, values, names, bounds, bool(normalized))


def limit_dashes(bound: FloatArray) -> list[tuple[float, int, tuple[float, tuple[float, float]]]]:
    """``(value, joint, dash style)`` of every finite limit line of one panel.

    A joint alone at its value gets an ordinary dashed line; ``m`` joints that
    share a value take turns along one line (joint ``i`` draws dash ``i`` of every
    ``m``), so each joint's colour stays visible.

    Examples
    --------
    >>> import numpy as np
    >>> limit_dashes(np.array([5.0, 2.0, 5.0, np.inf]))
    [(2.0, 1, (0.0, (4.0, 4.0))), (5.0, 0, (0.0, (4.0, 4.0))), (5.0, 2, (4.0, (4.0, 4.0)))]
    """
    out = []
    for value in np.unique(bound[np.isfinite(bound)]):
        group = np.flatnonzero(bound == value)
        gap = DASH if group.size == 1 else (group.size - 1) * DASH
        for i, k in enumerate(group):
            out.append((float(value), int(k), (i * DASH, (DASH, gap))))
    return out
