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
    LIMIT_MARGIN,
    PEAK_ROUNDING,
    seven_segment,
    time_optimal_timing,
    timing_of_duration,
)

#: The kernels integrate exactly in float64: states agree with the oracle to a few ulp
#: of the largest term (tens of segments of cumulative sums).
_STATE_RTOL = 1e-12
#: A refined sample lies below the certified peak (it is a supremum), up to rounding.
_PEAK_RTOL = 1e-12
#: Certified peak vs the limit it was built for: never above it (the closed form plans
#: a few ulps inside the limits, csrc/bz_seven.c).
_LIMIT_RTOL = 0.0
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
    # The own duration as the kernel sums it: in the order of the segments (the last knot).
    own_duration = sg.knot_times(seven_segment(*limits)[0])[:, -1]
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


def _cruise_velocity_oracle(d, a, j, duration, top):
    """The cruise velocity ``V' <= top`` whose 7-segment lasts ``duration``, to 1e-40.

    Bisection in 50-digit decimals on the duration as a function of ``V'``
    (``D/V' + V'/A + A/J`` with an acceleration plateau, ``D/V' + 2 sqrt(V'/J)``
    without), decreasing up to the time-optimal peak ``top``: no closed form.
    """
    from decimal import Decimal, localcontext

    with localcontext() as ctx:
        ctx.prec = 50
        dist, acc, jerk, target = (Decimal(float(x)) for x in (d, a, j, duration))

        def lasts(w):
            if w >= acc * acc / jerk:
                return dist / w + w / acc + acc / jerk
            return dist / w + 2 * (w / jerk).sqrt()

        lo, hi = Decimal(0), Decimal(float(top))
        for _ in range(160):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if lasts(mid) > target else (lo, mid)
        return float((lo + hi) / 2)


def test_cruise_velocity_of_a_duration_against_an_oracle() -> None:
    """The compiled closed forms (Viete's cubic root, the stable quadratic root) give
    the cruise velocity of a duration to rounding, never above the time-optimal peak;
    the end position stays exact next to the cubic's double root (a duration a few
    ulps above the time-optimal one), where the cruise velocity itself is
    ill-conditioned (a rounding of ``T`` moves it by about ``sqrt(eps)``)."""
    rng = np.random.default_rng(5)
    n = 1500
    limits = tuple(10 ** rng.uniform(-4, 4, n) for _ in range(4))
    own = time_optimal_timing(*limits)
    own_duration = 4 * own[0] + 2 * own[1] + own[2]
    near = rng.random(n) < 0.5
    rel = np.where(near, rng.integers(1, 64, n) * 2.0**-52, 10 ** rng.uniform(-6, 0.5, n))
    target = own_duration * (1.0 + rel)
    timing = timing_of_duration(*limits, target)
    assert np.all(timing[3] <= own[3])
    # The closed form plans against the acceleration limit times 1 - LIMIT_MARGIN and
    # reports the cruise velocity times 1 + PEAK_ROUNDING (the module docstring).
    for i in np.flatnonzero(~near & (target > own_duration)):
        a_planned = limits[2][i] * (1.0 - LIMIT_MARGIN)
        oracle = _cruise_velocity_oracle(
            limits[0][i], a_planned, limits[3][i], target[i], own[3][i] / (1.0 + PEAK_ROUNDING)
        )
        reported = oracle * (1.0 + PEAK_ROUNDING)
        assert timing[3][i] == pytest.approx(reported, rel=1e-13, abs=0.0)
    h, jerk0, rate = seven_segment(*limits, duration=target)
    end = sg.knot_states(h, jerk0, rate)[0][:, -1]
    assert np.max(np.abs(end - limits[0]) / limits[0]) <= 2e-15


def _exact_knot_states(h, jerk0, snap):
    """Knot p, v, a of one profile in exact rational arithmetic (the float data as given)."""
    from fractions import Fraction

    pos = vel = acc = Fraction(0)
    out = [(pos, vel, acc)]
    for length, j, s in zip(h, jerk0, snap, strict=True):
        t, jj, ss = Fraction(length), Fraction(j), Fraction(s)
        pos += t * (vel + t * (acc / 2 + t * (jj / 6 + t * ss / 24)))
        vel += t * (acc + t * (jj / 2 + t * ss / 6))
        acc += t * (jj + t * ss / 2)
        out.append((pos, vel, acc))
    return [np.array([float(row[d]) for row in out]) for d in range(3)]


#: Profiles whose states are sums that cancel: a ramp whose acceleration ends 1e-21
#: off zero before a cruise of 6e8 s (a moving average's float data), and a joint
#: swinging 3000 times its distance (a synchronized joint far below its limits).
CANCELLING = [
    (
        [2.2907711427248114, 7.6655536419467651e-04, 2.2900045873606167, 7.6655536419467651e-04,
         2.2907711427248114, 6.0626676138224971e08, 2.2907711427248114, 7.6655536419467651e-04,
         2.2900045873606167, 7.6655536419467651e-04, 2.2907711427248114],
        [0.0, 1.0898098017730149e-05, 1.0894451212800926e-05, -1.0894451212800926e-05,
         -1.0898098017730149e-05, 0.0, 0.0, -1.0898098017730149e-05, -1.0894451212800926e-05,
         1.0894451212800926e-05, 1.0898098017730149e-05],
        [4.757392746255373e-06, -4.757392746255373e-06, -9.514785492510746e-06,
         -4.757392746255373e-06, 4.757392746255373e-06, 0.0, -4.757392746255373e-06,
         4.757392746255373e-06, 9.514785492510746e-06, 4.757392746255373e-06,
         -4.757392746255373e-06],
    ),
    (
        [0.032052302516169175, 5.290320769843747e-05, 0.07481868911989535, 0.009686750134005391,
         0.08739659473082048, 0.0842747235756925, 0.007357154304071943, 0.009612037137749989,
         0.019700242141393143, 0.012832701704257052, 0.12807482780027346, 0.005734206625878188,
         0.00844938937698869, 0.17131505588459464, 0.006119622008769648, 0.15494008051152372,
         0.04324676037143265, 6.745802143363346e-05, 0.01893896857675904, 0.10793966546057068,
         0.0006343978768634567, 0.14596913061068972, 0.09307851196822493, 0.0006619908196964886,
         0.0020269554515377456, 0.007439851932394519, 0.0006734464890009959,
         0.0006917733558897523, 0.04128541614028572, 7.22360699778881e-05, 0.06504184995869754,
         0.0001697308802758989, 0.014069443025186602],
        [0.0, 4.39685551463552, 4.39685551463552, -5.8665870473664175, -5.8665870473664175,
         6.12226147010667, -5.4383364904062255, -5.4383364904062255, -6.756891950647421,
         -4.054461501061359, -5.814819753875544, 11.754168078295049, 10.967563808217,
         10.967563808217, -12.533011472647376, -12.533011472647376, 8.721285222309254,
         2.7888016906400024, 2.7888016906400024, 5.386802517139886, -9.420093589272692,
         -9.420093589272692, 10.603590405610273, -2.1646894530708796, -2.0738791911637273,
         -2.351931922337046, -1.3313514513858986, -1.4237331736500705, -1.3288374171537192,
         -6.992268602444216, -6.992268602444216, 1.9300113657025175, 1.9300113657025175],
        [137.1775245293992 * x for x in
         [1, 0, -1, 0, 1, -1, 0, -1, 1, -1, 1, -1, 0, -1, 0, 1, -1, 0, 1, -1, 0, 1, -1, 1, -1,
          1, -1, 1, -1, 0, 1, 0, -1]],
    ),
]  # fmt: skip


@pytest.mark.parametrize("case", CANCELLING, ids=["long-cruise", "swing"])
def test_knot_states_are_the_exact_states_of_the_float_data(case) -> None:
    """To an ulp of each state (plain float sums miss by eps of the largest partial sum)."""
    h, j0, s = (np.array(x) for x in case)
    exact = _exact_knot_states(h, j0, s)
    got = sg.knot_states(h, j0, s)[:3]
    plain = sg.float_knot_states(h, j0, s)[:3]
    plain_error = 0.0
    for e, g, f in zip(exact, got, plain, strict=True):
        tol = 2.0 * np.spacing(np.abs(e)) + 1e-300
        assert np.all(np.abs(g - e) <= tol), np.max(np.abs(g - e) / tol)
        plain_error = max(plain_error, float(np.max(np.abs(f - e) / tol)))
    # The plain sums are what the check above must tell apart.
    assert plain_error > 4.0


def test_synchronized_closed_forms_refuse_arrays_of_other_shapes() -> None:
    """The compiled pass reads every array at the distances' shape: it checks them."""
    from beztraj.optimal.seven_segment import synchronized_profile, synchronized_timing

    d = np.full((4, 3), 0.5)
    with pytest.raises(ValueError, match="v: shape"):
        synchronized_timing(d, np.ones((1, 3)), np.ones((4, 3)), np.ones((4, 3)))
    with pytest.raises(ValueError, match="v: shape"):
        synchronized_profile(np.full(3, 0.5), np.ones(1), np.ones(3), np.ones(3))
    import beztraj._ckernel as ckernel

    with pytest.raises(ValueError, match="duration: shape"):
        ckernel.seven_segment_timing(
            np.ones(3), np.ones(3), np.ones(3), np.ones(3), np.ones(2), np.empty((5, 3))
        )


@pytest.mark.parametrize("sync", ["time", "phase", "batch"])
def test_reported_peaks_bound_the_exact_suprema_and_stay_within_the_limits(sync: str) -> None:
    """The 7-segment plan's reported peaks against the exact suprema of its float segments.

    ``certified_peaks`` evaluates the segments' float data in double-double arithmetic
    (the exact motion they define, rounded once). Every reported peak must bound it,
    lie within 32 ulps of it, and never exceed its limit (closed-form peaks once came
    out 1-2 ulps above a limit on about 1 % of random problems).
    """
    import beztraj

    rng = np.random.default_rng(77 + len(sync))
    n, n_dof = 400, 3
    start = rng.uniform(-5.0, 5.0, (n, n_dof))
    goal = start + rng.normal(0.0, 1.0, (n, n_dof)) * 10 ** rng.uniform(-3, 1, (n, n_dof))
    v, a, j = (10 ** rng.uniform(lo, hi, (n, n_dof)) for lo, hi in ((-2, 1), (-2, 2), (-2, 3)))
    if sync == "batch":
        result = beztraj.plan_batch(start, goal, v, a, j, profile="optimal")
        motions = [result.motion(i) for i in range(n)]
    else:
        motions = [
            beztraj.plan(start[i], goal[i], v[i], a[i], j[i], profile="optimal", sync=sync)
            for i in range(n)
        ]
    eps = np.finfo(np.float64).eps
    for i, m in enumerate(motions):
        reported = (m.peak_velocity, m.peak_acceleration, m.peak_jerk)
        for k in range(n_dof):
            exact = sg.certified_peaks(m.h[k], m.jerk0[k], m.snap[k])
            truth = (exact.velocity, exact.acceleration, exact.jerk)
            for peak, sup, limit in zip(reported, truth, (v[i, k], a[i, k], j[i, k]), strict=True):
                assert sup <= peak[k] <= limit
                assert peak[k] - sup <= 32.0 * eps * limit
