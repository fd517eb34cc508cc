"""``beztraj paper``: reproduce the paper's 6-DOF case (Tables 1-3) with no arguments."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from beztraj.errors import InputError
from beztraj.paper.tables import format_solvers, format_tables, timed_plan
from beztraj.planner import DEFAULT_SOLVER

__all__ = ["register", "run"]


def register(sub: Any) -> None:
    """Add the ``paper`` sub-command."""
    p = sub.add_parser(
        "paper",
        help="reproduce the paper's Tables 2 and 3",
        description="Run the paper's 6-DOF case (Table 1) and print Tables 2 and 3 "
        "beside the printed values.",
    )
    p.add_argument("--seed", type=int, default=0, help="APSO seed (default 0)")
    p.add_argument(
        "--out",
        metavar="DIR",
        help="also write the paper's figures (PNG) and a self-contained report.html "
        "into DIR (needs the 'plot' extra)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run ``beztraj paper``: the tables with the default solver, then both solvers."""
    others = [name for name in ("exact", "apso") if name != DEFAULT_SOLVER]
    runs = [timed_plan(name, args.seed) for name in [DEFAULT_SOLVER, *others]]
    sys.stdout.write(format_tables(runs[0][0]) + "\n" + format_solvers(runs) + "\n")
    if args.out is not None:
        _write_outputs(args.out, args.seed)
    return 0


def _write_outputs(out: str, seed: int) -> None:
    """``--out DIR``: figures and report (:func:`beztraj.paper.report.write_paper_outputs`)."""
    from beztraj.paper.report import write_paper_outputs

    try:
        written = write_paper_outputs(out, seed=seed, field="--out")
    except ImportError as err:
        raise InputError(f"--out: {err}") from None
    sys.stdout.write(
        f"\nwrote {len(written)} files to {out}: " + ", ".join(p.name for p in written) + "\n"
    )
