"""Property-based tests of the planner over random problems (issue 6, item 1).

For every solver in ``beztraj.solvers.SOLVERS`` and random problems of 1-12 joints,
with displacements and limits spread over 1e-6 .. 1e6 (zero and negative moves,
extreme limit ratios), the plan must be certified: an independent oracle written
here (de Casteljau on hodographs, dense samples, golden-section refinement; no code
from the package's peak kernel) confirms every reported peak and every limit.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import oracle
from _profiles import profile
from hypothesis import example, given
from hypothesis import strategies as st

import beztraj
from beztraj.solvers import SOLVERS

#: Certified peaks may exceed their limit by rounding only (issue 6 contract).
LIMIT_RTOL = 1e-9
#: Reported peak vs the oracle's refined supremum: both resolve the supremum to
#: about 1e-13 relative (double rounding in ~60 de Casteljau steps, golden-section
#: bracket below 1e-12 in t_r at a quadratic maximum); 1e-10 leaves room for that
#: and still catches any peak that is sampled rather than found (grid misses are
#: ~1e-4 relative at 256 cells).
PEAK_RTOL = 1e-10
#: Zero derivatives at rest, relative to the joint's certified peak (issue 6).
REST_RTOL = 1e-12
#: at_time vs the oracle's evaluation at the same instants, relative to the peak:
#: two evaluations of the same polynomial in double precision differ by ~1e-14.
EVAL_RTOL = 1e-11


def _load_long_run():
    """scripts/long_property_run.py: its main() is exercised here."""
    path = Path(__file__).parent.parent / "scripts" / "long_property_run.py"
    spec = importlib.util.spec_from_file_location("long_property_run", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


LONG_RUN = _load_long_run()
# De Casteljau evaluation of both curves and their hodographs, written apart from
# the package's Bernstein kernel; dense samples plus golden-section refinement
# (tests/oracle.py, which the long run shares).
shape_rates = oracle.shape_rates


def oracle_peaks(m_t, m_p):
    """Suprema of |s'|, |s''|, |s'''| per shape, shape (3, M), from the shared oracle.

    2048 cells on [0, 1]; the 4 largest sampled local maxima of each order refined
    by 48 golden-section steps (bracket 0.618**48 ~ 1e-10 of two cells): every value
    is attained, so it never exceeds the supremum and equals it up to rounding.
    """
    return oracle.oracle_peaks(m_t, m_p, cells=2048, keep=4, iterations=48)


def test_oracle_agrees_with_root_oracle():
    # The oracle itself is checked against tests/oracle.py (Chebyshev interpolant and
    # the real roots of its derivatives), a different method, at shapes over the box
    # including its corners.
    shapes = [(0.0, 0.0), (0.75, 1.5), (0.0, 1.5), (0.75, 0.0), (0.3, 0.5), (0.62, 1.1)]
    mt, mp = np.array(shapes).T
    ours = oracle_peaks(mt, mp)
    for i, (a, b) in enumerate(shapes):
        # 1e-9: the root oracle interpolates at degree 30 and solves a colleague
        # matrix eigenproblem, accurate to ~1e-11 relative.
        np.testing.assert_allclose(ours[:, i], oracle.peaks(a, b), rtol=1e-9)


def test_oracle_catches_a_sampled_peak():
    # Able to fail: a peak taken from a coarse grid is below the oracle's by far
    # more than PEAK_RTOL, so a planner that sampled its peaks would be caught.
    grid = np.linspace(0.0, 1.0, 257)
    coarse = np.abs(shape_rates(np.array([[0.31]]), np.array([[0.47]]), grid[None])).max(axis=2)
    exact = oracle_peaks([0.31], [0.47])
    assert np.any(exact[:, 0] > coarse[:, 0] * (1 + PEAK_RTOL))


# --- random problems ----------------------------------------------------------------
def _magnitude(lo=-6.0, hi=6.0):
    return st.floats(lo, hi).map(lambda e: 10.0**e)


_signed = st.tuples(st.sampled_from([-1.0, 1.0]), _magnitude()).map(lambda p: p[0] * p[1])
_position = st.one_of(st.just(0.0), _signed)
_displacement = st.one_of(st.just(0.0), _signed)
# Limits at the ends of the range: ratios up to 1e12 between joints and quantities.
_extreme_limit = st.sampled_from([1e-6, 1e6])
_limit = st.one_of(_magnitude(), _extreme_limit)


@st.composite
def problems(draw, max_dof=12):
    n = draw(st.integers(1, max_dof))
    vec = lambda s: draw(st.lists(s, min_size=n, max_size=n))  # noqa: E731
    start = vec(_position)
    goal = [s + d for s, d in zip(start, vec(_displacement), strict=True)]
    return start, goal, vec(_limit), vec(_limit), vec(_limit)


PAPER = (
    [0.0, -math.pi / 6, 0.0, -math.pi / 3, 0.0, 0.0],
    [2 * math.pi / 3, math.pi / 6, math.pi / 4, math.pi / 3, -math.pi / 4, math.pi / 6],
    [8.0, 10, 10, 5, 5, 5],
    [10.0, 12, 12, 8, 8, 8],
    [30.0, 40, 40, 20, 20, 20],
)
ALL_STILL = ([1.0, -2.0], [1.0, -2.0], [1.0, 1.0], [1.0, 1.0], [1.0, 1.0])
EXTREME = ([0.0, 1e6], [-1e6, 1e6 - 1e-6], [1e-6, 1e6], [1e6, 1e-6], [1e-6, 1e6])


def check_certified(traj, start, goal, vmax, amax, jmax):
    """Every property of issue 6 item 1 except determinism; returns nothing."""
    p = traj.problem
    limits = np.stack([p.max_velocity, p.max_acceleration, p.max_jerk])
    dist = np.abs(p.goal - p.start)
    moving = dist > 0.0
    T = traj.duration
    reported = np.stack([traj.peak_velocity, traj.peak_acceleration, traj.peak_jerk])
    assert np.all(np.isfinite(reported)) and math.isfinite(T)
    assert np.all(reported <= limits * (1 + LIMIT_RTOL))
    # Shapes inside the box where both curves are monotone (GUIDE §2.3).
    assert np.all((traj.m_t >= 0.0) & (traj.m_t <= 0.75))
    assert np.all((traj.m_p >= 0.0) & (traj.m_p <= 1.5))

    # T_sync is the largest joint duration; stretch factors c_k = T_k / T.
    assert T == traj.joint_durations.max()
    assert (T > 0.0) == bool(moving.any())
    assert np.all(traj.joint_durations[~moving] == 0.0)
    if T > 0.0:
        np.testing.assert_allclose(traj.sync_factors, traj.joint_durations / T, rtol=1e-15)
    assert np.all(reported[:, ~moving] == 0.0)

    if moving.any():
        S = oracle_peaks(traj.m_t[moving], traj.m_p[moving])
        D = dist[moving]
        lim = limits[:, moving]
        truth = np.stack([D * S[r] / T ** (r + 1) for r in range(3)])
        # The true supremum is within the limits, and the reported peak is it.
        assert np.all(truth <= lim * (1 + LIMIT_RTOL)), (truth / lim).max()
        np.testing.assert_allclose(reported[:, moving], truth, rtol=PEAK_RTOL, atol=0.0)
        # Each joint alone in its own T_k is feasible and time-optimal for its shape
        # (eq 14): its duration is the oracle's, so one limit is active.
        Tk = traj.joint_durations[moving]
        oracle_Tk = np.maximum.reduce(
            [
                D * S[0] / p.max_velocity[moving],
                np.sqrt(D * S[1] / p.max_acceleration[moving]),
                np.cbrt(D * S[2] / p.max_jerk[moving]),
            ]
        )
        # 1e-12: durations are rounded up by 1e-14 by design; the oracle's S to 1e-13.
        assert np.all(Tk >= oracle_Tk * (1 - 1e-12))
        np.testing.assert_allclose(Tk, oracle_Tk, rtol=1e-10)

    # Exact ends, rest at both ends.
    q0, *d0 = traj.at_time(0.0)
    q1, *d1 = traj.at_time(T)
    assert np.array_equal(q0, p.start)
    assert np.array_equal(q1, p.goal)
    scale = np.where(moving, reported, 0.0)
    for r in range(3):
        assert np.all(np.abs(d0[r]) <= REST_RTOL * scale[r])
        assert np.all(np.abs(d1[r]) <= REST_RTOL * scale[r])

    if T > 0.0:
        t = np.linspace(0.0, T, 1025)
        q, qd, qdd, qddd = traj.at_time(t)
        # at_time is the motion the oracle certified (same shapes, same T).
        f = shape_rates(traj.m_t[None, :], traj.m_p[None, :], (t / T)[:, None])
        signed = p.goal - p.start
        for r, got in enumerate((qd, qdd, qddd)):
            want = signed * f[r] / T ** (r + 1)
            assert np.all(np.abs(got - want) <= EVAL_RTOL * reported[r] + 0.0)
        # Monotone per joint, exactly (float rounding is monotone and the package
        # evaluates q from the nearer end); and never outside [start, goal].
        step = np.sign(signed) * np.diff(q, axis=0)
        assert np.all(step >= 0.0), step.min()
        assert np.all(q >= np.minimum(p.start, p.goal)) and np.all(q <= np.maximum(p.start, p.goal))
        assert np.all(q[:, ~moving] == p.start[~moving])


def examples(solver, n):
    """``n`` examples, a third of them for APSO, whose 1550 shape evaluations per joint
    make it ~4x slower than the exact solver; keeps CI's share fast."""
    return n if solver != "apso" else max(1, n // 3)


def _certified(solver):
    @profile(max_examples=examples(solver, 60))
    @given(problem=problems(), seed=st.integers(0, 2**32 - 1))
    @example(problem=PAPER, seed=0)
    @example(problem=ALL_STILL, seed=1)
    @example(problem=EXTREME, seed=2)
    def test(problem, seed):
        traj = beztraj.plan(*problem, solver=solver, seed=seed)
        assert traj.solver == solver
        check_certified(traj, *problem)

    return test


def _deterministic(solver):
    @profile(max_examples=examples(solver, 12))
    @given(problem=problems(max_dof=4), seed=st.integers(0, 2**32 - 1))
    def test(problem, seed):
        first = beztraj.plan(*problem, solver=solver, seed=seed)
        again = beztraj.plan(*problem, solver=solver, seed=seed)
        with_rng = beztraj.plan(*problem, solver=solver, rng=np.random.default_rng(seed))
        for other in (again, with_rng):
            assert other.duration == first.duration
            for name in ("m_t", "m_p", "joint_durations", "peak_jerk"):
                assert np.array_equal(getattr(other, name), getattr(first, name))

    return test


# One test function per solver, so each gets its own example budget.
for _solver in SOLVERS:
    globals()[f"test_plan_is_certified_{_solver}"] = _certified(_solver)
    globals()[f"test_plan_is_deterministic_{_solver}"] = _deterministic(_solver)


def test_long_run_script_smoke(capsys):
    # The long property run (scripts/long_property_run.py) keeps working: a few
    # problems, one worker, exit 0 and the counts printed.
    assert LONG_RUN.main(["--n", "12", "--workers", "1", "--max-dof", "4", "--chunk", "6"]) == 0
    out = capsys.readouterr().out
    assert "violations 0" in out and "problems 12" in out


def test_known_velocity_peak_underestimate():
    """Found by scripts/long_property_run.py --seed 1: two velocity maxima at
    0.5 +- 0.011, where the secant start of the refinement landed on t = 1/2."""
    problem = ([418086.3768919389], [18211.95691310527], [1.1173820625469306])
    problem += ([1.0883670520632294e-05], [508.05334859265633])
    traj = beztraj.plan(*problem, solver="exact")
    check_certified(traj, *problem)
