"""The defined numerical range (issue 6, item 3): certified inside, a clear error outside.

Inputs are drawn over the whole float range (subnormals to 1.8e308). The only
outcomes allowed are an :class:`InputError` naming the field and the range, or a
plan whose every number is finite and certified, checked here in exact rational
arithmetic (no float overflow or underflow can hide in the check). The accepted
set must be exactly the documented rule of ``beztraj.problem`` and
``docs/numerical_range.md``, evaluated here independently in rationals.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction

import numpy as np
import pytest
from _profiles import profile
from hypothesis import example, given
from hypothesis import strategies as st

import beztraj
from beztraj.errors import InputError
from beztraj.problem import DISPLACEMENT_MIN, LIMIT_RANGE, POSITION_MAX, TIME_SCALE_RANGE
from beztraj.solvers import SOLVERS, APSOSettings

#: Certified peaks may exceed a limit by rounding only (issue 6).
LIMIT_RTOL = Fraction(1, 10**9)
#: Reported peak ``fl(|D| S / T**r)`` vs the same value in exact arithmetic from the
#: same S and T: a handful of roundings of normal floats, ~1e-15; 1e-12 catches any
#: overflow, underflow or loss of precision, which are orders of magnitude larger.
PEAK_RTOL = Fraction(1, 10**12)
#: Inputs within this relative distance of a documented bound are not used to
#: check the accept/refuse rule (the package decides them in floating point).
EDGE = Fraction(1, 10**6)

FAST_APSO = APSOSettings(n_particles=6, n_iterations=3)  # the range is solver-agnostic


def plan(problem, solver):
    kwargs = {"apso": FAST_APSO} if solver == "apso" else {}
    return beztraj.plan(*problem, solver=solver, **kwargs)


def _root_ge(x: Fraction, n: int, bound: float) -> bool:
    """Exactly: ``x ** (1/n) >= bound``."""
    return x >= Fraction(bound) ** n


def documented_verdict(problem):
    """The documented rule in exact rationals: True accept, False refuse, None on an edge."""
    start, goal, v, a, j = problem
    edge = False
    for x in list(start) + list(goal):
        if abs(Fraction(x)) > POSITION_MAX * (1 + EDGE):
            return False
        edge |= abs(Fraction(x)) > POSITION_MAX * (1 - EDGE)
    lo, hi = LIMIT_RANGE
    for x in list(v) + list(a) + list(j):
        if not lo * (1 - EDGE) <= Fraction(x) <= hi * (1 + EDGE):
            return False
        edge |= not lo * (1 + EDGE) <= Fraction(x) <= hi * (1 - EDGE)
    t_lo, t_hi = TIME_SCALE_RANGE
    for s, g, vk, ak, jk in zip(start, goal, v, a, j, strict=True):
        d = abs(Fraction(g) - Fraction(s))
        if d == 0:
            continue
        if d < DISPLACEMENT_MIN * (1 - EDGE):
            return False
        edge |= d < DISPLACEMENT_MIN * (1 + EDGE)
        ratios = [(d / Fraction(vk), 1), (d / Fraction(ak), 2), (d / Fraction(jk), 3)]
        if any(_root_ge(x, n, t_hi * (1 + 1e-6)) for x, n in ratios):
            return False
        if not any(_root_ge(x, n, t_lo * (1 - 1e-6)) for x, n in ratios):
            return False
        edge |= any(_root_ge(x, n, t_hi * (1 - 1e-6)) for x, n in ratios)
        edge |= not any(_root_ge(x, n, t_lo * (1 + 1e-6)) for x, n in ratios)
    return None if edge else True


def check_exactly(traj, problem):
    start, goal, v, a, j = problem
    T = traj.duration
    assert math.isfinite(T) and T >= 0.0
    reported = [traj.peak_velocity, traj.peak_acceleration, traj.peak_jerk]
    for r, (peaks, limits) in enumerate(zip(reported, (v, a, j), strict=True), start=1):
        assert np.all(np.isfinite(peaks))
        for k, lim in enumerate(limits):
            d = abs(Fraction(goal[k]) - Fraction(start[k]))
            if d == 0:
                assert peaks[k] == 0.0
                continue
            exact = d * Fraction(float(traj.normalized_peaks[r - 1, k])) / Fraction(T) ** r
            assert exact <= Fraction(lim) * (1 + LIMIT_RTOL), (r, k)
            assert abs(Fraction(float(peaks[k])) - exact) <= PEAK_RTOL * exact, (r, k)
    t = np.linspace(0.0, T, 17)
    q, qd, qdd, qddd = traj.at_time(t)
    for x in (q, qd, qdd, qddd):
        assert np.all(np.isfinite(x))
    assert np.array_equal(q[0], traj.problem.start)
    assert np.array_equal(q[-1], traj.problem.goal)


def _anything():
    """Any magnitude a float can hold, from the smallest subnormal to the largest."""
    return st.one_of(
        st.floats(-324.0, 308.25).map(lambda e: 10.0**e),
        st.sampled_from([5e-324, 2.2250738585072014e-308, 1.7976931348623157e308]),
        st.floats(-110.0, 110.0).map(lambda e: 10.0**e),  # near the documented bounds
        st.floats(-45.0, 45.0).map(lambda e: 10.0**e),  # mostly inside: accepted plans
        st.floats(-20.0, 20.0).map(lambda e: 10.0**e),
    )


_sign = st.sampled_from([-1.0, 0.0, 1.0])


@st.composite
def wide_problems(draw):
    n = draw(st.integers(1, 3))
    start = [draw(_sign) * draw(_anything()) for _ in range(n)]
    goal = []
    for s in start:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            g = s + draw(_sign) * draw(_anything())
        goal.append(g if math.isfinite(g) else s)
    lim = lambda: [draw(_anything()) for _ in range(n)]  # noqa: E731
    return start, goal, lim(), lim(), lim()


@pytest.mark.parametrize("solver", SOLVERS)
@profile(max_examples=100)
@given(problem=wide_problems())
@example(problem=([0.0], [1.0], [1e-103], [1e300], [1e300]))  # was: T**3 overflow
@example(problem=([0.0], [1e-250], [1e100], [1e100], [1e100]))  # was: T**3 underflow, inf
@example(problem=([0.0, 0.0], [1.0, 1e-300], [1e100] * 2, [1e100] * 2, [1e-120, 1e-220]))
@example(problem=([-1e308], [1e308], [1.0], [1.0], [1.0]))  # goal - start overflows
# A slowed-down joint whose jerk peak underflowed before DISPLACEMENT_MIN existed:
@example(problem=([0.0, 0.0], [1.0, 1e-220], [1e-40, 1e100], [1e100] * 2, [1e100, 1e-100]))
def test_certified_or_refused(solver, problem):
    verdict = documented_verdict(problem)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow, underflow-to-inf or invalid op
        try:
            traj = plan(problem, solver)
        except InputError as err:
            message = str(err)
            assert "\n" not in message
            assert "[" in message.split(":")[0]  # names the field and index
            assert "certified" in message or "must be" in message
            assert verdict is not True, message
            return
        assert verdict is not False
        check_exactly(traj, problem)


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize(
    "problem",
    [
        ([POSITION_MAX], [-POSITION_MAX], [1e100], [1e100], [1e100]),
        ([0.0], [1e-61], [LIMIT_RANGE[0]], [1.0], [1.0]),  # tau = 1e39 s from v
        ([0.0], [1.0], [LIMIT_RANGE[1]], [LIMIT_RANGE[1]], [LIMIT_RANGE[1]]),
        ([0.0], [1e40 * 0.999], [1.0], [1e100], [1e100]),  # time scale just below 1e40 s
        ([0.0], [1e-40 * 1.001], [1.0], [1e100], [1e100]),  # just above 1e-40 s
        ([0.0, 0.0], [1e-140, 1e40], [1e-100, 1.0], [1e100] * 2, [1e100] * 2),
        # v = 1e-40 itself puts |D| / v = 1 / fl(1e-40) past fl(1e40) by 4e-17 (exactly):
        # refused; just inside instead.
        ([0.0, 0.0], [1.0, 1e-149], [1.0000000000001e-40, 1e100], [1e100] * 2, [1e100, 1e-100]),
        ([1e100, 0.0], [1e100, 1e-30], [1e-100, 1.0], [1e-100, 1.0], [1e-100, 1.0]),
    ],
)
def test_edges_inside_are_certified(solver, problem):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_exactly(plan(problem, solver), problem)


@pytest.mark.parametrize(
    "problem, message",
    [
        (([1.1e100], [0.0], [1.0], [1.0], [1.0]), "start[0]: |start| must be <= 1e+100"),
        (([0.0, 0.0], [0.0, -2e100], [1.0] * 2, [1.0] * 2, [1.0] * 2), "goal[1]: |goal| must"),
        (([0.0], [1.0], [9e-101], [1.0], [1.0]), "max_velocity[0]: must be in [1e-100, 1e+100]"),
        (([0.0], [1.0], [1.0], [2e100], [1.0]), "max_acceleration[0]: must be in [1e-100"),
        (([0.0], [1.0], [1.0], [1.0], [1e101]), "max_jerk[0]: must be in [1e-100, 1e+100]"),
        (([0.0], [1e41], [1.0], [1e100], [1e100]), "max_velocity[0]: too small for |goal"),
        (([0.0], [1.0], [1.0], [1e-82], [1.0]), "max_acceleration[0]: too small"),
        (([0.0], [1e30], [1.0], [1.0], [1e-100]), "max_jerk[0]: too small"),
        (([0.0], [1e-41], [1.0], [1e100], [1e100]), "goal[0]: |goal - start| = 1e-41 is too"),
        (([0.0], [5e-324], [1.0], [1.0], [1.0]), "goal[0]: |goal - start| = 4.94066e-324"),
        (([0.0], [1e-151], [1.0], [1.0], [1e-100]), "goal[0]: |goal - start| = 1e-151 is nonzero"),
    ],
)
def test_outside_is_refused_with_the_range(problem, message):
    with pytest.raises(InputError) as info:
        beztraj.make_problem(*problem)
    text = str(info.value)
    assert text.startswith(message), text
    assert "\n" not in text
    assert any(bound in text for bound in ("1e+100", "1e-40", "1e+40", "1e-150"))


def test_stationary_joint_needs_no_time_scale():
    # start == goal exactly is a stationary joint whatever the limits (in range).
    traj = beztraj.plan([3.0, 0.0], [3.0, 1.0], [1e-100, 1.0], [1e100, 1.0], [1.0, 1.0])
    assert traj.peak_velocity[0] == 0.0 and traj.duration > 0.0


def test_all_documented_bounds_are_in_the_docs():
    from pathlib import Path

    text = (Path(__file__).parent.parent / "docs" / "numerical_range.md").read_text()
    for value in ("1e100", "1e-100", "1e-40", "1e40", "1e-150"):
        assert value in text
