"""The exact solver: global optimum against brute force, never worse than APSO, certified."""

import numpy as np
import pytest
from scipy.optimize import minimize

import beztraj
from beztraj import bezier_profile, kernel, paper
from beztraj.solvers import exact, solve_apso, solve_exact
from beztraj.timing import JointMoves

LO = np.array([bezier_profile.M_T_BOUNDS[0], bezier_profile.M_P_BOUNDS[0]])
HI = np.array([bezier_profile.M_T_BOUNDS[1], bezier_profile.M_P_BOUNDS[1]])
#: The issue's accuracy: the global minimum to 1e-6 relative.
GLOBAL_RTOL = 1e-6
#: Exact may beat a reference, never lose to it by more than rounding of eq 14.
ROUNDING = 1e-9


@pytest.fixture(scope="module")
def fine_grid():
    """Brute force: certified peaks on a grid 5x finer than the solver's (0.005)."""
    mt = np.linspace(*bezier_profile.M_T_BOUNDS, 151)
    mp = np.linspace(*bezier_profile.M_P_BOUNDS, 301)
    grid = np.stack(np.meshgrid(mt, mp, indexing="ij"), axis=-1).reshape(-1, 2)
    return grid, bezier_profile.normalized_peaks(grid[:, 0], grid[:, 1])


def brute_force(coeffs, fine_grid):
    """Fine grid, then Nelder-Mead (a different local method) from its 3 best points."""
    grid, peaks = fine_grid
    cost = exact.shape_costs(peaks, coeffs[:, None]).max(axis=0)

    def f(x):
        x = np.clip(x, LO, HI)
        return exact.shape_costs(bezier_profile.normalized_peaks(*x), coeffs).max()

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
    np.testing.assert_array_equal(peaks[:, 0], bezier_profile.normalized_peaks(*shapes[0]))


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
    return JointMoves(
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
            JointMoves(*(np.array([getattr(limits, f)[k]]) for f in limits.__dataclass_fields__))
        )
        assert alone.durations[0] == a.durations[k]
        assert alone.m_t[0] == a.m_t[k] and alone.m_p[0] == a.m_p[k]


def test_extreme_ratios_stay_finite_and_certified():
    d = np.array([1e-9, 1e9, 1.0, 1.0])
    limits = JointMoves(d, np.array([1e6, 1e-6, 1.0, 1e-8]), np.ones(4), np.array([1, 1, 1e12, 1]))
    sol = solve_exact(limits)
    assert np.all(np.isfinite(sol.durations)) and np.all(sol.durations > 0)
    # The certified peaks of the runtime kernel, and the numpy reference's to 1e-12.
    np.testing.assert_array_equal(sol.normalized_peaks, kernel.normalized_peaks(sol.m_t, sol.m_p))
    np.testing.assert_allclose(
        sol.normalized_peaks, bezier_profile.normalized_peaks(sol.m_t, sol.m_p), rtol=1e-12
    )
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


@pytest.mark.parametrize("shape", [(0.3, 0.5), (0.1, 0.9), (0.55, 0.25), (0.27, 0.18)])
def test_piece_hessians_match_differences_of_the_certified_peaks(shape):
    """Second order of a piece: the stencil (with the moving maximum) vs the peak itself."""
    x = np.array([shape])
    lm = bezier_profile.peaks_and_maxima(x[:, 0], x[:, 1])
    refined = np.arange(lm.order.size) >= 3  # the first 3 entries are grid values
    h = 1e-3
    offsets = [(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    around = np.array([[shape[0] + i * h, shape[1] + j * h] for i, j in offsets])
    peak = bezier_profile.normalized_peaks(around[:, 0], around[:, 1]).reshape(3, 3, 3)
    for r in (1, 2, 3):
        mine = refined & (lm.order == r)
        if not mine.any():
            continue
        top = np.flatnonzero(mine)[np.argmax(lm.value[mine])]
        if lm.value[top] < lm.peaks[r - 1, 0] * (1 - 1e-12):
            continue  # S_r is a grid value here, not a refined maximum
        sign = np.sign(bezier_profile.shape_derivatives(*shape, lm.t_r[top], max_order=3)[r])
        ours = exact.pieces.piece_hessians(
            x[:, 0], x[:, 1], lm.t_r[top : top + 1], lm.order[top : top + 1] * 0 + r, sign[None]
        )[0]
        f = peak[r - 1]
        ref = (
            np.array(
                [
                    [f[2, 1] - 2 * f[1, 1] + f[0, 1], (f[2, 2] - f[2, 0] - f[0, 2] + f[0, 0]) / 4],
                    [0.0, f[1, 2] - 2 * f[1, 1] + f[1, 0]],
                ]
            )
            / h**2
        )
        ref[1, 0] = ref[0, 1]
        np.testing.assert_allclose(ours, ref, atol=2e-4 * np.abs(ref).max())


def quadratic_pieces(d, pieces):
    """Values, gradients, Hessians of quadratic pieces (v, g, H) at the point d."""
    value = np.array([[v + g @ d + 0.5 * d @ H @ d for v, g, H in pieces]])
    grad = np.array([[g + H @ d for _, g, H in pieces]])
    hess = np.array([[H for *_, H in pieces]])
    return value, grad, hess


@pytest.mark.parametrize("n_pieces", [1, 2])
def test_newton_steps_converge_quadratically_to_the_minimax(n_pieces):
    from scipy.optimize import minimize as scipy_minimize

    pieces = [
        (1.0, np.array([0.03, -0.02]), np.array([[2.0, 0.3], [0.3, 1.0]])),
        (1.001, np.array([-0.15, 0.04]), np.array([[0.5, 0.1], [0.1, 0.2]])),
    ][:n_pieces]  # minimax within _RADIUS_START of the start: steps are not refused
    d = np.zeros(2)
    for _ in range(8):
        value, grad, hess = quadratic_pieces(d, pieces)
        step, ok = exact.steps.newton_steps(value, grad, hess, np.ones((1, n_pieces), dtype=bool))
        assert ok[0]
        d = d + step[0]
    assert np.abs(step).max() < 1e-12  # converged

    def worst(z):
        return max(piece_value(z, p) for p in pieces)

    def piece_value(z, p):
        return p[0] + p[1] @ z + 0.5 * z @ p[2] @ z

    ref = scipy_minimize(
        lambda z: z[2],
        np.zeros(3),
        constraints=[
            {"type": "ineq", "fun": lambda z, p=p: z[2] - piece_value(z[:2], p)} for p in pieces
        ],
        method="SLSQP",
        options={"ftol": 1e-15, "maxiter": 500},
    )
    assert worst(d) <= ref.fun + 1e-10
    np.testing.assert_allclose(d, ref.x[:2], atol=1e-6)


def test_newton_steps_refuse_saddles_and_vertices():
    saddle = (1.0, np.array([0.3, -0.2]), np.array([[1.0, 0.0], [0.0, -1.0]]))
    value, grad, hess = quadratic_pieces(np.zeros(2), [saddle])
    assert not exact.steps.newton_steps(value, grad, hess, np.ones((1, 1), dtype=bool))[1][0]
    three = [saddle] * 3
    value, grad, hess = quadratic_pieces(np.zeros(2), three)
    value += np.array([[0.0, 1e-3, 2e-3]])  # three distinct binding pieces: the LP's vertex
    assert not exact.steps.newton_steps(value, grad, hess, np.ones((1, 3), dtype=bool))[1][0]


def test_a_valley_converges_in_a_few_shape_evaluations(piece_rows):
    """Newton along the valley: the acceleration+jerk case took 19 evaluations with LP steps."""
    one = np.ones(1)
    sol = solve_exact(JointMoves(one, one, 2 * one, 5 * one))
    assert len(piece_rows) <= 6
    assert round(float(sol.durations[0]), 8) == 2.06947778


def test_the_newton_stop_needs_the_binding_pieces_at_the_top():
    """From the velocity minimizer (a tiny velocity gradient) in a mixed regime the
    search must go on to the optimum, not stop on the velocity piece's tiny step."""
    coeffs = np.array([[1.0], [0.45685], [0.18504]])
    start = exact.single_term_minimizers()[0][:1]
    _, peaks = exact.search.slp(start.copy(), coeffs)
    _, best = exact.minimize_shapes(coeffs, table=False)
    ours = exact.shape_costs(peaks, coeffs).max()
    assert ours <= exact.shape_costs(best, coeffs).max() * (1 + ROUNDING)


#: A limit is reached when the joint's own peak (at its own duration) is this close to it.
REACHED = 1e-6


@pytest.mark.parametrize("solver", ["exact", "apso"])
def test_regime_names_the_limits_a_joint_reaches(solver):
    """Each joint alone: its regime names exactly the limits its certified peaks reach."""
    from beztraj.solvers.solution import Regime

    rng = np.random.default_rng(1107)
    n = 40
    d = rng.uniform(0.01, 3.0, n) * rng.choice([-1.0, 1.0], n)
    v, a, j = (10.0 ** rng.uniform(-1.0, 1.0, n) for _ in range(3))
    d[:2] = 0.0  # stationary joints reach nothing
    seen = set()
    for k in range(n):
        traj = beztraj.plan([0.0], [d[k]], [v[k]], [a[k]], [j[k]], solver=solver)
        regime = Regime(int(traj.solution.regimes[0]))
        ratios = np.array(
            [
                traj.peak_velocity[0] / v[k],
                traj.peak_acceleration[0] / a[k],
                traj.peak_jerk[0] / j[k],
            ]
        )
        reached = np.flatnonzero(ratios >= 1.0 - REACHED)
        if d[k] == 0.0:
            assert regime is Regime.NONE
        elif reached.size == 1:
            assert regime == Regime(int(reached[0])), (k, ratios)
        else:
            assert regime is Regime.MIXED, (k, ratios)
        seen.add(regime)
    assert {Regime.NONE, Regime.MIXED} <= seen and len(seen) >= 4
