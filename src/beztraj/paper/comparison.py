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

from beztraj.api import plan
from beztraj.baselines import BASELINE_NAMES, SCurve, TimeScaled, make_baseline
from beztraj.motion import Motion
from beztraj.optimal.trajectory import OptimalMotion
from beztraj.optimal.vibration import DurationTooShortError, solve_joint
from beztraj.paper.cases import TABLE4, VIBRATION_PRINTED_UM
from beztraj.shaping import ShapedTrajectory, make_shaper, plan_shaped
from beztraj.vibration import FlexibleBase, residual_vibration, sensitivity_curve

__all__ = [
    "BAND_TOLERANCE",
    "OPTIMAL_NAMES",
    "SMOOTH_SNAP",
    "PAPER_DURATION",
    "PAPER_FIGURES",
    "PROFILE_NAMES",
    "ResidualRow",
    "comparison_motions",
    "residual_rows",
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
    base's frequency at 0.9 and 1.1 omega_n.
    """

    name: str
    motion: Motion
    residual: float
    residual_closed_form: float
    residual_low: float
    residual_high: float


def comparison_motions(
    distance: float, v: float, a: float, j: float, base: FlexibleBase
) -> tuple[list[Motion], list[Motion]]:
    """Every profile of :data:`PROFILE_NAMES` for a move of ``distance`` under the limits.

    Returns
    -------
    own, common : list of Motion
        Each profile at its own minimal time, and stretched to
        :data:`PAPER_DURATION` (a shaped profile keeps its shaper tuned: its unshaped
        part is stretched, then shaped).
    """
    move = ([0.0], [distance], [v], [a], [j])
    own: list[Motion] = [plan(*move)]
    for shaper in ("zv", "zvd"):
        own.append(
            plan_shaped(
                *move,
                shaper=shaper,
                natural_frequency=base.natural_frequency,
                damping_ratio=base.damping_ratio,
            )
        )
    own += [make_baseline(name, *move) for name in BASELINE_NAMES]
    nominal = base.mode
    band = dataclasses.replace(nominal, tolerance=BAND_TOLERANCE)
    own.append(plan(*move, profile="optimal", modes=[nominal]))
    own.append(plan(*move, profile="optimal", modes=[band]))
    own.append(plan(*move, profile="optimal", max_snap=SMOOTH_SNAP, modes=[band]))
    for shaper in ("zv", "zvd"):
        own.append(ShapedTrajectory(SCurve(*move), make_shaper(shaper, base.mode)))
    common: list[Motion] = []
    for motion in own:
        if isinstance(motion, OptimalMotion):
            common.append(_optimal_at(motion, PAPER_DURATION))
        elif isinstance(motion, ShapedTrajectory):
            # Keep the shaper tuned: stretch the unshaped part, then shape.
            inner = max(PAPER_DURATION - motion.shaper.delay, 1e-6)
            common.append(ShapedTrajectory(TimeScaled(motion.inner, inner), motion.shaper))
        else:
            common.append(TimeScaled(motion, PAPER_DURATION))
    return own, common


def _optimal_at(motion: OptimalMotion, duration: float) -> Motion:
    """The one-joint optimal motion re-solved at ``duration``, its modes kept.

    A duration below its own minimal one leaves the time stretch (flagged by the
    table as over its limits).
    """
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
    off = [base.natural_frequency * f / (2.0 * math.pi) for f in OFF_NOMINAL]
    for name, motion in zip(PROFILE_NAMES, motions, strict=True):
        r = residual_vibration(motion, base, window=window)
        side = sensitivity_curve(motion, base, off, window=window).peak_to_peak
        rows.append(
            ResidualRow(
                name,
                motion,
                r.peak_to_peak,
                r.peak_to_peak_closed_form,
                float(side[0]),
                float(side[1]),
            )
        )
    return rows
