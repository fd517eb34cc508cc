"""The §4.2 comparison: every profile on the Table 4 stage, and its residual base vibration.

Each profile at its own minimal time and every profile stretched to the paper's
common duration (Figure 7), then the residual vibration of the flexible base
(Figure 8) by the exact simulation and the closed form, and (closed form) with the
base's frequency at 0.9 and 1.1 omega_n.

Beyond the paper (issue 12), the rows of the ``optimal`` family: ``optimal`` (zero
residual at omega_n), ``optimal-band`` (residual amplitude bounded over +-10 %, see
:meth:`beztraj.modes.Mode.residual_bound`), ``optimal-smooth`` (the same band with the
snap limited to the Bezier profile's own peak snap on this stage, so the jerk is
continuous), and the 7-segment S-curve convolved with the ZV and ZVD shapers
(``scurve-zv``, ``scurve-zvd``). At the common duration the optimal rows are
re-solved (a time stretch would detune their zero-residual frequencies).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import BoolArray
from beztraj.api import plan
from beztraj.baselines import BASELINE_NAMES, SCurve, TimeScaled, make_baseline
from beztraj.motion import Motion
from beztraj.optimal.trajectory import OptimalMotion
from beztraj.paper.cases import TABLE4, VIBRATION_PRINTED_UM
from beztraj.shaping import ShapedTrajectory, make_shaper
from beztraj.vibration import FlexibleBase, residual_vibration, sensitivity_curve

__all__ = [
    "BAND_TOLERANCE",
    "OPTIMAL_NAMES",
    "SMOOTH_SNAP",
    "PAPER_DURATION",
    "PAPER_FIGURES",
    "PROFILE_NAMES",
    "BAND_SAMPLES",
    "ResidualRow",
    "bounded_peak_jerk",
    "common_motions",
    "comparison_motions",
    "own_motions",
    "pareto_document",
    "pareto_front",
    "residual_rows",
    "row_summary",
]

#: The rows of the ``optimal`` family and the shaped 7-segment profiles (issue 12).
OPTIMAL_NAMES = ("optimal", "optimal-band", "optimal-smooth", "scurve-zv", "scurve-zvd")
#: Every profile, in table order.
PROFILE_NAMES = ("bezier", "bezier-zv", "bezier-zvd") + BASELINE_NAMES + OPTIMAL_NAMES
#: The band of ``optimal-band`` and ``optimal-smooth``, relative (+-10 %).
BAND_TOLERANCE = 0.1
#: The snap limit of ``optimal-smooth``: the paper's Bezier profile's own peak snap on
#: the Table 4 stage, m/s⁴ (issue 12).
SMOOTH_SNAP = 5287.0
#: Relative base frequencies of the two off-nominal residual columns.
OFF_NOMINAL = (1.0 - BAND_TOLERANCE, 1.0 + BAND_TOLERANCE)
#: Frequencies, evenly spaced, ends and omega_n included, at which the worst residual
#: over the band is taken (``residual_band_max``): a 0.5 % step. It is a sampled
#: maximum (a lower bound of the band's supremum); on the Table 4 stage it is within
#: 2 % of a 20x finer sampling for every profile (``optimal-band`` 2.0 %, others < 0.4 %).
BAND_SAMPLES = 41
_MICRO = 1e6
#: The paper's common duration for the comparison (§4.2, Figure 7), s.
PAPER_DURATION = TABLE4["duration"]
#: The paper's reported residual peak-to-peak by profile name here, m (§4.2, Figure 8).
PAPER_FIGURES = {
    "bezier": VIBRATION_PRINTED_UM["bezier"] / _MICRO,
    "sine-jerk": VIBRATION_PRINTED_UM["asymmetric-sine-jerk"] / _MICRO,
}


@dataclass(frozen=True)
class ResidualRow:
    """One profile of the comparison: its motion and residual peak-to-peak (m).

    ``residual_low`` and ``residual_high`` are the closed-form residuals with the
    base's frequency at 0.9 and 1.1 omega_n, ``residual_band_max`` the largest over
    :data:`BAND_SAMPLES` frequencies evenly covering that band (ends included).
    """

    name: str
    motion: Motion
    residual: float
    residual_closed_form: float
    residual_low: float
    residual_high: float
    residual_band_max: float


def comparison_motions(
    distance: float, v: float, a: float, j: float, base: FlexibleBase
) -> tuple[list[Motion], list[Motion]]:
    """Every profile of :data:`PROFILE_NAMES`, at its own minimal time and at the common one.

    Returns
    -------
    own, common : list of Motion
        :func:`own_motions` and :func:`common_motions` of them.
    """
    own = own_motions(distance, v, a, j, base)
    return own, common_motions(own)


def own_motions(distance: float, v: float, a: float, j: float, base: FlexibleBase) -> list[Motion]:
    """Every profile of :data:`PROFILE_NAMES` for a move of ``distance`` under the limits.

    Each at its own minimal time (s); ``v, a, j`` in m/s, m/s², m/s³; the shapers and
    the optimal rows take the base's :class:`~beztraj.modes.Mode`.
    """
    move = ([0.0], [distance], [v], [a], [j])
    own: list[Motion] = [plan(*move)]
    for shaper in ("zv", "zvd"):
        own.append(plan(*move, shaper=shaper, modes=[base.mode]))
    own += [make_baseline(name, *move) for name in BASELINE_NAMES]
    nominal = base.mode
    band = dataclasses.replace(nominal, tolerance=BAND_TOLERANCE)
    own.append(plan(*move, profile="optimal", modes=[nominal]))
    own.append(plan(*move, profile="optimal", modes=[band]))
    own.append(plan(*move, profile="optimal", max_snap=SMOOTH_SNAP, modes=[band]))
    for shaper in ("zv", "zvd"):
        own.append(ShapedTrajectory(SCurve(*move), make_shaper(shaper, base.mode)))
    return own


def common_motions(own: Sequence[Motion]) -> list[Motion]:
    """The motions of :func:`own_motions` stretched to :data:`PAPER_DURATION`.

    A shaped profile keeps its shaper tuned (its unshaped part is stretched, then
    shaped); an optimal one is re-solved at that duration (a time stretch would
    detune its zero-residual frequencies).
    """
    common: list[Motion] = []
    for motion in own:
        if isinstance(motion, OptimalMotion):
            common.append(_optimal_at(motion, PAPER_DURATION))
        elif isinstance(motion, ShapedTrajectory):
            inner = max(PAPER_DURATION - motion.shaper.delay, 1e-6)
            common.append(ShapedTrajectory(TimeScaled(motion.inner, inner), motion.shaper))
        else:
            common.append(TimeScaled(motion, PAPER_DURATION))
    return common


def _optimal_at(motion: OptimalMotion, duration: float) -> Motion:
    """The one-joint optimal motion re-solved at ``duration``, its modes kept.

    A duration below its own minimal one leaves the time stretch (flagged by the
    table as over its limits).
    """
    # Lazy: the LP solver (scipy) only when a comparison runs, not for ``beztraj --help``.
    from beztraj.optimal.vibration import DurationTooShortError, solve_joint

    problem = motion.problem
    snap = None if motion.max_snap is None else float(motion.max_snap[0])
    try:
        seg = solve_joint(
            float(abs(problem.displacement[0])),
            float(problem.max_velocity[0]),
            float(problem.max_acceleration[0]),
            float(problem.max_jerk[0]),
            max_snap=snap,
            modes=motion.modes,
            duration=duration,
        )
    except DurationTooShortError:
        return TimeScaled(motion, duration)
    return OptimalMotion(
        problem,
        seg.h[None, :],
        seg.jerk0[None, :],
        seg.snap[None, :],
        [seg.duration],
        max_snap=motion.max_snap,
        modes=motion.modes,
    )


def residual_rows(
    motions: Sequence[Motion], base: FlexibleBase, window: float
) -> list[ResidualRow]:
    """The residual vibration of ``base`` after each motion (in :data:`PROFILE_NAMES` order)."""
    rows = []
    relative = np.linspace(OFF_NOMINAL[0], OFF_NOMINAL[1], BAND_SAMPLES)
    band = base.natural_frequency * relative / (2.0 * math.pi)  # Hz, ends 0.9 and 1.1 wn
    for name, motion in zip(PROFILE_NAMES, motions, strict=True):
        r = residual_vibration(motion, base, window=window)
        side = sensitivity_curve(motion, base, band, window=window).peak_to_peak
        rows.append(
            ResidualRow(
                name,
                motion,
                r.peak_to_peak,
                r.peak_to_peak_closed_form,
                float(side[0]),
                float(side[-1]),
                float(side.max()),
            )
        )
    return rows


def bounded_peak_jerk(motion: Motion) -> float | None:
    """The motion's (first joint's) certified peak jerk, units/s³; ``None`` if impulsive."""
    return float(motion.peak_jerk[0]) if motion.jerk_is_bounded else None


def row_summary(row: ResidualRow) -> dict[str, str | float | None]:
    """One row as ``beztraj vibration --json`` prints it: SI units (m, s).

    ``peak_jerk`` is ``None`` for a motion whose jerk is impulsive (the trapezoid).
    """
    m = row.motion
    return {
        "name": row.name,
        "duration": m.duration,
        "peak_velocity": float(m.peak_velocity[0]),
        "peak_acceleration": float(m.peak_acceleration[0]),
        "peak_jerk": bounded_peak_jerk(m),
        "residual_p2p": row.residual,
        "residual_p2p_low": row.residual_low,
        "residual_p2p_high": row.residual_high,
        "residual_p2p_band_max": row.residual_band_max,
    }


def pareto_front(durations: ArrayLike, residuals: ArrayLike) -> BoolArray:
    """Which points no other point beats in both duration and residual (both minimized).

    Parameters
    ----------
    durations, residuals : array_like, shape (n,)
        Duration (s) and worst residual (m) of each profile.

    Returns
    -------
    ndarray of bool, shape (n,)
        ``True`` where no other point is at least as good in both and better in one.

    Examples
    --------
    >>> pareto_front([1.0, 2.0, 3.0, 2.5], [3.0, 1.0, 0.5, 2.0]).tolist()
    [True, True, True, False]
    """
    d = np.asarray(durations, dtype=np.float64)
    r = np.asarray(residuals, dtype=np.float64)
    no_worse = (d[None, :] <= d[:, None]) & (r[None, :] <= r[:, None])  # [i, j]: j vs i
    better = (d[None, :] < d[:, None]) | (r[None, :] < r[:, None])
    out: BoolArray = ~np.any(no_worse & better, axis=1)
    return out


def pareto_document(rows: Sequence[ResidualRow], window: float) -> dict[str, Any]:
    """The Pareto figure's numbers: :func:`row_summary` of each row and ``pareto_front``.

    ``residual_p2p_band_max`` (m) is the worst closed-form residual over
    :data:`BAND_SAMPLES` frequencies covering ±10 % of omega_n (``band``), over a
    ``window`` (s) after the motion; ``pareto_front`` is :func:`pareto_front` of it and
    the duration (s). ``beztraj paper --out`` writes it beside the figure.
    """
    front = pareto_front(
        [r.motion.duration for r in rows], [r.residual_band_max for r in rows]
    ).tolist()
    return {
        "band": list(OFF_NOMINAL),
        "band_samples": BAND_SAMPLES,
        "window": window,
        "profiles": [
            {**row_summary(r), "pareto_front": f} for r, f in zip(rows, front, strict=True)
        ],
    }
