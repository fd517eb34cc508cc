"""The compiled switch-time program against independent computations.

:class:`beztraj.optimal.switch_program.SwitchProgram` evaluates its rows in C
(``csrc/bz_switch.c``). Its values are checked against the exact knot states
(double-double sums), the modal end state of :mod:`beztraj.optimal.residual` and a dense
sampling of the motion's derivatives (the interior extrema); its Jacobians against
central finite differences of its own values, on random level sequences of both
orders with nominal modes, bands and a fixed duration.
"""

import numpy as np
import pytest

from beztraj.modes import Mode
from beztraj.optimal.exchange import mode_rows
from beztraj.optimal.lp import ModeRows
from beztraj.optimal.residual import modal_end_state
from beztraj.optimal.segments import knot_states
from beztraj.optimal.switch_program import SwitchProgram

LIMITS = (1.24, 6.0, 80.0, 5287.0)
DISTANCE = 0.8


#: Segment lengths (scaled by ``scale_t`` = 0.9): ordinary (18-180 ms), short (0.1-3 ms,
#: so that ``|lambda h| < 0.5`` and the phi-functions take their series), and ordinary
#: with some segments of length 0.
KINDS = ("ordinary", "short", "zeros")


def _program(seed, order, with_duration, kind="ordinary"):
    rng = np.random.default_rng(seed)
    if order == 3:
        levels = rng.choice([-1.0, 0.0, 1.0], size=int(rng.integers(2, 14)))
    else:
        # Jerk triangles and trapezoids (a level-0 snap holds the jerk) of either sign,
        # so that the acceleration crosses zero inside segments of both kinds: the
        # velocity's interior extrema (two roots, or one where the snap is zero).
        signs = rng.choice([-1.0, 1.0], size=int(rng.integers(1, 4)))
        pulses = [np.array([1.0, -1.0, -1.0, 1.0]), np.array([1.0, 0.0, -1.0, -1.0, 0.0, 1.0])]
        levels = np.concatenate([sign * pulses[int(rng.integers(0, 2))] for sign in signs])
    n = levels.size
    modes = [Mode(150.8, 0.03), Mode(90.0, 0.02, 0.1)][: int(rng.integers(0, 3))]
    rows = tuple(mode_rows(modes, LIMITS[1], 5))
    if kind == "short":
        x = rng.uniform(1e-4, 3e-3, size=n)
    else:
        x = rng.uniform(0.02, 0.2, size=n)
        if kind == "zeros":
            x[rng.random(n) < 0.3] = 0.0
    scale_t = 0.9
    own = rng.uniform(0.2, 1.0, size=order - 1) * np.array(LIMITS[: order - 1])
    duration = 0.95 if with_duration else None
    limits = LIMITS[:order]
    program = SwitchProgram(
        levels, order, limits, DISTANCE, rows, LIMITS[1], scale_t, duration, own
    )
    return program, x, rows, own, duration


def _dense_derivatives(h, j0, snap, samples=4001):
    """v, a, j sampled densely on each segment, (n, samples) each (exact knot states)."""
    _, v, a, _ = knot_states(h, j0, snap)
    tau = np.linspace(0.0, 1.0, samples)[None, :] * h[:, None]
    j0, snap, a, v = j0[:, None], snap[:, None], a[:-1, None], v[:-1, None]
    jerk = j0 + snap * tau
    acc = a + j0 * tau + snap * tau**2 / 2.0
    vel = v + a * tau + j0 * tau**2 / 2.0 + snap * tau**3 / 6.0
    return vel, acc, jerk


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("order", [3, 4])
def test_values_are_the_motions_end_state_modes_and_peaks(seed, order, kind):
    program, x, rows, own, duration = _program(seed, order, seed % 2 == 0, kind)
    h, j0, snap = program.segments(x)
    p, v, a, j = knot_states(h, j0, snap)
    eq = program.equalities(x)
    ends = [p[-1] / DISTANCE - 1.0, v[-1] / own[0], a[-1] / own[1]]
    if order == 4:
        ends.append(j[-1] / own[2])
    assert np.allclose(eq[:order], ends, rtol=0.0, atol=1e-12)
    at = order
    ineq = program.inequalities(x)
    band_rows = []
    for c in rows:
        z = modal_end_state(h, j0, snap, c.poles)
        if c.bound is None:
            scale = np.abs(c.poles) ** 2 / (c.poles.imag * LIMITS[1])
            q = c.poles.size
            assert np.allclose(eq[at : at + q], (z * scale).real, rtol=0.0, atol=1e-11)
            assert np.allclose(eq[at + q : at + 2 * q], (z * scale).imag, rtol=0.0, atol=1e-11)
            at += 2 * q
        else:
            band_rows.append(1.0 - np.abs(z) / (c.bound * c.poles.imag))
    if duration is not None:
        assert eq[at] == pytest.approx(np.sum(h) / duration - 1.0, abs=1e-14)
        at += 1
    assert at == eq.size
    n = h.size
    band = np.concatenate(band_rows) if band_rows else np.zeros(0)
    assert np.allclose(ineq[ineq.size - band.size :], band, rtol=0.0, atol=1e-9)
    # The limit rows: knots then interior extrema. On each segment the smallest row
    # of a derivative is 1 - (sup |x^(d)| / X)^2 of the sampled motion there
    # (sampling only lowers the sup). Compared as squares: a row holds (x / X)^2 to an
    # absolute rounding of a few eps, which for a small peak is a large relative one.
    sampled = _dense_derivatives(h, j0, snap)
    knots = (order - 1) * (n + 1)
    interior = ineq[knots : ineq.size - band.size].reshape(-1, n)
    blocks = {1: [interior[0]]} if order == 3 else {2: [interior[0]], 1: list(interior[1:])}
    for d in range(1, order):
        at_knots = ineq[(d - 1) * (n + 1) : d * (n + 1)]
        rows_d = np.stack([at_knots[:-1], at_knots[1:], *blocks.get(d, [])])
        sup_sq = 1.0 - np.min(rows_d, axis=0)
        peak_sq = (np.max(np.abs(sampled[d - 1]), axis=1) / LIMITS[d - 1]) ** 2
        eps = np.finfo(np.float64).eps
        assert np.all(peak_sq <= sup_sq * (1.0 + 1e-12) + 4.0 * eps)
        assert np.all(peak_sq >= sup_sq * (1.0 - 2e-6) - 4.0 * eps)


@pytest.mark.parametrize("kind", ["ordinary", "short"])
@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("order", [3, 4])
def test_jacobians_are_the_derivatives_of_the_values(seed, order, kind):
    program, x, _, _, _ = _program(100 + seed, order, seed % 2 == 1, kind)
    # Central differences: the step small against the segments, the slack above the
    # rounding of the values (about eps / step) and 1e-9 of the largest derivative.
    step = min(1e-6, 1e-3 * float(np.min(x)))
    noise = 10.0 * np.finfo(np.float64).eps / step
    eq_jac, in_jac = program.equality_jacobian(x), program.inequality_jacobian(x)
    eq_atol = max(noise, 1e-9 * float(np.max(np.abs(eq_jac))))
    in_atol = max(noise, 1e-9 * float(np.max(np.abs(in_jac))))
    for i in range(x.size):
        up, down = x.copy(), x.copy()
        up[i] += step
        down[i] -= step
        d_eq = (program.equalities(up) - program.equalities(down)) / (2.0 * step)
        d_in = (program.inequalities(up) - program.inequalities(down)) / (2.0 * step)
        assert np.allclose(eq_jac[:, i], d_eq, rtol=1e-5, atol=eq_atol)
        # A clipped interior extremum has a kink where its root leaves the segment.
        close = np.isclose(in_jac[:, i], d_in, rtol=1e-5, atol=in_atol)
        assert np.mean(close) >= 0.99, np.nonzero(~close)


def test_rows_count_and_order_follow_the_constraints():
    levels = np.array([1.0, 0.0, -1.0])
    rows = tuple(mode_rows([Mode(150.8, 0.03), Mode(90.0, 0.02, 0.1)], LIMITS[1], 5))
    program = SwitchProgram(levels, 3, LIMITS[:3], DISTANCE, rows, LIMITS[1], 1.0, 1.0)
    x = np.array([0.3, 0.2, 0.3])
    n_band = rows[1].poles.size
    assert program.equalities(x).size == 3 + 2 + 1
    assert program.inequalities(x).size == 2 * 4 + 3 + n_band
    assert program.equality_jacobian(x).shape == (6, 3)
    assert program.inequality_jacobian(x).shape == (2 * 4 + 3 + n_band, 3)


def test_arrays_of_the_wrong_shape_are_refused():
    """The compiled kernel checks every array against the program (no memory overrun)."""
    levels = np.array([1.0, 0.0, -1.0])
    program = SwitchProgram(levels, 3, LIMITS[:3], DISTANCE, (), LIMITS[1], 1.0, None)
    with pytest.raises(ValueError, match="x: shape"):
        program.equalities(np.ones(2))
    with pytest.raises(ValueError, match="x: shape"):
        program.jacobians(np.ones((4, 5)))
    with pytest.raises(ValueError, match="levels"):
        SwitchProgram(np.zeros(0), 3, LIMITS[:3], DISTANCE, (), LIMITS[1], 1.0, None)
    with pytest.raises(ValueError, match="duration"):
        SwitchProgram(levels, 3, LIMITS[:3], DISTANCE, (), LIMITS[1], 1.0, 0.0)
    band = mode_rows([Mode(90.0, 0.02, 0.1)], LIMITS[1], 5)[0]
    with pytest.raises(ValueError, match="bound"):
        SwitchProgram(
            levels, 3, LIMITS[:3], DISTANCE, (ModeRows(band.poles, 0.0),), LIMITS[1], 1.0, None
        )


def test_a_nan_duration_stays_nan():
    """A NaN segment length gives NaN rows, not the rows of a segment of length 0."""
    program = SwitchProgram(
        np.array([1.0, -1.0]), 3, LIMITS[:3], DISTANCE, (), LIMITS[1], 1.0, None
    )
    assert np.isnan(program.equalities(np.array([np.nan, 0.1]))).any()
