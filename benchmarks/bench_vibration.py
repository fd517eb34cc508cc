"""Vibration-constrained plans of the optimal family on random stages, against Ruckig.

Run in one process (ratios are measured in the same run)::

    .venv/bin/python benchmarks/bench_vibration.py [--stages N] [--seed S] [--reps R] [--latency]

1. The Table 4 stage: each profile's duration and residual (peak-to-peak over 1 s of the
   paper's base, m2/m1 0.1) at 0.9, 1.0 and 1.1 omega_n, printed beside issue 12's
   table and targets.
2. ``N`` random 1-DOF stages (default 200; moves 0.01-1 m, limits over a decade each,
   one mode of 5-50 Hz, damping 0-0.1): the median and p90 of each profile's duration
   over Ruckig's (the time-optimal 7-segment) and of its worst residual over the +-10 %
   band (2001 frequencies, relative to the static deflection a_max / omega^2), and how
   each joint was solved and how long it took (``scurve-zv`` and ``scurve-zvd`` are the
   7-segment convolved with the shapers). ``optimal`` must never be slower than
   ``scurve-zv``, and within 0.5 % of the fine-grid LP's optimum (printed).
3. Latency (medians over ``R`` calls, wall and CPU time, the solution cache cleared):
   one nominal mode, a +-10 % band, with a snap limit, no mode, on the Table 4 stage,
   with Ruckig's single call measured in the same run. ``--latency``: this section only.

Needs the ``compare`` extra (ruckig).
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np
import ruckig
from _common import machine, median_time

from beztraj.modes import Mode
from beztraj.optimal.exchange import mode_rows
from beztraj.optimal.grid_search import minimal_grid_duration
from beztraj.optimal.residual import residual_amplitude
from beztraj.optimal.seven_segment import seven_segment
from beztraj.optimal.shaped import convolve_impulses, zv_impulses
from beztraj.optimal.vibration import (
    _BISECTION_RTOL,
    LP_INTERVALS,
    _own_solution,
    solve_joint,
    solve_joint_detailed,
)
from beztraj.shapers import make_shaper

STAGE = (0.8, 1.24, 6.0, 80.0)
WN, XI, MASS_RATIO = 150.8, 0.03, 0.1
SNAP = 5287.0
ISSUE_TABLE = """\
issue 12's table (Ruckig-based rows measured by the issue's author):
  time-optimal 7-segment (Ruckig)   0.92683 s   3.00 um   12.7 / 1.37 um
  7-segment convolved with ZV       0.94766 s   0        1.97 / 0.21 um
  7-segment convolved with ZVD      0.96851 s   0        0.28 / 0.03 um
targets: optimal <= 0.9275 s and <= 0.003 um; optimal-band <= 0.940 s and <= 0.01 um
over the band; optimal-smooth jerk continuous, snap <= 5287, <= 0.01 um, <= 0.955 s"""


def _ruckig_duration(d: float, v: float, a: float, j: float) -> float:
    otg, inp, out = ruckig.Ruckig(1), ruckig.InputParameter(1), ruckig.Trajectory(1)
    inp.current_position, inp.target_position = [0.0], [d]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    otg.calculate(inp, out)
    return float(out.duration)


def _p2p(profile, w: float, xi: float) -> float:  # type: ignore[no-untyped-def]
    """Residual peak-to-peak bound of the Table 4 base: 2 m2/m1 times the amplitude."""
    return float(2.0 * MASS_RATIO * residual_amplitude(*profile, [w], xi)[0])


def table4() -> None:
    d, v, a, j = STAGE
    band = Mode(WN, XI, 0.1)
    seven = seven_segment(d, v, a, j)
    rows = [
        ("scurve (7-segment)", seven, "-"),
        ("scurve-zv", convolve_impulses(*seven, *zv_impulses(WN, XI)), "-"),
    ]
    for name, kwargs in (
        ("optimal", dict(modes=[Mode(WN, XI)])),
        ("optimal-band", dict(modes=[band])),
        ("optimal-smooth", dict(modes=[band], max_snap=SNAP)),
    ):
        clear_solution_cache()
        t0 = time.perf_counter()
        sol = solve_joint_detailed(d, v, a, j, **kwargs)  # type: ignore[arg-type]
        seg = sol.segments
        rows.append(
            (name, (seg.h, seg.jerk0, seg.snap), f"{sol.method}, {time.perf_counter() - t0:.2f} s")
        )
    print("Table 4 stage (0.8 m; 1.24, 6, 80; 150.8 rad/s, xi 0.03; m2/m1 0.1)")
    print(
        f"{'profile':<20}{'T (s)':>10}{'0.9 wn':>11}{'1.0 wn':>11}{'1.1 wn':>11}"
        f"{'band max':>11}   (amplitude bound x 2 m2/m1, um)  method, time"
    )
    for name, profile, how in rows:
        freqs = band.band_frequencies(2001)
        worst = 2 * MASS_RATIO * residual_amplitude(*profile, freqs, XI).max()
        cells = [_p2p(profile, f * WN, XI) for f in (0.9, 1.0, 1.1)]
        print(
            f"{name:<20}{sum(profile[0]):10.5f}"
            + "".join(f"{c * 1e6:11.4g}" for c in cells)
            + f"{worst * 1e6:11.4g}   {how}"
        )
    print(ISSUE_TABLE)
    print()


def random_stages(n: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    ratios: dict[str, list[float]] = {
        "optimal": [],
        "optimal-band": [],
        "scurve-zv": [],
        "scurve-zvd": [],
    }
    worst: dict[str, list[float]] = {k: [] for k in ratios}
    methods: dict[str, dict[str, int]] = {k: {} for k in ("optimal", "optimal-band")}
    times: dict[str, list[float]] = {k: [] for k in ("optimal", "optimal-band")}
    slower_than_zv = 0
    over_lp: list[float] = []
    t0 = time.perf_counter()
    for _ in range(n):
        d = 10.0 ** rng.uniform(-2.0, 0.0)
        v = 10.0 ** rng.uniform(-0.5, 0.5)
        a = 10.0 ** rng.uniform(0.3, 1.3)
        j = 10.0 ** rng.uniform(1.3, 2.3)
        w = 2.0 * math.pi * rng.uniform(5.0, 50.0)
        xi = rng.uniform(0.0, 0.1)
        ref = _ruckig_duration(d, v, a, j)
        band = Mode(w, xi, 0.1)
        freqs = band.band_frequencies(2001)
        static = a / w**2
        seven = seven_segment(d, v, a, j)
        zv = convolve_impulses(*seven, *zv_impulses(w, xi))
        zvd_shaper = make_shaper("zvd", w, xi)
        zvd = convolve_impulses(*seven, np.array(zvd_shaper.amplitudes), np.array(zvd_shaper.times))
        profiles = {"scurve-zv": zv, "scurve-zvd": zvd}
        for name, mode in (("optimal", Mode(w, xi)), ("optimal-band", band)):
            clear_solution_cache()
            t1 = time.perf_counter()
            sol = solve_joint_detailed(d, v, a, j, modes=[mode])
            times[name].append(time.perf_counter() - t1)
            methods[name][sol.method] = methods[name].get(sol.method, 0) + 1
            seg = sol.segments
            profiles[name] = (seg.h, seg.jerk0, seg.snap)
        if sum(profiles["optimal"][0]) > sum(zv[0]) * (1 + 1e-12):
            slower_than_zv += 1
        # The fine-grid LP's own optimum (200 intervals, the planner's search).
        grid = minimal_grid_duration(
            d,
            (v, a, j),
            mode_rows([Mode(w, xi)], a, 1),
            sum(seven[0]),
            sum(zv[0]),
            LP_INTERVALS,
            _BISECTION_RTOL,
        )
        over_lp.append(sum(profiles["optimal"][0]) / grid.duration - 1.0)
        for name, profile in profiles.items():
            ratios[name].append(sum(profile[0]) / ref)
            worst[name].append(float(residual_amplitude(*profile, freqs, xi).max()) / static)
    elapsed = time.perf_counter() - t0
    print(f"{n} random stages (seed {seed}; {elapsed:.0f} s): duration / Ruckig's, and the worst")
    print("residual amplitude over the +-10 % band / (a_max / omega^2)")
    print(f"{'profile':<16}{'T median':>10}{'T p90':>10}{'band median':>14}{'band p90':>12}")
    for name in ratios:
        r, b = np.array(ratios[name]), np.array(worst[name])
        print(
            f"{name:<16}{np.median(r):10.5f}{np.percentile(r, 90):10.5f}"
            f"{np.median(b):14.3g}{np.percentile(b, 90):12.3g}"
        )
    print(f"methods: {methods}")
    for name, spent in times.items():
        print(
            f"{name} plan time (wall, cache cleared): median {np.median(spent) * 1e3:.0f} ms,"
            f" p90 {np.percentile(spent, 90) * 1e3:.0f} ms"
        )
    print(f"optimal slower than scurve-zv on {slower_than_zv} of {n} stages (target: 0)")
    gap = np.array(over_lp)
    print(
        "optimal / the grid LP's optimum - 1: median "
        f"{np.median(gap):.2e}, max {gap.max():.2e}, min {gap.min():.2e} (target: max <= 5e-3)"
    )
    print()


def clear_solution_cache() -> None:
    """Forget the cached minimal-time solutions, so a timing measures a solve."""
    _own_solution.cache_clear()


def _uncached(d: float, v: float, a: float, j: float, kwargs: dict[str, object]) -> None:
    clear_solution_cache()
    solve_joint(d, v, a, j, **kwargs)  # type: ignore[arg-type]


def latency(reps: int) -> None:
    d, v, a, j = STAGE
    rk = median_time(lambda: _ruckig_duration(d, v, a, j), 50 * reps)
    cases = (
        ("one nominal mode", dict(modes=[Mode(WN, XI)]), "<= 50 ms"),
        ("+-10 % band", dict(modes=[Mode(WN, XI, 0.1)]), "<= 200 ms"),
        ("+-10 % band, snap", dict(modes=[Mode(WN, XI, 0.1)], max_snap=SNAP), "none set"),
        ("no mode (7-segment)", {}, "<= 20 us"),
    )
    print(
        f"latency, Table 4 stage, median of {reps} calls (Ruckig single call {rk * 1e6:.1f} us);"
        " wall and this process's CPU time"
    )
    for name, kwargs, target in cases:
        med = median_time(lambda kw=kwargs: _uncached(d, v, a, j, kw), reps)
        cpu = []
        for _ in range(reps):
            c0 = time.process_time()
            _uncached(d, v, a, j, kwargs)
            cpu.append(time.process_time() - c0)
        print(
            f"  {name:<22}{med * 1e3:10.3f} ms wall {np.median(cpu) * 1e3:10.3f} ms CPU"
            f"  ({med / rk:.0f}x Ruckig; target {target})"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stages", type=int, default=200)
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--reps", type=int, default=5)
    parser.add_argument("--latency", action="store_true", help="only the latency section")
    args = parser.parse_args()
    print(machine())
    print("load average at start: {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))
    print()
    if not args.latency:
        table4()
        random_stages(args.stages, args.seed)
    latency(args.reps)
    print("load average at end: {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))


if __name__ == "__main__":
    main()
