import numpy as np
import pytest

import beztraj
from beztraj import bezier_profile, paper, timing
from beztraj.errors import InputError

LIMIT_RTOL = 1e-9  # certified peaks may exceed a limit by rounding only


def random_problem(rng, n):
    start = rng.uniform(-2, 2, n)
    goal = start + rng.uniform(-3, 3, n) * (rng.random(n) > 0.2)  # some joints stay still
    return dict(
        start=start,
        goal=goal,
        max_velocity=10 ** rng.uniform(-0.5, 1, n),
        max_acceleration=10 ** rng.uniform(-0.5, 1.5, n),
        max_jerk=10 ** rng.uniform(0, 2, n),
    )


@pytest.mark.parametrize("seed", range(6))
def test_phase_path_is_a_straight_line(seed):
    rng = np.random.default_rng(seed)
    kw = random_problem(rng, 5)
    traj = beztraj.plan(**kw, sync="phase")
    assert traj.sync == "phase"
    assert np.all(traj.m_t == traj.m_t[0]) and np.all(traj.m_p == traj.m_p[0])
    t = np.linspace(0, traj.duration, 401)
    q, qd, _, _ = traj.at_time(t)
    d = kw["goal"] - kw["start"]
    moving = d != 0.0
    progress = (q[:, moving] - kw["start"][moving]) / d[moving]  # fraction of the way
    # collinear displacements: every moving joint is at the same fraction at every time
    np.testing.assert_allclose(progress, progress[:, :1].repeat(moving.sum(), 1), atol=1e-12)
    assert np.all(q[:, ~moving] == kw["start"][~moving])
    # velocities are parallel to the displacement, too
    np.testing.assert_allclose(
        qd[:, moving] / d[moving],
        (qd[:, moving] / d[moving])[:, :1].repeat(moving.sum(), 1),
        atol=1e-9,
    )


@pytest.mark.parametrize("seed", range(6))
def test_phase_limits_hold_and_cost_at_least_time_sync(seed):
    rng = np.random.default_rng(100 + seed)
    kw = random_problem(rng, 4)
    phase = beztraj.plan(**kw, sync="phase")
    timed = beztraj.plan(**kw)
    assert phase.duration >= timed.duration * (1 - 1e-12)
    assert phase.duration == phase.joint_durations.max()
    for peak, limit in (
        (phase.peak_velocity, kw["max_velocity"]),
        (phase.peak_acceleration, kw["max_acceleration"]),
        (phase.peak_jerk, kw["max_jerk"]),
    ):
        assert np.all(peak <= limit * (1 + LIMIT_RTOL))


def test_phase_optimum_against_brute_force():
    """The shared shape minimizes the slowest joint's time: compare with a fine grid."""
    rng = np.random.default_rng(7)
    kw = random_problem(rng, 3)
    kw["goal"] = kw["start"] + np.array([1.0, -0.4, 2.5])
    phase = beztraj.plan(**kw, sync="phase")
    mt, mp = np.meshgrid(
        np.linspace(*bezier_profile.M_T_BOUNDS, 151),
        np.linspace(*bezier_profile.M_P_BOUNDS, 301),
        indexing="ij",
    )
    S = bezier_profile.normalized_peaks(mt, mp)
    d = np.abs(kw["goal"] - kw["start"])
    worst = np.max(
        [
            timing.duration_from_peaks(
                S, d[k], kw["max_velocity"][k], kw["max_acceleration"][k], kw["max_jerk"][k]
            )
            for k in range(3)
        ],
        axis=0,
    )
    assert phase.duration <= worst.min() * (1 + 1e-12)
    # and the grid (spacing 0.005) comes within 1% of it: they solve the same problem
    assert worst.min() <= phase.duration * 1.01


def test_phase_on_table1_costs_nothing():
    """All six joints of Table 1 are jerk-limited: they share the jerk-optimal shape anyway."""
    p = paper.table1_problem()
    timed = beztraj.plan_problem(p)
    phase = beztraj.plan_problem(p, sync="phase")
    assert phase.duration == pytest.approx(timed.duration, rel=1e-12)
    apso = beztraj.plan_problem(p, sync="phase", solver="apso")
    assert apso.duration >= phase.duration * (1 - 1e-12)
    assert apso.solution.cost_history.shape == (31, 1)


def test_phase_when_nothing_moves_and_bad_mode():
    traj = beztraj.plan([1.0, 2.0], [1.0, 2.0], [1, 1], [1, 1], [1, 1], sync="phase")
    assert traj.duration == 0.0
    with pytest.raises(InputError, match="sync: unknown mode 'space'"):
        beztraj.plan([0.0], [1.0], [1], [1], [1], sync="space")
