"""Input shaping: shaper invariants, limits and rest kept, zero residual, Table 4 targets."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

import beztraj
from beztraj.baselines import SCurve, SineJerkSCurve
from beztraj.errors import InputError
from beztraj.shaping import ShapedTrajectory, make_shaper, plan_shaped
from beztraj.vibration import FlexibleBase, residual_vibration

MOVE = ([0.0], [0.8], [1.24], [6.0], [80.0])
LIMITS = np.array([1.24, 6.0, 80.0])
BASE = FlexibleBase(0.1, 150.8, 0.03)


@pytest.fixture(scope="module")
def plain() -> beztraj.Trajectory:
    return beztraj.plan(*MOVE)


@pytest.fixture(scope="module")
def zv() -> ShapedTrajectory:
    return plan_shaped(*MOVE, shaper="zv", natural_frequency=150.8, damping_ratio=0.03)


@pytest.fixture(scope="module")
def zvd() -> ShapedTrajectory:
    return plan_shaped(*MOVE, shaper="zvd", natural_frequency=150.8, damping_ratio=0.03)


@pytest.mark.parametrize("name", ["zv", "zvd"])
@pytest.mark.parametrize("xi", [0.0, 0.03, 0.4])
def test_shaper_impulses(name: str, xi: float) -> None:
    s = make_shaper(name, 150.8, xi)
    amps, times = np.array(s.amplitudes), np.array(s.times)
    assert np.all(amps > 0) and math.fsum(amps) == 1.0
    half = math.pi / (150.8 * math.sqrt(1 - xi * xi))
    assert times == pytest.approx(half * np.arange(amps.size), rel=1e-15)
    # Zero vibration at the mode: sum A_i exp(-lambda t_i) = 0 (and its derivative
    # in lambda for ZVD), the residual after the last impulse.
    lam = complex(-xi * 150.8, 150.8 * math.sqrt(1 - xi * xi))
    assert abs(np.sum(amps * np.exp(-lam * times))) < 1e-15
    if name == "zvd":
        assert abs(np.sum(amps * times * np.exp(-lam * times))) < 1e-15 * times[-1]


def _dense_peaks(m: beztraj.Motion, n: int = 200_001) -> np.ndarray:
    t = np.linspace(0.0, m.duration, n)
    return np.abs(np.stack(m.at_time(t)[1:])).max(axis=1)  # (3, n_dof)


@pytest.mark.parametrize("inner_kind", ["bezier", "scurve", "sine-jerk"])
@pytest.mark.parametrize("name", ["zv", "zvd"])
def test_shaped_keeps_limits_and_rest(
    inner_kind: str, name: str, plain: beztraj.Trajectory
) -> None:
    inner = {"bezier": plain, "scurve": SCurve(*MOVE), "sine-jerk": SineJerkSCurve(*MOVE)}[
        inner_kind
    ]
    shaper = make_shaper(name, 150.8, 0.03)
    m = ShapedTrajectory(inner, shaper)
    delay = (0.5 if name == "zv" else 1.0) * BASE.damped_period
    # The sum, rounded up when it rounds below the exact sum (the last copy ends then).
    total = inner.duration + delay
    assert m.duration in (total, math.nextafter(total, math.inf))
    assert Fraction(m.duration) >= Fraction(inner.duration) + Fraction(m.shaper.delay)
    certified = np.stack([m.peak_velocity, m.peak_acceleration, m.peak_jerk])
    unshaped = np.stack([inner.peak_velocity, inner.peak_acceleration, inner.peak_jerk])
    dense = _dense_peaks(m)
    # Certified peaks: not below any attained value, and at most the unshaped ones.
    assert np.all(certified >= dense * (1 - 1e-12))
    assert np.all(certified <= unshaped * (1 + 1e-12))
    assert np.all(dense <= LIMITS[:, None] * (1 + 1e-12))
    q0, *d0 = m.at_time(0.0)
    q1, *d1 = m.at_time(m.duration)
    assert q0.tolist() == [0.0] and q1.tolist() == [0.8]
    assert all(np.all(d == 0) for d in d0 + d1)
    # Just inside the ends the motion leaves / reaches rest continuously.
    eps = 1e-7
    _, qd, qdd, _ = m.at_time(np.array([eps, m.duration - eps]))
    assert np.abs(qd).max() < 1e-9 and np.abs(qdd).max() < 1e-4


def test_certified_peaks_find_maxima_between_samples(plain: beztraj.Trajectory) -> None:
    m = ShapedTrajectory(plain, make_shaper("zv", 150.8, 0.03))
    dense = _dense_peaks(m, 400_001)
    # The refined peaks equal the dense maxima to the dense grid's own error.
    assert np.stack([m.peak_velocity, m.peak_acceleration, m.peak_jerk]) == pytest.approx(
        dense, rel=1e-8
    )


def test_zv_at_nominal_leaves_no_residual(plain: beztraj.Trajectory) -> None:
    before = residual_vibration(plain, BASE)
    after = residual_vibration(ShapedTrajectory(plain, make_shaper("zv", 150.8, 0.03)), BASE)
    # Exactly zero in theory; left: rounding (closed form) and FOH interpolation (sim).
    assert after.peak_to_peak_closed_form < 1e-10 * before.peak_to_peak_closed_form
    assert after.peak_to_peak < 1e-7 * before.peak_to_peak


def test_table4_zv_target(zv: ShapedTrajectory, plain: beztraj.Trajectory) -> None:
    peaks = np.stack([zv.peak_velocity, zv.peak_acceleration, zv.peak_jerk])[:, 0]
    assert np.all(peaks <= LIMITS)
    assert zv.duration <= 1.022 * plain.duration
    r = residual_vibration(zv, BASE)
    assert r.peak_to_peak <= 0.01e-6 and r.peak_to_peak_closed_form <= 0.01e-6
    # Re-optimization beats shaping the plain optimum.
    assert zv.duration < plain.duration + zv.shaper.delay


@pytest.mark.parametrize("factor", [0.9, 1.1])
def test_table4_zvd_robust_target(zvd: ShapedTrajectory, factor: float) -> None:
    peaks = np.stack([zvd.peak_velocity, zvd.peak_acceleration, zvd.peak_jerk])[:, 0]
    assert np.all(peaks <= LIMITS)
    off = BASE.with_natural_frequency(150.8 * factor)
    assert residual_vibration(zvd, off).peak_to_peak <= 0.1e-6


def test_multi_joint_plan_shaped() -> None:
    m = plan_shaped(
        [0.0, 1.0, 2.0],
        [0.8, 0.2, 2.0],
        [1.24, 2.0, 1.0],
        [6.0, 8.0, 1.0],
        [80.0, 50.0, 1.0],
        shaper="zv",
        natural_frequency=100.0,
        reoptimize=False,
    )
    assert m.n_dof == 3
    peaks = np.stack([m.peak_velocity, m.peak_acceleration, m.peak_jerk])
    assert np.all(peaks <= np.array([[1.24, 2.0, 1.0], [6.0, 8.0, 1.0], [80.0, 50.0, 1.0]]))
    q, *_ = m.at_time(m.duration)
    assert q.tolist() == [0.8, 0.2, 2.0]


def test_bad_inputs() -> None:
    with pytest.raises(InputError, match="^shaper:"):
        make_shaper("ei", 10.0)
    with pytest.raises(InputError, match="^natural_frequency:"):
        plan_shaped(*MOVE, shaper="zv", natural_frequency=-3.0)
    with pytest.raises(InputError, match="^damping_ratio:"):
        make_shaper("zv", 10.0, 1.2)


def test_multi_joint_plan_shaped_reoptimized() -> None:
    """Re-optimizing every joint for the shaped time keeps limits and rest, and is
    never slower than shaping the plain plan."""
    move = ([0.0, 1.0], [0.8, 0.2], [1.24, 2.0], [6.0, 8.0], [80.0, 50.0])
    limits = np.array(move[2:])
    fast = plan_shaped(*move, shaper="zv", natural_frequency=150.8, damping_ratio=0.03)
    plain = plan_shaped(
        *move, shaper="zv", natural_frequency=150.8, damping_ratio=0.03, reoptimize=False
    )
    assert fast.duration <= plain.duration * (1 + 1e-12)
    for m in (fast, plain):
        peaks = np.stack([m.peak_velocity, m.peak_acceleration, m.peak_jerk])
        assert np.all(peaks <= limits * (1 + 1e-9))  # certified peaks, rounding only
        t = np.linspace(0.0, m.duration, 20_001)
        _, qd, qdd, qddd = m.at_time(t)
        dense = np.stack([np.abs(x).max(axis=0) for x in (qd, qdd, qddd)])
        assert np.all(dense <= peaks * (1 + 1e-12))  # samples never beat the suprema
        q0, *d0 = m.at_time(0.0)
        q1, *d1 = m.at_time(m.duration)
        assert q0.tolist() == [0.0, 1.0] and q1.tolist() == [0.8, 0.2]
        assert all(np.all(np.abs(x) <= 1e-12) for x in d0 + d1)
