"""The vibration-constrained joint solver: every residual claim by an independent simulation.

The oracle is scipy's solve_ivp on the mode's ODE driven by the profile's acceleration
(sampled from the segments' own polynomials, not from the residual functional under
test), integrated piece by piece from rest and then through the free ringing.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import beztraj
from beztraj.modes import Mode
from beztraj.optimal.residual import mode_end_state, residual_amplitude
from beztraj.optimal.segments import certified_peaks, evaluate, knot_states, knot_times
from beztraj.optimal.seven_segment import seven_segment
from beztraj.optimal.shaped import convolve_impulses, moving_average, zv_impulses
from beztraj.optimal.vibration import SOLVE_MARGIN, solve_joint, solve_joint_detailed
from beztraj.vibration import free_peak_to_peak

# The paper's Table 4 stage.
D, V, A, J = 0.8, 1.24, 6.0, 80.0
WN, XI, MASS_RATIO = 150.8, 0.03, 0.1
SNAP = 5287.0
#: solve_ivp tolerances: the mode's deflection is ~3e-5 m during the move, so 1e-12
#: relative and 1e-18 absolute put the simulated residual's error near 1e-16 m, far
#: below every bound checked here (>= 3e-9 m).
RTOL, ATOL = 1e-12, 1e-18


def simulate(h, jerk0, snap, wn, xi, gain=1.0, window=0.0):
    """End state (y, y') of y'' + 2 xi wn y' + wn^2 y = gain a(t) from rest, by solve_ivp.

    The acceleration on each segment is its own polynomial ``a_k + j0 tau + s tau^2 / 2``
    (not the residual functional under test); the ringing's peak-to-peak over
    ``window`` s after the move is the exact free response from that end state
    (vibration.free_peak_to_peak).
    """
    _, _, acc, _ = knot_states(h, jerk0, snap)
    knots = knot_times(h)
    state = np.zeros(2)
    for k in range(len(h)):
        if h[k] <= 0.0:
            continue
        a0, j0, s0, t0 = acc[k], jerk0[k], snap[k], knots[k]

        def rhs(t, y, a0=a0, j0=j0, s0=s0, t0=t0):
            tau = t - t0
            a = a0 + tau * (j0 + tau * s0 / 2.0)
            return [y[1], gain * a - 2.0 * xi * wn * y[1] - wn * wn * y[0]]

        sol = solve_ivp(rhs, (t0, knots[k + 1]), state, method="DOP853", rtol=RTOL, atol=ATOL)
        state = sol.y[:, -1]
    if window <= 0.0:
        return state, 0.0
    wd = wn * math.sqrt(1.0 - xi * xi)
    lam = complex(-xi * wn, wd)
    # Modal variable of vibration.py: y = Im(z) / wd, y' = Im(lam z) / wd.
    z0 = complex((state[1] + xi * wn * state[0]), wd * state[0])
    p2p = free_peak_to_peak(np.array([z0]), np.array([lam]), window)[0]
    return state, float(p2p)


def check_profile(seg, distance, limits, duration=None):
    """End state, certified peaks within limits, and the peaks against dense sampling."""
    p, v, a, j = knot_states(seg.h, seg.jerk0, seg.snap)
    assert abs(p[-1] - distance) <= 1e-12 * distance
    assert abs(v[-1]) <= 1e-12 * limits[0] and abs(a[-1]) <= 1e-12 * limits[1]
    if duration is not None:
        assert seg.duration == pytest.approx(duration, rel=1e-12)
    pk = certified_peaks(seg.h, seg.jerk0, seg.snap)
    peaks = [pk.velocity, pk.acceleration, pk.jerk, pk.snap]
    for peak, limit in zip(peaks, limits, strict=False):
        assert peak <= limit  # no slack: the solver keeps SOLVE_MARGIN
    # Oracle: dense sampling (the supremum is never below a sample).
    t = np.linspace(0.0, seg.duration, 200_001)
    sampled = np.abs(evaluate(seg.h, seg.jerk0, seg.snap, t))
    for row, peak in zip((1, 2, 3), peaks, strict=False):
        assert sampled[row].max() <= peak * (1.0 + 1e-12)
        assert sampled[row].max() >= peak * (1.0 - 1e-6)
    return pk


def test_end_state_functional_matches_simulation():
    rng = np.random.default_rng(12)
    for _ in range(3):
        n = 6
        h = rng.uniform(0.01, 0.1, n)
        jerk0 = rng.uniform(-50.0, 50.0, n)
        snap = rng.uniform(-800.0, 800.0, n)
        wn, xi = rng.uniform(20.0, 200.0), rng.uniform(0.0, 0.1)
        y, yd = mode_end_state(h, jerk0, snap, wn, xi)
        sim, _ = simulate(h, jerk0, snap, wn, xi)
        scale = np.max(np.abs(sim))
        assert abs(y - sim[0]) <= 1e-8 * scale / wn + 1e-15
        assert abs(yd - sim[1]) <= 1e-8 * scale + 1e-15
        # The amplitude is sqrt(y^2 + ((y' + xi wn y) / wd)^2).
        wd = wn * math.sqrt(1 - xi * xi)
        amp = residual_amplitude(h, jerk0, snap, [wn], xi)[0]
        assert amp == pytest.approx(math.hypot(y, (yd + xi * wn * y) / wd), rel=1e-12)


def test_zv_fallback_cancels_the_damped_mode():
    h, j0, s = seven_segment(D, V, A, J)
    shaped = convolve_impulses(h, j0, s, *zv_impulses(WN, XI))
    unshaped, _ = simulate(h, j0, s, WN, XI)
    state, _ = simulate(*shaped, WN, XI)
    assert np.max(np.abs(state)) <= 1e-9 * np.max(np.abs(unshaped))
    pk = certified_peaks(*shaped)
    assert pk.velocity <= V * (1 + 1e-12) and pk.acceleration <= A * (1 + 1e-12)
    assert pk.jerk <= J * (1 + 1e-12)


def test_moving_average_is_jerk_continuous_and_snap_limited():
    h, j0, _ = seven_segment(D, V, A, J)
    out = moving_average(h, j0, J / SNAP)
    _, _, _, jerk = knot_states(*out)
    jerk_end = out[1] + out[2] * out[0]
    assert np.max(np.abs(jerk_end[:-1] - out[1][1:])) <= 1e-12 * J
    assert np.max(np.abs(out[2])) <= SNAP * (1 + 1e-12)
    assert sum(out[0]) == pytest.approx(sum(h) + J / SNAP, rel=1e-14)


@pytest.fixture(scope="module")
def nominal():
    return solve_joint_detailed(D, V, A, J, modes=[Mode(WN, XI)])


def test_nominal_mode_table4(nominal):
    seg = nominal.segments
    assert nominal.method in ("exact", "grid")
    # Issue 12 target: <= 0.9275 s, above the unconstrained time-optimal 0.92683 s.
    assert 0.926827 < seg.duration <= 0.9275
    check_profile(seg, D, (V, A, J))
    if nominal.method == "exact":
        # Recovered switch times: bang-bang jerk, every segment at -J, 0 or +J.
        # (The solver's jerk limit is J times 1 - SOLVE_MARGIN, so that rounding never
        # carries a certified peak above J.)
        J_solver = J * (1.0 - SOLVE_MARGIN)
        assert set(np.unique(seg.jerk0).tolist()) <= {-J_solver, 0.0, J_solver}
        assert not np.any(seg.snap)
    state, p2p = simulate(seg.h, seg.jerk0, seg.snap, WN, XI, gain=MASS_RATIO, window=1.0)
    assert p2p <= 0.003e-6  # the target, um -> m
    # And far below it: the switch times are exact.
    unshaped = seven_segment(D, V, A, J)
    _, p2p_unshaped = simulate(*unshaped, WN, XI, gain=MASS_RATIO, window=1.0)
    assert p2p <= 1e-8 * p2p_unshaped


def test_nominal_mode_at_a_longer_duration(nominal):
    target = nominal.segments.duration * 1.03
    seg = solve_joint(D, V, A, J, modes=[Mode(WN, XI)], duration=target)
    check_profile(seg, D, (V, A, J), duration=target)
    state, _ = simulate(seg.h, seg.jerk0, seg.snap, WN, XI, gain=MASS_RATIO)
    assert np.max(np.abs(state[0])) <= 1e-15


def test_zero_distance_rests():
    seg = solve_joint(0.0, V, A, J, modes=[Mode(WN)], duration=0.5)
    assert seg.duration == 0.5 and not np.any(seg.jerk0)


def band_residuals_by_simulation(seg, mode, count=1):
    """Residual p2p of the Table 4 base by simulation at the band's ends, middle and between."""
    low, high = mode.band
    rng = np.random.default_rng(4)
    freqs = np.concatenate([[low, mode.natural_frequency, high], rng.uniform(low, high, count)])
    out = []
    for w in freqs:
        _, p2p = simulate(seg.h, seg.jerk0, seg.snap, w, mode.damping_ratio, MASS_RATIO, 1.0)
        out.append(p2p)
    return np.array(out)


@pytest.fixture(scope="module")
def band():
    mode = Mode(WN, XI, tolerance=0.1)
    return mode, solve_joint_detailed(D, V, A, J, modes=[mode])


def test_band_table4(band):
    mode, sol = band
    seg = sol.segments
    assert sol.method != "shaped"
    # Issue 12 targets: <= 0.940 s, <= 0.01 um over the whole +-10 % band.
    assert seg.duration <= 0.940
    check_profile(seg, D, (V, A, J))
    p2p = band_residuals_by_simulation(seg, mode)
    assert np.all(p2p <= 0.01e-6)
    # The chosen bound: amplitude <= 1e-4 a_max / wn^2 at every frequency of the band,
    # so p2p <= 2 * mass_ratio * bound (the ringing decays inside the window).
    assert np.all(p2p <= 2.0 * MASS_RATIO * mode.residual_bound(A) * (1 + 1e-6))
    # The solver certifies the band between its samples too (beztraj.optimal.band):
    # no frequency of a dense set exceeds the bound beyond rounding.
    dense = residual_amplitude(seg.h, seg.jerk0, seg.snap, mode.band_frequencies(40001), XI)
    assert dense.max() <= mode.residual_bound(A) * (1 + 1e-9)


def test_band_table4_is_within_a_thousandth_of_an_exact_bang_bang_profile(band):
    """The band's grid profile against a feasible bang-bang one found offline.

    ``tests/data/table4_band_bang_bang.json`` (50 segments, 0.9390921 s) is checked
    here independently: its end state in exact rationals, its peaks by dense sampling,
    its band by the Duhamel integral of the oracle at 401 frequencies and the closed
    form at 40001. The planner's answer may not be more than 1e-3 (relative) slower
    (docs/vibration.md: 8.9e-4 on this stage).
    """
    import json
    from pathlib import Path

    from oracle import exact_end_state, modal_residual

    from beztraj.optimal.trajectory import OptimalMotion

    mode, sol = band
    doc = json.loads((Path(__file__).parent / "data" / "table4_band_bang_bang.json").read_text())
    h = np.array(doc["h"])
    jerk = J * np.array(doc["levels"], dtype=np.float64)
    snap = np.zeros_like(h)
    assert np.all(h >= 0.0) and set(doc["levels"]) <= {-1, 0, 1}
    p, v, a, _ = exact_end_state(h, jerk, snap)
    assert abs(p - D) <= 1e-12 * D and abs(v) <= 1e-12 * V and abs(a) <= 1e-12 * A
    t = np.linspace(0.0, h.sum(), 400_001)
    sampled = np.abs(evaluate(h, jerk, snap, t))
    assert sampled[1].max() <= V * (1 + 1e-12) and sampled[2].max() <= A * (1 + 1e-12)
    bound = mode.residual_bound(A)
    dense = residual_amplitude(h, jerk, snap, mode.band_frequencies(40001), XI)
    assert dense.max() <= bound
    motion = beztraj.plan([0.0], [D], [V], [A], [J], profile="optimal", modes=[mode])
    exact = OptimalMotion(
        motion.problem, h[None, :], jerk[None, :], snap[None, :], [h.sum()], modes=motion.modes
    )
    for w in mode.band_frequencies(401):
        amplitude, rounding = modal_residual(exact, 0, float(w), XI)
        assert amplitude <= bound + rounding
    assert sol.segments.duration <= h.sum() * (1.0 + 1e-3)


def test_snap_limit_alone_is_no_slower_than_the_cascade():
    seg = solve_joint(D, V, A, J, max_snap=SNAP)
    # The cascade under the limits the solver plans against (1 - SOLVE_MARGIN of the
    # given ones; the cascade at the given limits may exceed them by rounding).
    v, a, j, s = (x * (1.0 - SOLVE_MARGIN) for x in (V, A, J, SNAP))
    cascade = seven_segment(D, v, a, j)[0].sum() + j / s
    assert seg.duration <= cascade * (1 + 1e-12)
    pk = check_profile(seg, D, (V, A, J, SNAP))
    assert pk.snap <= SNAP
    # Jerk continuous: each segment ends at the next one's start jerk.
    jerk_end = seg.jerk0 + seg.snap * seg.h
    assert np.max(np.abs(jerk_end[:-1] - seg.jerk0[1:])) <= 1e-12 * J
    assert seg.jerk0[0] == 0.0 and abs(jerk_end[-1]) <= 1e-12 * J


def test_smooth_band_table4():
    mode = Mode(WN, XI, tolerance=0.1)
    sol = solve_joint_detailed(D, V, A, J, max_snap=SNAP, modes=[mode])
    seg = sol.segments
    # Issue 12 targets: jerk continuous, snap <= 5287, band residual <= 0.01 um, <= 0.955 s.
    assert seg.duration <= 0.955
    pk = check_profile(seg, D, (V, A, J, SNAP))
    assert pk.snap <= SNAP * (1 + 1e-12)
    jerk_end = seg.jerk0 + seg.snap * seg.h
    assert np.max(np.abs(jerk_end[:-1] - seg.jerk0[1:])) <= 1e-12 * J
    assert np.all(band_residuals_by_simulation(seg, mode, count=0) <= 0.01e-6)


def test_band_fallback_is_feasible():
    # The always-feasible upper bound: ZV shapers stacked until the band holds.
    from beztraj.optimal.vibration import _shaped_fallback

    mode = Mode(WN, XI, tolerance=0.1)
    profile = _shaped_fallback(D, (V, A, J), [mode])
    r = residual_amplitude(*profile, mode.band_frequencies(2001), XI)
    assert r.max() <= mode.residual_bound(A)
    pk = certified_peaks(*profile)
    assert pk.velocity <= V * (1 + 1e-12) and pk.acceleration <= A * (1 + 1e-12)


def test_stacked_shapers_stay_exact():
    # Convolving a shaped profile again (a start minus a shift once rounded to the
    # wrong segment): each ZV divides the band-edge residual, the end stays at rest.
    mode = Mode(WN, XI, tolerance=0.1)
    profile = seven_segment(0.5, V, A, J)
    zv = zv_impulses(WN, XI)
    freqs = mode.band_frequencies(401)
    last = residual_amplitude(*profile, freqs, XI).max()
    for _ in range(4):
        profile = convolve_impulses(*profile, *zv)
        now = residual_amplitude(*profile, freqs, XI).max()
        assert now <= 0.2 * last
        last = now
        p, v, a, _ = knot_states(*profile)
        assert abs(p[-1] - 0.5) <= 1e-12 and abs(v[-1]) <= 1e-12 and abs(a[-1]) <= 1e-11


@pytest.mark.parametrize("uniform", [True, False])
@pytest.mark.parametrize("with_snap", [True, False])
def test_modal_end_state_matches_the_direct_sum(uniform, with_snap):
    """The closed form's recurrence (a batch, one length or many, with and without snap)
    against the direct sum of its pieces, each with its own exponential."""
    from beztraj.modal import phi12
    from beztraj.optimal.residual import modal_end_state, poles
    from beztraj.optimal.segments import knot_states, knot_times

    rng = np.random.default_rng(5)
    shape = (3, 40)
    h = np.full(shape, 0.02) if uniform else rng.uniform(0.0, 0.04, shape)
    j0 = rng.uniform(-80.0, 80.0, shape)
    s = rng.uniform(-4000.0, 4000.0, shape) if with_snap else np.zeros(shape)
    lam = poles(np.linspace(120.0, 180.0, 7), 0.03)
    got = modal_end_state(h, j0, s, lam)
    t = knot_times(h)
    a_end = knot_states(h, j0, s)[2][..., -1]
    x = lam[:, None, None] * h[None]  # (m, batch, n)
    phi1, phi2 = phi12(x.astype(np.complex128))
    decay = np.exp(lam[:, None, None] * (t[None, :, -1:] - t[None, :, 1:]))
    integral = np.sum(decay * h * (j0 * phi1 + s * h * phi2), axis=-1)  # (m, batch)
    want = ((integral - a_end) / lam[:, None]).T
    scale = np.max(np.abs(want))
    assert np.max(np.abs(got - want)) <= 1e-12 * scale
