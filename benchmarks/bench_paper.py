"""``import beztraj`` and ``beztraj paper --out`` wall times, and where the time goes.

Run from the repository root (issue 13 item 5: ``import beztraj`` <= 0.2 s,
``beztraj paper --out`` <= 6 s)::

    PYTHONPATH=src .venv/bin/python benchmarks/bench_paper.py [--imports N] [--runs R] [--no-split]

1. ``import beztraj``: ``N`` fresh interpreters (default 20), each timing the import
   statement itself (``time.perf_counter`` around it); median and p90.
2. ``beztraj paper --out DIR``: ``R`` fresh interpreters (default 3), wall time and the
   child's CPU time (user + sys); medians.
3. The split, in this process (cold: nothing planned before it): ``beztraj paper --out``
   run through :func:`beztraj.cli.main` with timers around the stages, CPU and wall
   time of each: the imports (the package and the CLI, matplotlib), the comparison
   of ``beztraj vibration`` by profile row (Pareto figure), its residuals, each figure's
   drawing and saving, and the rest (Tables 1-3, the Table 4 simulations, the HTML).

Wall times on a shared machine depend on its load; the load average is printed beside
every section, and CPU times are printed too (they depend on it less).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
from _common import machine

_IMPORT = (
    "import time; t, c = time.perf_counter(), time.process_time(); import beztraj; "
    "print(time.perf_counter() - t, time.process_time() - c)"
)


def _load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} {five:.2f} {fifteen:.2f} on {os.cpu_count()} cores"


def import_times(n: int) -> list[tuple[float, float]]:
    """``n`` fresh interpreters' ``import beztraj``: (wall, CPU), s each."""
    out = []
    for _ in range(n):
        res = subprocess.run(
            [sys.executable, "-c", _IMPORT], capture_output=True, text=True, check=True
        )
        wall, cpu = res.stdout.split()
        out.append((float(wall), float(cpu)))
    return out


def paper_runs(r: int) -> list[tuple[float, float]]:
    """``r`` fresh ``beztraj paper --out`` runs: (wall, child CPU user + sys), s each."""
    out = []
    for _ in range(r):
        with tempfile.TemporaryDirectory() as tmp:
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "beztraj.cli", "paper", "--out", str(Path(tmp) / "out")],
                capture_output=True,
                check=True,
            )
            wall = time.perf_counter() - t0
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        out.append((wall, cpu))
    return out


class Timers:
    """Accumulated (CPU, wall) seconds by stage name, in first-seen order."""

    def __init__(self) -> None:
        self.cpu: dict[str, float] = defaultdict(float)
        self.wall: dict[str, float] = defaultdict(float)

    @contextlib.contextmanager
    def stage(self, name: str) -> Iterator[None]:
        c0, w0 = time.process_time(), time.perf_counter()
        try:
            yield
        finally:
            self.cpu[name] += time.process_time() - c0
            self.wall[name] += time.perf_counter() - w0

    def wrap(self, fn: Callable[..., Any], name: Callable[..., str]) -> Callable[..., Any]:
        def timed(*args: Any, **kwargs: Any) -> Any:
            with self.stage(name(*args, **kwargs)):
                return fn(*args, **kwargs)

        return timed


def _row_name(*args: Any, **kwargs: Any) -> str:
    """The comparison row a ``plan`` call of :func:`own_motions` makes."""
    if kwargs.get("profile") == "optimal":
        if kwargs.get("max_snap") is not None:
            return "comparison: optimal-smooth (LP, snap)"
        band = any(not m.is_nominal for m in kwargs.get("modes", ()))
        return "comparison: optimal-band (LP)" if band else "comparison: optimal (nominal)"
    if kwargs.get("shaper"):
        return f"comparison: bezier-{kwargs['shaper']} (shaped Bezier)"
    return "comparison: bezier"


def split() -> tuple[Timers, float, float]:
    """Run ``beztraj paper --out`` in this process with stage timers; (timers, cpu, wall)."""
    timers = Timers()
    c0, w0 = time.process_time(), time.perf_counter()
    with timers.stage("import beztraj, beztraj.cli"):
        import beztraj.cli
        from beztraj.cli import main
        from beztraj.paper import comparison, report
    with timers.stage("import matplotlib"):
        from beztraj import plots

        plots._mpl()
    comparison.plan = timers.wrap(comparison.plan, _row_name)  # type: ignore[assignment]
    comparison.make_baseline = timers.wrap(  # type: ignore[assignment]
        comparison.make_baseline, lambda *a, **k: "comparison: baselines (5)"
    )
    comparison.ShapedTrajectory = timers.wrap(  # type: ignore[assignment,misc]
        comparison.ShapedTrajectory, lambda *a, **k: "comparison: scurve-zv/zvd (certified)"
    )
    report.residual_rows = timers.wrap(  # type: ignore[assignment]
        report.residual_rows, lambda *a, **k: "comparison: residuals (13 rows, 41-freq band)"
    )
    plots.save_figure = timers.wrap(  # type: ignore[assignment]
        plots.save_figure, lambda fig, path: f"save {Path(path).name}"
    )
    with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stdout(io.StringIO()):
        with timers.stage("rest (tables, Table 4 simulations, figure drawing, HTML)"):
            assert main(["paper", "--out", str(Path(tmp) / "out")]) == 0
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    # The stages inside "rest" were counted there too: take them out of it.
    rest = "rest (tables, Table 4 simulations, figure drawing, HTML)"
    inner = [k for k in timers.cpu if k != rest and not k.startswith("import")]
    timers.cpu[rest] -= sum(timers.cpu[k] for k in inner)
    timers.wall[rest] -= sum(timers.wall[k] for k in inner)
    _ = beztraj.cli
    return timers, cpu, wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--imports", type=int, default=20, help="fresh interpreters (20)")
    parser.add_argument("--runs", type=int, default=3, help="paper --out runs (3)")
    parser.add_argument(
        "--no-split", action="store_true", help="sections 1 and 2 only (e.g. for older code)"
    )
    args = parser.parse_args()
    print(f"machine: {machine()}")
    where = subprocess.run(
        [sys.executable, "-c", "import beztraj; print(beztraj.__file__)"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    print(f"python: {sys.executable}; beztraj from {where}")
    print(f"start {time.strftime('%Y-%m-%d %H:%M:%S', time.gmtime())} UTC; {_load()}")

    times = np.array(import_times(args.imports))
    print(f"\n# import beztraj, {args.imports} fresh interpreters ({_load()})")
    for col, label in ((0, "wall"), (1, "CPU ")):
        x = times[:, col]
        print(
            f"  {label} median {np.median(x):.3f} s  p90 {np.percentile(x, 90):.3f} s  "
            f"min {x.min():.3f} s  (target <= 0.2 s)"
        )
    runs = np.array(paper_runs(args.runs))
    print(
        f"\n# beztraj paper --out DIR, {args.runs} fresh runs ({_load()})\n"
        f"  wall median {np.median(runs[:, 0]):.2f} s (runs "
        + ", ".join(f"{w:.2f}" for w in runs[:, 0])
        + f")  CPU median {np.median(runs[:, 1]):.2f} s  (target <= 6 s)"
    )
    if args.no_split:
        print(f"\nend {time.strftime('%Y-%m-%d %H:%M:%S', time.gmtime())} UTC; {_load()}")
        return
    timers, cpu, wall = split()
    print(f"\n# where the time goes, one cold in-process run ({_load()})")
    print(f"  {'stage':<58}{'CPU (s)':>9}{'wall (s)':>10}")
    for name in timers.cpu:
        print(f"  {name:<58}{timers.cpu[name]:9.3f}{timers.wall[name]:10.3f}")
    print(f"  {'total':<58}{cpu:9.3f}{wall:10.3f}")
    print(f"\nend {time.strftime('%Y-%m-%d %H:%M:%S', time.gmtime())} UTC; {_load()}")


if __name__ == "__main__":
    main()
