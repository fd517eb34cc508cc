"""Reliability of the snap-limited and vibration-constrained ``optimal`` family.

Faults found by the long property run's ``optimal-snap``, ``optimal-modes`` and
``optimal-smooth`` families (``scripts/long_property_run.py --family ...``), each
with a test that failed before its fix.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from oracle import modal_residual

import beztraj
from beztraj import Mode

OPTIONS = [
    {"max_snap": [1.0]},
    {"modes": [Mode(3.0, 0.05)]},
    {"max_snap": [1.0], "modes": [Mode(3.0, 0.0, tolerance=0.1)]},
]


@pytest.mark.parametrize("sync", ["time", "phase"])
@pytest.mark.parametrize("options", OPTIONS, ids=["snap", "mode", "snap+band"])
def test_a_joint_that_stays_put(options: dict[str, object], sync: str) -> None:
    """Every joint at its goal: a motion of duration 0 at rest (it raised ValueError)."""
    m = beztraj.plan(
        [-1.25], [-1.25], [49.5], [4.02], [0.846], profile="optimal", sync=sync, **options
    )
    assert m.duration == 0.0
    assert m.peak_velocity.tolist() == [0.0]
    q = m.at_time([0.0])[0]
    assert q.tolist() == [[-1.25]]
    assert m.position_range.tolist() == [[-1.25], [-1.25]]


def test_synchronized_duration_is_the_slowest_joints() -> None:
    """``T == max_k T_k`` to the bit: the re-solved joint's segment sum was 2 ulp longer."""
    start = [-51.6341460048077, -0.0713874631399571]
    goal = [-53.10850406592693, -3.4270937281848424]
    v = [0.05289986560904723, 0.08828899516829099]
    a = [0.12988242888561083, 49.046342504179904]
    j = [1.3163176536034706, 2.3908558263540214]
    for factor in (0.13, 0.5, 1.0, 4.7, 9.0):
        snap = (np.array(j) ** 2 / np.array(a) * factor).tolist()
        m = beztraj.plan(start, goal, v, a, j, profile="optimal", max_snap=snap)
        assert m.duration == float(np.max(m.joint_durations))
        expected = np.asarray(m.joint_durations) / m.duration
        assert np.all(np.abs(np.asarray(m.sync_factors) - expected) <= 1e-15)
        q = m.at_time([0.0, m.duration])[0]
        assert np.all(np.abs(q - np.array([start, goal])) <= 1e-12 * 60.0)


def test_modal_residual_oracle_matches_the_closed_form() -> None:
    """The harness's quadrature oracle against the package's closed-form residual."""
    from beztraj.optimal.residual import residual_amplitude

    m = beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0], profile="optimal")
    seg = m.segments(0)
    for w in (50.0, 135.72, 150.8, 400.0):
        amp, err = modal_residual(m, 0, w, 0.03)
        closed = float(residual_amplitude(seg.h, seg.jerk0, seg.snap, [w], 0.03)[0])
        assert math.isclose(amp, closed, rel_tol=1e-9), (w, amp, closed)
        assert err < 1e-9 * amp
