"""Positions never leave [min(start, goal), max(start, goal)] and never step back, to the bit
(issue 14, item 4).

The construction (``beztraj.position``): every position is the float nearest to
the exact position, so monotone and in range for any times. Checked here against
exact rational arithmetic on the monomial form (``tests/oracle.py``, no shared
code) and by dense sampling of planned joints.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from oracle import exact_position_poly

import beztraj
from beztraj.shaping import plan_shaped
from beztraj.trajectory import BezierMotion


def _exact(poly: list[Fraction], start: float, goal: float, duration: float, t: float) -> float:
    if t <= 0.0:
        return start
    if t >= duration:
        return goal
    x = Fraction(t) / Fraction(duration)
    s = Fraction(0)
    for c in reversed(poly):
        s = s * x + c
    return float(Fraction(start) + (Fraction(goal) - Fraction(start)) * s)


def _check_monotone(q: np.ndarray, start: np.ndarray, goal: np.ndarray) -> None:
    lo, hi = np.minimum(start, goal), np.maximum(start, goal)
    assert np.all(q >= lo) and np.all(q <= hi)
    steps = np.diff(q, axis=0) * np.sign(goal - start)
    assert np.all(steps >= 0.0)


def test_issue_example_never_passes_the_goal() -> None:
    traj = beztraj.plan([0], [1], [1], [2], [5])
    t = np.linspace(0.0, traj.duration, 400_001)
    q = traj.at_time(t)[0]
    assert q.max() == 1.0
    _check_monotone(q, traj.start, traj.goal)
    s = traj.sample(traj.duration / 400_000)[1]
    _check_monotone(s, traj.start, traj.goal)


def test_random_joints_equal_the_exact_rounding() -> None:
    rng = np.random.default_rng(14)
    n = 50
    start = rng.normal(size=n) * 10.0 ** rng.uniform(-3, 3, n)
    goal = start + rng.normal(size=n) * 10.0 ** rng.uniform(-6, 3, n)
    m_t = rng.uniform(0.0, 0.75, n)
    m_p = rng.uniform(0.0, 1.5, n)
    m_t[:5], m_p[5:10], m_t[10:13], m_p[13:16] = 0.0, 0.0, 0.75, 1.5  # the box's edges
    duration = 1.7
    motion = BezierMotion(start, goal, m_t, m_p, duration)
    # Dense near both ends (where the position differs from start or goal by a few
    # ulps) and random inside.
    t = np.concatenate([duration * 10.0 ** -rng.uniform(1, 12, 30), rng.uniform(0, duration, 30)])
    t = np.concatenate([t, duration - t])
    q = motion.at_time(t)[0]
    for k in range(n):
        poly = exact_position_poly(m_t[k], m_p[k])
        exact = [_exact(poly, start[k], goal[k], duration, float(x)) for x in t]
        assert q[:, k].tolist() == exact, k
    order = np.argsort(t)
    _check_monotone(q[order], start, goal)


@pytest.mark.parametrize("solver", ["exact", "apso"])
def test_many_planned_joints_dense(solver: str) -> None:
    rng = np.random.default_rng(7 + len(solver))
    n = 30
    start = rng.normal(size=n) * 3.0
    goal = start + rng.normal(size=n) * 10.0 ** rng.uniform(-4, 2, n)
    limits = [np.exp(rng.normal(size=n)) for _ in range(3)]
    traj = beztraj.plan(start, goal, *limits, solver=solver)
    t, q = traj.sample(traj.duration / 5_000)[:2]
    _check_monotone(q, traj.start, traj.goal)
    assert np.array_equal(q, traj.at_time(t)[0])  # one function of t, whatever the call


def test_shaped_positions_monotone_and_in_range() -> None:
    m = plan_shaped(
        [0.0, 2.0],
        [1.0, -1.0],
        [1.0, 2.0],
        [2.0, 3.0],
        [5.0, 9.0],
        shaper="zvd",
        natural_frequency=3.0,
        reoptimize=False,
    )
    t = np.linspace(0.0, m.duration, 200_001)
    q = m.at_time(t)[0]
    _check_monotone(q, np.array([0.0, 2.0]), np.array([1.0, -1.0]))
    assert m.position_extremes.tolist() == [[0.0, -1.0], [1.0, 2.0]]
