"""``beztraj plot PROBLEM -o FILE``: the Fig 4-style plot of any problem file.

Position, velocity, acceleration and jerk of every joint with the limits drawn,
as ``.png``, ``.svg`` or ``.pdf`` (by extension); needs the ``plot`` extra.
It takes the planning options of ``beztraj plan`` (robot files, scaling, sync,
shaping, waypoints) and prints the path it wrote. ``--normalized`` draws each
derivative as a fraction of its joint's limit.
"""

from __future__ import annotations

import argparse
import sys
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
    p.add_argument(
        "--normalized",
        action="store_true",
        help="draw velocity, acceleration and jerk as fractions of each joint's limit",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run ``beztraj plot``."""
    from beztraj import plots

    check_output_path(args.output, plots.FIGURE_SUFFIXES, "--output")
    try:
        plots._mpl()
    except ImportError as err:
        raise InputError(f"--output: {err}") from None
    result = plan_from_args(args)
    fig = plots.plot_trajectory(
        result.motion,
        unit=args.unit,
        joint_names=result.joint_names,
        limit_values=result.limits,
        normalized=args.normalized,
    )
    written = plots.save_figure(fig, args.output)
    sys.stdout.write(f"wrote {written}\n")
    return 0
