"""``beztraj plot PROBLEM -o FILE``: the Fig 4-style plot of any problem file.

Position, velocity, acceleration and jerk of every joint with the limits drawn,
as ``.png``, ``.svg`` or ``.pdf`` (by extension); needs the ``plot`` extra.
Limits may come from ``--joint-limits`` and ``--urdf`` as for ``beztraj plan``.
"""

from __future__ import annotations

import argparse
from typing import Any

from beztraj.cli.plan import add_problem_arguments, plan_from_args
from beztraj.errors import InputError
from beztraj.io.export import check_output_path

__all__ = ["register", "run"]


def register(sub: Any) -> None:
    """Add the ``plot`` sub-command."""
    p = sub.add_parser(
        "plot",
        help="plot a problem's trajectory (PNG, SVG or PDF)",
        description="Plan a problem file and plot position, velocity, acceleration and "
        "jerk of every joint with the limits (the paper's Fig 4).",
    )
    add_problem_arguments(p)
    p.add_argument(
        "-o", "--output", required=True, metavar="FILE", help="figure file: .png, .svg or .pdf"
    )
    p.add_argument("--unit", default="rad", help="position unit for the labels (default rad)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run ``beztraj plot``."""
    from beztraj import plots

    check_output_path(args.output, plots.FIGURE_SUFFIXES, "--output")
    try:
        plots._mpl()
    except ImportError as err:
        raise InputError(f"--output: {err}") from None
    traj = plan_from_args(args)
    fig = plots.plot_trajectory(traj, unit=args.unit)
    plots.save_figure(fig, args.output)
    return 0
