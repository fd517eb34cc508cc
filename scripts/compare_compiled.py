"""The compiled exact solver against the numpy reference on many random joints.

    PYTHONPATH=src python scripts/compare_compiled.py [--joints 100000] [--direct 20000]

Draws joints over every regime (log-uniform distance and limits, as
tests/test_compiled.py, plus the joints of random 6-DOF problems as
benchmarks/bench_vs_ruckig.py draws them), solves them with
:func:`beztraj.solvers.exact.solve_exact` (compiled) and with the numpy reference
:func:`beztraj.solvers.exact.solve_exact_reference`, and prints the largest relative duration
difference, the joints beyond 1e-9, the fallback count, and the largest loss
against the direct multi-start solve (``minimize_shapes(table=False)``) on the
first ``--direct`` joints without a single-limit certificate. Exit code 1 when a
joint differs by more than 1e-9 or loses to the direct solve by more than 1e-9.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from beztraj import timing
from beztraj.solvers import exact
from beztraj.solvers.exact import data, solve_exact, solve_exact_reference
from beztraj.timing import JointMoves

#: The issue's agreement in duration (relative).
RTOL = 1e-9


def draw(rng: np.random.Generator, n: int) -> JointMoves:
    """Half log-uniform joints, half joints of random 6-DOF problems."""
    half = n // 2
    d = np.concatenate(
        [10.0 ** rng.uniform(-3, 1, half), np.abs(rng.uniform(-np.pi, np.pi, n - half) * 2)]
    )
    v = np.concatenate([10.0 ** rng.uniform(-1, 1.5, half), rng.uniform(0.5, 10.0, n - half)])
    a = np.concatenate([10.0 ** rng.uniform(-1, 2, half), rng.uniform(0.5, 20.0, n - half)])
    j = np.concatenate([10.0 ** rng.uniform(-1, 3, half), rng.uniform(0.5, 100.0, n - half)])
    return JointMoves(d, v, a, j)


def main() -> int:
    """Run the comparison; returns the exit code."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--joints", type=int, default=100_000)
    ap.add_argument("--direct", type=int, default=20_000)
    ap.add_argument("--seed", type=int, default=20261215)
    args = ap.parse_args()
    limits = draw(np.random.default_rng(args.seed), args.joints)
    t0 = time.perf_counter()
    ours = solve_exact(limits)
    t1 = time.perf_counter()
    ref = solve_exact_reference(limits)
    t2 = time.perf_counter()
    rel = (ours.durations - ref.durations) / np.where(ref.durations > 0, ref.durations, 1.0)
    print(f"joints {args.joints}: compiled {t1 - t0:.2f} s, numpy {t2 - t1:.2f} s")
    print(f"fallbacks to numpy: {ours.fallbacks}")
    print(f"max |relative difference| vs numpy: {np.abs(rel).max():.3e}")
    print(f"joints worse than numpy by > {RTOL:g}: {int(np.sum(rel > RTOL))}")
    print(f"joints better than numpy by > {RTOL:g}: {int(np.sum(rel < -RTOL))}")
    coeffs = exact.joint_coefficients(limits)
    norm = coeffs / coeffs.max(axis=0)
    terms = data.single_term_powers()[:, :, None] * norm[None]
    own = terms[[0, 1, 2], [0, 1, 2]]
    certified = ((terms <= own[:, None, :]).all(axis=1) & (norm > 0.0)).any(axis=0)
    mixed = np.flatnonzero(~certified)[: args.direct]
    _, peaks = exact.minimize_shapes(coeffs[:, mixed], table=False)
    direct = timing.duration_from_peaks(
        peaks,
        limits.distance[mixed],
        limits.max_velocity[mixed],
        limits.max_acceleration[mixed],
        limits.max_jerk[mixed],
    )
    loss = ours.durations[mixed] / direct - 1.0
    print(f"mixed joints vs the direct multi-start solve: {mixed.size}")
    losing = int(np.sum(loss > RTOL))
    print(f"max loss vs direct: {loss.max():.3e}; joints losing > {RTOL:g}: {losing}")
    bad = np.sum(np.abs(rel) > RTOL) + np.sum(loss > RTOL)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
