"""The Pareto figure of the vibration comparison: duration against the worst band residual.

Beyond the paper (issue 12): every profile of ``beztraj vibration`` on the Table 4
stage as one point, its duration (s) against the worst residual peak-to-peak over the
+-10 % band of the base's frequency (µm, log scale), the Pareto front marked. It draws
on :mod:`beztraj.plots`' canvas and style (that module is the one that imports
matplotlib); it computes nothing: the front comes in with the points
(:func:`beztraj.paper.comparison.pareto_front`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["RESIDUAL_FLOOR", "plot_pareto"]

#: Smallest residual drawn, m: a zero (or a rounding-level) residual sits here on the
#: log axis instead of at minus infinity.
RESIDUAL_FLOOR = 1e-15
_MICRO = 1e6
#: Points closer than this in duration (s) and in residual (decades) get their labels
#: on opposite sides.
_NEAR_S = 0.03
_NEAR_DECADES = 0.3


def plot_pareto(
    names: Sequence[str],
    durations: ArrayLike,
    residuals: ArrayLike,
    front: ArrayLike,
    path: str | Path | None = None,
    *,
    title: str = "Duration against the worst residual over the band",
    band_label: str = "±10 % band",
) -> Figure:
    """One point per profile: duration against worst band residual, the front joined.

    Parameters
    ----------
    names : sequence of str, length n
        Profile names (each point is labelled).
    durations : array_like, shape (n,)
        Durations, s.
    residuals : array_like, shape (n,)
        Worst residual peak-to-peak over the band, m (drawn in µm, log scale, floor
        :data:`RESIDUAL_FLOOR`).
    front : array_like of bool, shape (n,)
        Which points are on the Pareto front (drawn filled and joined by a step line).
    path : str or Path, optional
        Also save the figure here.
    title : str
        Figure title.
    band_label : str
        What the band is, for the axis label.
    """
    from beztraj import plots

    d = np.asarray(durations, dtype=np.float64)
    r = np.maximum(np.asarray(residuals, dtype=np.float64), RESIDUAL_FLOOR) * _MICRO
    on = np.asarray(front, dtype=bool)
    with plots._style():
        fig = plots._new_figure(9.0, 6.0)
        ax = fig.subplots()
        ax.set_yscale("log")
        order = np.flatnonzero(on)[np.argsort(d[on])]
        ax.step(d[order], r[order], where="post", color="C3", lw=1.2, label="Pareto front")
        ax.scatter(d[~on], r[~on], s=28, facecolors="none", edgecolors="0.35", label="dominated")
        ax.scatter(d[on], r[on], s=40, color="C3", zorder=3, label="on the front")
        # Of two points close in both axes, the shorter one has its label on its left.
        close_d = np.abs(d[:, None] - d[None, :]) < _NEAR_S
        close_r = np.abs(np.log10(r[:, None] / r[None, :])) < _NEAR_DECADES
        shorter = (d[:, None] < d[None, :]) | (
            (d[:, None] == d[None, :]) & np.tri(d.size, k=-1, dtype=bool).T
        )
        left = np.asarray(np.any(close_d & close_r & shorter, axis=1), dtype=bool).tolist()
        for name, x, y, on_left in zip(names, d, r, left, strict=True):
            ax.annotate(
                name,
                (x, y),
                xytext=(-6, 0) if on_left else (5, 2),
                textcoords="offset points",
                ha="right" if on_left else "left",
                va="center" if on_left else "bottom",
                fontsize=8,
            )
        ax.margins(x=0.08, y=0.1)
        ax.set_xlabel("duration T [s]")
        ax.set_ylabel(f"worst residual peak-to-peak over the {band_label} [µm]")
        ax.set_title(title)
        ax.legend(fontsize=8, loc="upper right")
    return plots._finish(fig, path)
