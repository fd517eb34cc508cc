"""The compiled exact solver (beztraj.solvers.compiled) against the numpy reference
(beztraj.solvers.exact), its direct multi-start solve and the independent oracle."""

from __future__ import annotations

import numpy as np
import oracle
import pytest

import beztraj
from beztraj import kernel, timing
from beztraj.solvers import exact
from beztraj.solvers.exact import data, solve_exact, solve_exact_reference
from beztraj.solvers.exact.compiled import _fall_back
from beztraj.timing import JointMoves as JointLimits

#: The issue's agreement in duration with the numpy reference: both converge to the
#: same local optimum to the SLP's stopping radius (1e-9 in shape, where T is flat
#: to first order: ~1e-15 relative seen); 1e-9 leaves room for a basin tie.
DURATION_RTOL = 1e-9


def random_joints(rng, n):
    """Joints over every regime: log-uniform distances and limits over wide ranges."""
    return JointLimits(
        10.0 ** rng.uniform(-3, 1, n),
        10.0 ** rng.uniform(-1, 1.5, n),
        10.0 ** rng.uniform(-1, 2, n),
        10.0 ** rng.uniform(-1, 3, n),
    )


def regimes(limits):
    """0-2: single-limit certificate (v, a, j); 3: table start; 4: direct solve."""
    coeffs = exact.joint_coefficients(limits)
    coeffs = coeffs / coeffs.max(axis=0)
    terms = data.single_term_powers()[:, :, None] * coeffs[None]
    own = terms[[0, 1, 2], [0, 1, 2]]
    ok = (terms <= own[:, None, :]).all(axis=1) & (coeffs > 0.0)
    _, z = exact.table_coordinates(coeffs)
    inside = (z >= data.TABLE_Z_MIN) & (z <= 0.0)
    return np.where(ok.any(axis=0), np.argmax(ok, axis=0), np.where(inside, 3, 4))


@pytest.fixture(scope="module")
def joints():
    rng = np.random.default_rng(20261215)
    limits = random_joints(rng, 2500)
    # Plus velocity+acceleration joints with a negligible jerk limit: outside the
    # table (z < -1.5), for the direct solve, which the random draw rarely reaches.
    lam_a = rng.uniform(0.2, 0.6, 60)  # v^2 / (|D| a), the mixed band near 0.35
    far = JointLimits(np.ones(60), np.sqrt(lam_a), np.ones(60), 10.0 ** rng.uniform(5, 8, 60))
    return JointLimits(
        *(
            np.concatenate([getattr(limits, f), getattr(far, f)])
            for f in limits.__dataclass_fields__
        )
    )


def test_every_regime_is_drawn(joints):
    counts = np.bincount(regimes(joints), minlength=5)
    assert np.all(counts >= 20), counts


def test_durations_equal_the_numpy_reference(joints):
    ours = solve_exact(joints)
    ref = solve_exact_reference(joints)
    assert ours.fallbacks == 0
    np.testing.assert_allclose(ours.durations, ref.durations, rtol=DURATION_RTOL)
    # Certificate joints take the very same shape.
    cert = regimes(joints) < 3
    np.testing.assert_array_equal(ours.m_t[cert], ref.m_t[cert])
    np.testing.assert_array_equal(ours.m_p[cert], ref.m_p[cert])


def test_never_worse_than_the_direct_multi_start_solve(joints):
    mixed = np.flatnonzero(regimes(joints) >= 3)[:300]
    sub = JointLimits(*(getattr(joints, f)[mixed] for f in joints.__dataclass_fields__))
    ours = solve_exact(sub)
    coeffs = exact.joint_coefficients(sub)
    _, direct_peaks = exact.minimize_shapes(coeffs, table=False)
    direct = timing.duration_from_peaks(
        direct_peaks, sub.distance, sub.max_velocity, sub.max_acceleration, sub.max_jerk
    )
    assert np.all(ours.durations <= direct * (1.0 + DURATION_RTOL))


def test_peaks_are_certified_against_the_oracle_and_within_the_limits(joints):
    rng = np.random.default_rng(5)
    pick = rng.choice(joints.distance.size, 40, replace=False)
    sub = JointLimits(*(getattr(joints, f)[pick] for f in joints.__dataclass_fields__))
    sol = solve_exact(sub)
    np.testing.assert_array_equal(sol.normalized_peaks, kernel.normalized_peaks(sol.m_t, sol.m_p))
    T = sol.durations
    for k in range(pick.size):
        true = oracle.peaks(sol.m_t[k], sol.m_p[k])
        # The oracle is accurate to ~1e-11 relative (a colleague matrix's roots).
        np.testing.assert_allclose(sol.normalized_peaks[:, k], true, rtol=1e-9)
        d = sub.distance[k]
        assert d * true[0] / T[k] <= sub.max_velocity[k] * (1 + 1e-9)
        assert d * true[1] / T[k] ** 2 <= sub.max_acceleration[k] * (1 + 1e-9)
        assert d * true[2] / T[k] ** 3 <= sub.max_jerk[k] * (1 + 1e-9)
    # With the kernel's own peaks the limits hold exactly (the round-up's job).
    peaks = sol.normalized_peaks
    assert np.all(sub.distance * peaks[0] / T <= sub.max_velocity)
    assert np.all(sub.distance * peaks[1] / T**2 <= sub.max_acceleration)
    assert np.all(sub.distance * peaks[2] / T**3 <= sub.max_jerk)


def test_deterministic_independent_of_the_batch_and_of_threads(joints):
    n = 6000  # enough joints for two threads
    sub = JointLimits(*(np.resize(getattr(joints, f), n) for f in joints.__dataclass_fields__))
    one = solve_exact(sub)
    two = solve_exact(sub, threads=2)
    for field in ("m_t", "m_p", "durations", "normalized_peaks"):
        np.testing.assert_array_equal(getattr(one, field), getattr(two, field))
    for k in (0, 7, 2531):
        alone = solve_exact(
            JointLimits(*(getattr(sub, f)[k : k + 1] for f in sub.__dataclass_fields__))
        )
        assert alone.durations[0] == one.durations[k]
        assert (alone.m_t[0], alone.m_p[0]) == (one.m_t[k], one.m_p[k])


def test_stationary_and_extreme_joints():
    d = np.array([0.0, 1e-9, 1e9, 1.0, 1.0])
    limits = JointLimits(
        d, np.array([1.0, 1e6, 1e-6, 1.0, 1e-8]), np.ones(5), np.array([1, 1, 1, 1e12, 1.0])
    )
    sol = solve_exact(limits)
    ref = solve_exact_reference(limits)
    assert sol.durations[0] == 0.0
    np.testing.assert_allclose(sol.durations, ref.durations, rtol=DURATION_RTOL)
    assert np.all(np.isfinite(sol.normalized_peaks))


def test_the_fallback_solves_like_the_numpy_reference(joints):
    index = np.flatnonzero(regimes(joints) >= 3)[:5]
    out = np.zeros((7, joints.distance.size))
    _fall_back(joints, out, index, exact.minimize_shapes)
    ref = solve_exact_reference(
        JointLimits(*(getattr(joints, f)[index] for f in joints.__dataclass_fields__))
    )
    np.testing.assert_array_equal(out[0, index], ref.m_t)
    np.testing.assert_allclose(out[2, index], ref.durations, rtol=1e-15)


def test_plan_batch_threads_change_nothing_and_plan_agrees():
    rng = np.random.default_rng(12)
    n = 800  # 4800 joints: two threads of the compiled loop
    start, goal = rng.uniform(-3, 3, (n, 6)), rng.uniform(-3, 3, (n, 6))
    v, a, j = (
        rng.uniform(0.5, 10, (n, 6)),
        rng.uniform(0.5, 20, (n, 6)),
        rng.uniform(1, 100, (n, 6)),
    )
    one = beztraj.plan_batch(start, goal, v, a, j)
    two = beztraj.plan_batch(start, goal, v, a, j, threads=2)
    np.testing.assert_array_equal(one.duration, two.duration)
    np.testing.assert_array_equal(one.m_t, two.m_t)
    for i in (0, 17, 799):
        single = beztraj.plan(start[i], goal[i], v[i], a[i], j[i])
        assert single.duration == one.duration[i]
        np.testing.assert_array_equal(single.joint_durations, one.joint_durations[i])
    for bad in (0, 1.5, True, "2"):
        with pytest.raises(ValueError, match="^threads: "):
            beztraj.plan_batch(start[:1], goal[:1], v[0], a[0], j[0], threads=bad)
