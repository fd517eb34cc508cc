#!/usr/bin/env python3
"""The 7-segment profile of ``profile="optimal"`` against Ruckig on random 1-DOF problems.

For ``--n`` random rest-to-rest problems (displacement and limits log-uniform over
six decades each, independently), the duration of
:func:`beztraj.optimal.seven_segment.seven_segment` (vectorized, one call) must equal
Ruckig's to ``1e-9`` relative (issue 12). Each profile is also checked: the
end state (position ``D``, velocity and acceleration 0) and its certified peaks
(:func:`beztraj.optimal.segments.certified_peaks`) within the limits to ``1e-12``.
Prints the counts and the worst ratios; exits 1 unless every count is 0.

Usage::

    python scripts/optimal_vs_ruckig.py --n 100000 --seed 0
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
import ruckig

from beztraj.optimal import segments
from beztraj.optimal.seven_segment import seven_segment

#: The issue's agreement with Ruckig.
DURATION_RTOL = 1e-9
#: Limits and end state, relative: the closed form rounds in the last bits.
STATE_RTOL = 1e-12


def main() -> int:
    """Run the comparison; returns the exit code."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="random problems")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    n = args.n
    d = 10 ** rng.uniform(-3, 3, n)
    v = 10 ** rng.uniform(-3, 3, n)
    a = 10 ** rng.uniform(-3, 3, n)
    j = 10 ** rng.uniform(-3, 3, n)
    t0 = time.perf_counter()
    h, jerk0, snap = seven_segment(d, v, a, j)
    ours = h.sum(axis=-1)
    t_ours = time.perf_counter() - t0
    p, vel, acc, _ = segments.knot_states(h, jerk0, snap)
    peaks = segments.certified_peaks(h, jerk0, snap)
    end_errors = int(
        np.sum(
            (np.abs(p[:, -1] - d) > STATE_RTOL * d)
            | (np.abs(vel[:, -1]) > STATE_RTOL * v)
            | (np.abs(acc[:, -1]) > STATE_RTOL * a)
        )
    )
    ratios = np.stack([peaks.velocity / v, peaks.acceleration / a, peaks.jerk / j])
    violations = int(np.sum(np.any(ratios > 1.0 + STATE_RTOL, axis=0)))
    otg, inp, out = ruckig.Ruckig(1), ruckig.InputParameter(1), ruckig.Trajectory(1)
    theirs = np.empty(n)
    failures = 0
    t0 = time.perf_counter()
    for i in range(n):
        inp.current_position = [0.0]
        inp.target_position = [float(d[i])]
        inp.max_velocity = [float(v[i])]
        inp.max_acceleration = [float(a[i])]
        inp.max_jerk = [float(j[i])]
        result = otg.calculate(inp, out)
        if result != ruckig.Result.Working and result != ruckig.Result.Finished:
            failures += 1
            theirs[i] = np.nan
        else:
            theirs[i] = out.duration
    t_ruckig = time.perf_counter() - t0
    ok = np.isfinite(theirs)
    rel = np.abs(ours[ok] - theirs[ok]) / theirs[ok]
    mismatches = int(np.sum(rel > DURATION_RTOL))
    print(f"problems {n}, seed {args.seed}")
    print(
        f"duration vs ruckig: worst relative difference {rel.max():.3e}, "
        f"median {np.median(rel):.3e}"
    )
    print(f"mismatches (> {DURATION_RTOL:g}) {mismatches}; ruckig failures {failures}")
    print(
        f"end-state errors {end_errors}; peak violations {violations}; "
        f"worst peak/limit {ratios.max():.17g}"
    )
    print(f"time: seven_segment (vectorized) {t_ours:.3f} s, ruckig loop {t_ruckig:.3f} s")
    return 0 if mismatches == end_errors == violations == failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
