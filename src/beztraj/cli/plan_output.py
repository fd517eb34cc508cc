"""``beztraj plan``'s outputs: the ``--json`` document and the table of a plan.

:class:`CliPlan` holds a planned motion with the limits it was planned under;
:func:`motion_summary` is the ``--json`` document (SI units, no NaN or inf) and
:func:`format_table` the readable table. The optimal family's keys come from
:mod:`beztraj.cli.optimal_output`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from beztraj._types import FloatArray
from beztraj.cli.optimal_output import format_optimal_table, optimal_summary, planned_under
from beztraj.motion import Motion
from beztraj.optimal.trajectory import OptimalMotion
from beztraj.solvers.solution import Regime
from beztraj.trajectory import Trajectory
from beztraj.waypoints import WaypointMotion

__all__ = ["CliPlan", "format_table", "motion_summary", "trajectory_summary"]


@dataclass(frozen=True, eq=False)
class CliPlan:
    """A planned motion with the limits it was planned under, for tables and files.

    Attributes
    ----------
    motion : Motion
        A :class:`~beztraj.trajectory.Trajectory`, a shaped one, or a
        :class:`~beztraj.waypoints.WaypointMotion`.
    joint_names : tuple of str
    limits : ndarray, shape (3, n_dof)
        Velocity, acceleration, jerk limits used (after scaling; ``inf``: none).
    min_position, max_position : ndarray, shape (n_dof,)
        Position bounds checked (``-inf``/``inf``: none).
    solver, sync : str
    shaper : str or None
    velocity_scaling, acceleration_scaling : float
    profile : str
        ``"bezier"`` or ``"optimal"``.
    """

    motion: Motion
    joint_names: tuple[str, ...]
    limits: FloatArray
    min_position: FloatArray
    max_position: FloatArray
    solver: str
    sync: str
    shaper: str | None
    velocity_scaling: float
    acceleration_scaling: float
    profile: str = "bezier"


def _number_or_none(value: float) -> float | None:
    """JSON has no inf: ``None`` (null) stands for "no limit"."""
    return float(value) if math.isfinite(value) else None


def motion_summary(result: CliPlan) -> dict[str, Any]:
    """The ``--json`` document: duration, options, one entry per joint, legs (SI units).

    Each joint lists its certified peaks and the limits used (``null``: none);
    a single time-synchronized plan adds each joint's own duration, shape and
    synchronization factor; a waypoint motion adds ``segments``.
    """
    motion = result.motion
    legs = motion.segments if isinstance(motion, WaypointMotion) else (motion,)
    single = legs[0] if len(legs) == 1 else None
    inner: Any = getattr(single, "inner", single)
    joints = []
    optimal = optimal_summary(single) if isinstance(single, OptimalMotion) else None
    optimal_legs = all(isinstance(leg, OptimalMotion) for leg in legs)
    for k, name in enumerate(result.joint_names):
        entry: dict[str, Any] = {"name": name}
        if optimal is not None:
            entry.update(optimal["joints"][k])
        elif optimal_legs:
            entry.update({"m_t": None, "m_p": None, "peak_snap": _legs_peak_snap(legs, k)})
        if isinstance(single, Trajectory):
            entry["duration"] = float(single.joint_durations[k])
            entry["sync_factor"] = float(single.sync_factors[k])
            regimes = single.solution.regimes
            entry["regime"] = None if regimes is None else Regime(int(regimes[k])).label
        if inner is not None and hasattr(inner, "m_t"):
            entry["m_t"] = float(inner.m_t[k])
            entry["m_p"] = float(inner.m_p[k])
        entry["peak_velocity"] = float(motion.peak_velocity[k])
        entry["peak_acceleration"] = float(motion.peak_acceleration[k])
        entry["peak_jerk"] = float(motion.peak_jerk[k])
        for i, key in enumerate(("max_velocity", "max_acceleration", "max_jerk")):
            entry[key] = _number_or_none(result.limits[i, k])
        entry["min_position"] = _number_or_none(result.min_position[k])
        entry["max_position"] = _number_or_none(result.max_position[k])
        joints.append(entry)
    doc: dict[str, Any] = {
        "profile": result.profile,
        "duration": motion.duration,
        "solver": result.solver if result.profile == "bezier" else None,
        "sync": result.sync,
        "shaper": result.shaper,
        "velocity_scaling": result.velocity_scaling,
        "acceleration_scaling": result.acceleration_scaling,
        "joints": joints,
    }
    if isinstance(legs[0], OptimalMotion) and optimal_legs:
        doc.update(planned_under(legs[0]))
    if isinstance(motion, WaypointMotion):
        doc["segments"] = [
            {"start_time": float(t0), "duration": leg.duration}
            for t0, leg in zip(motion.start_times, motion.segments, strict=True)
        ]
    return doc


def _legs_peak_snap(legs: Sequence[Motion], k: int) -> float | None:
    """Joint ``k``'s largest certified snap over optimal legs; ``None`` if a jerk jumps."""
    if not all(isinstance(leg, OptimalMotion) and leg.jerk_is_continuous for leg in legs):
        return None
    return max(float(leg.peak_snap[k]) for leg in legs if isinstance(leg, OptimalMotion))


def trajectory_summary(traj: Trajectory) -> dict[str, Any]:
    """:func:`motion_summary` of a plain :class:`~beztraj.trajectory.Trajectory`."""
    n = traj.n_dof
    return motion_summary(
        CliPlan(
            traj,
            traj.joint_names,
            traj.limits,
            np.full(n, -np.inf),
            np.full(n, np.inf),
            traj.solver,
            traj.sync,
            None,
            1.0,
            1.0,
        )
    )


def format_table(result: CliPlan) -> str:
    """A readable per-joint table of the plan (from :func:`motion_summary`)."""
    if isinstance(result.motion, OptimalMotion):
        return format_optimal_table(result.motion)
    doc = motion_summary(result)
    names = result.joint_names
    width = max(5, *(len(n) for n in names))
    family = f"solver {doc['solver']}" if doc["solver"] else f"profile {doc['profile']}"
    what = f"{len(names)} joints, {family}, sync {doc['sync']}"
    if doc["shaper"]:
        what += f", shaper {doc['shaper']}"
    scaling = (doc["velocity_scaling"], doc["acceleration_scaling"])
    if scaling != (1.0, 1.0):
        what += f", scaling v {scaling[0]:g} a {scaling[1]:g}"
    lines = [f"duration {doc['duration']:.6f} s  ({what})"]
    for i, leg in enumerate(doc.get("segments", [])):
        lines.append(f"  segment {i + 1}: from {leg['start_time']:.6f} s, {leg['duration']:.6f} s")
    lines.append("")
    joints = doc["joints"]
    per_joint = "duration" in joints[0]
    head = f"{'joint':<{width}}"
    if per_joint:
        head += f"  {'T_k [s]':>9}  {'c_k':>6}  {'m_t':>7}  {'m_p':>7}"
    head += f"  {'|v|max / limit':>19}  {'|a|max / limit':>19}  {'|j|max / limit':>19}"
    lines.append(head)

    def limit(value: float | None) -> str:
        return "none" if value is None else f"{value:.4g}"

    for entry in joints:
        row = f"{entry['name']:<{width}}"
        if per_joint:
            row += (
                f"  {entry['duration']:9.6f}  {entry['sync_factor']:6.4f}"
                f"  {entry['m_t']:7.4f}  {entry['m_p']:7.4f}"
            )
        for peak, key in (
            ("peak_velocity", "max_velocity"),
            ("peak_acceleration", "max_acceleration"),
            ("peak_jerk", "max_jerk"),
        ):
            row += f"  {entry[peak]:9.4f} / {limit(entry[key]):<7}"
        lines.append(row)
    lines.append("")
    lines.append("peaks are certified suprema of the synchronized motion (units/s, /s², /s³)")
    return "\n".join(lines)
