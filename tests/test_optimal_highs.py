"""The direct HiGHS solve (beztraj.optimal.highs) against scipy's linprog, warm and cold."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.optimize import linprog

from beztraj.modes import Mode
from beztraj.optimal.exchange import BAND_POINTS, mode_rows
from beztraj.optimal.highs import DIRECT, WarmStart, solve_lp
from beztraj.optimal.lp import grid_lp
from beztraj.optimal.vibration import LP_INTERVALS

#: HiGHS's own optimality tolerance is about 1e-7 relative on these problems; two
#: exact solvers of the same LP agree far closer on the objective (measured 1e-15).
_OBJ_RTOL = 1e-9
#: Two solves of one grid LP from different bases end at vertices that meet the rows
#: to HiGHS's primal feasibility tolerance (1e-7 absolute; rows and variables are
#: normalized to 1), so their objectives (``rho`` near 1, an effort near 1) agree to
#: that, not to rounding (measured: 1.2e-9 after the exchange, 1e-10 elsewhere).
_GRID_ATOL = 1e-7


def _random_lp(rng: np.random.Generator, n: int = 12, m_ub: int = 8, m_eq: int = 3):  # type: ignore[no-untyped-def]
    a_ub = rng.normal(size=(m_ub, n))
    a_eq = rng.normal(size=(m_eq, n))
    x0 = rng.uniform(-0.5, 0.5, size=n)  # a feasible point inside the bounds
    b_ub = a_ub @ x0 + rng.uniform(0.1, 1.0, size=m_ub)
    b_eq = a_eq @ x0
    cost = rng.normal(size=n)
    return cost, a_ub, b_ub, a_eq, b_eq, np.full(n, -1.0), np.full(n, 1.0)


@pytest.mark.parametrize("seed", range(20))
def test_solve_lp_matches_linprog(seed: int) -> None:
    cost, a_ub, b_ub, a_eq, b_eq, lo, hi = _random_lp(np.random.default_rng(seed))
    ref = linprog(
        cost,
        A_ub=a_ub,
        b_ub=b_ub,
        A_eq=a_eq,
        b_eq=b_eq,
        bounds=np.stack([lo, hi], axis=1),
        method="highs",
    )
    assert ref.status == 0
    stacked = sp.csc_array(np.vstack([a_ub, a_eq]))  # solve_lp's stacked form
    for a_in, e_in in ((a_ub, a_eq), (sp.csr_array(a_ub), sp.csr_array(a_eq)), (stacked, None)):
        got = solve_lp(cost, a_in, b_ub, e_in, b_eq, lo, hi)
        assert got is not None
        assert got.fun == pytest.approx(ref.fun, rel=_OBJ_RTOL, abs=1e-12)
        # The point is feasible (HiGHS's primal tolerance 1e-7).
        assert np.all(a_ub @ got.x <= b_ub + 1e-7)
        np.testing.assert_allclose(a_eq @ got.x, b_eq, atol=1e-7)
        assert np.all((got.x >= lo - 1e-9) & (got.x <= hi + 1e-9))


def test_solve_lp_infeasible_and_no_rows() -> None:
    # x0 + x1 = 3 with both in [-1, 1]: infeasible.
    lo, hi = np.full(2, -1.0), np.full(2, 1.0)
    assert solve_lp(np.ones(2), None, None, np.ones((1, 2)), np.array([3.0]), lo, hi) is None
    # Bounds only: the minimum of x0 - x1 is -2.
    got = solve_lp(np.array([1.0, -1.0]), None, None, None, None, lo, hi)
    assert got is not None
    assert got.fun == pytest.approx(-2.0)


def test_warm_start_same_optimum_and_layout_key() -> None:
    """A sequence of grid LPs warm-started from each other ends where cold solves do."""
    distance, limits = 0.8, (1.24, 6.0, 80.0)
    rows = mode_rows([Mode(150.8, 0.03, 0.1)], limits[1], BAND_POINTS)
    warm = WarmStart()
    for duration in (0.9395, 0.9401, 0.93993):
        cold = grid_lp(distance, limits, rows, duration, LP_INTERVALS, "excess")
        hot = grid_lp(distance, limits, rows, duration, LP_INTERVALS, "excess", warm)
        assert cold is not None and hot is not None
        assert hot.excess == pytest.approx(cold.excess, rel=0.0, abs=_GRID_ATOL)
        assert warm.basis is not None or not DIRECT
    # A basis saved for another layout is not used (a nominal mode: other rows).
    nominal = mode_rows([Mode(150.8, 0.03)], limits[1], BAND_POINTS)
    cold = grid_lp(distance, limits, nominal, 0.9270, LP_INTERVALS, "excess")
    hot = grid_lp(distance, limits, nominal, 0.9270, LP_INTERVALS, "excess", warm)
    assert cold is not None and hot is not None
    assert hot.excess == pytest.approx(cold.excess, rel=0.0, abs=_GRID_ATOL)


def test_warm_start_across_layouts() -> None:
    """The exchange's appended frequencies and the structure LP start from a basis of
    another layout (carried over by the grid LP) and end at the cold optimum."""
    distance, limits = 0.8, (1.24, 6.0, 80.0)
    band = Mode(150.8, 0.03, 0.1)
    rows = mode_rows([band], limits[1], BAND_POINTS)
    more = [*rows, mode_rows([Mode(150.8 * 1.0995, 0.03, 0.0)], limits[1], 1)[0]]
    more[-1] = type(more[-1])(more[-1].poles, rows[0].bound)  # a band frequency added
    warm = WarmStart()
    assert grid_lp(distance, limits, rows, 0.9400, LP_INTERVALS, "excess", warm) is not None
    cold = grid_lp(distance, limits, more, 0.9401, LP_INTERVALS, "excess")
    hot = grid_lp(distance, limits, more, 0.9401, LP_INTERVALS, "excess", warm)
    assert cold is not None and hot is not None
    assert hot.excess == pytest.approx(cold.excess, rel=0.0, abs=_GRID_ATOL)
    assert warm.key is not None and warm.key[4] == ((True, BAND_POINTS), (True, 1))
    # The least-effort structure LP from the nominal phase-1 basis.
    nominal = mode_rows([Mode(150.8, 0.03)], limits[1], BAND_POINTS)
    warm = WarmStart()
    assert grid_lp(distance, limits, nominal, 0.9275, LP_INTERVALS, "excess", warm) is not None
    cold = grid_lp(distance, limits, nominal, 0.9276, LP_INTERVALS, "effort")
    hot = grid_lp(distance, limits, nominal, 0.9276, LP_INTERVALS, "effort", warm)
    assert cold is not None and hot is not None
    effort = [float(np.sum(np.abs(g.control))) for g in (cold, hot)]
    assert effort[1] == pytest.approx(effort[0], rel=0.0, abs=_GRID_ATOL * LP_INTERVALS)
    assert warm.key is not None and warm.key[0] == "effort"


def test_fallback_without_the_direct_binding(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without scipy's private HiGHS module the same optima come from linprog."""
    import beztraj.optimal.highs as highs

    cost, a_ub, b_ub, a_eq, b_eq, lo, hi = _random_lp(np.random.default_rng(7))
    direct = solve_lp(cost, a_ub, b_ub, a_eq, b_eq, lo, hi)
    distance, limits = 0.8, (1.24, 6.0, 80.0)
    rows = mode_rows([Mode(150.8, 0.03, 0.1)], limits[1], BAND_POINTS)
    grid = grid_lp(distance, limits, rows, 0.9401, LP_INTERVALS, "excess", WarmStart())
    monkeypatch.setattr(highs, "_highs", None)
    fallback = solve_lp(cost, a_ub, b_ub, a_eq, b_eq, lo, hi, WarmStart())
    assert direct is not None and fallback is not None
    assert fallback.fun == pytest.approx(direct.fun, rel=_OBJ_RTOL, abs=1e-12)
    warm = WarmStart()
    slow = grid_lp(distance, limits, rows, 0.9401, LP_INTERVALS, "excess", warm)
    assert grid is not None and slow is not None and warm.basis is None
    assert slow.excess == pytest.approx(grid.excess, rel=0.0, abs=_GRID_ATOL)
