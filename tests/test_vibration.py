"""Base-vibration simulation against independent oracles (solve_ivp, dense sampling)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import beztraj
from beztraj.baselines import SCurve, SineJerkSCurve, TrapezoidalVelocity, make_baseline
from beztraj.errors import InputError
from beztraj.vibration import (
    FlexibleBase,
    free_peak_to_peak,
    residual_vibration,
    sensitivity_curve,
    simulate_base,
)

MOVE = ([0.0], [0.8], [1.24], [6.0], [80.0])
BASE = FlexibleBase()


@pytest.fixture(scope="module")
def bezier() -> beztraj.Trajectory:
    return beztraj.plan(*MOVE)


def _ivp_x(motion: beztraj.Motion, model: FlexibleBase, t_eval: np.ndarray) -> np.ndarray:
    """Reference: adaptive Runge-Kutta on eq 22 with the corrected damping term."""
    wn, xi, mu = model.natural_frequency, model.damping_ratio, model.mass_ratio

    def rhs(t: float, y: np.ndarray) -> list[float]:
        acc = float(motion.at_time(t)[2][0])
        return [y[1], mu * acc - 2.0 * xi * wn * y[1] - wn * wn * y[0]]

    cuts = np.union1d(motion.breakpoints, [t_eval[-1]])
    y = np.zeros(2)
    out = np.empty(t_eval.size)
    # Integrate piece by piece so that acceleration kinks and jumps are stepped on.
    for lo, hi in zip(cuts[:-1], cuts[1:], strict=True):
        sel = (t_eval >= lo) & (t_eval <= hi)
        sol = solve_ivp(
            rhs,
            (lo, hi),
            y,
            method="DOP853",
            rtol=1e-11,
            atol=1e-16,
            t_eval=t_eval[sel],
            max_step=1e-3,
        )
        out[sel] = sol.y[0]
        y = (
            sol.y[:, -1]
            if sol.t.size and sol.t[-1] == hi
            else solve_ivp(
                rhs, (lo, hi), y, method="DOP853", rtol=1e-11, atol=1e-16, max_step=1e-3
            ).y[:, -1]
        )
    return out


@pytest.mark.parametrize("kind", ["scurve", "trapezoid", "bezier"])
def test_simulation_matches_solve_ivp(kind: str, bezier: beztraj.Trajectory) -> None:
    motion = bezier if kind == "bezier" else make_baseline(kind, *MOVE)
    resp = simulate_base(motion, BASE, window=0.3)
    pick = np.unique(np.linspace(0, resp.t.size - 1, 400).astype(int))
    ref = _ivp_x(motion, BASE, resp.t[pick])
    scale = np.abs(ref).max()
    # FOH is exact for piecewise-linear input (scurve, trapezoid with the jump on
    # the grid); for the smooth Bezier its error is O(dt^2) ~ 1e-8 relative.
    assert np.abs(resp.x[pick] - ref).max() <= 1e-6 * scale


def test_simulation_uses_damping_with_natural_frequency() -> None:
    # An S-curve ending leaves free ringing that decays as exp(-xi wn t): the paper's
    # printed eq 22 (2 xi x') would decay 150 times slower.
    model = FlexibleBase(0.1, 150.8, 0.05)
    motion = SCurve(*MOVE)
    resp = simulate_base(motion, model, window=1.0)
    after = resp.t >= motion.duration
    t, x = resp.t[after] - motion.duration, resp.x[after]
    period = model.damped_period
    first = np.abs(x[t < period]).max()
    later = np.abs(x[(t >= 5 * period) & (t < 6 * period)]).max()
    expected = math.exp(-model.damping_ratio * model.natural_frequency * 5 * period)
    assert later / first == pytest.approx(expected, rel=2e-3)  # sampling of the crest


@pytest.mark.parametrize("name", ["scurve", "sine-jerk", "quintic", "septic", "trapezoid"])
def test_simulation_agrees_with_closed_form(name: str) -> None:
    r = residual_vibration(make_baseline(name, *MOVE), BASE)
    # Sampling 1000 points per period under-estimates a crest by < 5e-6 relative.
    assert r.peak_to_peak == pytest.approx(r.peak_to_peak_closed_form, rel=2e-5)
    assert r.peak_to_peak <= r.peak_to_peak_closed_form * (1 + 1e-9)
    # p2p over a 1 s window is at most twice the envelope and close to it.
    assert 1.5 * r.amplitude < r.peak_to_peak_closed_form <= 2.0 * r.amplitude * (1 + 1e-12)


def test_bezier_closed_form_and_simulation(bezier: beztraj.Trajectory) -> None:
    r = residual_vibration(bezier, BASE)
    assert r.peak_to_peak == pytest.approx(r.peak_to_peak_closed_form, rel=2e-5)
    assert 1e-7 < r.peak_to_peak < 1e-5  # micrometres, as in the paper's Figure 8


def test_free_peak_to_peak_against_dense_sampling() -> None:
    rng = np.random.default_rng(4)
    z0 = rng.normal(size=5) + 1j * rng.normal(size=5)
    poles = -rng.uniform(0, 5, 5) + 1j * rng.uniform(20, 200, 5)
    exact = free_peak_to_peak(z0, poles, 0.7)
    tau = np.linspace(0.0, 0.7, 2_000_001)
    for k in range(5):
        x = np.imag(z0[k] * np.exp(poles[k] * tau)) / poles[k].imag
        # Dense sampling reaches the crests to (200 * 3.5e-7)^2 relative.
        assert exact[k] == pytest.approx(np.ptp(x), rel=1e-8)


def test_sensitivity_curve_matches_pointwise(bezier: beztraj.Trajectory) -> None:
    freqs = np.array([8.0, 24.0, 51.5])
    curve = sensitivity_curve(bezier, BASE, freqs)
    for f, p2p in zip(freqs, curve.peak_to_peak, strict=True):
        r = residual_vibration(bezier, BASE.with_natural_frequency(2 * math.pi * f))
        assert p2p == pytest.approx(r.peak_to_peak, rel=2e-5)
    default = sensitivity_curve(bezier)
    assert default.frequencies_hz[0] == 5.0 and default.frequencies_hz[-1] == 60.0
    assert np.all(np.isfinite(default.peak_to_peak)) and np.all(default.peak_to_peak >= 0)


def test_rest_motion_has_no_vibration() -> None:
    r = residual_vibration(SineJerkSCurve([0.3], [0.3], [1.0], [1.0], [1.0]), BASE)
    assert r.peak_to_peak == 0.0 and r.peak_to_peak_closed_form == 0.0


def test_second_joint_drives_the_base() -> None:
    two = TrapezoidalVelocity([0.0, 0.0], [0.0, 0.8], [1.0, 1.24], [1.0, 6.0])
    one = TrapezoidalVelocity([0.0], [0.8], [1.24], [6.0])
    assert residual_vibration(two, joint=1).peak_to_peak == pytest.approx(
        residual_vibration(one).peak_to_peak, rel=1e-12
    )
    assert residual_vibration(two, joint=0).peak_to_peak == 0.0


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"mass_ratio": -1.0}, "mass_ratio"),
        ({"natural_frequency": 0.0}, "natural_frequency"),
        ({"natural_frequency": math.inf}, "natural_frequency"),
        ({"damping_ratio": 1.0}, "damping_ratio"),
        ({"damping_ratio": "x"}, "damping_ratio"),
    ],
)
def test_base_model_validation(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(InputError, match=f"^{field}:"):
        FlexibleBase(**kwargs)  # type: ignore[arg-type]


def test_bad_arguments() -> None:
    motion = SCurve(*MOVE)
    with pytest.raises(InputError, match="^joint:"):
        residual_vibration(motion, joint=1)
    with pytest.raises(InputError, match="^window:"):
        residual_vibration(motion, window=-1.0)
    with pytest.raises(InputError, match="^frequencies_hz:"):
        sensitivity_curve(motion, frequencies_hz=[10.0, -1.0])
    with pytest.raises(InputError, match="^motion:"):
        residual_vibration("not a motion")  # type: ignore[arg-type]


def test_long_windows_stay_finite():
    """The summation restarts in blocks: a 200 s window gave NaN (exp(-xi w t) underflowed)."""
    from beztraj.vibration import TABLE4_BASE, FlexibleBase, residual_vibration, simulate_base

    move = beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0])
    short = residual_vibration(move, TABLE4_BASE, window=1.0).peak_to_peak
    for window in (200.0, 400.0):
        long = residual_vibration(move, TABLE4_BASE, window=window).peak_to_peak
        assert np.isfinite(long) and abs(long - short) <= 1e-5 * short
    heavy = simulate_base(
        move, FlexibleBase(natural_frequency=150.8, damping_ratio=0.99), window=10.0
    )
    assert np.all(np.isfinite(heavy.x))
