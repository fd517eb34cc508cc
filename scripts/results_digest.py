#!/usr/bin/env python3
"""Digest of ``plan`` and ``plan_batch`` results on a fixed random set (refactor check).

Plans ``--n`` random problems (1-8 joints, displacements and limits log-uniform over
1e-3 .. 1e3, 10 % stationary joints) once with ``beztraj.plan`` one by one and once
with ``beztraj.plan_batch`` per joint count, and hashes the raw bytes of every
duration, joint duration, synchronization factor, shape parameter and normalized
peak. Two commits whose digests agree give bit-identical results on this set.

Usage::

    python scripts/results_digest.py                   # print the digest
    python scripts/results_digest.py --check FILE      # exit 1 unless FILE's digest matches
    python scripts/results_digest.py --write FILE      # store the digest

The stored reference is ``scripts/results_digest.json``; it records the commit it
was taken on.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import beztraj


def random_problems(n: int, seed: int) -> list[tuple[np.ndarray, ...]]:
    """``n`` problems ``(start, goal, v, a, j)``, each array shape (n_dof,)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        k = int(rng.integers(1, 9))
        start = rng.uniform(-3.0, 3.0, k)
        dist = 10.0 ** rng.uniform(-3.0, 3.0, k) * rng.choice([-1.0, 1.0], k)
        dist[rng.random(k) < 0.1] = 0.0
        v, a, j = (10.0 ** rng.uniform(-3.0, 3.0, k) for _ in range(3))
        out.append((start, start + dist, v, a, j))
    return out


def digest(n: int, seed: int) -> dict[str, object]:
    """Hash of single-plan and batch results on ``n`` random problems."""
    problems = random_problems(n, seed)
    single = hashlib.sha256()
    t0 = time.perf_counter()
    for start, goal, v, a, j in problems:
        traj = beztraj.plan(start, goal, v, a, j)
        for arr in (
            np.float64(traj.duration),
            traj.joint_durations,
            traj.sync_factors,
            traj.m_t,
            traj.m_p,
            traj.normalized_peaks,
        ):
            single.update(np.ascontiguousarray(arr, dtype=np.float64).tobytes())
    t_single = time.perf_counter() - t0
    batch = hashlib.sha256()
    t0 = time.perf_counter()
    by_dof: dict[int, list[int]] = {}
    for i, p in enumerate(problems):
        by_dof.setdefault(p[0].size, []).append(i)
    for k in sorted(by_dof):
        rows = [problems[i] for i in by_dof[k]]
        res = beztraj.plan_batch(*(np.array([r[c] for r in rows]) for c in range(5)))
        for arr in (
            res.duration,
            res.joint_durations,
            res.sync_factors,
            res.m_t,
            res.m_p,
            res.normalized_peaks,
        ):
            batch.update(np.ascontiguousarray(arr, dtype=np.float64).tobytes())
    t_batch = time.perf_counter() - t0
    return {
        "n": n,
        "seed": seed,
        "plan": single.hexdigest(),
        "plan_batch": batch.hexdigest(),
        "seconds": {"plan": round(t_single, 1), "plan_batch": round(t_batch, 1)},
    }


def _commit() -> str:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
        )
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return out.stdout.strip()


def main() -> int:
    """Print the digest; with --check, exit 1 unless it matches the stored one."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=11)
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--check", type=Path)
    group.add_argument("--write", type=Path)
    args = parser.parse_args()
    result = digest(args.n, args.seed)
    result["commit"] = _commit()
    print(json.dumps(result, indent=2))
    if args.write:
        args.write.write_text(json.dumps(result, indent=2) + "\n")
    if args.check:
        ref = json.loads(args.check.read_text())
        same = all(ref[key] == result[key] for key in ("n", "seed", "plan", "plan_batch"))
        print("bit-identical to", ref.get("commit"), "" if same else "-- NO, results differ")
        return 0 if same else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
