#!/usr/bin/env python3
"""Plan N random problems and check every certified peak independently (issue 6).

Each problem has 1-12 joints (``--max-dof``), start positions and displacements
log-uniform in 1e-6 .. 1e6 with random signs (10 % of joints stationary, 10 % of
starts at 0), and limits log-uniform in 1e-6 .. 1e6 independently, so limit ratios
reach 1e12. Problems are planned in chunks (``beztraj.plan_batch`` when the package
has it and the solver is ``exact``, else one ``beztraj.plan`` per problem), spread
over ``--workers`` processes.

The check shares no code with the package's peak kernel: the normalized shape
derivatives are evaluated by de Casteljau on hodographs, densely sampled on
``[0, 1]`` and every large sampled local maximum is refined by golden-section
search; the synchronized peak is ``|D| S_r / T**r``. Per problem it counts

* **violations**: an oracle peak above its limit by more than ``1e-9`` relative;
* **mismatches**: a reported peak differing from the oracle's by more than
  ``1e-9`` relative (an under- or over-estimated certificate);
* **nonfinite**: any NaN or inf in the duration, peaks or end states;
* **end errors**: ``q(0) != start``, ``q(T) != goal`` or a nonzero end derivative;
* **failures**: any exception while planning a valid problem.

It prints the counts, the worst peak/limit ratio, wall time and throughput, and
exits 1 unless every count is 0. Deterministic for a given ``--seed``.

Usage::

    python scripts/long_property_run.py --n 1000000 --workers 2
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np

import beztraj
from beztraj.planner import DEFAULT_SOLVER

#: Limits hold to this relative tolerance (the package's certificate).
LIMIT_RTOL = 1e-9
#: Reported vs oracle peak: the oracle resolves the supremum to ~1e-13 relative
#: (golden-section bracket ~1e-12 in t_r at a quadratic maximum, double rounding).
MATCH_RTOL = 1e-9
_PHI = (math.sqrt(5.0) - 1.0) / 2.0
_COUNTERS = ("problems", "joints", "violations", "mismatches", "nonfinite", "end_errors")


# --- independent oracle -------------------------------------------------------------
def _de_casteljau(control: list[Any], x: np.ndarray) -> np.ndarray:
    pts = list(control)
    while len(pts) > 1:
        pts = [a + x * (b - a) for a, b in zip(pts[:-1], pts[1:], strict=True)]
    return np.asarray(pts[0] + 0.0 * x)


def _hodograph(control: list[Any]) -> list[Any]:
    n = len(control) - 1
    return [n * (b - a) for a, b in zip(control[:-1], control[1:], strict=True)]


def shape_rates(m_t: np.ndarray, m_p: np.ndarray, t_r: np.ndarray) -> np.ndarray:
    """``s', s'', s'''`` at ``T = 1`` (eq 8-11), shape ``(3,) + broadcast shape``."""
    w0 = [0.0 * m_t, m_t, 0.5 + 0.0 * m_t, 1.0 - m_t, 1.0 + 0.0 * m_t]
    z, o = 0.0 * m_p, 1.0 + 0.0 * m_p
    p0 = [z, z, z, z, m_p, 0.5 + z, o - m_p, o, o, o, o]
    w1 = _hodograph(w0)
    w2 = _hodograph(w1)
    w3 = _hodograph(w2)
    p1 = _hodograph(p0)
    p2 = _hodograph(p1)
    p3 = _hodograph(p2)
    u = _de_casteljau(w0, t_r)
    du, ddu, dddu = (_de_casteljau(w, t_r) for w in (w1, w2, w3))
    s1, s2, s3 = (_de_casteljau(p, u) for p in (p1, p2, p3))
    return np.stack([s1 * du, s2 * du**2 + s1 * ddu, s3 * du**3 + 3.0 * s2 * du * ddu + s1 * dddu])


def oracle_peaks(
    m_t: np.ndarray, m_p: np.ndarray, cells: int = 512, keep: int = 6, iterations: int = 44
) -> np.ndarray:
    """Suprema of ``|s'|, |s''|, |s'''|`` per shape, shape (3, M): samples + golden section."""
    m_t = np.asarray(m_t, dtype=float)[:, None]
    m_p = np.asarray(m_p, dtype=float)[:, None]
    grid = np.linspace(0.0, 1.0, cells + 1)
    f = np.abs(shape_rates(m_t, m_p, grid[None, :]))
    best = f.max(axis=2)
    inner = f[..., 1:-1]
    score = np.where((inner >= f[..., :-2]) & (inner >= f[..., 2:]), inner, -1.0)
    top = np.argpartition(-score, keep - 1, axis=2)[..., :keep] + 1
    valid = np.take_along_axis(score, top - 1, axis=2) >= 0.0
    order = np.broadcast_to(np.arange(3)[:, None, None], top.shape)
    idx = np.broadcast_to(np.arange(m_t.shape[0])[None, :, None], top.shape)
    mt, mp = m_t[idx, 0], m_p[idx, 0]

    def value(x: np.ndarray) -> np.ndarray:
        return np.abs(np.take_along_axis(shape_rates(mt, mp, x), order[None], axis=0)[0])

    a, b = grid[top - 1], grid[top + 1]
    c, d = b - _PHI * (b - a), a + _PHI * (b - a)
    fc, fd = value(c), value(d)
    for _ in range(iterations):
        left = fc > fd
        a, b = np.where(left, a, c), np.where(left, d, b)
        new = np.where(left, b - _PHI * (b - a), a + _PHI * (b - a))
        fnew = value(new)
        c, d = np.where(left, new, d), np.where(left, c, new)
        fc, fd = np.where(left, fnew, fd), np.where(left, fc, fnew)
    refined = np.where(valid, np.maximum(fc, fd), 0.0).max(axis=2)
    out: np.ndarray = np.maximum(best, refined)
    return out


# --- problems ---------------------------------------------------------------------
def random_problem(rng: np.random.Generator, max_dof: int) -> tuple[list[float], ...]:
    """One random problem ``(start, goal, v, a, j)`` of 1 to ``max_dof`` joints."""
    n = int(rng.integers(1, max_dof + 1))

    def mag() -> np.ndarray:
        return 10.0 ** rng.uniform(-6.0, 6.0, n)

    start = rng.choice([-1.0, 1.0], n) * mag() * (rng.random(n) >= 0.1)
    disp = rng.choice([-1.0, 1.0], n) * mag() * (rng.random(n) >= 0.1)
    goal = start + disp
    return (start.tolist(), goal.tolist(), mag().tolist(), mag().tolist(), mag().tolist())


def _plan_all(problems: list[tuple[list[float], ...]], solver: str) -> list[Any]:
    """Trajectories (or the exception raised) of every problem, in order.

    With ``beztraj.plan_batch`` (exact solver only) the problems of each joint count
    are planned as one batch and read back as ``Trajectory`` objects; otherwise, or
    for another solver, one ``beztraj.plan`` per problem.
    """
    out: list[Any] = [None] * len(problems)
    batch = getattr(beztraj, "plan_batch", None)
    if batch is not None and solver == "exact":
        by_dof: dict[int, list[int]] = {}
        for i, problem in enumerate(problems):
            by_dof.setdefault(len(problem[0]), []).append(i)
        for rows in by_dof.values():
            arrays = [np.array([problems[i][f] for i in rows]) for f in range(5)]
            try:
                result = batch(*arrays)
                for pos, i in enumerate(rows):
                    out[i] = result.trajectory(pos)
            except Exception:  # redo one by one to find the culprit
                for i in rows:
                    out[i] = _plan_one(problems[i], solver)
        return out
    return [_plan_one(problem, solver) for problem in problems]


def _plan_one(problem: tuple[list[float], ...], solver: str) -> Any:
    try:
        return beztraj.plan(*problem, solver=solver)
    except Exception as err:  # counted and reported
        return err


def run_chunk(args: tuple[int, int, int, str, int]) -> dict[str, Any]:
    """Plan and check ``count`` problems of chunk ``index``; returns the counters."""
    seed, index, count, solver, max_dof = args
    rng = np.random.default_rng([seed, index])
    problems = [random_problem(rng, max_dof) for _ in range(count)]
    result: dict[str, Any] = dict.fromkeys(_COUNTERS, 0)
    result.update(failures=0, worst_ratio=0.0, examples=[])
    trajs = _plan_all(problems, solver)
    rows: list[tuple[int, Any]] = []
    for i, (problem, traj) in enumerate(zip(problems, trajs, strict=True)):
        result["problems"] += 1
        result["joints"] += len(problem[0])
        if isinstance(traj, Exception):
            result["failures"] += 1
            result["examples"].append(("failure", problem, repr(traj)))
            continue
        rows.append((i, traj))
        T = traj.duration
        peaks = np.stack([traj.peak_velocity, traj.peak_acceleration, traj.peak_jerk])
        ends = np.concatenate([np.ravel(x) for x in traj.at_time(np.array([0.0, T]))])
        if not (math.isfinite(T) and np.all(np.isfinite(peaks)) and np.all(np.isfinite(ends))):
            result["nonfinite"] += 1
            result["examples"].append(("nonfinite", problem, None))
            continue
        q, qd, qdd, qddd = traj.at_time(np.array([0.0, T]))
        if not (
            np.array_equal(q[0], traj.problem.start)
            and np.array_equal(q[1], traj.problem.goal)
            and all(np.all(x == 0.0) for x in (qd, qdd, qddd))
        ):
            result["end_errors"] += 1
            result["examples"].append(("end", problem, None))
    # Vectorized oracle over every moving joint of the chunk.
    mt, mp, dist, dur, lims, reps, owner = [], [], [], [], [], [], []
    for i, traj in rows:
        p = traj.problem
        d = np.abs(p.goal - p.start)
        moving = d > 0.0
        if not moving.any():
            continue
        mt.append(traj.m_t[moving])
        mp.append(traj.m_p[moving])
        dist.append(d[moving])
        dur.append(np.full(int(moving.sum()), traj.duration))
        lims.append(np.stack([p.max_velocity, p.max_acceleration, p.max_jerk])[:, moving])
        reps.append(
            np.stack([traj.peak_velocity, traj.peak_acceleration, traj.peak_jerk])[:, moving]
        )
        owner.append(np.full(int(moving.sum()), i))
    if mt:
        S = oracle_peaks(np.concatenate(mt), np.concatenate(mp))
        D, T = np.concatenate(dist), np.concatenate(dur)
        limit = np.concatenate(lims, axis=1)
        reported = np.concatenate(reps, axis=1)
        who = np.concatenate(owner)
        truth = np.stack([D * S[r] / T ** (r + 1) for r in range(3)])
        ratio = truth / limit
        result["worst_ratio"] = float(ratio.max())
        bad = (ratio > 1.0 + LIMIT_RTOL).any(axis=0) | (reported > limit * (1 + LIMIT_RTOL)).any(
            axis=0
        )
        off = (np.abs(reported - truth) > MATCH_RTOL * truth).any(axis=0)
        for mask, key in ((bad, "violations"), (off, "mismatches")):
            problems_hit = np.unique(who[mask])
            result[key] += int(problems_hit.size)
            for i in problems_hit[:3]:
                result["examples"].append((key, problems[int(i)], None))
    return result


def main(argv: list[str] | None = None) -> int:
    """Run the long property check; returns 0 when every count is 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000, help="problems (default 1e6)")
    parser.add_argument("--chunk", type=int, default=500, help="problems per chunk")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--solver", default=DEFAULT_SOLVER)
    parser.add_argument("--max-dof", type=int, default=12)
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    args = parser.parse_args(argv)
    if args.n < 1 or args.chunk < 1 or args.max_dof < 1 or args.workers < 1:
        parser.error("--n, --chunk, --max-dof and --workers must be >= 1")
    chunks = [
        (args.seed, i, min(args.chunk, args.n - i * args.chunk), args.solver, args.max_dof)
        for i in range(math.ceil(args.n / args.chunk))
    ]
    total: dict[str, Any] = dict.fromkeys(_COUNTERS, 0)
    total.update(failures=0, worst_ratio=0.0)
    examples: list[Any] = []
    batch = (
        "plan_batch" if hasattr(beztraj, "plan_batch") and args.solver == "exact" else "plan loop"
    )
    print(
        f"long property run: {args.n} problems, solver {args.solver}, 1-{args.max_dof} joints, "
        f"{args.workers} workers, {batch}, seed {args.seed}",
        flush=True,
    )
    t0 = time.perf_counter()
    last = t0

    def absorb(res: dict[str, Any]) -> None:
        nonlocal last
        for key in (*_COUNTERS, "failures"):
            total[key] += res[key]
        total["worst_ratio"] = max(total["worst_ratio"], res["worst_ratio"])
        examples.extend(res["examples"][:3])
        now = time.perf_counter()
        if now - last > 60.0:
            last = now
            print(
                f"  {total['problems']} problems, {now - t0:.0f} s, "
                f"violations {total['violations']}, failures {total['failures']}",
                flush=True,
            )

    if args.workers == 1:
        for chunk in chunks:
            absorb(run_chunk(chunk))
    else:
        with ProcessPoolExecutor(args.workers) as pool:
            for res in pool.map(run_chunk, chunks):
                absorb(res)
    wall = time.perf_counter() - t0
    bad = sum(total[k] for k in ("violations", "mismatches", "nonfinite", "end_errors"))
    bad += total["failures"]
    print(
        f"problems {total['problems']}  joints {total['joints']}\n"
        f"violations {total['violations']}  mismatches {total['mismatches']}  "
        f"nonfinite (NaN/inf) {total['nonfinite']}  end errors {total['end_errors']}  "
        f"failures {total['failures']}\n"
        f"worst oracle peak / limit {total['worst_ratio']:.15f}\n"
        f"wall time {wall:.1f} s  throughput {total['problems'] / wall:.1f} problems/s"
    )
    for kind, problem, detail in examples[:5]:
        print(f"  {kind}: {problem!r} {detail or ''}")
    return 0 if bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
