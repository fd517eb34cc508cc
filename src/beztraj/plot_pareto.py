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
#: Points closer than this in duration (s), and within a factor 2 in residual, get
#: their labels on opposite sides.
_NEAR_S = 0.03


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
        # Two points close in both axes get their labels on leader lines, the first
        # up-left and the second down-right, so each label is next to its own point.
        close_d = np.abs(d[:, None] - d[None, :]) < _NEAR_S
        close_r = np.abs(np.log10(r[:, None] / r[None, :])) < 0.3
        near = np.asarray(close_d & close_r, dtype=bool)
        first = np.asarray(np.triu(near, 1).any(axis=1), dtype=bool).tolist()
        second = np.asarray(np.tril(near, -1).any(axis=1), dtype=bool).tolist()
        for name, x, y, up, down in zip(names, d, r, first, second, strict=True):
            offset, align = ((-14, 12), "right") if up else ((14, -16), "left")
            ax.annotate(
                name,
                (x, y),
                xytext=offset if up or down else (5, 2),
                textcoords="offset points",
                ha=align,
                fontsize=8,
                arrowprops={"arrowstyle": "-", "lw": 0.6, "color": "0.4"} if up or down else None,
            )
        ax.margins(x=0.08, y=0.1)
        ax.set_xlabel("duration T [s]")
        ax.set_ylabel(f"worst residual peak-to-peak over the {band_label} [µm]")
        ax.set_title(title)
        ax.legend(fontsize=8, loc="upper right")
    return plots._finish(fig, path)
