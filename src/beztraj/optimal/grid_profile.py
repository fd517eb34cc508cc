r"""The fine-grid LP's own profile made exact: its end state and nominal modes to rounding.

With the grid fixed, the end state and the modal end states are linear in the control
values; :func:`exact_grid_profile` corrects the LP's controls (those not at a limit)
by least-norm steps computed from the exact functionals, not from HiGHS's states. It
is the answer of a band (certified by :mod:`beztraj.optimal.band`) and the fallback of
the switch-time recovery (:mod:`beztraj.optimal.recovery`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from beztraj._types import FloatArray
from beztraj.optimal.lp import GridProfile, ModeRows
from beztraj.optimal.residual import modal_end_state
from beztraj.optimal.segments import float_knot_states
from beztraj.optimal.switch_program import own_scales, profile_of

__all__ = ["exact_grid_profile"]


def _end_functional(
    h: FloatArray,
    jerk0: FloatArray,
    snap: FloatArray,
    distance: float,
    limits: Sequence[float],
    constraints: Sequence[ModeRows],
    accel_limit: float,
    order: int,
) -> FloatArray:
    """Scaled end state and nominal modal end states, shape (..., k); linear in the control."""
    p, v, a, j = float_knot_states(h, jerk0, snap)
    parts = [p[..., -1:] / distance, v[..., -1:] / limits[0], a[..., -1:] / limits[1]]
    if order == 4:
        parts.append(j[..., -1:] / limits[2])
    for c in constraints:
        if c.bound is None:
            scale = np.abs(c.poles) ** 2 / (c.poles.imag * accel_limit)
            rel = modal_end_state(h, jerk0, snap, c.poles) * scale
            parts += [rel.real, rel.imag]
    return np.concatenate(parts, axis=-1)


def exact_grid_profile(
    grid: GridProfile,
    distance: float,
    limits: Sequence[float],
    constraints: Sequence[ModeRows],
    accel_limit: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The LP's own grid profile, its end state and nominal modes made exact.

    With the grid fixed the end state and the modal end states are *linear* in the
    control values, so one least-norm correction of the controls that are not at
    their limit (computed from the exact functionals, not from HiGHS's states) meets
    them to rounding; a second step removes the rounding of the first. The LP's
    knot bounds carry a margin for this correction and for the extrema between
    knots (:data:`beztraj.optimal.lp.KNOT_MARGIN`).

    Returns
    -------
    h, jerk0, snap : ndarray, shape (N,)
        ``N`` equal segments.
    """
    order = grid.order
    limit = limits[order - 1]
    n = grid.control.size
    h = np.full(n, grid.duration / n)
    levels = np.clip(grid.control / limit, -1.0, 1.0)
    target = np.zeros(0)
    unit = np.eye(n)
    basis = _end_functional(
        *profile_of(unit, h, order, limit), distance, limits, constraints, accel_limit, order
    )  # (n, k): row i is the functional of a unit control on interval i
    target = np.zeros(basis.shape[1])
    target[0] = 1.0
    # End v, a (and j) rows weighted by the profile's own peaks, not the limits
    # (own_scales; the weights move only the correction's rounding, not its step).
    weight = np.ones(basis.shape[1])
    weight[1:order] = np.asarray(limits[: order - 1]) / own_scales(levels, h, order, limits)
    basis, target = basis * weight, target * weight
    for _ in range(2):
        free = np.abs(levels) < 1.0 - 1e-9
        now = levels @ basis
        delta, *_ = np.linalg.lstsq(basis[free].T, target - now, rcond=None)
        levels = levels.copy()
        levels[free] = np.clip(levels[free] + delta, -1.0, 1.0)
    return profile_of(levels, h, order, limit)
