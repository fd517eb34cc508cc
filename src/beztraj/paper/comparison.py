"""The §4.2 comparison: every profile on the Table 4 stage, and its residual base vibration.

Each profile at its own minimal time and every profile stretched to the paper's
common duration (Figure 7), then the residual vibration of the flexible base
(Figure 8) by the exact simulation and the closed form.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from beztraj.api import plan
from beztraj.baselines import BASELINE_NAMES, TimeScaled, make_baseline
from beztraj.motion import Motion
from beztraj.paper.cases import TABLE4, VIBRATION_PRINTED_UM
from beztraj.shaping import ShapedTrajectory, plan_shaped
from beztraj.vibration import FlexibleBase, residual_vibration

__all__ = [
    "PAPER_DURATION",
    "PAPER_FIGURES",
    "PROFILE_NAMES",
    "ResidualRow",
    "comparison_motions",
    "residual_rows",
]

#: Every profile, in table order.
PROFILE_NAMES = ("bezier", "bezier-zv", "bezier-zvd") + BASELINE_NAMES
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
    """One profile of the comparison: its motion and residual peak-to-peak (m)."""

    name: str
    motion: Motion
    residual: float
    residual_closed_form: float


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
    common: list[Motion] = []
    for motion in own:
        if isinstance(motion, ShapedTrajectory):
            # Keep the shaper tuned: stretch the unshaped part, then shape.
            inner = max(PAPER_DURATION - motion.shaper.delay, 1e-6)
            common.append(ShapedTrajectory(TimeScaled(motion.inner, inner), motion.shaper))
        else:
            common.append(TimeScaled(motion, PAPER_DURATION))
    return own, common


def residual_rows(
    motions: Sequence[Motion], base: FlexibleBase, window: float
) -> list[ResidualRow]:
    """The residual vibration of ``base`` after each motion (in :data:`PROFILE_NAMES` order)."""
    rows = []
    for name, motion in zip(PROFILE_NAMES, motions, strict=True):
        r = residual_vibration(motion, base, window=window)
        rows.append(ResidualRow(name, motion, r.peak_to_peak, r.peak_to_peak_closed_form))
    return rows
