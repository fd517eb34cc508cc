#!/usr/bin/env python3
"""Plan N random problems and check every certified peak independently (issues 6, 14).

The problems, the plans and the checks are those of the CI random harness
(``tests/harness.py``), at any size: each problem has 1-12 joints (``--max-dof``),
start positions and displacements log-uniform in 1e-6 .. 1e6 with random signs
(10 % of joints stationary, 10 % of starts at 0), and limits log-uniform in
1e-6 .. 1e6 independently, so limit ratios reach 1e12. ``--family``, ``--solver``,
``--sync`` and ``--shaper`` choose the configuration (shaped plans are slow: use a
small ``--n`` and ``--decades``). Chunks of problems are spread over ``--workers``
processes.

The oracle shares no code with the package's peak kernel (``tests/oracle.py``:
de Casteljau on hodographs, dense samples, golden-section refinement). Per problem
it counts failures (a valid input raised), NaN/inf, limit violations (beyond
``1e-12`` relative), mismatches of a reported peak (beyond ``1e-9``), end-state
errors, positions out of range or stepping back, and synchronization errors.

It prints the counts, the worst true peak / limit, wall time and throughput, and
exits 1 unless every count is 0. Deterministic for a given ``--seed``.

Usage::

    python scripts/long_property_run.py --n 1000000 --workers 2
    python scripts/long_property_run.py --n 200 --shaper zvd --max-dof 2 --decades 2
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from harness import COUNTERS, FAMILIES, Case, Report, run_case  # noqa: E402

from beztraj.planner import DEFAULT_SOLVER  # noqa: E402
from beztraj.shaping import SHAPER_NAMES  # noqa: E402
from beztraj.solvers import SOLVERS  # noqa: E402
from beztraj.sync import SYNC_MODES  # noqa: E402


def run_chunk(args: tuple[Case, int, int]) -> Report:
    """Plan and check one chunk of ``case.count`` problems (seed, chunk index)."""
    case, seed, index = args
    return run_case(case, seed, index)


def main(argv: list[str] | None = None) -> int:
    """Run the long property check; returns 0 when every count is 0."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[1])
    parser.add_argument("--n", type=int, default=1_000_000, help="problems (default 1e6)")
    parser.add_argument("--chunk", type=int, default=500, help="problems per chunk")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--family", choices=sorted(FAMILIES), default="bezier")
    parser.add_argument("--solver", choices=SOLVERS, default=DEFAULT_SOLVER)
    parser.add_argument("--sync", choices=SYNC_MODES, default="time")
    parser.add_argument("--shaper", choices=SHAPER_NAMES, default=None)
    parser.add_argument("--max-dof", type=int, default=12)
    parser.add_argument("--decades", type=float, default=6.0, help="magnitudes 10**+-decades")
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    args = parser.parse_args(argv)
    if args.n < 1 or args.chunk < 1 or args.max_dof < 1 or args.workers < 1:
        parser.error("--n, --chunk, --max-dof and --workers must be >= 1")
    chunks = []
    for i in range(math.ceil(args.n / args.chunk)):
        count = min(args.chunk, args.n - i * args.chunk)
        case = Case(
            args.family, args.solver, args.sync, args.shaper, count, args.max_dof, args.decades
        )
        chunks.append((case, args.seed, i))
    print(
        f"long property run: {args.n} problems, {chunks[0][0].name}, 1-{args.max_dof} joints, "
        f"{args.workers} workers, seed {args.seed}",
        flush=True,
    )
    total = Report()
    t0 = time.perf_counter()
    last = t0

    def absorb(res: Report) -> None:
        nonlocal last
        total.add(res)
        now = time.perf_counter()
        if now - last > 60.0:
            last = now
            print(
                f"  {total.counts['problems']} problems, {now - t0:.0f} s, "
                f"violations {total.counts['violations']}, failures {total.counts['failures']}",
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
    counts = total.counts
    print("  ".join(f"{key} {counts[key]}" for key in COUNTERS))
    print(
        f"worst true peak / limit {total.worst_ratio:.15f}\n"
        f"wall time {wall:.1f} s  throughput {counts['problems'] / wall:.1f} problems/s"
    )
    for kind, name, problem, detail in total.examples[:5]:
        print(f"  {kind} ({name}): {problem!r} {detail}")
    return 0 if total.bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
