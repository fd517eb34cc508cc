"""``beztraj plan --profile optimal``: the JSON document and the table of an optimal-family plan.

The JSON keys are those of the Bezier plan's (``duration``, ``joints`` with
``name``, ``duration``, ``sync_factor`` and the certified peaks), with
``profile: "optimal"``, the planner's ``sync``, ``max_snap`` and ``modes`` (each with
its ``joints`` and ``max_residual``, :func:`planned_under`), and per joint
``peak_snap`` (``null`` when the jerk jumps) and ``m_t``/``m_p`` ``null`` (this
family has no Bezier shape). A waypoint motion of optimal legs has the same keys,
its peaks the largest of its legs'.
"""

from __future__ import annotations

from typing import Any

from beztraj.optimal.trajectory import OptimalMotion

__all__ = ["format_optimal_table", "optimal_summary", "planned_under"]


def optimal_summary(motion: OptimalMotion) -> dict[str, Any]:
    """The ``--json`` document of an optimal-family plan (SI units, no NaN or inf).

    Examples
    --------
    >>> from beztraj.optimal import plan_optimal
    >>> from beztraj.problem import make_problem
    >>> doc = optimal_summary(plan_optimal(make_problem([0.0], [0.8], [1.24], [6.0], [80.0])))
    >>> doc["profile"], doc["joints"][0]["peak_jerk"], doc["joints"][0]["peak_snap"]
    ('optimal', 80.0, None)
    """
    snap = motion.peak_snap.tolist() if motion.jerk_is_continuous else None
    joints = []
    for k, name in enumerate(motion.joint_names):
        joints.append(
            {
                "name": name,
                "duration": float(motion.joint_durations[k]),
                "m_t": None,
                "m_p": None,
                "sync_factor": float(motion.sync_factors[k]),
                "peak_velocity": float(motion.peak_velocity[k]),
                "peak_acceleration": float(motion.peak_acceleration[k]),
                "peak_jerk": float(motion.peak_jerk[k]),
                "peak_snap": None if snap is None else float(snap[k]),
            }
        )
    return {
        "profile": "optimal",
        "duration": motion.duration,
        "sync": motion.sync,
        **planned_under(motion),
        "joints": joints,
    }


def planned_under(motion: OptimalMotion) -> dict[str, Any]:
    """``max_snap`` (per joint, or ``None``) and ``modes`` as the plan applied them.

    Each mode as its ``Mode`` fields: ``natural_frequency`` (rad/s), ``damping_ratio``,
    ``tolerance``, ``max_residual`` (``None``: the default bound) and ``joints``
    (``None``: every joint).

    Examples
    --------
    >>> from beztraj import Mode, plan
    >>> m = plan([0.0, 0.0], [0.8, 0.1], [1.24] * 2, [6.0] * 2, [80.0] * 2,
    ...          profile="optimal", modes=[Mode(150.8, 0.03, joints=(1,))])
    >>> planned_under(m)["modes"][0]["joints"], planned_under(m)["max_snap"]
    ([1], None)
    """
    return {
        "max_snap": None if motion.max_snap is None else motion.max_snap.tolist(),
        "modes": [
            {
                "natural_frequency": mode.natural_frequency,
                "damping_ratio": mode.damping_ratio,
                "tolerance": mode.tolerance,
                "max_residual": mode.max_residual,
                "joints": None if mode.joints is None else list(mode.joints),
            }
            for mode in motion.modes
        ],
    }


def format_optimal_table(motion: OptimalMotion) -> str:
    """A readable per-joint table of an optimal-family plan."""
    p = motion.problem
    width = max(5, *(len(n) for n in motion.joint_names))
    snap = motion.peak_snap if motion.jerk_is_continuous else None
    limits = motion.max_snap
    head = f"duration {motion.duration:.6f} s  ({motion.n_dof} joints, profile optimal"
    head += (
        f", {len(motion.modes)} mode{'s' if len(motion.modes) != 1 else ''}, sync {motion.sync})"
    )
    columns = (
        f"{'joint':<{width}}  {'T_k [s]':>9}  {'c_k':>6}"
        f"  {'|v|max / limit':>19}  {'|a|max / limit':>19}  {'|j|max / limit':>19}"
    )
    if snap is not None:
        columns += f"  {'|s|max / limit':>21}"
    lines = [head, "", columns]
    for k, name in enumerate(motion.joint_names):
        row = (
            f"{name:<{width}}  {motion.joint_durations[k]:9.6f}  {motion.sync_factors[k]:6.4f}"
            f"  {motion.peak_velocity[k]:9.4f} / {p.max_velocity[k]:<7.4g}"
            f"  {motion.peak_acceleration[k]:9.4f} / {p.max_acceleration[k]:<7.4g}"
            f"  {motion.peak_jerk[k]:9.4f} / {p.max_jerk[k]:<7.4g}"
        )
        if snap is not None:
            bound = "-" if limits is None else f"{limits[k]:.4g}"
            row += f"  {snap[k]:11.4f} / {bound:<7}"
        lines.append(row)
    lines.append("")
    lines.append("peaks are certified suprema of the synchronized motion (units/s, /s², /s³, /s⁴)")
    return "\n".join(lines)
