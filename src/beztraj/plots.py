r"""Figures: the paper's (Han, Song & Pak 2026, Figs 1, 3, 4, 5, 7, 8) and plots of any plan.

This is the only module that imports matplotlib (the ``plot`` extra). Figures are
built on :class:`matplotlib.figure.Figure` with the Agg canvas, never through
``pyplot``: nothing global is touched, the user's backend included, and the
functions are safe to call from scripts, servers and notebooks (a notebook shows a
returned figure). Every function returns the figure and, given ``path``, also
saves it; the format follows the extension (``.png``, ``.svg``, ``.pdf``).

The functions draw; they do not compute. Each takes the results it shows (a
trajectory, a cost history, a base response, ...), so the numbers in a figure are
the numbers of the objects passed in.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from beztraj import bezier, bezier_profile
from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.io.figure_file import DPI, FIGURE_SUFFIXES, save_figure
from beztraj.motion import Motion

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from beztraj.vibration import BaseResponse, SensitivityCurve

__all__ = [
    "FIGURE_SUFFIXES",
    "plot_convergence",
    "plot_duration_map",
    "plot_motion_comparison",
    "plot_sensitivity",
    "plot_time_law",
    "plot_trajectory",
    "plot_vibration",
    "save_figure",
]


_MISSING = "plotting needs the 'plot' extra: pip install 'beztraj[plot]'"

#: Local style (applied with ``rc_context``, never globally).
_STYLE = {
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 9,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.6,
}

_QUANTITIES = (
    ("position", ""),
    ("velocity", "/s"),
    ("acceleration", "/s²"),
    ("jerk", "/s³"),
)


def _mpl() -> Any:
    """Import matplotlib or raise an ImportError with the install hint."""
    try:
        import matplotlib
        from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: F401
        from matplotlib.figure import Figure  # noqa: F401
    except ImportError as err:
        raise ImportError(_MISSING) from err
    return matplotlib


@contextlib.contextmanager
def _style() -> Iterator[None]:
    with _mpl().rc_context(_STYLE):
        yield


def _new_figure(width: float, height: float) -> Figure:
    _mpl()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _finish(fig: Figure, path: str | Path | None) -> Figure:
    if path is not None:
        save_figure(fig, path)
    return fig


def _colors(n: int) -> list[Any]:
    mpl = _mpl()
    cmap = mpl.colormaps["tab10"]
    return [cmap(i % 10) for i in range(n)]


# --------------------------------------------------------------------------- Fig 4


def plot_trajectory(
    traj: Motion,
    path: str | Path | None = None,
    *,
    unit: str = "rad",
    joint_names: Sequence[str] | None = None,
    limits: bool = True,
    dt: float | None = None,
    title: str | None = None,
) -> Figure:
    """Position, velocity, acceleration and jerk of every joint, limits drawn (Fig 4).

    Parameters
    ----------
    traj : Motion
        A :class:`~beztraj.trajectory.Trajectory` (its problem supplies names and
        limits) or any other motion.
    path : str or Path, optional
        Also save the figure here (.png, .svg, .pdf).
    unit : str
        Position unit for the axis labels (``rad``, ``m``, ...).
    joint_names : sequence of str, optional
        Legend names; default the trajectory's, else ``j1 .. jN``.
    limits : bool
        Draw ``±limit`` of each joint as a dashed line in the joint's colour.
    dt : float, optional
        Sample period, s; default ``duration / 2000``.
    title : str, optional
        Figure title; default states the duration.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not isinstance(traj, Motion):
        raise InputError(f"traj: must be a beztraj Motion, got {type(traj).__name__}")
    problem = getattr(traj, "problem", None)
    names = list(joint_names or getattr(traj, "joint_names", None) or [])
    names = names or [f"j{k + 1}" for k in range(traj.n_dof)]
    if len(names) != traj.n_dof:
        raise InputError(f"joint_names: has {len(names)} entries, expected {traj.n_dof}")
    step = dt if dt is not None else max(traj.duration, 1e-9) / 2000
    t, *values = traj.sample(step)
    bounds = (
        [None, problem.max_velocity, problem.max_acceleration, problem.max_jerk]
        if limits and problem is not None
        else [None] * 4
    )
    with _style():
        fig = _new_figure(10.0, 8.0)
        axes = fig.subplots(4, 1, sharex=True)
        colors = _colors(traj.n_dof)
        for row, (ax, (quantity, per), data, bound) in enumerate(
            zip(axes, _QUANTITIES, values, bounds, strict=True)
        ):
            for k in range(traj.n_dof):
                ax.plot(t, data[:, k], color=colors[k], label=names[k])
                if bound is not None:
                    for sign in (1.0, -1.0):
                        ax.axhline(sign * bound[k], color=colors[k], ls="--", lw=0.9, alpha=0.8)
            ax.set_ylabel(f"{quantity}\n[{unit}{per}]")
            if row == 0:
                ax.legend(ncol=min(traj.n_dof, 6), loc="upper left", fontsize=8)
        if bounds[1] is not None:
            (handle,) = axes[1].plot([], [], color="0.3", ls="--", lw=0.9)
            axes[1].legend([handle], ["±limit (joint colour)"], loc="upper right", fontsize=8)
        axes[-1].set_xlabel("time t [s]")
        axes[-1].set_xlim(0.0, max(traj.duration, 1e-9))
        fig.suptitle(title or f"Synchronized trajectory, duration T = {traj.duration:.4f} s")
    return _finish(fig, path)


# --------------------------------------------------------------------------- Fig 1


def plot_time_law(
    path: str | Path | None = None,
    m_t_values: Sequence[float] = (0.0, 0.25, 0.5, 0.75, 1.0),
) -> Figure:
    """The time law ``u(t_r)`` for several ``m_t`` (eq 8-9, Fig 1).

    ``u`` is monotone only for ``m_t <= 0.75`` (``u'(1/2) = 1.5 - 2 m_t``); larger
    values, which the paper allows, are drawn dashed.

    Parameters
    ----------
    path : str or Path, optional
        Also save the figure here.
    m_t_values : sequence of float
        Time-law parameters to draw.
    """
    t_r = np.linspace(0.0, 1.0, 401)
    with _style():
        fig = _new_figure(6.4, 5.0)
        ax = fig.subplots()
        colors = _colors(len(m_t_values))
        for color, m_t in zip(colors, m_t_values, strict=True):
            u = bezier.evaluate(bezier_profile.time_control_points(m_t), t_r)
            monotone = m_t <= bezier_profile.M_T_BOUNDS[1]
            label = f"m_t = {m_t:g}"
            if m_t == 0.25:
                label += " (u = t_r: control points equally spaced)"
            if not monotone:
                label += " (not monotone: outside beztraj's bounds)"
            ax.plot(t_r, u, color=color, ls="-" if monotone else "--", label=label)
        ax.set_xlabel("normalized time t_r = t / T [-]")
        ax.set_ylabel("curve parameter u [-]")
        ax.set_xlim(0, 1)
        ax.set_ylim(-0.05, 1.05)
        ax.set_title("Fig 1: time law u(t_r), control points [0, m_t, 0.5, 1 − m_t, 1]")
        ax.legend(loc="upper left")
    return _finish(fig, path)


# --------------------------------------------------------------------------- Fig 3


def plot_duration_map(
    distance: float,
    max_velocity: float,
    max_acceleration: float,
    max_jerk: float,
    path: str | Path | None = None,
    *,
    optimum: tuple[float, float] | None = None,
    best_path: FloatArray | None = None,
    joint_label: str = "joint 4",
    unit: str = "rad",
    resolution: int = 151,
) -> Figure:
    """Minimal duration over the ``(m_t, m_p)`` box for one joint (eq 14, Fig 3).

    Parameters
    ----------
    distance, max_velocity, max_acceleration, max_jerk : float
        ``|D|`` and the joint's limits (units, /s, /s², /s³).
    path : str or Path, optional
        Also save the figure here.
    optimum : (float, float), optional
        The planner's ``(m_t, m_p)``, marked with a star.
    best_path : ndarray, shape (k, 2), optional
        The swarm's best shape after each APSO iteration, drawn as a path.
    joint_label, unit : str
        For the title.
    resolution : int
        Grid points per axis.
    """
    from beztraj.solvers.solution import joint_durations
    from beztraj.timing import JointMoves

    m_t = np.linspace(*bezier_profile.M_T_BOUNDS, resolution)
    m_p = np.linspace(*bezier_profile.M_P_BOUNDS, resolution)
    mt_grid, mp_grid = np.meshgrid(m_t, m_p)
    limits = JointMoves(
        distance=np.array([distance]),
        max_velocity=np.array([max_velocity]),
        max_acceleration=np.array([max_acceleration]),
        max_jerk=np.array([max_jerk]),
    )
    duration = joint_durations(mt_grid[None], mp_grid[None], limits)[0]
    best = float(duration.min())
    with _style():
        mpl = _mpl()
        fig = _new_figure(7.6, 5.8)
        ax = fig.subplots()
        # Colour up to 2x the optimum: beyond that the map is only "much worse".
        norm = mpl.colors.Normalize(vmin=best, vmax=2.0 * best)
        mesh = ax.pcolormesh(m_t, m_p, duration, cmap="viridis_r", norm=norm, shading="auto")
        levels = best * np.array([1.01, 1.05, 1.1, 1.2, 1.4, 1.7, 2.0])
        contours = ax.contour(m_t, m_p, duration, levels=levels, colors="white", linewidths=0.8)
        ax.clabel(contours, fmt=lambda v: f"{v:.3f} s", fontsize=8)
        fig.colorbar(mesh, ax=ax, label="minimal duration T [s] (eq 14)", extend="max")
        if best_path is not None:
            bp = np.asarray(best_path, dtype=np.float64)
            ax.plot(
                bp[:, 0],
                bp[:, 1],
                "-o",
                color="tab:red",
                ms=3.5,
                lw=1.2,
                label=f"APSO global best, {bp.shape[0]} iterations",
            )
            ax.plot(bp[0, 0], bp[0, 1], "s", color="tab:red", ms=7, label="APSO start")
        if optimum is not None:
            at = joint_durations(np.array([[optimum[0]]]), np.array([[optimum[1]]]), limits)
            ax.plot(
                *optimum,
                "*",
                color="gold",
                mec="black",
                ms=16,
                label=f"planner's optimum m_t = {optimum[0]:.4f}, m_p = {optimum[1]:.4f}: "
                f"T = {float(at[0, 0]):.5f} s",
            )
            _zoom_on_optimum(ax, limits, optimum, float(at[0, 0]))
        ax.set_xlabel("time-law parameter m_t [-]")
        ax.set_ylabel("path parameter m_p [-]")
        ax.set_title(
            f"Fig 3: minimal duration of {joint_label} (|D| = {distance:.4g} {unit}); "
            f"grid minimum {best:.4f} s"
        )
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    return _finish(fig, path)


def _zoom_on_optimum(ax: Any, limits: Any, optimum: tuple[float, float], at: float) -> None:
    """Inset of Fig 3: ``T / T_min - 1`` near the optimum on a grid 60x finer.

    The main map's grid cannot resolve the optimum (its grid minimum lies above the
    true one); the inset shows how narrow the valley is and where the star sits in
    it. ``T_min`` is the smaller of the star's duration ``at`` and the inset grid's.
    """
    from beztraj.solvers.solution import joint_durations

    half = np.array([0.01, 0.02])  # half-widths in m_t, m_p
    lo = np.maximum(
        np.asarray(optimum) - half, [bezier_profile.M_T_BOUNDS[0], bezier_profile.M_P_BOUNDS[0]]
    )
    hi = np.minimum(
        np.asarray(optimum) + half, [bezier_profile.M_T_BOUNDS[1], bezier_profile.M_P_BOUNDS[1]]
    )
    m_t = np.linspace(lo[0], hi[0], 101)
    m_p = np.linspace(lo[1], hi[1], 101)
    mt_grid, mp_grid = np.meshgrid(m_t, m_p)
    duration = joint_durations(mt_grid[None], mp_grid[None], limits)[0]
    excess = duration / min(at, float(duration.min())) - 1.0
    mpl = _mpl()
    inset = ax.inset_axes((0.56, 0.06, 0.4, 0.4))
    levels = [0.0, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1]
    inset.contourf(
        m_t,
        m_p,
        excess,
        levels=levels,
        cmap="viridis_r",
        norm=mpl.colors.BoundaryNorm(levels, 256),
        extend="max",
    )
    lines = inset.contour(m_t, m_p, excess, levels=levels[1:], colors="white", linewidths=0.6)
    inset.clabel(lines, fmt=lambda v: f"{v:.0e}", fontsize=6)
    inset.plot(*optimum, "*", color="gold", mec="black", ms=11)
    inset.set_title("zoom: T / T_min - 1", fontsize=8, color="white")
    inset.tick_params(labelsize=6, colors="white")
    ax.indicate_inset_zoom(inset, edgecolor="white")


# --------------------------------------------------------------------------- Fig 5, 7


def plot_motion_comparison(
    motions: Mapping[str, Motion],
    path: str | Path | None = None,
    *,
    joint: int = 0,
    unit: str = "rad",
    limits: tuple[float, float, float] | None = None,
    title: str = "",
    samples: int = 2000,
) -> Figure:
    """One joint of several motions: position, velocity, acceleration, jerk (Figs 5, 7).

    Parameters
    ----------
    motions : mapping of str to Motion
        Legend label to motion; all must have joint ``joint``.
    path : str or Path, optional
        Also save the figure here.
    joint : int
        Joint index (0-based).
    unit : str
        Position unit (``rad``, ``m``).
    limits : (float, float, float), optional
        Velocity, acceleration and jerk limits, drawn dashed.
    title : str
        Figure title.
    samples : int
        Samples per motion.
    """
    horizon = max(m.duration for m in motions.values())
    with _style():
        fig = _new_figure(10.0, 7.0)
        axes = fig.subplots(2, 2, sharex=True).ravel()
        styles = ("-", "--", "-.", ":")
        for i, ((label, motion), color) in enumerate(
            zip(motions.items(), _colors(len(motions)), strict=True)
        ):
            t = np.linspace(0.0, horizon, samples)
            values = motion.at_time(t)
            for ax, data in zip(axes, values, strict=True):
                ax.plot(
                    t,
                    data[:, joint],
                    color=color,
                    ls=styles[i % 4],
                    label=f"{label} (T = {motion.duration:.4f} s)",
                )
        for r, (ax, (quantity, per)) in enumerate(zip(axes, _QUANTITIES, strict=True)):
            ax.set_ylabel(f"{quantity} [{unit}{per}]")
            if limits is not None and r > 0:
                for sign in (1.0, -1.0):
                    ax.axhline(
                        sign * limits[r - 1],
                        color="0.35",
                        ls="--",
                        lw=0.9,
                        label="±limit" if sign > 0 else None,
                    )
        for ax in axes[2:]:
            ax.set_xlabel("time t [s]")
        axes[0].set_xlim(0.0, horizon)
        axes[0].legend(loc="lower right", fontsize=8)
        if limits is not None:
            axes[1].legend(
                handles=axes[1].get_legend_handles_labels()[0][-1:],
                loc="upper right",
                fontsize=8,
            )
        fig.suptitle(title)
    return _finish(fig, path)


# --------------------------------------------------------------------------- Fig 8


def plot_vibration(
    responses: Mapping[str, BaseResponse],
    path: str | Path | None = None,
    *,
    residuals: Mapping[str, float] | None = None,
    notes: Mapping[str, str] | None = None,
    title: str = "Fig 8: base vibration x(t)",
) -> Figure:
    """Base vibration against time, with the residual window enlarged (Fig 8).

    Parameters
    ----------
    responses : mapping of str to BaseResponse
        Label to simulated response (``t`` in s, ``x`` in m).
    path : str or Path, optional
        Also save the figure here.
    residuals : mapping of str to float, optional
        Residual peak-to-peak per label, m, shown in the legend.
    notes : mapping of str to str, optional
        Text appended to a label's legend entry (e.g. the paper's printed value).
    title : str
        Figure title.
    """
    with _style():
        fig = _new_figure(10.0, 7.0)
        top, bottom = fig.subplots(2, 1)
        for (label, resp), color in zip(responses.items(), _colors(len(responses)), strict=True):
            text = label
            if residuals is not None and label in residuals:
                text += f": residual p-p {residuals[label] * 1e6:.3f} µm"
            if notes is not None and label in notes:
                text += f" {notes[label]}"
            um = resp.x * 1e6
            top.plot(resp.t, um, color=color, lw=1.1, label=text)
            after = resp.t >= resp.motion_duration
            bottom.plot(resp.t[after], um[after], color=color, lw=1.1, label=text)
            for ax in (top, bottom):
                ax.axvline(resp.motion_duration, color=color, ls=":", lw=1.0)
        ends = [r.motion_duration for r in responses.values()]
        top.axvspan(min(ends), max(r.t[-1] for r in responses.values()), color="0.9", zorder=0)
        top.set_title("during and after the motion (dotted: end of motion)")
        bottom.set_title("after the motion: residual vibration (enlarged)")
        for ax in (top, bottom):
            ax.set_xlabel("time t [s]")
            ax.set_ylabel("base displacement x [µm]")
            ax.legend(loc="upper right", fontsize=8)
        top.set_xlim(0.0, max(r.t[-1] for r in responses.values()))
        bottom.set_xlim(min(ends), max(r.t[-1] for r in responses.values()))
        fig.suptitle(title)
    return _finish(fig, path)


# --------------------------------------------------------------------------- APSO


def plot_convergence(
    cost_history: FloatArray,
    path: str | Path | None = None,
    *,
    joint_names: Sequence[str] | None = None,
    reference: FloatArray | None = None,
    reference_label: str = "reference optimum",
    title: str = "APSO convergence: best duration per iteration",
) -> Figure:
    """APSO cost history: each joint's best duration against the iteration.

    Parameters
    ----------
    cost_history : ndarray, shape (k, n)
        Best duration after each iteration, s.
    path : str or Path, optional
        Also save the figure here.
    joint_names : sequence of str, optional
        Legend names.
    reference : ndarray, shape (n,), optional
        Reference optimum per joint, s (e.g. the exact solver's, or the final
        value); the right panel shows ``T - reference`` on a log scale.
    reference_label : str
        What ``reference`` is, for the panel title.
    title : str
        Figure title.
    """
    hist = np.asarray(cost_history, dtype=np.float64)
    k, n = hist.shape
    names = list(joint_names or [f"j{i + 1}" for i in range(n)])
    ref = hist[-1] if reference is None else np.asarray(reference, dtype=np.float64)
    moving = ref > 0
    it = np.arange(k)
    with _style():
        fig = _new_figure(10.0, 4.6)
        left, right = fig.subplots(1, 2)
        for j, color in zip(range(n), _colors(n), strict=True):
            left.plot(it, hist[:, j], "-o", ms=2.5, color=color, label=names[j])
            if moving[j]:
                gap = np.maximum((hist[:, j] - ref[j]) / ref[j], 1e-16)
                right.semilogy(it, gap, "-o", ms=2.5, color=color, label=names[j])
        left.set_xlabel("iteration [-]")
        left.set_ylabel("best duration T_k [s]")
        left.set_title("best duration of each joint")
        right.set_xlabel("iteration [-]")
        right.set_ylabel("relative excess (T − T_ref) / T_ref [-]")
        label = "final value" if reference is None else reference_label
        right.set_title(f"excess over the {label} (floor 1e-16)")
        left.legend(fontsize=8, ncol=2)
        fig.suptitle(title)
    return _finish(fig, path)


# --------------------------------------------------------------------------- sensitivity


def plot_sensitivity(
    curves: Mapping[str, SensitivityCurve],
    path: str | Path | None = None,
    *,
    mark_hz: float | None = None,
    title: str = "Residual vibration against the base natural frequency",
) -> Figure:
    """Residual peak-to-peak against natural frequency, log scale.

    Parameters
    ----------
    curves : mapping of str to SensitivityCurve
        Label to curve (frequencies in Hz, peak-to-peak in m).
    path : str or Path, optional
        Also save the figure here.
    mark_hz : float, optional
        A frequency to mark (the paper's 24 Hz).
    title : str
        Figure title.
    """
    with _style():
        fig = _new_figure(9.0, 5.2)
        ax = fig.subplots()
        for (label, curve), color in zip(curves.items(), _colors(len(curves)), strict=True):
            ax.semilogy(
                curve.frequencies_hz,
                np.maximum(curve.peak_to_peak, 1e-18) * 1e6,
                color=color,
                label=label,
            )
        if mark_hz is not None:
            ax.axvline(
                mark_hz, color="0.3", ls="--", lw=1.0, label=f"{mark_hz:.4g} Hz (paper's base)"
            )
        ax.set_xlabel("base natural frequency f_n [Hz]")
        ax.set_ylabel("residual vibration, peak-to-peak [µm]")
        ax.set_title(title)
        ax.legend(fontsize=8)
    return _finish(fig, path)
