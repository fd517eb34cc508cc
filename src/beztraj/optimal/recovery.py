r"""From the grid LP's solution to exact segments: switching structure, then switch times.

The LP (:mod:`beztraj.optimal.lp`) returns the control (jerk, or snap) constant on a
fine grid; it is only a guess of the optimal structure. Here:

1. **Structure.** Every grid interval whose control is not at a level of
   ``{-U, 0, +U}`` is replaced by the two neighbouring levels with the same
   integral (a switch inside the interval); equal neighbours merge. The result is a
   bang-bang sequence of levels with approximate durations ``h``.
2. **Switch times.** With the levels fixed, the durations are the unknowns of a
   small nonlinear program solved by SLSQP: minimize ``sum(h)`` (or, for a given
   duration, keep it) subject to the exact end state, the exact modal end states
   (:mod:`beztraj.optimal.residual`; zero for a nominal mode, inside the bound at
   every frequency of the band's set), and the limits at each segment's ends and at
   the closed-form interior extremum of each derivative, ``h >= 0``.
3. **Polish.** Newton steps (least-norm, on the segments of positive length) on the
   equalities and the active limits make the end state and the nominal modes hold to
   ``1e-12`` relative; active limits are met at ``(1 - 1e-12)`` of the limit so the
   certified peaks never exceed it.

The caller certifies the peaks and the band on a denser frequency set and falls back
to a shaped profile if anything fails (:mod:`beztraj.optimal.vibration`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize

from beztraj.optimal.lp import GridProfile, ModeRows
from beztraj.optimal.residual import modal_end_state
from beztraj.optimal.segments import knot_states

__all__ = ["Structure", "levels_from_grid", "profile_of", "solve_switch_times"]

FloatArray = NDArray[np.float64]

#: A grid control within this fraction of a level counts as that level.
_LEVEL_ATOL = 1e-6
#: Relative accuracy of the polished equalities (the issue's 1e-12).
EQUALITY_RTOL = 1e-12
#: Active limits are polished to this fraction of the limit, so rounding in the
#: certified peaks cannot exceed the limit itself.
_LIMIT_MARGIN = 1e-12
#: A limit counts as active in the polish when within this relative slack.
_ACTIVE_RTOL = 1e-7
_POLISH_STEPS = 12
_SLSQP_ITERATIONS = 300
_SLSQP_FTOL = 1e-14


@dataclass(frozen=True)
class Structure:
    """A bang-bang sequence: control level of each segment and its duration.

    Attributes
    ----------
    levels : ndarray, shape (n,)
        ``-1``, ``0`` or ``+1``: the control over its limit ``U``.
    h : ndarray, shape (n,)
        Durations, s.
    order : int
        3: the control is the jerk; 4: the snap (the jerk is continuous).
    """

    levels: FloatArray
    h: FloatArray
    order: int


def levels_from_grid(grid: GridProfile, control_limit: float) -> Structure:
    """The switching structure of the LP's solution (step 1 of the module docstring).

    Parameters
    ----------
    grid : GridProfile
        The LP's control on ``N`` equal intervals.
    control_limit : float
        ``U``: the jerk limit (order 3) or the snap limit (order 4).

    Returns
    -------
    Structure
    """
    u = grid.control / control_limit
    dt = grid.duration / u.size
    levels: list[float] = []
    lengths: list[float] = []

    def push(level: float, length: float) -> None:
        if length <= 0.0:
            return
        if levels and levels[-1] == level:
            lengths[-1] += length
        else:
            levels.append(level)
            lengths.append(length)

    for c in np.clip(u, -1.0, 1.0):
        nearest = float(np.round(c))
        if abs(c - nearest) <= _LEVEL_ATOL:
            push(nearest, dt)
            continue
        lo, hi = (0.0, 1.0) if c > 0.0 else (-1.0, 0.0)
        at_hi = (c - lo) / (hi - lo) * dt
        first_hi = bool(levels) and levels[-1] == hi
        if first_hi:
            push(hi, at_hi)
            push(lo, dt - at_hi)
        else:
            push(lo, dt - at_hi)
            push(hi, at_hi)
    return Structure(np.array(levels), np.array(lengths), grid.order)


def profile_of(
    levels: FloatArray, h: FloatArray, order: int, control_limit: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Segments ``(h, jerk0, snap)`` of a level sequence with durations ``h``.

    Order 3: jerk ``levels * U``, no snap. Order 4: snap ``levels * U`` and the jerk
    continuous from 0.
    """
    if order == 3:
        return h, levels * control_limit, np.zeros_like(h)
    snap = levels * control_limit
    jerk_end = np.cumsum(snap * h)
    jerk0 = np.concatenate([[0.0], jerk_end[:-1]])
    return h, jerk0, snap


def _segment_extremes(
    h: FloatArray, jerk0: FloatArray, snap: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per-segment candidates for the extremes of v, a and j, continuous in ``h``.

    Returns arrays of shape (n, c): the values at both ends and at the interior
    roots of the next derivative, clipped into the segment (a root outside gives an
    end value again).
    """
    _, v, a, _ = knot_states(h, jerk0, snap)
    vk, ak = v[:-1], a[:-1]
    j_end = jerk0 + snap * h
    jerk = np.stack([jerk0, j_end], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_a = np.where(snap != 0.0, -jerk0 / np.where(snap != 0.0, snap, 1.0), 0.0)
    t_a = np.clip(t_a, 0.0, h)
    a_mid = ak + t_a * (jerk0 + t_a * snap / 2.0)
    acc = np.stack([ak, a[1:], a_mid], axis=1)
    # Velocity: zeros of ak + j0 t + s t^2 / 2.
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = jerk0 * jerk0 - 2.0 * snap * ak
        root = np.sqrt(np.maximum(disc, 0.0))
        quad = snap != 0.0
        safe_s = np.where(quad, snap, 1.0)
        r1 = np.where(
            quad,
            (-jerk0 + root) / safe_s,
            np.where(jerk0 != 0.0, -ak / np.where(jerk0 != 0.0, jerk0, 1.0), 0.0),
        )
        r2 = np.where(quad, (-jerk0 - root) / safe_s, 0.0)
    r1 = np.where(np.isfinite(r1) & (disc >= 0.0), r1, 0.0)
    r2 = np.where(np.isfinite(r2) & (disc >= 0.0), r2, 0.0)
    cand = [vk, v[1:]]
    for r in (r1, r2):
        t = np.clip(r, 0.0, h)
        cand.append(vk + t * (ak + t * (jerk0 / 2.0 + t * snap / 6.0)))
    vel = np.stack(cand, axis=1)
    return vel, acc, jerk


@dataclass(frozen=True)
class _Problem:
    distance: float
    limits: tuple[float, ...]  # V, A, J[, S]
    constraints: tuple[ModeRows, ...]
    order: int
    levels: FloatArray
    scale_t: float
    duration: float | None
    accel_limit: float

    @property
    def control_limit(self) -> float:
        return self.limits[self.order - 1]

    def segments(self, x: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        return profile_of(
            self.levels, np.maximum(x, 0.0) * self.scale_t, self.order, self.control_limit
        )

    def equalities(self, x: FloatArray) -> FloatArray:
        h, j0, s = self.segments(x)
        p, v, a, j = knot_states(h, j0, s)
        out = [p[-1] / self.distance - 1.0, v[-1] / self.limits[0], a[-1] / self.limits[1]]
        if self.order == 4:
            out.append(j[-1] / self.limits[2])
        for c in self.constraints:
            if c.bound is None:
                z = modal_end_state(h, j0, s, c.poles)
                w2 = np.abs(c.poles) ** 2
                rel = z * w2 / (c.poles.imag * self.accel_limit)
                out.extend(rel.real.tolist())
                out.extend(rel.imag.tolist())
        if self.duration is not None:
            out.append(float(np.sum(h)) / self.duration - 1.0)
        return np.array(out)

    def inequalities(self, x: FloatArray) -> FloatArray:
        h, j0, s = self.segments(x)
        vel, acc, jerk = _segment_extremes(h, j0, s)
        parts = [
            1.0 - np.abs(vel).ravel() / self.limits[0],
            1.0 - np.abs(acc).ravel() / self.limits[1],
        ]
        if self.order == 4:
            parts.append(1.0 - np.abs(jerk).ravel() / self.limits[2])
        for c in self.constraints:
            if c.bound is not None:
                z = modal_end_state(h, j0, s, c.poles)
                parts.append(1.0 - (np.abs(z) / (c.bound * c.poles.imag)) ** 2)
        return np.concatenate(parts)


def _polish(problem: _Problem, x: FloatArray) -> FloatArray:
    """Least-norm Newton steps on the equalities and the active limits (step 3)."""
    x = np.maximum(x, 0.0)
    live = x > 0.0
    ineq0 = problem.inequalities(x)
    active = ineq0 < _ACTIVE_RTOL

    def residual(y: FloatArray) -> FloatArray:
        eq = problem.equalities(y)
        act = problem.inequalities(y)[active] - _LIMIT_MARGIN
        return np.concatenate([eq, act])

    for _ in range(_POLISH_STEPS):
        r = residual(x)
        if np.max(np.abs(r)) <= 0.25 * EQUALITY_RTOL:
            break
        idx = np.nonzero(live)[0]
        step = 1e-7 * np.maximum(x[idx], 1e-3)
        jac = np.empty((r.size, idx.size))
        for col, (k, dk) in enumerate(zip(idx, step, strict=True)):
            y = x.copy()
            y[k] += dk
            jac[:, col] = (residual(y) - r) / dk
        delta, *_ = np.linalg.lstsq(jac, -r, rcond=None)
        x = x.copy()
        x[idx] = np.maximum(x[idx] + delta, 0.0)
    return x


def solve_switch_times(
    structure: Structure,
    distance: float,
    limits: Sequence[float],
    constraints: Sequence[ModeRows],
    accel_limit: float,
    duration: float | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Exact switch times for a structure (steps 2 and 3 of the module docstring).

    Parameters
    ----------
    structure : Structure
        Levels and starting durations.
    distance : float
        ``D > 0``.
    limits : sequence of float
        ``(V, A, J)`` or ``(V, A, J, S)``.
    constraints : sequence of ModeRows
        The modes (a band with its frequency set).
    accel_limit : float
        ``A``: the scale of a nominal mode's residual (``A / omega^2``).
    duration : float, optional
        Keep ``sum(h)`` at this value instead of minimizing it.

    Returns
    -------
    h, jerk0, snap : ndarray, shape (n,)
        Segments of positive length.
    """
    scale_t = float(np.sum(structure.h))
    problem = _Problem(
        distance,
        tuple(float(x) for x in limits),
        tuple(constraints),
        structure.order,
        structure.levels,
        scale_t,
        duration,
        accel_limit,
    )
    x0 = structure.h / scale_t
    n = x0.size
    if duration is None:

        def objective(x: FloatArray) -> float:
            return float(np.sum(x))

        def gradient(x: FloatArray) -> FloatArray:
            return np.ones_like(x)
    else:

        def objective(x: FloatArray) -> float:
            return 0.0

        def gradient(x: FloatArray) -> FloatArray:
            return np.zeros_like(x)

    result = minimize(
        objective,
        x0,
        jac=gradient,
        method="SLSQP",
        bounds=[(0.0, None)] * n,
        constraints=[
            {"type": "eq", "fun": problem.equalities},
            {"type": "ineq", "fun": problem.inequalities},
        ],
        options={"maxiter": _SLSQP_ITERATIONS, "ftol": _SLSQP_FTOL},
    )
    x = _polish(problem, np.asarray(result.x, dtype=np.float64))
    h, j0, s = problem.segments(x)
    keep = h > 0.0
    return h[keep], j0[keep] + 0.0, s[keep] + 0.0
