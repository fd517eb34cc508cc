import math

import numpy as np
import oracle
import pytest

import beztraj
from beztraj import bezier_profile, paper

TABLE1 = paper.table1_problem()
LIMIT_RTOL = 1e-9  # certified peaks may exceed a limit by rounding only


@pytest.fixture(scope="module")
def table1():
    return beztraj.plan_problem(TABLE1, solver="apso", seed=0)


def test_table3_duration_and_max_jerk(table1):
    assert table1.duration == pytest.approx(paper.TABLE3_PRESENT["execution_time"], rel=1e-3)
    assert table1.peak_jerk.max() == pytest.approx(20.0, rel=1e-3)
    assert np.argmax(table1.peak_jerk) == 3  # joint 4 sets the pace


def test_table2_every_entry_within_one_percent(table1):
    before = table1.unsynchronized_peaks
    after = np.stack([table1.peak_velocity, table1.peak_acceleration, table1.peak_jerk])
    np.testing.assert_allclose(before.T, paper.TABLE2_PRINTED["before"], rtol=0.01)
    np.testing.assert_allclose(after.T, paper.TABLE2_PRINTED["after"], rtol=0.01)


def test_end_conditions_exact(table1):
    q0, *d0 = table1.at_time(0.0)
    q1, *d1 = table1.at_time(table1.duration)
    assert np.array_equal(q0, TABLE1.start)
    assert np.array_equal(q1, TABLE1.goal)
    for arr in d0 + d1:
        assert np.all(arr == 0.0)
    # and at rest outside [0, T]
    q, qd, _, _ = table1.at_time([-1.0, table1.duration + 1.0])
    assert np.array_equal(q[0], TABLE1.start) and np.array_equal(q[1], TABLE1.goal)
    assert np.all(qd == 0.0)


def test_certified_peaks_vs_dense_oracle_and_limits(table1):
    dense = oracle.dense_peaks(table1)
    for ours, ref, limit in zip(
        (table1.peak_velocity, table1.peak_acceleration, table1.peak_jerk),
        dense,
        (TABLE1.max_velocity, TABLE1.max_acceleration, TABLE1.max_jerk),
        strict=True,
    ):
        assert np.all(ours >= ref * (1 - 1e-12))  # never below what the samples show
        np.testing.assert_allclose(ours, ref, rtol=1e-6)  # 200k samples resolve it to 1e-6
        assert np.all(ours <= limit * (1 + LIMIT_RTOL))


def test_peaks_equal_root_oracle(table1):
    for k in range(6):
        S = oracle.peaks(table1.m_t[k], table1.m_p[k])
        D = abs(TABLE1.displacement[k])
        T = table1.duration
        np.testing.assert_allclose(
            [table1.peak_velocity[k], table1.peak_acceleration[k], table1.peak_jerk[k]],
            [D * S[0] / T, D * S[1] / T**2, D * S[2] / T**3],
            rtol=1e-9,
        )


def test_synchronization(table1):
    assert table1.duration == table1.joint_durations.max()
    np.testing.assert_allclose(table1.sync_factors, table1.joint_durations / table1.duration)
    before = table1.unsynchronized_peaks
    c = table1.sync_factors
    np.testing.assert_allclose(table1.peak_velocity, c * before[0], rtol=1e-12)
    np.testing.assert_allclose(table1.peak_acceleration, c**2 * before[1], rtol=1e-12)
    np.testing.assert_allclose(table1.peak_jerk, c**3 * before[2], rtol=1e-12)


def test_monotone_motion(table1):
    t = np.linspace(0, table1.duration, 5001)
    q, qd, _, _ = table1.at_time(t)
    direction = np.sign(TABLE1.displacement)
    assert np.all(np.diff(q, axis=0) * direction >= -1e-15)
    assert np.all(qd * direction >= -1e-12)


def test_derivatives_consistent_with_finite_differences(table1):
    t = np.linspace(0.05, table1.duration - 0.05, 50)
    h = 1e-5
    q, qd, qdd, qddd = table1.at_time(t)
    qp, qdp, qddp, _ = table1.at_time(t + h)
    qm, qdm, qddm, _ = table1.at_time(t - h)
    np.testing.assert_allclose((qp - qm) / (2 * h), qd, atol=1e-6)
    np.testing.assert_allclose((qdp - qdm) / (2 * h), qdd, atol=1e-5)
    np.testing.assert_allclose((qddp - qddm) / (2 * h), qddd, atol=1e-4)


def test_apso_deterministic_for_a_seed():
    a = beztraj.plan_problem(TABLE1, solver="apso", seed=5)
    b = beztraj.plan_problem(TABLE1, solver="apso", rng=np.random.default_rng(5))
    c = beztraj.plan_problem(TABLE1, solver="apso", seed=6)
    assert a.duration == b.duration
    assert np.array_equal(a.m_t, b.m_t) and np.array_equal(a.m_p, b.m_p)
    assert not np.array_equal(a.m_t, c.m_t)


def test_apso_history_is_monotone(table1):
    hist = table1.solution.cost_history
    assert hist.shape == (31, 6)
    assert np.all(np.diff(hist, axis=0) <= 0.0)
    np.testing.assert_array_equal(hist[-1], table1.joint_durations)
    assert table1.solution.best_path.shape == (31, 6, 2)


def test_zero_and_negative_displacement():
    traj = beztraj.plan([0.0, 1.0, 2.0], [1.0, 1.0, -2.0], [1, 1, 1], [2, 2, 2], [5, 5, 5])
    assert traj.joint_durations[1] == 0.0 and traj.sync_factors[1] == 0.0
    assert traj.peak_velocity[1] == 0.0
    t = np.linspace(0, traj.duration, 101)
    q, qd, _, _ = traj.at_time(t)
    assert np.all(q[:, 1] == 1.0) and np.all(qd[:, 1] == 0.0)
    assert np.all(np.diff(q[:, 2]) <= 0.0)
    assert traj.duration == traj.joint_durations[2]  # the longer move sets the pace
    # a negative move mirrors a positive one
    mirrored = beztraj.plan([2.0], [-2.0], [1], [2], [5])
    forward = beztraj.plan([-2.0], [2.0], [1], [2], [5])
    assert mirrored.duration == forward.duration


def test_all_joints_still():
    traj = beztraj.plan([1.0, 2.0], [1.0, 2.0], [1, 1], [1, 1], [1, 1])
    assert traj.duration == 0.0
    t, q, qd, _, _ = traj.sample(0.01)
    assert t.tolist() == [0.0] and q.tolist() == [[1.0, 2.0]] and np.all(qd == 0)


def test_sample_grid():
    traj = beztraj.plan([0.0], [1.0], [1.0], [2.0], [5.0])
    t, q, qd, qdd, qddd = traj.sample(0.01)
    assert t[0] == 0.0 and t[-1] == traj.duration
    assert q.shape == (t.size, 1) and qddd.shape == (t.size, 1)
    assert np.all(np.diff(t) > 0) and np.all(np.diff(t) <= 0.01 + 1e-15)
    assert q[-1, 0] == 1.0


def test_at_time_shapes():
    traj = beztraj.plan([0.0, 0.0], [1.0, 2.0], [1, 1], [2, 2], [5, 5])
    q, qd, qdd, qddd = traj.at_time(0.3)
    assert q.shape == (2,) and qddd.shape == (2,)
    q, *_ = traj.at_time(np.array([0.1, 0.2, 0.3]))
    assert q.shape == (3, 2)


def test_trajectory_is_immutable():
    traj = beztraj.plan([0.0], [1.0], [1.0], [2.0], [5.0])
    with pytest.raises(AttributeError):
        traj.m_t = np.zeros(1)
    with pytest.raises(ValueError):
        traj.m_t[0] = 1.0
    with pytest.raises(ValueError):
        traj.peak_jerk[0] = 1.0


def test_solver_returns_shape_inside_bounds(table1):
    assert np.all(
        (table1.m_t >= bezier_profile.M_T_BOUNDS[0]) & (table1.m_t <= bezier_profile.M_T_BOUNDS[1])
    )
    assert np.all(
        (table1.m_p >= bezier_profile.M_P_BOUNDS[0]) & (table1.m_p <= bezier_profile.M_P_BOUNDS[1])
    )


def test_scaling_by_distance_and_limits():
    """Scaling positions and limits by k leaves the duration unchanged (same seed)."""
    a = beztraj.plan([0.0], [1.0], [1.0], [2.0], [5.0])
    b = beztraj.plan([0.0], [1000.0], [1000.0], [2000.0], [5000.0])
    assert b.duration == pytest.approx(a.duration, rel=1e-12)
    assert b.peak_jerk[0] == pytest.approx(1000 * a.peak_jerk[0], rel=1e-12)
    assert math.isfinite(b.duration)


def test_plan_routes_shaper():
    from beztraj.shaping import ShapedTrajectory

    m = beztraj.plan(
        [0.0],
        [0.8],
        [1.24],
        [6.0],
        [80.0],
        shaper="zv",
        natural_frequency=150.8,
        damping_ratio=0.03,
    )
    assert isinstance(m, ShapedTrajectory)
    plain = beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0])
    assert plain.duration < m.duration < plain.duration + np.pi / 150.8
    assert m.peak_jerk[0] <= 80.0 * (1 + LIMIT_RTOL)
    with pytest.raises(ValueError, match="natural_frequency: required"):
        beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0], shaper="zv")
