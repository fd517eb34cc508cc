"""The optimal family's segment kernels and 7-segment closed form, against independent oracles.

Oracles: piecewise polynomials integrated with numpy's ``Polynomial.integ`` (not the
kernels' cumulative sums), dense sampling refined by a bounded scalar search on each
segment, and Ruckig's time-optimal duration.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import Polynomial
from scipy.optimize import minimize_scalar

from beztraj.optimal import segments as sg
from beztraj.optimal.seven_segment import (
    joint_timing_of_duration,
    seven_segment,
    time_optimal_timing,
    timing_of_duration,
)

#: The kernels integrate exactly in float64: states agree with the oracle to a few ulp
#: of the largest term (tens of segments of cumulative sums).
_STATE_RTOL = 1e-12
#: A refined sample lies below the certified peak (it is a supremum), up to rounding.
_PEAK_RTOL = 1e-12
#: Certified peak vs the limit it was built for: equal up to the rounding of the closed form.
_LIMIT_RTOL = 1e-12
#: The issue's requirement against Ruckig.
_RUCKIG_RTOL = 1e-9


def _random_profile(
    rng: np.random.Generator, n: int, snap: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    h = rng.uniform(0.0, 1.0, n)
    h[rng.random(n) < 0.15] = 0.0
    jerk0 = rng.normal(0.0, 3.0, n)
    rate = rng.normal(0.0, 5.0, n) if snap else np.zeros(n)
    return h, jerk0, rate


def _oracle_pieces(h: np.ndarray, jerk0: np.ndarray, snap: np.ndarray) -> list[list[Polynomial]]:
    """Per segment, the polynomials [p, v, a, j] in local time, integrated with numpy."""
    pieces = []
    state = [0.0, 0.0, 0.0]  # p, v, a at the segment start
    for length, j0, s in zip(h, jerk0, snap, strict=True):
        jerk = Polynomial([j0, s])
        acc = jerk.integ(k=[state[2]])
        vel = acc.integ(k=[state[1]])
        pos = vel.integ(k=[state[0]])
        pieces.append([pos, vel, acc, jerk])
        state = [pos(length), vel(length), acc(length)]
    return pieces


@pytest.mark.parametrize("snap", [False, True])
def test_knot_states_and_evaluate_match_numpy_integration(snap: bool) -> None:
    rng = np.random.default_rng(12)
    for _ in range(30):
        h, jerk0, rate = _random_profile(rng, int(rng.integers(1, 20)), snap)
        pieces = _oracle_pieces(h, jerk0, rate)
        p, v, a, j = sg.knot_states(h, jerk0, rate)
        knots = sg.knot_times(h)
        scale = 1.0 + np.max(np.abs(np.stack([p, v, a])))
        for k, piece in enumerate(pieces):
            for row, poly in zip((p, v, a), piece[:3], strict=True):
                assert row[k] == pytest.approx(poly(0.0), abs=_STATE_RTOL * scale)
                assert row[k + 1] == pytest.approx(poly(h[k]), abs=_STATE_RTOL * scale)
            assert j[k] == jerk0[k]
        assert j[-1] == pytest.approx(jerk0[-1] + rate[-1] * h[-1])
        # Evaluation inside segments of positive length.
        live = np.nonzero(h > 0.0)[0]
        k = rng.choice(live, 50)
        tau = rng.uniform(0.0, 1.0, 50) * h[k]
        t = knots[k] + tau
        out = sg.evaluate(h, jerk0, rate, t)
        for i in range(50):
            want = [poly(tau[i]) for poly in pieces[k[i]]]
            got = out[:4, i]
            assert np.allclose(got, want, rtol=0.0, atol=1e-9 * scale)
            assert out[4, i] == rate[k[i]]
        # At rest outside the motion.
        outside = sg.evaluate(h, jerk0, rate, [-1.0, knots[-1], knots[-1] + 1.0])
        assert outside[0].tolist() == [0.0, p[-1], p[-1]]
        assert not np.any(outside[1:])


def _refined_max(func: object, lo: float, hi: float) -> float:
    """Dense samples of ``|func|`` on [lo, hi], the best refined by a bounded search."""
    f = np.vectorize(func)  # type: ignore[call-overload]
    t = np.linspace(lo, hi, 201)
    values = np.abs(f(t))
    i = int(np.argmax(values))
    a, b = t[max(i - 1, 0)], t[min(i + 1, t.size - 1)]
    if b > a:
        res = minimize_scalar(
            lambda x: -abs(float(f(x))), bounds=(a, b), method="bounded", options={"xatol": 1e-13}
        )
        return max(float(values[i]), -float(res.fun))
    return float(values[i])


@pytest.mark.parametrize("snap", [False, True])
def test_certified_peaks_are_the_suprema(snap: bool) -> None:
    rng = np.random.default_rng(7 + snap)
    for _ in range(25):
        h, jerk0, rate = _random_profile(rng, int(rng.integers(1, 12)), snap)
        pieces = _oracle_pieces(h, jerk0, rate)
        peaks = sg.certified_peaks(h, jerk0, rate)
        low, high = sg.position_extremes(h, jerk0, rate)
        sampled = np.zeros(4)
        p_low, p_high = 0.0, 0.0
        for length, piece in zip(h, pieces, strict=True):
            if length <= 0.0:
                continue
            for order in (1, 2, 3):
                sampled[order] = max(sampled[order], _refined_max(piece[order], 0.0, length))
            t = np.linspace(0.0, length, 401)
            pos = piece[0](t)
            p_low = min(
                p_low, pos.min(), -_refined_max(lambda x, q=piece[0]: min(q(x), 0.0), 0.0, length)
            )
            p_high = max(
                p_high, pos.max(), _refined_max(lambda x, q=piece[0]: max(q(x), 0.0), 0.0, length)
            )
        certified = [peaks.velocity, peaks.acceleration, peaks.jerk]
        for order, value in zip((1, 2, 3), certified, strict=True):
            tol = _PEAK_RTOL * (1.0 + float(value))
            assert float(value) >= sampled[order] - tol
            # A supremum, not a bound: attained to the refinement's accuracy.
            assert float(value) <= sampled[order] * (1.0 + 1e-9) + tol
        assert float(peaks.snap) == pytest.approx(np.max(np.where(h > 0, np.abs(rate), 0.0)))
        scale = 1.0 + max(abs(p_low), abs(p_high))
        assert float(low) <= p_low + 1e-12 * scale
        assert float(low) >= p_low - 1e-9 * scale
        assert float(high) >= p_high - 1e-12 * scale
        assert float(high) <= p_high + 1e-9 * scale


def test_kernels_broadcast_over_a_batch() -> None:
    rng = np.random.default_rng(3)
    rows = [_random_profile(rng, 6, snap=True) for _ in range(5)]
    h, jerk0, rate = (np.stack([r[i] for r in rows]) for i in range(3))
    batch = sg.certified_peaks(h, jerk0, rate)
    low, high = sg.position_extremes(h, jerk0, rate)
    for k, (hk, jk, sk) in enumerate(rows):
        one = sg.certified_peaks(hk, jk, sk)
        assert batch.velocity[k] == one.velocity
        assert batch.acceleration[k] == one.acceleration
        lo1, hi1 = sg.position_extremes(hk, jk, sk)
        assert (low[k], high[k]) == (lo1, hi1)


def _random_limits(rng: np.random.Generator, n: int) -> tuple[np.ndarray, ...]:
    return (
        10 ** rng.uniform(-4, 2, n),
        10 ** rng.uniform(-2, 1.5, n),
        10 ** rng.uniform(-2, 2, n),
        10 ** rng.uniform(-2, 3, n),
    )


def _check_profile(h: np.ndarray, jerk0: np.ndarray, rate: np.ndarray, limits: tuple) -> None:
    d, v, a, j = limits
    p, vel, acc, _ = sg.knot_states(h, jerk0, rate)
    assert np.allclose(p[:, -1], d, rtol=1e-12, atol=0.0)
    assert np.all(np.abs(vel[:, -1]) <= 1e-12 * v)
    assert np.all(np.abs(acc[:, -1]) <= 1e-12 * a)
    peaks = sg.certified_peaks(h, jerk0, rate)
    assert np.all(peaks.velocity <= v * (1.0 + _LIMIT_RTOL))
    assert np.all(peaks.acceleration <= a * (1.0 + _LIMIT_RTOL))
    assert np.all(peaks.jerk <= j * (1.0 + _LIMIT_RTOL))
    assert np.all(h >= 0.0)


def test_seven_segment_duration_equals_ruckig() -> None:
    ruckig = pytest.importorskip("ruckig")
    rng = np.random.default_rng(2026)
    n = 3000
    limits = _random_limits(rng, n)
    h, jerk0, rate = seven_segment(*limits)
    _check_profile(h, jerk0, rate, limits)
    duration = h.sum(axis=-1)
    otg = ruckig.Ruckig(1)
    out = ruckig.Trajectory(1)
    inp = ruckig.InputParameter(1)
    worst = 0.0
    for d, v, a, j, t in zip(*limits, duration, strict=True):
        inp.current_position = [0.0]
        inp.target_position = [float(d)]
        inp.max_velocity = [float(v)]
        inp.max_acceleration = [float(a)]
        inp.max_jerk = [float(j)]
        otg.calculate(inp, out)
        worst = max(worst, abs(out.duration - t) / out.duration)
    assert worst <= _RUCKIG_RTOL


def test_profile_of_a_given_duration() -> None:
    rng = np.random.default_rng(99)
    n = 5000
    limits = _random_limits(rng, n)
    own = time_optimal_timing(*limits)
    own_duration = 4 * own[0] + 2 * own[1] + own[2]
    target = own_duration * (1.0 + 10 ** rng.uniform(-13, 1.5, n))
    h, jerk0, rate = seven_segment(*limits, duration=target)
    _check_profile(h, jerk0, rate, limits)
    assert np.allclose(h.sum(axis=-1), target, rtol=1e-13, atol=0.0)
    # The time-optimal duration gives the time-optimal profile back.
    same = timing_of_duration(*limits, own_duration)
    for x, y in zip(same, own, strict=True):
        assert np.array_equal(x, y)


def test_zero_distance_is_at_rest() -> None:
    h, jerk0, rate = seven_segment(0.0, 1.0, 1.0, 1.0)
    assert not np.any(h) and not np.any(jerk0)
    h, jerk0, rate = seven_segment(0.0, 1.0, 1.0, 1.0, duration=2.0)
    assert not np.any(jerk0)
    assert float(sg.knot_states(h, jerk0, rate)[0][-1]) == 0.0


def test_profile_of_a_long_duration_over_wide_ranges() -> None:
    """Limits over twelve decades and durations up to 1e9 times the optimum.

    A very long duration makes the cruise velocity tiny: the cubic's small root
    must come without cancellation (it once lost every digit here).
    """
    rng = np.random.default_rng(404)
    n = 20000
    limits = tuple(10 ** rng.uniform(-6, 6, n) for _ in range(4))
    own = time_optimal_timing(*limits)
    own_duration = 4 * own[0] + 2 * own[1] + own[2]
    target = own_duration * 10 ** rng.uniform(0, 9, n)
    h, jerk0, rate = seven_segment(*limits, duration=target)
    _check_profile(h, jerk0, rate, limits)
    np.testing.assert_allclose(h.sum(axis=-1), target, rtol=1e-13, atol=0.0)
    for i in range(0, n, 97):
        one = joint_timing_of_duration(*(float(x[i]) for x in limits), float(target[i]))
        arrays = [float(x[i]) for x in timing_of_duration(*limits, target)]
        np.testing.assert_allclose(one, arrays, rtol=1e-13, atol=1e-15 * float(target[i]))
