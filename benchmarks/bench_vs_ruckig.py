"""beztraj vs Ruckig: single-plan latency, batch throughput, time-optimality gap.

Run in one process (ratios are measured in the same run):

    .venv/bin/python benchmarks/bench_vs_ruckig.py [--batch N] [--gap N] [--reps R]

Needs the ``compare`` extra (ruckig). The machine is shared and noisy: medians.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import ruckig
from _common import PI, T1, machine, median_time

import beztraj
from beztraj import bezier_profile
from beztraj.solvers import exact, solve_apso, solve_exact
from beztraj.timing import JointMoves


def ruckig_duration(otg, inp, out, s, g, v, a, j) -> float:
    inp.current_position = s
    inp.target_position = g
    inp.max_velocity = v
    inp.max_acceleration = a
    inp.max_jerk = j
    otg.calculate(inp, out)
    return out.duration


def _needs_search_joints(traj: beztraj.Trajectory) -> float:
    """Share of the moving joints without a single-limit certificate (searched)."""
    single = exact.single_term_minimizers()[0]
    moving = traj.problem.displacement != 0.0
    shapes = np.stack([traj.m_t, traj.m_p], axis=1)[moving]
    searched = [not (shape == single).all(axis=1).any() for shape in shapes]
    return float(np.mean(searched)) if searched else 0.0


def _needs_search(traj: beztraj.Trajectory) -> bool:
    """Whether some moving joint had no single-limit certificate (the search ran)."""
    return _needs_search_joints(traj) > 0.0


def random_problems(rng, n, dof):
    start = rng.uniform(-PI, PI, (n, dof))
    goal = rng.uniform(-PI, PI, (n, dof))
    v = rng.uniform(0.5, 10.0, (n, dof))
    a = rng.uniform(0.5, 20.0, (n, dof))
    j = rng.uniform(0.5, 100.0, (n, dof))
    return start, goal, v, a, j


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--batch", type=int, default=100_000, help="random 6-DOF problems")
    ap.add_argument("--gap", type=int, default=1000, help="random 1-DOF problems for the gap")
    ap.add_argument("--reps", type=int, default=2000, help="repetitions of the single plan")
    ap.add_argument("--single", type=int, default=200, help="random 6-DOF single plans")
    args = ap.parse_args()
    print("machine:", machine())

    # --- single plan, Table 1 ---------------------------------------------------
    otg, inp, out = ruckig.Ruckig(6), ruckig.InputParameter(6), ruckig.Trajectory(6)
    s, g, v, a, j = (T1[k] for k in ("start", "goal", "v", "a", "j"))
    beztraj.plan(s, g, v, a, j, solver="exact")  # warm the caches (first use only)
    # Interleaved rounds: both tools see the same load on a shared machine; the
    # ratio is the median of the rounds' ratios.
    rounds = 20
    per_round = max(args.reps // rounds, 10)
    t_rs, t_es = [], []
    for _ in range(rounds):
        t_rs.append(median_time(lambda: ruckig_duration(otg, inp, out, s, g, v, a, j), per_round))
        t_es.append(median_time(lambda: beztraj.plan(s, g, v, a, j, solver="exact"), per_round))
    ratios = np.array(t_es) / np.array(t_rs)
    t_r, t_e = float(np.median(t_rs)), float(np.median(t_es))
    t_a = median_time(lambda: beztraj.plan(s, g, v, a, j, solver="apso"), 5)
    T_e = beztraj.plan(s, g, v, a, j).duration
    T_r = ruckig_duration(otg, inp, out, s, g, v, a, j)
    print(f"\n# single plan, Table 1 (median of {rounds} interleaved rounds of {per_round} calls)")
    print(f"ruckig calculate       {t_r * 1e6:10.1f} us")
    print(
        f"plan(solver='exact')   {t_e * 1e6:10.1f} us   ratio {np.median(ratios):8.1f}x  "
        f"(rounds {ratios.min():.1f}-{ratios.max():.1f}x; target <= 10x)"
    )
    print(f"plan(solver='apso')    {t_a * 1e6:10.1f} us   ratio {t_a / t_r:8.1f}x")
    print(f"duration: bezier {T_e:.6f} s, ruckig {T_r:.6f} s, gap {T_e / T_r:.4f}")

    # --- single plan, random 6-DOF problems ------------------------------------------
    # Table 1 is all jerk-limited (the single-limit certificate, no search); a random
    # problem has a joint in a mixed regime more often than not, and then the search
    # runs. Both are reported.
    rng = np.random.default_rng(2)
    times: dict[str, list[float]] = {"certified": [], "search": [], "ruckig": []}
    for problem in zip(*(x.tolist() for x in random_problems(rng, args.single, 6)), strict=True):
        kind = "search" if _needs_search(beztraj.plan(*problem)) else "certified"
        times[kind].append(median_time(lambda p=problem: beztraj.plan(*p), 3))
        calc = lambda p=problem: ruckig_duration(otg, inp, out, *p)  # noqa: E731
        times["ruckig"].append(median_time(calc, 20))
    every = times["certified"] + times["search"]
    rk = float(np.median(times["ruckig"]))
    print(f"\n# single plan, {args.single} random 6-DOF problems (median over problems)")
    print(f"ruckig calculate       {rk * 1e6:10.1f} us")
    groups = [("all problems", every)] + [(k, times[k]) for k in ("certified", "search")]
    for name, values in groups:
        if values:
            med, p90 = np.median(values), np.quantile(values, 0.9)
            print(
                f"plan, {name:<16}{med * 1e6:10.1f} us   ratio {med / rk:8.1f}x   "
                f"p90 {p90 * 1e6:10.1f} us   ({len(values)} problems)"
            )

    # --- batch -------------------------------------------------------------------
    rng = np.random.default_rng(0)
    start, goal, v6, a6, j6 = random_problems(rng, args.batch, 6)
    t0 = time.perf_counter()
    res = beztraj.plan_batch(start, goal, v6, a6, j6)
    t_batch = time.perf_counter() - t0
    lists = [x.tolist() for x in (start, goal, v6, a6, j6)]
    t0 = time.perf_counter()
    T_loop = [ruckig_duration(otg, inp, out, *(x[i] for x in lists)) for i in range(args.batch)]
    t_loop = time.perf_counter() - t0
    print(f"\n# batch of {args.batch} random 6-DOF problems")
    per = t_batch / args.batch * 1e6
    print(f"plan_batch             {t_batch:10.3f} s  ({per:.1f} us/problem)")
    print(f"python loop of ruckig  {t_loop:10.3f} s  ({t_loop / args.batch * 1e6:.1f} us/problem)")
    print(f"ratio batch/loop       {t_batch / t_loop:10.2f}  (target < 1)")
    gap6 = res.duration / np.array(T_loop)
    print(f"6-DOF gap T_bezier/T_ruckig: median {np.median(gap6):.4f}, max {gap6.max():.4f}")
    # The floor of any search on this kernel: each joint without a single-limit
    # certificate needs at least one certified peak evaluation at its final shape.
    shapes = np.random.default_rng(3).uniform((0.0, 0.0), (0.75, 1.5), (3000, 2))
    costs = {}  # per shape, at the call size where the kernel is cheapest
    for size in (100, 300, 1000, 3000):
        calls = shapes.shape[0] // size
        t0 = time.perf_counter()
        for c in range(calls):
            part = shapes[c * size : (c + 1) * size]
            bezier_profile.normalized_peaks(part[:, 0], part[:, 1])
        costs[size] = (time.perf_counter() - t0) / (calls * size)
    best = min(costs, key=costs.__getitem__)
    per_shape = costs[best]
    mixed_share = float(np.mean([_needs_search_joints(res.trajectory(i)) for i in range(200)]))
    floor = mixed_share * 6 * per_shape
    print(
        f"one certified peak evaluation: {per_shape * 1e6:.1f} us/shape (best call size "
        f"{best}); "
        f"{mixed_share:.0%} of joints need a search, so even one evaluation each costs "
        f"{floor * 1e6:.1f} us/problem against the loop's {t_loop / args.batch * 1e6:.1f}"
    )

    # --- time-optimality gap, 1-DOF, split by active limit ------------------------
    o1, i1, r1 = ruckig.Ruckig(1), ruckig.InputParameter(1), ruckig.Trajectory(1)
    s1, g1, v1, a1, jj1 = random_problems(np.random.default_rng(1), args.gap, 1)
    b = beztraj.plan_batch(s1, g1, v1, a1, jj1)
    T_rk = np.array(
        [
            ruckig_duration(o1, i1, r1, [s1[i, 0]], [g1[i, 0]], [v1[i, 0]], [a1[i, 0]], [jj1[i, 0]])
            for i in range(args.gap)
        ]
    )
    gap = b.duration / T_rk
    D = np.abs(g1 - s1)[:, 0]
    S = b.normalized_peaks[:, :, 0]
    T = b.duration
    used = np.stack(
        [D * S[0] / T / v1[:, 0], D * S[1] / T**2 / a1[:, 0], D * S[2] / T**3 / jj1[:, 0]]
    )
    active = used >= 1 - 1e-6
    labels = {(1, 0, 0): "velocity", (0, 1, 0): "acceleration", (0, 0, 1): "jerk"}
    print(f"\n# time-optimality gap T_bezier/T_ruckig on {args.gap} random 1-DOF problems")
    print(f"{'active limits':<28}{'count':>6}{'median':>9}{'min':>9}{'max':>9}")
    keys = [tuple(int(x) for x in col) for col in active.T]
    for key in sorted(set(keys), key=lambda k: (sum(k), k[::-1])):
        sel = np.array([k == key for k in keys])
        name = labels.get(key) or "+".join(
            n for n, on in zip(("v", "a", "j"), key, strict=True) if on
        )
        print(
            f"{name:<28}{sel.sum():6d}{np.median(gap[sel]):9.4f}"
            f"{gap[sel].min():9.4f}{gap[sel].max():9.4f}"
        )
    print(f"{'all':<28}{gap.size:6d}{np.median(gap):9.4f}{gap.min():9.4f}{gap.max():9.4f}")

    # --- APSO vs exact -------------------------------------------------------------
    lim = JointMoves(D, v1[:, 0], a1[:, 0], jj1[:, 0])
    t0 = time.perf_counter()
    ex = solve_exact(lim)
    t_ex = time.perf_counter() - t0
    t0 = time.perf_counter()
    ap_ = solve_apso(lim, np.random.default_rng(0))
    t_ap = time.perf_counter() - t0
    rel = ap_.durations / ex.durations - 1.0
    print(f"\n# APSO (paper settings, seed 0) vs exact on the same {args.gap} joints")
    print(
        f"gap T_apso/T_exact - 1: median {np.median(rel):.2e}, p99 {np.quantile(rel, 0.99):.2e},"
        f" max {rel.max():.2e}, min {rel.min():.2e}"
    )
    print(
        f"time per joint (vectorized): exact {t_ex / args.gap * 1e6:.0f} us,"
        f" apso {t_ap / args.gap * 1e6:.0f} us"
    )

    # --- mixed-regime joints: table starts vs the full direct solve ----------------
    coeffs = exact.joint_coefficients(lim)
    certified, _ = exact.certificate.certify(coeffs / coeffs.max(axis=0))
    mix = coeffs[:, ~certified]
    rows = []
    pieces = exact.search.evaluate_pieces

    def counting(x, cc):  # type: ignore[no-untyped-def]
        rows.append(x.shape[0])
        return pieces(x, cc)

    exact.search.evaluate_pieces = counting
    stats = {}
    for name, table in (("table", True), ("direct", False)):
        rows.clear()
        t0 = time.perf_counter()
        _, pk = exact.minimize_shapes(mix, table=table)
        stats[name] = (time.perf_counter() - t0, sum(rows), exact.shape_costs(pk, mix).max(0))
    exact.search.evaluate_pieces = pieces
    (t_tab, n_tab, T_tab), (t_dir, n_dir, T_dir) = stats["table"], stats["direct"]
    m = mix.shape[1]
    print(f"\n# {m} mixed-regime joints of the {args.gap} (no single-limit certificate)")
    print(f"table start  {t_tab / m * 1e3:7.2f} ms/joint, {n_tab / m:6.1f} shape evaluations/joint")
    print(f"direct solve {t_dir / m * 1e3:7.2f} ms/joint, {n_dir / m:6.1f} shape evaluations/joint")
    rel = np.abs(T_tab / T_dir - 1.0).max()
    print(f"speed-up {t_dir / t_tab:.1f}x; max |T_table / T_direct - 1| = {rel:.1e}")


if __name__ == "__main__":
    main()
