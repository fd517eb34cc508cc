"""Switch-time recovery and the duration search of the nominal-mode planner.

Known cases: a perturbed 7-segment structure without modes must come back to the
closed-form 7-segment (an independent solution); with a nominal mode, the recovered
profile must meet the end state and the mode to 1e-12, stay within 0.5 % of the
fine-grid LP's own optimum and never be slower than the ZV-shaped 7-segment (issue
12's targets) on random stages; the duration search must return a feasible grid
duration whose bracket is closed.
"""

import math

import numpy as np
import pytest

from beztraj.modes import Mode
from beztraj.optimal.lp import NOMINAL_EXCESS_TOL, grid_lp, minimal_grid_duration
from beztraj.optimal.recovery import Structure, solve_switch_times
from beztraj.optimal.residual import residual_amplitude
from beztraj.optimal.segments import certified_peaks, knot_states
from beztraj.optimal.seven_segment import seven_segment
from beztraj.optimal.shaped import convolve_impulses, zv_impulses
from beztraj.optimal.vibration import (
    _BISECTION_RTOL,
    LP_INTERVALS,
    _mode_rows,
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
        _mode_rows([Mode(w, xi)], a, 1),
        seven[0].sum(),
        zv[0].sum(),
        LP_INTERVALS,
        _BISECTION_RTOL,
    )
    assert seg.duration <= grid.duration * 1.005


def test_nominal_duration_search_closes_its_bracket():
    rows = _mode_rows([Mode(150.8, 0.03)], A, 1)
    lower = seven_segment(D, V, A, J)[0].sum()
    rtol = 2e-5
    found = minimal_grid_duration(D, (V, A, J), rows, lower, 0.95, LP_INTERVALS, rtol)
    assert found.excess <= NOMINAL_EXCESS_TOL
    below = grid_lp(D, (V, A, J), rows, found.duration * (1 - rtol), LP_INTERVALS, "excess")
    assert below is None or below.excess > NOMINAL_EXCESS_TOL
