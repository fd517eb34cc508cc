"""Switch-time recovery and the duration search of the nominal-mode planner.

Known cases: a perturbed 7-segment structure without modes must come back to the
closed-form 7-segment (an independent solution); with a nominal mode, the recovered
profile must meet the end state and the mode to 1e-12, stay within 0.5 % of the
fine-grid LP's own optimum and never be slower than the ZV-shaped 7-segment (issue
12's targets) on random stages; the duration search must return a feasible grid
duration whose bracket is closed; on Table 4 the KKT Newton's point must be feasible,
shorter than where the sequential LP stops alone, and confirmed optimal by an
independent solver (SLSQP).
"""

import math

import numpy as np
import pytest
from scipy.optimize import minimize

from beztraj.modes import Mode
from beztraj.optimal.exchange import mode_rows
from beztraj.optimal.grid_search import minimal_grid_duration
from beztraj.optimal.lp import NOMINAL_EXCESS_TOL, grid_lp
from beztraj.optimal.recovery import (
    _SLP_EARLY_STOP,
    Structure,
    _kkt_point,
    _sequential_lp,
    levels_from_grid,
    solve_switch_times,
)
from beztraj.optimal.residual import residual_amplitude
from beztraj.optimal.segments import certified_peaks, knot_states
from beztraj.optimal.seven_segment import seven_segment
from beztraj.optimal.shaped import convolve_impulses, zv_impulses
from beztraj.optimal.switch_program import SwitchProgram
from beztraj.optimal.vibration import (
    _BISECTION_RTOL,
    _STRUCTURE_SLACK,
    LP_INTERVALS,
    _own_solution,
    solve_joint_detailed,
)

D, V, A, J = 0.8, 1.24, 6.0, 80.0


def _stage(seed):
    rng = np.random.default_rng(seed)
    d = 10.0 ** rng.uniform(-2.0, 0.0)
    v = 10.0 ** rng.uniform(-0.5, 0.5)
    a = 10.0 ** rng.uniform(0.3, 1.3)
    j = 10.0 ** rng.uniform(1.3, 2.3)
    w = 2.0 * math.pi * rng.uniform(5.0, 50.0)
    xi = rng.uniform(0.0, 0.1)
    return d, v, a, j, w, xi


def test_perturbed_seven_segment_structure_recovers_the_closed_form():
    h, j0, _ = seven_segment(D, V, A, J)
    levels = np.round(j0 / J)
    rng = np.random.default_rng(3)
    start = h * (1.0 + 0.01 * rng.uniform(-1.0, 1.0, h.size))
    out_h, out_j, out_s = solve_switch_times(Structure(levels, start, 3), D, (V, A, J), [], A)
    keep = h > 0.0
    assert out_h.size == np.count_nonzero(keep)
    np.testing.assert_allclose(out_h, h[keep], rtol=0.0, atol=1e-12 * h.sum())
    np.testing.assert_array_equal(out_j, j0[keep])
    assert not np.any(out_s)


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_nominal_plan_is_exact_and_near_the_grid_optimum(seed):
    d, v, a, j, w, xi = _stage(seed)
    _own_solution.cache_clear()
    sol = solve_joint_detailed(d, v, a, j, modes=[Mode(w, xi)])
    seg = sol.segments
    assert sol.method in ("exact", "grid")
    p, vel, acc, _ = knot_states(seg.h, seg.jerk0, seg.snap)
    assert abs(p[-1] - d) <= 1e-12 * d
    assert abs(vel[-1]) <= 1e-12 * v and abs(acc[-1]) <= 1e-12 * a
    pk = certified_peaks(seg.h, seg.jerk0, seg.snap)
    assert pk.velocity <= v * (1 + 1e-12) and pk.acceleration <= a * (1 + 1e-12)
    assert pk.jerk <= j * (1 + 1e-12)
    # Zero residual at the mode, relative to its static deflection a / w^2.
    assert residual_amplitude(seg.h, seg.jerk0, seg.snap, [w], xi)[0] <= 4e-12 * a / w**2
    seven = seven_segment(d, v, a, j)
    zv = convolve_impulses(*seven, *zv_impulses(w, xi))
    assert seg.duration <= zv[0].sum() * (1 + 1e-12)
    grid = minimal_grid_duration(
        d,
        (v, a, j),
        mode_rows([Mode(w, xi)], a, 1),
        seven[0].sum(),
        zv[0].sum(),
        LP_INTERVALS,
        _BISECTION_RTOL,
    )
    assert seg.duration <= grid.duration * 1.005


def test_nominal_duration_search_closes_its_bracket():
    rows = mode_rows([Mode(150.8, 0.03)], A, 1)
    lower = seven_segment(D, V, A, J)[0].sum()
    rtol = 2e-5
    found = minimal_grid_duration(D, (V, A, J), rows, lower, 0.95, LP_INTERVALS, rtol)
    assert found.excess <= NOMINAL_EXCESS_TOL
    below = grid_lp(D, (V, A, J), rows, found.duration * (1 - rtol), LP_INTERVALS, "excess")
    assert below is None or below.excess > NOMINAL_EXCESS_TOL


def _table4_program():
    """The switch-time program of Table 4's nominal plan, as the planner poses it."""
    mode = Mode(150.8, 0.03)
    rows = mode_rows([mode], A, 1)
    seven = seven_segment(D, V, A, J)
    zv = convolve_impulses(*seven, *zv_impulses(mode.natural_frequency, mode.damping_ratio))
    grid = minimal_grid_duration(
        D, (V, A, J), rows, seven[0].sum(), zv[0].sum(), LP_INTERVALS, _BISECTION_RTOL
    )
    near = grid_lp(
        D, (V, A, J), rows, grid.duration * (1 + _STRUCTURE_SLACK), LP_INTERVALS, "effort"
    )
    structure = levels_from_grid(near, J)
    scale = float(structure.h.sum())
    problem = SwitchProgram(structure.levels, 3, (V, A, J), D, tuple(rows), A, scale, None)
    return problem, structure.h / scale


def test_kkt_newton_reaches_a_local_optimum_the_sequential_lp_only_approaches():
    problem, x0 = _table4_program()
    early, _, _ = _sequential_lp(problem, x0, minimize_time=True, stop=_SLP_EARLY_STOP)
    full, _, _ = _sequential_lp(problem, x0, minimize_time=True)
    x = _kkt_point(problem, early)
    assert x is not None
    # Feasible to rounding (the scaled constraints are O(1)).
    assert np.max(np.abs(problem.equalities(x))) <= 1e-12
    assert np.min(problem.inequalities(x)) >= -1e-12
    # No longer than where the sequential LP stops on its own (about 2e-6 shorter).
    assert x.sum() <= full.sum() * (1 - 1e-7)
    # An independent solver started there finds nothing shorter nearby (SLSQP, on
    # the same exact constraints).
    n = x.size
    res = minimize(
        lambda y: float(np.sum(y)),
        x,
        jac=lambda y: np.ones(n),
        method="SLSQP",
        bounds=[(0.0, None)] * n,
        constraints=[
            {"type": "eq", "fun": problem.equalities, "jac": problem.equality_jacobian},
            {"type": "ineq", "fun": problem.inequalities, "jac": problem.inequality_jacobian},
        ],
        options={"maxiter": 50, "ftol": 1e-14},
    )
    # SLSQP confirms the optimum (from the sequential LP's own stop it runs out of
    # its 50 iterations, 2e-6 of duration still to go).
    assert res.status == 0
    assert res.x.sum() >= x.sum() * (1 - 1e-9)


def test_table4_nominal_plan_is_the_kkt_optimum():
    _own_solution.cache_clear()
    sol = solve_joint_detailed(D, V, A, J, modes=[Mode(150.8, 0.03)])
    assert sol.method == "exact"
    # The sequential LP alone stopped at 0.9269054929 s; the local optimum of the same
    # structure is 0.9269034707 s.
    assert sol.segments.duration <= 0.92690348


@pytest.mark.parametrize("order", [3, 4])
def test_batched_jacobians_equal_single_evaluations(order):
    """SwitchProgram.jacobians (the curvature's batch) is, bit for bit, the stack of
    single evaluations; a nominal mode, a band and a fixed duration included."""
    h, j0, _ = seven_segment(0.8, 1.24, 6.0, 80.0)
    keep = h > 0.0
    h, j0 = h[keep], j0[keep]
    limits = (1.24, 6.0, 80.0) if order == 3 else (1.24, 6.0, 80.0, 5287.0)
    levels = j0 / 80.0 if order == 3 else np.repeat(np.sign(j0), 2) * np.tile([1.0, -1.0], h.size)
    if order == 4:
        h = np.repeat(h / 2.0, 2)
    rows = mode_rows([Mode(150.8, 0.03), Mode(90.0, 0.02, 0.1)], 6.0, 5)
    program = SwitchProgram(levels, order, limits, 0.8, tuple(rows), 6.0, float(np.sum(h)), 1.0)
    rng = np.random.default_rng(3)
    x0 = h / np.sum(h)
    xs = x0 * (1.0 + 0.05 * rng.normal(size=(6, x0.size)))
    xs[2, 1] = 0.0  # a dead segment
    batch = program.jacobians(xs)
    for x, jac in zip(xs, batch, strict=True):
        single = np.concatenate([program.equality_jacobian(x), program.inequality_jacobian(x)])
        assert np.array_equal(jac, single)
