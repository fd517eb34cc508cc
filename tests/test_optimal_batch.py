"""The vectorized 7-segment batch equals the single plans, problem by problem."""

from __future__ import annotations

import numpy as np
import pytest

from beztraj.errors import InputError
from beztraj.optimal import plan_optimal
from beztraj.optimal.batch import plan_seven_segment_batch
from beztraj.problem import make_problem


def test_batch_equals_single_plans() -> None:
    rng = np.random.default_rng(31)
    n, dof = 300, 4
    start = rng.uniform(-2.0, 2.0, (n, dof))
    goal = start + rng.uniform(-3.0, 3.0, (n, dof)) * (rng.random((n, dof)) < 0.9)
    goal[0] = start[0]  # one problem at rest
    v = 10 ** rng.uniform(-1, 1, (n, dof))
    a = 10 ** rng.uniform(-1, 1.5, (n, dof))
    j = 10 ** rng.uniform(-1, 2.5, (n, dof))
    res = plan_seven_segment_batch(start, goal, v, a, j)
    assert len(res) == n and res.duration[0] == 0.0
    for i in range(0, n, 7):
        single = plan_optimal(make_problem(start[i], goal[i], v[i], a[i], j[i]))
        assert res.duration[i] == pytest.approx(single.duration, rel=1e-15)
        motion = res.motion(i)
        np.testing.assert_allclose(motion.h, single.h, rtol=1e-13, atol=1e-15 * single.duration)
        np.testing.assert_allclose(motion.peak_velocity, single.peak_velocity, rtol=1e-13)
        np.testing.assert_allclose(motion.peak_acceleration, single.peak_acceleration, rtol=1e-13)
        np.testing.assert_array_equal(motion.peak_jerk, single.peak_jerk)
        t = np.linspace(0.0, single.duration, 50)
        np.testing.assert_allclose(motion.at_time(t)[0], single.at_time(t)[0], atol=1e-12)
    assert np.all(res.peak_velocity <= v * (1 + 1e-12))
    assert np.all(res.peak_acceleration <= a * (1 + 1e-12))
    with pytest.raises(InputError, match="^i: "):
        res.motion(n)
