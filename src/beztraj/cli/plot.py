"""``beztraj plot PROBLEM -o FILE``: the Fig 4-style plot of any problem file.

Position, velocity, acceleration and jerk of every joint with the limits drawn,
as ``.png``, ``.svg`` or ``.pdf`` (by extension); needs the ``plot`` extra.
Limits may come from ``--joint-limits`` and ``--urdf`` as for ``beztraj plan``.
"""

from __future__ import annotations

import argparse
from typing import Any

from beztraj.errors import InputError
from beztraj.io.export import check_output_path
from beztraj.planner import DEFAULT_SOLVER, plan_problem
from beztraj.problem import as_seed
from beztraj.solvers import SOLVERS

__all__ = ["register", "run"]


def register(sub: Any) -> None:
    """Add the ``plot`` sub-command."""
    from beztraj.cli.plan import _seed

    p = sub.add_parser(
        "plot",
        help="plot a problem's trajectory (PNG, SVG or PDF)",
        description="Plan a problem file and plot position, velocity, acceleration and "
        "jerk of every joint with the limits (the paper's Fig 4).",
    )
    p.add_argument("problem", metavar="PROBLEM", help="problem file, .toml or .json")
    p.add_argument(
        "-o", "--output", required=True, metavar="FILE", help="figure file: .png, .svg or .pdf"
    )
    p.add_argument("--solver", choices=SOLVERS, help="shape solver (overrides the file)")
    p.add_argument("--seed", type=_seed, help="random seed (overrides the file)")
    p.add_argument("--unit", default="rad", help="position unit for the labels (default rad)")
    p.add_argument("--joint-limits", metavar="YAML", help="MoveIt joint_limits.yaml")
    p.add_argument("--urdf", metavar="URDF", help="URDF (velocity limits)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run ``beztraj plot``."""
    from beztraj import plots
    from beztraj.cli.plan import load_problem_with_limits

    check_output_path(args.output, plots.FIGURE_SUFFIXES, "--output")
    try:
        plots._mpl()
    except ImportError as err:
        raise InputError(f"--output: {err}") from None
    loaded = load_problem_with_limits(args.problem, args.joint_limits, args.urdf)
    solver = args.solver or loaded.solver or DEFAULT_SOLVER
    if solver not in SOLVERS:
        raise InputError(f"solver: unknown solver {solver!r}; choose one of {', '.join(SOLVERS)}")
    seed = as_seed(args.seed if args.seed is not None else loaded.seed)
    traj = plan_problem(loaded.problem, solver=solver, seed=0 if seed is None else seed)
    fig = plots.plot_trajectory(traj, unit=args.unit)
    plots.save_figure(fig, args.output)
    return 0
