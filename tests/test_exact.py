"""The exact solver: global optimum against brute force, never worse than APSO, certified."""

import numpy as np
import pytest
from scipy.optimize import minimize

import beztraj
from beztraj import paper, profile
from beztraj.solvers import JointLimits, exact, solve_apso, solve_exact

LO = np.array([profile.M_T_BOUNDS[0], profile.M_P_BOUNDS[0]])
HI = np.array([profile.M_T_BOUNDS[1], profile.M_P_BOUNDS[1]])
#: The issue's accuracy: the global minimum to 1e-6 relative.
GLOBAL_RTOL = 1e-6
#: Exact may beat a reference, never lose to it by more than rounding of eq 14.
ROUNDING = 1e-9


@pytest.fixture(scope="module")
def fine_grid():
    """Brute force: certified peaks on a grid 5x finer than the solver's (0.005)."""
    mt = np.linspace(*profile.M_T_BOUNDS, 151)
    mp = np.linspace(*profile.M_P_BOUNDS, 301)
    grid = np.stack(np.meshgrid(mt, mp, indexing="ij"), axis=-1).reshape(-1, 2)
    return grid, profile.normalized_peaks(grid[:, 0], grid[:, 1])


def brute_force(coeffs, fine_grid):
    """Fine grid, then Nelder-Mead (a different local method) from its 3 best points."""
    grid, peaks = fine_grid
    cost = exact.shape_costs(peaks, coeffs[:, None]).max(axis=0)

    def f(x):
        x = np.clip(x, LO, HI)
        return exact.shape_costs(profile.normalized_peaks(*x), coeffs).max()

    best = cost.min()
    for i in np.argsort(cost)[:3]:
        res = minimize(f, grid[i], method="Nelder-Mead", options={"xatol": 1e-11, "fatol": 1e-15})
        best = min(best, float(res.fun))
    return best


# (lambda_a, lambda_j): T v/|D| = max(S1, sqrt(la S2), cbrt(lj S3)).
REGIMES = {
    "velocity": (1e-3, 1e-4),
    "acceleration": (30.0, 1e-3),
    "jerk": (1e-3, 30.0),
    "velocity+acceleration": (0.35, 1e-3),
    "velocity+jerk": (1e-3, 0.06),
    "acceleration+jerk": (1.0, 0.3),
    "all three": (0.27, 0.055),
    "mixed 1": (0.15, 0.15),
    "mixed 2": (0.06, 0.015),
    "mixed 3": (1.2, 0.4),
}


@pytest.mark.parametrize("name", list(REGIMES))
def test_global_optimum_against_brute_force(name, fine_grid):
    la, lj = REGIMES[name]
    coeffs = np.array([1.0, np.sqrt(la), np.cbrt(lj)])
    shapes, peaks = exact.minimize_shapes(coeffs[:, None])
    ours = exact.shape_costs(peaks[:, 0], coeffs).max()
    ref = brute_force(coeffs, fine_grid)
    assert ours <= ref * (1 + ROUNDING)
    assert ours >= ref * (1 - GLOBAL_RTOL)
    # the peaks reported are the certified ones at the returned shape
    np.testing.assert_array_equal(peaks[:, 0], profile.normalized_peaks(*shapes[0]))


@pytest.mark.parametrize("r, name", [(0, "velocity"), (1, "acceleration"), (2, "jerk")])
def test_single_limit_regimes_use_the_single_term_minimizer(r, name, fine_grid):
    la, lj = REGIMES[name]
    coeffs = np.array([[1.0], [np.sqrt(la)], [np.cbrt(lj)]])
    shapes, _ = exact.minimize_shapes(coeffs)
    single, single_peaks = exact.single_term_minimizers()
    np.testing.assert_array_equal(shapes[0], single[r])
    # and that minimizer is global for S_r alone: no grid point of the fine grid beats it
    assert single_peaks[r, r] <= fine_grid[1][r].min() * (1 + ROUNDING)


def random_limits(rng, n):
    return JointLimits(
        distance=10.0 ** rng.uniform(-2, 1, n),
        max_velocity=10.0 ** rng.uniform(-1, 1, n),
        max_acceleration=10.0 ** rng.uniform(-1, 1.5, n),
        max_jerk=10.0 ** rng.uniform(-1, 2.5, n),
    )


def test_never_worse_than_apso():
    rng = np.random.default_rng(7)
    limits = random_limits(rng, 60)
    ours = solve_exact(limits)
    theirs = solve_apso(limits, np.random.default_rng(1))
    assert np.all(ours.durations <= theirs.durations * (1 + ROUNDING))


def test_deterministic_and_independent_of_the_batch():
    limits = random_limits(np.random.default_rng(3), 12)
    a = solve_exact(limits)
    b = solve_exact(limits)
    np.testing.assert_array_equal(a.m_t, b.m_t)
    np.testing.assert_array_equal(a.durations, b.durations)
    for k in (0, 5, 11):
        alone = solve_exact(
            JointLimits(*(np.array([getattr(limits, f)[k]]) for f in limits.__dataclass_fields__))
        )
        assert alone.durations[0] == a.durations[k]
        assert alone.m_t[0] == a.m_t[k] and alone.m_p[0] == a.m_p[k]


def test_extreme_ratios_stay_finite_and_certified():
    d = np.array([1e-9, 1e9, 1.0, 1.0])
    limits = JointLimits(d, np.array([1e6, 1e-6, 1.0, 1e-8]), np.ones(4), np.array([1, 1, 1e12, 1]))
    sol = solve_exact(limits)
    assert np.all(np.isfinite(sol.durations)) and np.all(sol.durations > 0)
    np.testing.assert_array_equal(sol.normalized_peaks, profile.normalized_peaks(sol.m_t, sol.m_p))
    peaks = sol.normalized_peaks
    T = sol.durations
    assert np.all(d * peaks[0] / T <= limits.max_velocity * (1 + 1e-12))
    assert np.all(d * peaks[1] / T**2 <= limits.max_acceleration * (1 + 1e-12))
    assert np.all(d * peaks[2] / T**3 <= limits.max_jerk * (1 + 1e-12))


def test_paper_case_with_exact_is_the_default():
    traj = beztraj.plan_problem(paper.table1_problem())
    assert traj.solver == "exact"
    assert f"{traj.duration:.5f}" == "1.65942"
    apso = beztraj.plan_problem(paper.table1_problem(), solver="apso", seed=0)
    assert traj.duration <= apso.duration
