"""Scale invariance (issue 6, item 2): units must not matter.

Scaling positions by ``k`` and time by ``s`` maps a problem to one whose limits are
``v * k / s``, ``a * k / s**2``, ``j * k / s**3``. Physics says the answer maps the
same way: duration and joint durations ``* s``, shapes and sync factors unchanged,
peaks ``* k / s**r``, and the motion at time ``s t`` is ``k`` times the motion at
``t``. With powers of two for ``k`` and ``s`` every float operation scales exactly,
so the answer must be bit-identical after scaling; with any real factors it must
agree to a stated rounding tolerance.
"""

from __future__ import annotations

import numpy as np
from _profiles import profile
from hypothesis import given
from hypothesis import strategies as st
from test_properties import examples, problems

import beztraj
from beztraj.solvers import SOLVERS

#: Real (non power-of-two) factors: each scaled input carries one rounding
#: (<= 1.1e-16 relative), eq 14 divides, takes a root and a max (a few ulp more),
#: and the optimum duration is Lipschitz with constant <= 1 in the relative
#: inputs; 1e-12 is ~1000x that rounding and far below any real solver change.
REAL_RTOL = 1e-12
#: Peaks that do not set a joint's duration depend on the minimizing shape, which
#: an optimizer resolves only to ~sqrt(eps) (T is flat to second order there).
ARGMIN_RTOL = 1e-6


def scaled(problem, k, s):
    start, goal, v, a, j = problem
    return (
        [k * x for x in start],
        [k * x for x in goal],
        [x * k / s for x in v],
        [x * k / s**2 for x in a],
        [x * k / s**3 for x in j],
    )


def _power_of_two(solver):
    @profile(max_examples=examples(solver, 25))
    @given(
        problem=problems(max_dof=6),
        k_exp=st.integers(-30, 30),
        s_exp=st.integers(-12, 12),
        seed=st.integers(0, 2**32 - 1),
    )
    def test(problem, k_exp, s_exp, seed):
        power_of_two_case(solver, problem, k_exp, s_exp, seed)

    return test


def power_of_two_case(solver, problem, k_exp, s_exp, seed):
    k, s = 2.0**k_exp, 2.0**s_exp
    base = beztraj.plan(*problem, solver=solver, seed=seed)
    big = beztraj.plan(*scaled(problem, k, s), solver=solver, seed=seed)
    assert big.duration == base.duration * s
    assert np.array_equal(big.joint_durations, base.joint_durations * s)
    assert np.array_equal(big.m_t, base.m_t)
    assert np.array_equal(big.m_p, base.m_p)
    assert np.array_equal(big.sync_factors, base.sync_factors)
    assert np.array_equal(big.peak_velocity, base.peak_velocity * (k / s))
    assert np.array_equal(big.peak_acceleration, base.peak_acceleration * (k / s**2))
    assert np.array_equal(big.peak_jerk, base.peak_jerk * (k / s**3))
    t = np.linspace(0.0, base.duration, 33)
    for r, (x, y) in enumerate(zip(base.at_time(t), big.at_time(t * s), strict=True)):
        assert np.array_equal(y, x * (k / s**r)), r


def _real(solver):
    @profile(max_examples=examples(solver, 25))
    @given(
        problem=problems(max_dof=6),
        k=st.floats(-3.0, 3.0).map(lambda e: 10.0**e),
        s=st.floats(-2.0, 2.0).map(lambda e: 10.0**e),
        seed=st.integers(0, 2**32 - 1),
    )
    def test(problem, k, s, seed):
        real_case(solver, problem, k, s, seed)

    return test


def real_case(solver, problem, k, s, seed):
    base = beztraj.plan(*problem, solver=solver, seed=seed)
    other = beztraj.plan(*scaled(problem, k, s), solver=solver, seed=seed)
    # goal - start cancels: scaling the positions scales the displacement only up
    # to rounding amplified by (|start| + |goal|) / |D|. Eq 14 has elasticity <= 1
    # in |D| and a peak |D| S / T**r at most 1 + 3, so the tolerance adds that
    # realized displacement error, times 4.
    d_base = base.problem.displacement * k
    d_other = other.problem.displacement
    moving = d_base != 0.0
    d_err = float(np.max(np.abs(d_other[moving] / d_base[moving] - 1.0), initial=0.0))
    rtol = REAL_RTOL + 4.0 * d_err
    np.testing.assert_allclose(other.duration, base.duration * s, rtol=rtol, atol=0.0)
    np.testing.assert_allclose(other.joint_durations, base.joint_durations * s, rtol=rtol, atol=0.0)
    # A peak that sets its joint's duration (at its limit before synchronization)
    # is fixed by the durations, so it scales to rtol. A peak that does not is fixed
    # by the shape alone, and the minimizing shape is resolved only to
    # ~sqrt(eps) = 1.5e-8 in (m_t, m_p), since T is quadratic at a smooth minimum:
    # such peaks may move at first order, by ~|dS/dm| / S * 1.5e-8 <~ 1e-7.
    active = base.unsynchronized_peaks >= (
        np.stack([base.problem.max_velocity, base.problem.max_acceleration, base.problem.max_jerk])
        * (1 - 1e-9)
    )
    for r, name in enumerate(("velocity", "acceleration", "jerk")):
        x, y = getattr(base, f"peak_{name}"), getattr(other, f"peak_{name}")
        tol = np.where(active[r], rtol, ARGMIN_RTOL)
        assert np.all(np.abs(y - x * (k / s ** (r + 1))) <= tol * np.abs(y)), name
        # The fraction of each limit used is dimensionless, so it is unchanged.
        used = x / getattr(base.problem, f"max_{name}")
        used2 = y / getattr(other.problem, f"max_{name}")
        assert np.all(np.abs(used2 - used) <= tol * used2 + 0.0), name


def test_units_do_not_matter_for_the_paper_case():
    # Radians to millidegrees (k = 180000/pi) and seconds to milliseconds (s = 1000).
    problem = (
        [0.0, -0.5236, 0.0, -1.0472, 0.0, 0.0],
        [2.0944, 0.5236, 0.7854, 1.0472, -0.7854, 0.5236],
        [8.0, 10, 10, 5, 5, 5],
        [10.0, 12, 12, 8, 8, 8],
        [30.0, 40, 40, 20, 20, 20],
    )
    k, s = 180000 / np.pi, 1000.0
    for solver in SOLVERS:
        base = beztraj.plan(*problem, solver=solver)
        other = beztraj.plan(*scaled(problem, k, s), solver=solver)
        np.testing.assert_allclose(other.duration, 1000.0 * base.duration, rtol=REAL_RTOL)
        np.testing.assert_allclose(other.peak_jerk, base.peak_jerk * k / s**3, rtol=REAL_RTOL)


for _solver in SOLVERS:
    globals()[f"test_power_of_two_scaling_is_exact_{_solver}"] = _power_of_two(_solver)
    globals()[f"test_real_scaling_transforms_the_answer_{_solver}"] = _real(_solver)
