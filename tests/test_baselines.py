"""Baselines: durations against ruckig, certified peaks against dense sampling."""

from __future__ import annotations

import math

import numpy as np
import pytest
import ruckig
from scipy.optimize import minimize_scalar

from beztraj.baselines import (
    BASELINE_NAMES,
    QUINTIC_PEAKS,
    SEPTIC_PEAKS,
    SCurve,
    SineJerkSCurve,
    TimeScaled,
    TrapezoidalVelocity,
    UnboundedJerkError,
    make_baseline,
)
from beztraj.errors import InputError

MOVE = ([0.0], [0.8], [1.24], [6.0], [80.0])


def _ruckig_duration(d: float, v: float, a: float, j: float) -> float:
    otg = ruckig.Ruckig(1)
    inp = ruckig.InputParameter(1)
    inp.current_position = [0.0]
    inp.current_velocity = [0.0]
    inp.current_acceleration = [0.0]
    inp.target_position = [d]
    inp.target_velocity = [0.0]
    inp.target_acceleration = [0.0]
    inp.max_velocity = [v]
    inp.max_acceleration = [a]
    inp.max_jerk = [j]
    traj = ruckig.Trajectory(1)
    result = otg.calculate(inp, traj)
    assert result == ruckig.Result.Working
    return float(traj.duration)


# Cases in each regime: cruise with plateau, cruise without plateau, plateau only,
# neither; plus the Table 4 move and random ones.
_CASES = [
    (0.8, 1.24, 6.0, 80.0),
    (5.0, 1.0, 10.0, 5.0),
    (0.8, 10.0, 2.0, 80.0),
    (0.01, 10.0, 6.0, 80.0),
    (-2.0, 1.5, 3.0, 7.0),
]
_RNG = np.random.default_rng(11)
_CASES += [
    tuple(x)
    for x in np.column_stack(
        [
            _RNG.uniform(-3, 3, 20),
            _RNG.uniform(0.1, 5, 20),
            _RNG.uniform(0.1, 20, 20),
            _RNG.uniform(0.5, 200, 20),
        ]
    )
]


@pytest.mark.parametrize("case", _CASES)
def test_scurve_duration_equals_ruckig(case: tuple[float, float, float, float]) -> None:
    d, v, a, j = case
    ours = SCurve([0.0], [d], [v], [a], [j]).duration
    assert abs(ours - _ruckig_duration(d, v, a, j)) <= 1e-9


def _oracle_peaks(motion: object, n: int = 40_001) -> np.ndarray:
    """Dense samples plus bounded Brent refinement around every sampled maximum.

    The piece ends (both one-sided limits) are sampled too: a kink of |a| (the
    triangular acceleration of an S-curve) peaks there, where Brent converges only
    to sqrt(eps) relative.
    """
    cuts = np.asarray(motion.breakpoints)
    t = np.sort(
        np.concatenate(
            [
                np.linspace(0.0, motion.duration, n),  # type: ignore[attr-defined]
                np.nextafter(cuts, -np.inf),
                np.nextafter(cuts, np.inf),
            ]
        )
    )
    t = np.clip(t, 0.0, motion.duration)  # type: ignore[attr-defined]
    derivs = np.abs(np.stack(motion.at_time(t)[1:]))[:, :, 0]  # type: ignore[attr-defined]
    out = derivs.max(axis=1)
    for r in range(3):
        f = derivs[r]
        idx = np.flatnonzero((f[1:-1] >= f[:-2]) & (f[1:-1] >= f[2:]) & (f[1:-1] > 0)) + 1
        for i in idx[:50]:
            res = minimize_scalar(
                lambda x, r=r: -abs(float(motion.at_time(x)[r + 1][0])),  # type: ignore[attr-defined]
                bounds=(t[i - 1], t[i + 1]),
                method="bounded",
                options={"xatol": 1e-13},
            )
            out[r] = max(out[r], -res.fun)
    return out


@pytest.mark.parametrize("name", ["scurve", "sine-jerk", "quintic", "septic"])
@pytest.mark.parametrize("case", _CASES[:5])
def test_certified_peaks_are_suprema(name: str, case: tuple[float, float, float, float]) -> None:
    d, v, a, j = case
    m = make_baseline(name, [0.0], [d], [v], [a], [j])
    certified = np.array([m.peak_velocity[0], m.peak_acceleration[0], m.peak_jerk[0]])
    oracle = _oracle_peaks(m)
    # Never under the attained values; equal to them to refinement precision.
    assert np.all(certified >= oracle * (1 - 1e-12))
    assert certified == pytest.approx(oracle, rel=1e-9)
    assert np.all(certified <= np.array([v, a, j]) * (1 + 1e-12))


@pytest.mark.parametrize("case", _CASES[:5])
def test_sine_jerk_peaks_equal_the_limits_they_hit(case: tuple[float, float, float, float]) -> None:
    d, v, a, j = case
    m = SineJerkSCurve([0.0], [d], [v], [a], [j])
    assert m.peak_jerk[0] == pytest.approx(j, rel=1e-15)  # every pulse has amplitude J
    oracle = _oracle_peaks(m)
    # A limit is "hit" when a phase of that kind exists: time-optimality means at
    # least one of v, a is reached unless the move is too short for either.
    hits = np.isclose(oracle[:2], [v, a], rtol=1e-9)
    # Hit to rounding, never above: the shared closed form plans a few ulps inside the
    # limits (beztraj.optimal.seven_segment.LIMIT_MARGIN).
    if hits[0]:
        assert m.peak_velocity[0] == pytest.approx(v, rel=1e-14) and m.peak_velocity[0] <= v
    if hits[1]:
        assert m.peak_acceleration[0] == pytest.approx(a, rel=1e-14)
        assert m.peak_acceleration[0] <= a
    if not hits.any():  # neither: no plateau, no cruise, D = 2 (2J/pi) t_j^3
        t_j = m.duration / 4
        assert abs(d) == pytest.approx(2 * (2 * j / math.pi) * t_j**3, rel=1e-12)


def test_trapezoid_peaks_and_impulsive_jerk() -> None:
    m = TrapezoidalVelocity([0.0], [0.8], [1.24], [6.0])
    assert not m.jerk_is_bounded
    with pytest.raises(UnboundedJerkError):
        _ = m.peak_jerk
    t = np.linspace(0, m.duration, 100_001)
    _, qd, qdd, qddd = m.at_time(t)
    assert np.abs(qd).max() == pytest.approx(m.peak_velocity[0], rel=1e-9)
    assert np.abs(qdd).max() == m.peak_acceleration[0] == 6.0
    assert np.all(qddd == 0.0)
    assert m.duration == pytest.approx(0.8 / 1.24 + 1.24 / 6.0, rel=1e-14)


@pytest.mark.parametrize(
    "peaks,coefficients",
    [(QUINTIC_PEAKS, [0, 0, 0, 10, -15, 6]), (SEPTIC_PEAKS, [0, 0, 0, 0, 35, -84, 70, -20])],
)
def test_polynomial_peak_constants(peaks: tuple[float, ...], coefficients: list[float]) -> None:
    poly = np.polynomial.Polynomial(coefficients)
    for r in range(1, 4):
        d = poly.deriv(r)
        crit = d.deriv().roots()
        crit = np.concatenate([crit[np.isreal(crit)].real, [0.0, 1.0]])
        crit = crit[(crit >= 0) & (crit <= 1)]
        assert peaks[r - 1] == pytest.approx(np.abs(d(crit)).max(), rel=1e-13)


@pytest.mark.parametrize("name", BASELINE_NAMES)
def test_rest_to_rest_and_derivative_consistency(name: str) -> None:
    m = make_baseline(name, [0.2, -1.0], [1.0, -3.0], [1.24, 2.0], [6.0, 5.0], [80.0, 30.0])
    q0, qd0, qdd0, qddd0 = m.at_time(0.0)
    q1, qd1, qdd1, qddd1 = m.at_time(m.duration)
    assert q0.tolist() == [0.2, -1.0] and q1.tolist() == [1.0, -3.0]
    assert np.all(qd0 == 0) and np.all(qd1 == 0) and np.all(qdd1 == 0)
    t = np.linspace(0.0, m.duration, 20_001)
    q, qd, qdd, _ = m.at_time(t)
    h = t[1] - t[0]
    # Central differences of position and velocity (error O(h^2) ~ 1e-7 relative).
    assert np.abs(np.gradient(q, h, axis=0)[1:-1] - qd[1:-1]).max() <= 1e-4 * np.abs(qd).max()
    if name != "trapezoid":
        assert (
            np.abs(np.gradient(qd, h, axis=0)[1:-1] - qdd[1:-1]).max() <= 1e-3 * np.abs(qdd).max()
        )
    # Synchronization: common duration, the slowest joint at its own minimal time.
    assert m.duration == pytest.approx(m.joint_durations.max(), rel=1e-15)
    assert np.all(m.peak_velocity <= np.array([1.24, 2.0]) * (1 + 1e-12))
    c = m.sync_factors
    alone = [
        make_baseline(name, [0.2], [1.0], [1.24], [6.0], [80.0]),
        make_baseline(name, [-1.0], [-3.0], [2.0], [5.0], [30.0]),
    ]
    for k in range(2):
        assert m.peak_velocity[k] == pytest.approx(alone[k].peak_velocity[0] * c[k], rel=1e-12)
        assert m.peak_acceleration[k] == pytest.approx(
            alone[k].peak_acceleration[0] * c[k] ** 2, rel=1e-12
        )


def test_zero_displacement_joint_stays() -> None:
    m = SCurve([0.0, 0.5], [0.8, 0.5], [1.24, 1.0], [6.0, 1.0], [80.0, 1.0])
    q, qd, _, _ = m.at_time(np.linspace(0, m.duration, 7))
    assert np.all(q[:, 1] == 0.5) and np.all(qd[:, 1] == 0.0)
    assert m.peak_velocity[1] == 0.0


def test_time_scaled() -> None:
    inner = SCurve(*MOVE)
    m = TimeScaled(inner, 1.0)
    c = inner.duration
    assert m.peak_jerk[0] == pytest.approx(80.0 * c**3, rel=1e-14)
    assert m.at_time(1.0)[0][0] == 0.8
    assert m.at_time(0.5)[1][0] == pytest.approx(inner.at_time(0.5 * c)[1][0] * c, rel=1e-14)


def test_bad_inputs() -> None:
    with pytest.raises(InputError, match=r"^max_jerk\[0\]"):
        SCurve([0.0], [1.0], [1.0], [1.0], [0.0])
    with pytest.raises(InputError, match=r"^max_acceleration\[0\]"):
        TrapezoidalVelocity([0.0], [1.0], [1.0], [-1.0])
    with pytest.raises(InputError, match="^name:"):
        make_baseline("cubic", *MOVE)
    with pytest.raises(InputError, match="^duration:"):
        TimeScaled(SCurve(*MOVE), -1.0)


def test_wrapped_motions_are_immutable_and_keep_the_inner_joints():
    from beztraj.shaping import ShapedTrajectory, make_shaper

    move = SCurve([0.0, 0.0], [0.8, 0.4], [1.24, 1.0], [6.0, 6.0], [80.0, 80.0])
    for wrapped in (TimeScaled(move, 1.0), ShapedTrajectory(move, make_shaper("zv", 150.8))):
        assert wrapped.n_dof == 2 and wrapped.jerk_is_bounded
        with pytest.raises(AttributeError, match=f"{type(wrapped).__name__} is immutable"):
            wrapped.inner = move
    assert not TimeScaled(TrapezoidalVelocity([0.0], [1.0], [1.0], [2.0]), 3.0).jerk_is_bounded
