"""Shaped plans never fail on valid input (issue 14, item 1).

The final correction of ``plan_shaped`` converges whichever limit binds: the
overhead crane of the issue (velocity-limited, a slow mode) and random 1-joint
problems against modes of 0.3-3.2 rad/s. Every plan is checked against dense
samples of the motion itself (a lower bound of every supremum) and the
residual-vibration closed form of :mod:`beztraj.vibration`.
"""

from __future__ import annotations

import numpy as np
import pytest

from beztraj.shaping import ShapedTrajectory, make_shaper, plan_shaped, unit_shaped_peaks
from beztraj.trajectory import BezierMotion
from beztraj.vibration import FlexibleBase, residual_vibration

#: Dense samples may not exceed a limit or a certified peak by more than rounding.
_RTOL = 1e-12


def _check(m: ShapedTrajectory, limits: np.ndarray, n: int = 100_001) -> None:
    certified = m.certified_peaks
    assert np.all(certified <= limits), certified / limits
    t = np.linspace(0.0, m.duration, n)
    dense = np.stack([np.abs(x).max(axis=0) for x in m.at_time(t)[1:]])
    assert np.all(dense <= certified * (1 + _RTOL) + 1e-300)
    # The binding limit is reached (the plan is not needlessly slow): within the
    # search tolerance of the duration, 1e-12 relative, times the order 3.
    assert float(np.max(certified / limits)) >= 1.0 - 1e-9


@pytest.mark.parametrize("shaper", ["zv", "zvd"])
def test_overhead_crane(shaper: str) -> None:
    """10 m rope, w_n = sqrt(9.81 / 10) = 0.99 rad/s; 5 m at 0.5 m/s, 0.5 m/s², 2 m/s³."""
    limits = np.array([[0.5], [0.5], [2.0]])
    m = plan_shaped([0.0], [5.0], [0.5], [0.5], [2.0], shaper=shaper, natural_frequency=0.99)
    _check(m, limits)
    # Velocity binds: the regime where a cube-root stretch stalled.
    assert m.certified_peaks[0, 0] == pytest.approx(0.5, rel=1e-9)
    # Zero residual at the design mode (an undamped pendulum driven by the trolley).
    base = FlexibleBase(1.0, 0.99, 0.0)
    plain_res = residual_vibration(m.inner, base, window=20.0).peak_to_peak_closed_form
    shaped_res = residual_vibration(m, base, window=20.0).peak_to_peak_closed_form
    assert shaped_res < 1e-9 * plain_res


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("shaper", ["zv", "zvd"])
def test_random_single_joint(shaper: str, seed: int) -> None:
    rng = np.random.default_rng(1400 + seed)
    dist, v, a, j = np.exp(rng.uniform(np.log([0.1, 0.1, 0.1, 0.5]), np.log([10, 2, 2, 10])))
    omega = rng.uniform(0.3, 3.2)
    xi = rng.uniform(0.0, 0.1)
    m = plan_shaped(
        [0.0], [dist], [v], [a], [j], shaper=shaper, natural_frequency=omega, damping_ratio=xi
    )
    _check(m, np.array([[v], [a], [j]]))


def test_two_joints_slower_joint_corrected() -> None:
    """A joint slowed to the common duration may exceed a limit after shaping (its
    shaped peaks are not monotone in T); the certified correction fixes that."""
    move = ([0.0, 0.0], [5.0, 0.3], [0.5, 0.2], [0.5, 1.0], [2.0, 1.0])
    m = plan_shaped(*move, shaper="zvd", natural_frequency=0.99)
    _check(m, np.array(move[2:]))


@pytest.mark.parametrize("omega", [1e-6, 3e-4, 0.5, 40.0, 1e6])
def test_unit_kernel_matches_dense_samples(omega: float) -> None:
    """The per-piece kernel equals the dense maxima of the convolution itself, from
    overlapping impulses to impulses far apart (separate copies)."""
    shaper = make_shaper("zvd", omega, 0.05)
    for m_t, m_p in [(0.0, 0.0), (0.3, 0.4), (0.75, 1.5)]:
        unit = unit_shaped_peaks(m_t, m_p, 1.0, shaper)
        motion = ShapedTrajectory(BezierMotion([0.0], [1.0], [m_t], [m_p], 1.0), shaper)
        assert np.array_equal(motion.certified_peaks[:, 0], unit)
        if shaper.delay < 50.0:
            t = np.linspace(0.0, motion.duration, 200_001)
            dense = np.stack([np.abs(x).max(axis=0) for x in motion.at_time(t)[1:]])[:, 0]
            assert np.all(dense <= unit * (1 + _RTOL))
            assert unit == pytest.approx(dense, rel=1e-6)
