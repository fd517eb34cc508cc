"""The paper's figures and a self-contained HTML report (written by ``beztraj paper``).

:func:`paper_results` computes everything the figures and tables show: the 6-DOF
case of Table 1 (default solver, and APSO for the swarm's history), the S-curve and
sine-jerk baselines, and the single-axis case of Table 4 with its base vibration.
:func:`write_paper_outputs` draws the figures (:mod:`beztraj.plots`, the
``plot`` extra), writes them as PNG files and writes ``report.html``: one file with
every figure embedded as a base64 PNG, every table with the paper's printed values
beside ours, and the errata. It needs no network and opens by double-click.
"""

from __future__ import annotations

import base64
import datetime
import html
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from beztraj import __version__
from beztraj.api import plan, plan_problem
from beztraj.baselines import SCurve, SineJerkSCurve, TimeScaled
from beztraj.errors import InputError
from beztraj.motion import Motion
from beztraj.paper import cases as paper
from beztraj.paper.cases import ERRATA
from beztraj.paper.comparison import (
    BAND_SAMPLES,
    ResidualRow,
    own_motions,
    pareto_document,
    residual_rows,
)
from beztraj.trajectory import Trajectory
from beztraj.vibration import (
    BaseResponse,
    FlexibleBase,
    ResidualVibration,
    SensitivityCurve,
    residual_vibration,
    sensitivity_curve,
    simulate_base,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "ERRATA",
    "FIGURES",
    "PARETO_DATA",
    "PaperResults",
    "paper_results",
    "render_html",
    "write_paper_outputs",
]

#: Joint of Figs 3 and 5 (the paper's joint 4), 0-based.
FIG_JOINT = 3
#: Observation window of the residual vibration after the motion, s.
WINDOW = 1.0

#: File name and caption of each figure, in report order.
FIGURES = (
    ("fig1_time_law.png", "Fig 1 — time law u(t_r) for several m_t"),
    (
        "fig3_duration_map.png",
        "Fig 3 — minimal duration of joint 4 over (m_t, m_p), optimum and APSO global-best path",
    ),
    ("fig4_trajectory.png", "Fig 4 — the synchronized 6-DOF trajectory with the limits"),
    (
        "fig5_joint4_comparison.png",
        "Fig 5 — joint 4: Bezier beside the S-curve and sine-jerk baselines (each synchronized)",
    ),
    ("fig7_table4_profiles.png", "Fig 7 — the Table 4 move, both profiles at 1 s"),
    ("fig8_residual_vibration.png", "Fig 8 — base vibration against time"),
    ("apso_convergence.png", "APSO convergence (cost history)"),
    ("vibration_sensitivity.png", "Residual vibration against the base natural frequency"),
    (
        "pareto_duration_residual.png",
        "Beyond the paper — every profile of beztraj vibration on the Table 4 stage: duration "
        "against the worst residual over ±10 % of ω_n, Pareto front marked (the trapezoid's "
        "jerk is impulsive: it ignores the jerk limit)",
    ),
)
#: The numbers of the Pareto figure, written beside it (JSON, SI units): the rows of
#: ``beztraj vibration --json`` plus ``pareto_front`` per profile.
PARETO_DATA = "pareto_duration_residual.json"


@dataclass(frozen=True, eq=False)
class PaperResults:
    """Everything the paper's figures and tables show, computed by beztraj.

    Attributes
    ----------
    trajectory : Trajectory
        Table 1 case, default solver.
    apso : Trajectory
        Table 1 case, APSO (cost history and best path for Figs 3 and convergence).
    scurve, sine_jerk : Motion
        Synchronized baselines of the Table 1 case.
    table4 : dict of str to Motion
        The Table 4 move: ``"Bezier"`` and ``"sine-jerk"`` stretched to 1 s.
    table4_own : dict of str to Motion
        The same profiles at their own minimal durations.
    base : FlexibleBase
        The base of §4.2.
    responses : dict of str to BaseResponse
        Simulated base response to each ``table4`` profile.
    residuals : dict of str to ResidualVibration
        Residual vibration of each ``table4`` profile over :data:`WINDOW`.
    sensitivity : dict of str to SensitivityCurve
        Residual vibration against natural frequency, each ``table4`` profile.
    comparison : list of ResidualRow
        Every profile of ``beztraj vibration`` on the Table 4 stage at its own
        minimal time, with its residuals (:mod:`beztraj.paper.comparison`).
    seed : int
        APSO seed.
    """

    trajectory: Trajectory
    apso: Trajectory
    scurve: Motion
    sine_jerk: Motion
    table4: dict[str, Motion]
    table4_own: dict[str, Motion]
    base: FlexibleBase
    responses: dict[str, BaseResponse]
    residuals: dict[str, ResidualVibration]
    sensitivity: dict[str, SensitivityCurve]
    comparison: list[ResidualRow]
    seed: int


def paper_results(seed: int = 0) -> PaperResults:
    """Compute the paper's cases (Table 1 and Table 4).

    Parameters
    ----------
    seed : int
        Seed of the APSO runs.
    """
    problem = paper.table1_problem()
    traj = plan_problem(problem, seed=seed)
    apso = traj if traj.solver == "apso" else plan_problem(problem, solver="apso", seed=seed)
    limits = (
        problem.start,
        problem.goal,
        problem.max_velocity,
        problem.max_acceleration,
        problem.max_jerk,
    )
    t4 = paper.TABLE4
    move = paper.table4_move()
    own: dict[str, Motion] = {"Bezier": plan(*move, seed=seed), "sine-jerk": SineJerkSCurve(*move)}
    common: dict[str, Motion] = {k: TimeScaled(m, t4["duration"]) for k, m in own.items()}
    base = paper.TABLE4_BASE
    responses = {k: simulate_base(m, base, window=WINDOW) for k, m in common.items()}
    residuals = {k: residual_vibration(m, base, window=WINDOW) for k, m in common.items()}
    sensitivity = {k: sensitivity_curve(m, base, window=WINDOW) for k, m in common.items()}
    stage = (t4["distance"], t4["max_velocity"], t4["max_acceleration"], t4["max_jerk"])
    comparison = residual_rows(own_motions(*stage, base), base, WINDOW)
    return PaperResults(
        trajectory=traj,
        apso=apso,
        scurve=SCurve(*limits),
        sine_jerk=SineJerkSCurve(*limits),
        table4=common,
        table4_own=own,
        base=base,
        responses=responses,
        residuals=residuals,
        sensitivity=sensitivity,
        comparison=comparison,
        seed=seed,
    )


def _figure_makers(r: PaperResults) -> dict[str, Callable[[], Figure]]:
    from beztraj import plots
    from beztraj.plot_pareto import plot_pareto

    pareto = pareto_document(r.comparison, WINDOW)["profiles"]

    traj, problem = r.trajectory, r.trajectory.problem
    k = FIG_JOINT
    history = r.apso.solution.cost_history
    best_path = r.apso.solution.best_path
    reference = traj.joint_durations if traj.solver != "apso" else None
    t4 = paper.TABLE4
    notes = {
        "Bezier": f"(paper {paper.VIBRATION_PRINTED_UM['bezier']:g} µm)",
        "sine-jerk": "(symmetric; the paper's asymmetric profile: "
        f"{paper.VIBRATION_PRINTED_UM['asymmetric-sine-jerk']:g} µm)",
    }
    residual = {n: v.peak_to_peak_closed_form for n, v in r.residuals.items()}
    return {
        "fig1_time_law.png": lambda: plots.plot_time_law(),
        "fig3_duration_map.png": lambda: plots.plot_duration_map(
            float(abs(problem.displacement[k])),
            float(problem.max_velocity[k]),
            float(problem.max_acceleration[k]),
            float(problem.max_jerk[k]),
            optimum=(float(traj.m_t[k]), float(traj.m_p[k])),
            best_path=None if best_path is None else best_path[:, k, :],
            joint_label=f"joint {k + 1}",
        ),
        "fig4_trajectory.png": lambda: plots.plot_trajectory(
            traj,
            title=f"Fig 4: Table 1 case after time synchronization, T = {traj.duration:.5f} s "
            f"(paper {paper.TABLE3_PRESENT['execution_time']} s); dashed: ±limits",
        ),
        "fig5_joint4_comparison.png": lambda: plots.plot_motion_comparison(
            {
                "Bezier (beztraj)": traj,
                "S-curve, 7 segments": r.scurve,
                "sine-jerk S-curve": r.sine_jerk,
            },
            joint=k,
            limits=(
                float(problem.max_velocity[k]),
                float(problem.max_acceleration[k]),
                float(problem.max_jerk[k]),
            ),
            title=f"Fig 5: joint {k + 1} of the Table 1 case, each profile synchronized",
        ),
        "fig7_table4_profiles.png": lambda: plots.plot_motion_comparison(
            r.table4,
            unit="m",
            limits=(t4["max_velocity"], t4["max_acceleration"], t4["max_jerk"]),
            title=f"Fig 7: Table 4 move ({t4['distance']} m), both profiles at "
            f"{t4['duration']:g} s",
        ),
        "fig8_residual_vibration.png": lambda: plots.plot_vibration(
            r.responses,
            residuals=residual,
            notes=notes,
            title="Fig 8: base vibration (eq 22 corrected; m₂/m₁ = 0.1, 24 Hz, ξ = 0.03)",
        ),
        "apso_convergence.png": lambda: plots.plot_convergence(
            np.asarray(history),
            joint_names=traj.joint_names,
            reference=reference,
            reference_label=f"{traj.solver} solver's optimum",
            title=f"APSO convergence, Table 1 case (seed {r.seed}, 50 particles)",
        ),
        "vibration_sensitivity.png": lambda: plots.plot_sensitivity(
            {f"{n} at {t4['duration']:g} s": c for n, c in r.sensitivity.items()},
            mark_hz=t4["natural_frequency"] / (2 * math.pi),
            title="Residual vibration against the base natural frequency (Table 4 move)",
        ),
        "pareto_duration_residual.png": lambda: plot_pareto(
            [p["name"] for p in pareto],
            [p["duration"] for p in pareto],
            [p["residual_p2p_band_max"] for p in pareto],
            [p["pareto_front"] for p in pareto],
            title=f"Table 4 stage, each profile at its own minimal time (window {WINDOW:g} s)",
        ),
    }


# --------------------------------------------------------------------------- HTML

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;max-width:1200px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:1em 0;font-size:.92em}
th,td{border:1px solid #bbb;padding:.25em .6em;text-align:right}
th{background:#f0f0f0}td.l,th.l{text-align:left}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-style:italic;color:#444}.ok{color:#176317}.warn{color:#a0520d}
code{background:#f4f4f4;padding:0 .2em}
"""


def _esc(value: object) -> str:
    return html.escape(str(value), quote=True)


def _table(header: list[str], rows: list[list[Any]], left: int = 1) -> str:
    def cell(tag: str, i: int, v: Any) -> str:
        cls = ' class="l"' if i < left else ""
        return f"<{tag}{cls}>{_esc(v)}</{tag}>"

    head = "".join(cell("th", i, h) for i, h in enumerate(header))
    body = "".join(
        "<tr>" + "".join(cell("td", i, v) for i, v in enumerate(row)) + "</tr>" for row in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _pct(ours: float, printed: float) -> str:
    return f"{100.0 * (ours - printed) / printed:+.2f} %"


def _table1(traj: Trajectory) -> str:
    p = traj.problem
    rows = [
        [
            name,
            f"{p.start[k]:.4f}",
            f"{p.goal[k]:.4f}",
            f"{p.max_velocity[k]:g}",
            f"{p.max_acceleration[k]:g}",
            f"{p.max_jerk[k]:g}",
        ]
        for k, name in enumerate(traj.joint_names)
    ]
    return _table(
        ["joint", "start [rad]", "goal [rad]", "v_max [rad/s]", "a_max [rad/s²]", "j_max [rad/s³]"],
        rows,
    )


def _table2(traj: Trajectory) -> str:
    before = traj.unsynchronized_peaks
    after = np.stack([traj.peak_velocity, traj.peak_acceleration, traj.peak_jerk])
    rows = []
    for k in range(traj.n_dof):
        for r, quantity in enumerate(
            ("velocity [rad/s]", "acceleration [rad/s²]", "jerk [rad/s³]")
        ):
            pb = paper.TABLE2_PRINTED["before"][k][r]
            pa = paper.TABLE2_PRINTED["after"][k][r]
            b, a = float(before[r, k]), float(after[r, k])
            rows.append(
                [
                    str(k + 1) if r == 0 else "",
                    quantity,
                    f"{b:.3f}",
                    f"{pb:g}",
                    _pct(b, pb),
                    f"{a:.3f}",
                    f"{100 * a / b:.1f} %",
                    f"{pa:g}",
                    _pct(a, pa),
                ]
            )
    return _table(
        [
            "joint",
            "quantity",
            "before (ours)",
            "before (paper)",
            "diff",
            "after (ours)",
            "after/before",
            "after (paper)",
            "diff",
        ],
        rows,
        left=2,
    )


def _table3(r: PaperResults) -> str:
    traj = r.trajectory
    t_paper = paper.TABLE3_PRESENT["execution_time"]
    j_paper = paper.TABLE3_PRESENT["max_jerk"]
    top = float(traj.peak_jerk.max())
    joints = ", ".join(str(i + 1) for i in np.flatnonzero(traj.peak_jerk >= 0.99 * top))
    rows: list[list[Any]] = [
        ["Present (paper)", "higher-order Bezier curve", f"{t_paper}", f"{j_paper:g} (joint 1, 4)"],
        [
            f"beztraj, solver {traj.solver}",
            "higher-order Bezier curve",
            f"{traj.duration:.5f} ({_pct(traj.duration, t_paper)})",
            f"{top:.2f} (joint {joints})",
        ],
    ]
    if r.apso is not traj:
        rows.append(
            [
                f"beztraj, solver apso, seed {r.seed}",
                "higher-order Bezier curve",
                f"{r.apso.duration:.5f} ({_pct(r.apso.duration, t_paper)})",
                f"{float(r.apso.peak_jerk.max()):.2f}",
            ]
        )
    for name, motion in (("beztraj baseline", r.scurve), ("beztraj baseline", r.sine_jerk)):
        kind = "7-segment constant-jerk S-curve" if motion is r.scurve else "sine-jerk S-curve"
        rows.append([name, kind, f"{motion.duration:.5f}", f"{float(motion.peak_jerk.max()):.2f}"])
    return _table(
        ["work", "trajectory model", "execution time [s]", "maximum jerk [rad/s³]"], rows, left=2
    )


def _table4(r: PaperResults) -> str:
    printed = {
        "Bezier": paper.VIBRATION_PRINTED_UM["bezier"],
        "sine-jerk": paper.VIBRATION_PRINTED_UM["asymmetric-sine-jerk"],
    }
    rows = []
    for name, motion in r.table4.items():
        own = r.table4_own[name]
        res = r.residuals[name]
        note = "" if name == "Bezier" else " (paper: Wu et al.'s asymmetric profile)"
        rows.append(
            [
                name,
                f"{own.duration:.5f}",
                f"{motion.duration:g}",
                f"{float(motion.peak_velocity[0]):.4f}",
                f"{float(motion.peak_acceleration[0]):.4f}",
                f"{float(motion.peak_jerk[0]):.3f}",
                f"{res.peak_to_peak * 1e6:.4f}",
                f"{res.peak_to_peak_closed_form * 1e6:.4f}",
                f"{printed[name]:g}{note}",
            ]
        )
    return _table(
        [
            "profile",
            "own minimal T [s]",
            "T used [s]",
            "peak v [m/s]",
            "peak a [m/s²]",
            "peak j [m/s³]",
            "residual p-p, simulated [µm]",
            "residual p-p, closed form [µm]",
            "paper [µm]",
        ],
        rows,
        left=1,
    )


def _pareto_table(r: PaperResults) -> str:
    rows = [
        [
            p["name"],
            f"{p['duration']:.5f}",
            f"{p['residual_p2p'] * 1e6:.4g}",
            f"{p['residual_p2p_band_max'] * 1e6:.4g}",
            "yes" if p["pareto_front"] else "",
        ]
        for p in pareto_document(r.comparison, WINDOW)["profiles"]
    ]
    return _table(
        [
            "profile",
            "own minimal T [s]",
            "residual p-p at ω_n [µm]",
            "worst over ±10 % of ω_n [µm]",
            "Pareto front",
        ],
        rows,
    )


def render_html(r: PaperResults, images: dict[str, bytes]) -> str:
    """The report as one HTML document; ``images`` maps figure file names to PNG bytes."""
    traj = r.trajectory
    t4 = paper.TABLE4
    figures = []
    for name, caption in FIGURES:
        if name not in images:
            continue
        data = base64.b64encode(images[name]).decode("ascii")
        figures.append(
            f'<figure id="{_esc(name)}"><img alt="{_esc(caption)}" '
            f'src="data:image/png;base64,{data}"><figcaption>{_esc(caption)} '
            f"(<code>{_esc(name)}</code>)</figcaption></figure>"
        )
    errata = "".join(f"<li>{_esc(e)}</li>" for e in ERRATA)
    stamp = datetime.date.today().isoformat()
    within = bool(
        np.all(traj.peak_velocity <= traj.problem.max_velocity)
        and np.all(traj.peak_acceleration <= traj.problem.max_acceleration)
        and np.all(traj.peak_jerk <= traj.problem.max_jerk)
    )
    verdict = (
        '<span class="ok">all certified peaks are within the limits</span>'
        if within
        else '<span class="warn">a certified peak exceeds its limit</span>'
    )
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>beztraj: reproduction of Han, Song &amp; Pak (2026)</title>
<style>{_CSS}</style></head><body>
<h1>beztraj {_esc(__version__)}: reproduction of the paper</h1>
<p>{_esc(paper.CITATION)}.</p>
<p>Generated {stamp} by <code>beztraj paper --out</code> (solver {_esc(traj.solver)},
APSO seed {r.seed}). Everything on this page was computed by beztraj; the paper's
printed values stand beside ours. This file is self-contained (no network needed).</p>

<h2>6-DOF case (Table 1)</h2>
{_table1(traj)}
<p><b>Execution time {traj.duration:.5f} s</b> (paper {paper.TABLE3_PRESENT["execution_time"]} s,
{_pct(traj.duration, paper.TABLE3_PRESENT["execution_time"])}); {verdict}.</p>

<h2>Table 2: peaks before and after time synchronization</h2>
<p>Peaks are certified suprema of the continuous motion, not maxima over samples.</p>
{_table2(traj)}

<h2>Table 3: execution time and maximum jerk</h2>
<p>The paper's other rows (Perumaal and Jawahar 2.513 s; Fang et al. 1.876 s; Wu et al.
1.6286 s; Han et al. 1.816 s; Wang et al. 4.609 s) are printed results of other methods,
shown in the paper only. The baselines below are beztraj's own, under the same limits.</p>
{_table3(r)}

<h2>Table 4: residual vibration of the single-axis stage (§4.2)</h2>
<p>Move {t4["distance"]} m under v = {t4["max_velocity"]} m/s, a = {t4["max_acceleration"]} m/s²,
j = {t4["max_jerk"]} m/s³; base m₂/m₁ = {t4["mass_ratio"]}, ω_n = {t4["natural_frequency"]} rad/s
(24 Hz), ξ = {t4["damping_ratio"]}; residual = peak-to-peak of x over [T, T + {WINDOW:g} s].
Both profiles are stretched to the paper's common {t4["duration"]:g} s.</p>
{_table4(r)}

<h2>Beyond the paper: every profile of <code>beztraj vibration</code></h2>
<p>The same stage and base, each profile at its own minimal time; the worst residual is
sampled at {BAND_SAMPLES} frequencies over ±10 % of ω_n (closed form, window {WINDOW:g} s).
Numbers: <code>{PARETO_DATA}</code>; figure: <code>pareto_duration_residual.png</code>.</p>
{_pareto_table(r)}

<h2>Figures</h2>
{"".join(figures)}

<h2>Errata of the paper</h2>
<ol>{errata}</ol>
</body></html>
"""


def write_paper_outputs(
    out_dir: str | Path, *, seed: int = 0, field: str = "out_dir"
) -> list[Path]:
    """Write every paper figure as PNG and ``report.html`` into ``out_dir``.

    Parameters
    ----------
    out_dir : str or Path
        Output folder; created if missing (its parent must exist).
    seed : int
        APSO seed.
    field : str
        The name of ``out_dir`` in error messages.

    Returns
    -------
    list of Path
        The PNG files in :data:`FIGURES` order, :data:`PARETO_DATA`, then
        ``report.html``.

    Raises
    ------
    InputError
        If ``out_dir`` cannot be created.
    ImportError
        If matplotlib (the ``plot`` extra) is missing.
    """
    from beztraj import plots
    from beztraj.io.atomic import write_file

    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{field}: not a folder: {str(out)!r}")
    if not out.parent.is_dir():
        raise InputError(f"{field}: parent folder does not exist: {str(out.parent)!r}")
    plots._mpl()  # fail before any computation if matplotlib is missing
    out.mkdir(exist_ok=True)
    results = paper_results(seed)
    makers = _figure_makers(results)
    images: dict[str, bytes] = {}
    written: list[Path] = []
    for name, _ in FIGURES:
        fig = makers[name]()
        path = plots.save_figure(fig, out / name)
        images[name] = path.read_bytes()
        written.append(path)
    data = out / PARETO_DATA
    text = json.dumps(pareto_document(results.comparison, WINDOW), indent=2, allow_nan=False) + "\n"
    write_file(data, text.encode("utf-8"), field)
    written.append(data)
    report = out / "report.html"
    write_file(report, render_html(results, images).encode("utf-8"), field)
    written.append(report)
    return written
