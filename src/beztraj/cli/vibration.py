"""``beztraj vibration``: residual base vibration of the paper's §4.2 case, all profiles.

Prints two tables, each profile at its own minimal time and every profile at the
paper's common 1.0 s, with the paper's reported figures beside; ``--json`` prints
the own-minimal-time table as ``{"profiles": [{"name", "duration", "peak_velocity",
"peak_acceleration", "peak_jerk", "residual_p2p", "residual_p2p_low",
"residual_p2p_high", "residual_p2p_band_max"}]}`` in SI units (m, s); ``_low`` and
``_high`` are the residuals with the base's frequency at 0.9 and 1.1 omega_n (closed
form), ``_band_max`` the worst over that band (sampled,
:data:`beztraj.paper.comparison.BAND_SAMPLES`; the Pareto figure of ``beztraj paper
--out`` plots it against the duration). ``peak_jerk`` is
``null`` for the trapezoid, whose jerk is impulsive. The rows of the ``optimal``
family are described in :mod:`beztraj.paper.comparison`.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from beztraj.errors import InputError, renamed_field
from beztraj.modes import Mode
from beztraj.motion import Motion
from beztraj.optimal.planner import MAX_BAND_OSCILLATIONS
from beztraj.paper.cases import TABLE4
from beztraj.paper.comparison import (
    PAPER_DURATION,
    PAPER_FIGURES,
    PROFILE_NAMES,
    ResidualRow,
    bounded_peak_jerk,
    common_motions,
    own_motions,
    residual_rows,
    row_summary,
)
from beztraj.vibration import FlexibleBase

__all__ = ["register", "run", "PROFILE_NAMES"]

#: Micrometres per metre (the tables print µm).
_MICRO = 1e6
#: Width of the profile-name column.
_NAME_WIDTH = 16

_STATEMENT = """\
Paper (§4.2, Figure 8), both profiles at 1 s: Bezier about 2.6 µm, Wu et al.'s locally
asymmetric 15-segment sine-jerk profile (alpha = 1, beta = 0.972) about 4.8 µm.
Reproduced: the model (eq 22 with the damping term 2 xi omega_n x' the paper drops),
the move and limits of Table 4, and the Bezier profile. Not reproduced: Wu et al.'s
profile is not specified in the paper (its segment times are not given), so
"sine-jerk" here is the symmetric sine-jerk S-curve, not the paper's comparison
profile. Residual = peak-to-peak of x over [T, T + window]; "sim" is the exact
first-order-hold simulation, "closed" the Duhamel integral with the exact free
response; they agree to about 1e-5 relative, down to an absolute floor near
1e-15 m (the simulation's rounding), which is where the shaped profiles sit.
"0.9 wn", "1.1 wn": closed-form residual (µm) with the base's frequency 10 % off.
Beyond the paper: "optimal" is the time-optimal jerk-limited move with zero residual
at omega_n; "optimal-band" keeps the residual amplitude below 1e-4 of the static
deflection a_max / omega^2 over the whole +-10 % band; "optimal-smooth" adds a snap
limit of 5287 m/s^4 (jerk continuous); "scurve-zv", "scurve-zvd" are the 7-segment
profile convolved with the ZV and ZVD shapers. In the 1-s table the optimal rows are
re-solved at 1 s (a time stretch would detune them)."""


def register(sub: Any) -> None:
    """Add the ``vibration`` sub-command."""
    p = sub.add_parser(
        "vibration",
        help="residual base vibration of the paper's Table 4 case, all profiles",
        description="Simulate the flexible base of the paper's §4.2 (eq 22, corrected) "
        "under the Bezier profile, its ZV/ZVD-shaped variants and five baselines.",
    )
    p.add_argument(
        "--natural-frequency",
        type=float,
        default=TABLE4["natural_frequency"],
        help="base natural frequency omega_n, rad/s (default 150.8 = 24 Hz)",
    )
    p.add_argument(
        "--damping",
        type=float,
        default=TABLE4["damping_ratio"],
        help="base damping ratio xi, 0 <= xi <= 0.99 (default 0.03)",
    )
    p.add_argument(
        "--mass-ratio",
        type=float,
        default=TABLE4["mass_ratio"],
        help="moving mass over base mass m2/m1 (default 0.1)",
    )
    p.add_argument(
        "--distance", type=float, default=TABLE4["distance"], help="move length, m (default 0.8)"
    )
    p.add_argument(
        "--max-velocity", type=float, default=TABLE4["max_velocity"], help="m/s (default 1.24)"
    )
    p.add_argument(
        "--max-acceleration",
        type=float,
        default=TABLE4["max_acceleration"],
        help="m/s² (default 6)",
    )
    p.add_argument("--max-jerk", type=float, default=TABLE4["max_jerk"], help="m/s³ (default 80)")
    p.add_argument(
        "--window",
        type=float,
        default=1.0,
        help="observation window after the motion, s (default 1)",
    )
    p.add_argument("--json", action="store_true", help="print JSON (own-minimal-time table)")
    p.set_defaults(run=run)


def _positive(name: str, value: float) -> float:
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(f"{name}: must be a finite number > 0, got {value!r}")
    return value


def _build(args: argparse.Namespace) -> tuple[FlexibleBase, list[Motion]]:
    """Validate the options; return the base and the motions at their own minimal times."""
    distance = _positive("--distance", args.distance)
    v = _positive("--max-velocity", args.max_velocity)
    a = _positive("--max-acceleration", args.max_acceleration)
    j = _positive("--max-jerk", args.max_jerk)
    _positive("--window", args.window)
    if args.window > 1e3:
        raise InputError(f"--window: must be <= 1000 s, got {args.window!r}")
    mode = Mode(args.natural_frequency, args.damping)  # the one validation of a mode
    base = FlexibleBase.from_mode(mode, args.mass_ratio)
    try:
        return base, own_motions(distance, v, a, j, base)
    except InputError as err:
        if not str(err).startswith("modes["):
            raise
        # The optimal-band rows' band is the command's own (+-10 %): name what sets it.
        reason = str(err).split(": ", 1)[1].split(" over joint", 1)[0]
        raise InputError(
            f"--natural-frequency: the optimal-band rows cannot be planned: {reason} over the "
            f"move at {args.natural_frequency:g} rad/s (at most {MAX_BAND_OSCILLATIONS:g}); "
            "give a lower frequency or a shorter move"
        ) from None


def _table(rows: list[ResidualRow], limits: tuple[float, float, float], title: str) -> list[str]:
    out = [
        title,
        f"{'profile':<{_NAME_WIDTH}}{'T (s)':>10}{'v (m/s)':>10}{'a (m/s²)':>10}"
        f"{'j (m/s³)':>11}{'sim (µm)':>12}{'closed (µm)':>13}{'0.9 wn':>10}{'1.1 wn':>10}"
        f"{'paper (µm)':>12}",
    ]
    flagged = False
    for row in rows:
        m = row.motion
        cells = []
        peaks = [float(m.peak_velocity[0]), float(m.peak_acceleration[0]), bounded_peak_jerk(m)]
        for peak, limit, width in zip(peaks, limits, (10, 10, 11), strict=True):
            if peak is None:
                cells.append(f"{'impulsive':>{width}}")
                continue
            over = peak > limit * (1.0 + 1e-9)
            flagged |= over
            cells.append(f"{peak:{width - 1}.4f}{'*' if over else ' '}")
        printed = PAPER_FIGURES.get(row.name)
        paper_cell = f"{printed * _MICRO:12.1f}" if printed is not None else f"{'':12}"
        out.append(
            f"{row.name:<{_NAME_WIDTH}}{m.duration:10.5f}{''.join(cells)}"
            f"{row.residual * _MICRO:12.4g}{row.residual_closed_form * _MICRO:13.4g}"
            f"{row.residual_low * _MICRO:10.3g}{row.residual_high * _MICRO:10.3g}"
            f"{paper_cell}"
        )
    if flagged:
        out.append("* exceeds its limit (the profile is slower than 1 s at its own minimal time)")
    return out


#: Python field names in error messages and the options that set them.
_OPTIONS = {
    "mass_ratio": "--mass-ratio",
    "natural_frequency": "--natural-frequency",
    "damping_ratio": "--damping",
    "window": "--window",
}


def run(args: argparse.Namespace) -> int:
    """Run ``beztraj vibration``; an error names the option, not the Python field."""
    try:
        return _run(args)
    except InputError as err:
        raise renamed_field(err, _OPTIONS) from None


def _run(args: argparse.Namespace) -> int:
    base, own = _build(args)
    own_rows = residual_rows(own, base, args.window)
    if args.json:
        doc = {"profiles": [row_summary(row) for row in own_rows]}
        sys.stdout.write(json.dumps(doc, indent=2, allow_nan=False) + "\n")
        return 0
    common_rows = residual_rows(common_motions(own), base, args.window)
    limits = (args.max_velocity, args.max_acceleration, args.max_jerk)
    header = [
        "beztraj vibration: residual vibration of a flexible base (Han et al. 2026, §4.2)",
        f"move {args.distance:g} m; limits v {args.max_velocity:g} m/s, "
        f"a {args.max_acceleration:g} m/s², j {args.max_jerk:g} m/s³; base m2/m1 "
        f"{base.mass_ratio:g}, omega_n {base.natural_frequency:g} rad/s "
        f"({base.natural_frequency / (2 * math.pi):.2f} Hz), xi {base.damping_ratio:g}; "
        f"window {args.window:g} s",
        "",
    ]
    body = _table(own_rows, limits, "Each profile at its own minimal time")
    body += [""]
    body += _table(
        common_rows,
        limits,
        f"Every profile stretched to the paper's {PAPER_DURATION:g} s "
        "(shaped: unshaped part stretched, then shaped)",
    )
    sys.stdout.write("\n".join(header + body + ["", _STATEMENT]) + "\n")
    return 0
