"""Write sampled trajectories to files controllers read.

CSV layout: header ``t`` then, per joint ``N``, ``N_pos,N_vel,N_acc,N_jerk``; one
row per sample from ``t = 0`` to exactly ``t = duration``. Every write is atomic.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from beztraj.io.atomic import atomic_write
from beztraj.motion import Motion

__all__ = ["write_samples_csv"]


def write_samples_csv(
    path: str | Path, motion: Motion, dt: float, joint_names: tuple[str, ...]
) -> int:
    """Sample ``motion`` every ``dt`` s and write the CSV; returns the row count.

    Values are written with ``repr`` precision (17 significant digits), so the
    file round-trips to the same floats.
    """
    t, q, qd, qdd, qddd = motion.sample(dt)
    header = ["t"]
    for name in joint_names:
        header += [f"{name}_pos", f"{name}_vel", f"{name}_acc", f"{name}_jerk"]
    table = np.empty((t.size, 1 + 4 * len(joint_names)))
    table[:, 0] = t
    table[:, 1::4] = q
    table[:, 2::4] = qd
    table[:, 3::4] = qdd
    table[:, 4::4] = qddd
    with atomic_write(path, field="--samples") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(header)
        writer.writerows([[repr(float(x)) for x in row] for row in table])
    return int(t.size)
