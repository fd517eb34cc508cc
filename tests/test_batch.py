import numpy as np
import pytest

import beztraj
from beztraj import paper


def random_batch(rng, n, dof):
    start = rng.uniform(-3, 3, (n, dof))
    goal = start + rng.uniform(-2, 2, (n, dof)) * (rng.random((n, dof)) > 0.1)
    v = 10.0 ** rng.uniform(-0.5, 1, (n, dof))
    a = 10.0 ** rng.uniform(-0.5, 1.5, (n, dof))
    j = 10.0 ** rng.uniform(-0.5, 2, (n, dof))
    return start, goal, v, a, j


def test_batch_equals_plan_problem_by_problem():
    rng = np.random.default_rng(4)
    start, goal, v, a, j = random_batch(rng, 12, 3)
    res = beztraj.plan_batch(start, goal, v, a, j)
    assert res.duration.shape == (12,) and res.sync_factors.shape == (12, 3)
    for i in range(12):
        traj = beztraj.plan(start[i], goal[i], v[i], a[i], j[i], solver="exact")
        # same solver on the same joints: equal to 1e-9 (the bound)
        np.testing.assert_allclose(res.duration[i], traj.duration, rtol=1e-9)
        np.testing.assert_allclose(res.joint_durations[i], traj.joint_durations, rtol=1e-9)
        np.testing.assert_allclose(res.sync_factors[i], traj.sync_factors, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(res.m_t[i], traj.m_t, rtol=1e-9)
        np.testing.assert_allclose(res.m_p[i], traj.m_p, rtol=1e-9)
        again = res.trajectory(i)
        np.testing.assert_allclose(again.peak_jerk, traj.peak_jerk, rtol=1e-9)


def test_limits_broadcast_and_paper_case():
    p = paper.table1_problem()
    start = np.stack([p.start, p.goal])
    goal = np.stack([p.goal, p.start])
    res = beztraj.plan_batch(start, goal, p.max_velocity, p.max_acceleration, p.max_jerk)
    assert f"{res.duration[0]:.5f}" == "1.65942"
    assert res.duration[1] == res.duration[0]  # a reversed move takes as long


def test_result_is_frozen():
    res = beztraj.plan_batch([[0.0]], [[1.0]], [1.0], [1.0], [1.0])
    with pytest.raises(ValueError):
        res.duration[0] = 0.0
    with pytest.raises(AttributeError):
        res.duration = np.zeros(1)


@pytest.mark.parametrize(
    "args, field",
    [
        (([[0.0]], [[1.0, 2.0]], [1.0], [1.0], [1.0]), "goal"),
        (([0.0], [1.0], [1.0], [1.0], [1.0]), "start"),
        (([[0.0]], [[1.0]], [0.0], [1.0], [1.0]), "max_velocity"),
        (([[0.0]], [[1.0]], [1.0], [[1.0], [1.0]], [1.0]), "max_acceleration"),
        (([[0.0]], [[np.nan]], [1.0], [1.0], [1.0]), "goal"),
        (([["a"]], [[1.0]], [1.0], [1.0], [1.0]), "start"),
    ],
)
def test_bad_input_names_the_field(args, field):
    with pytest.raises(beztraj.InputError, match=f"^{field}"):
        beztraj.plan_batch(*args)


def test_still_joints_and_index_errors():
    res = beztraj.plan_batch([[1.0, 2.0]], [[1.0, 3.0]], [1, 1], [1, 1], [1, 1])
    assert res.joint_durations[0, 0] == 0.0 and res.sync_factors[0, 0] == 0.0
    with pytest.raises(beztraj.InputError, match="^i:"):
        res.trajectory(5)


def test_batch_enforces_the_numerical_range():
    """As plan() does: a move too small for its limits is refused, not returned as 0 s."""
    with pytest.raises(ValueError, match="goal\\[0, 0\\]"):
        beztraj.plan_batch([[0.0]], [[1e-250]], [1e100], [1e100], [1e100])
    with pytest.raises(ValueError, match="max_jerk"):
        beztraj.plan_batch([[0.0]], [[1.0]], [1.0], [1.0], [1e-120])
