"""Draw docs/sensitivity.png: residual vibration against natural frequency, Table 4 move.

    .venv/bin/python docs/make_sensitivity_figure.py

Every profile at its own minimal time under the Table 4 limits; the shapers are
designed for 24 Hz (150.8 rad/s), xi = 0.03.
"""

from __future__ import annotations

from pathlib import Path

import beztraj
from beztraj import paper, plots
from beztraj.baselines import make_baseline
from beztraj.vibration import sensitivity_curve

OUT = Path(__file__).parent / "sensitivity.png"


def main() -> None:
    """Draw and save the figure."""
    t4 = paper.TABLE4
    move = paper.table4_move()
    mode = dict(natural_frequency=t4["natural_frequency"], damping_ratio=t4["damping_ratio"])
    motions = {
        "bezier (this method)": beztraj.plan(*move),
        "bezier + ZV": beztraj.plan(*move, shaper="zv", **mode),
        "bezier + ZVD": beztraj.plan(*move, shaper="zvd", **mode),
        "7-segment S-curve": make_baseline("scurve", *move),
        "sine-jerk S-curve": make_baseline("sine-jerk", *move),
        "septic": make_baseline("septic", *move),
    }
    curves = {label: sensitivity_curve(m) for label, m in motions.items()}
    plots.plot_sensitivity(
        curves,
        OUT,
        mark_hz=t4["natural_frequency"] / (2 * 3.141592653589793),
        title="Residual vibration against base natural frequency (Table 4 move, own minimal time)",
    )
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
