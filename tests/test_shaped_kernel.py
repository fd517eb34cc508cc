"""The compiled peaks of shaped unit moves and the shaped duration search (issue 13).

``kernel.unit_shaped_peaks`` (C) against the numpy reference
(``shapers.reference_unit_shaped_peaks``, the same algorithm) to 1e-12 relative, and
against an independent dense-sampling oracle (``tests/oracle.py``): the certified
peaks are true suprema, never below an attained value and attained themselves.
"""

from __future__ import annotations

import numpy as np
import pytest
from oracle import shaped_oracle_peaks

from beztraj import kernel
from beztraj.errors import InputError
from beztraj.shapers import Shaper, make_shaper, reference_unit_shaped_peaks, unit_shaped_peaks
from beztraj.shaping import ShapedTrajectory
from beztraj.trajectory import BezierMotion

#: The C and numpy kernels run the same algorithm; they differ by rounding only
#: (the polynomial forms differ: a centred power basis in C, Bernstein in numpy).
_SAME_ALGORITHM_RTOL = 1e-12
#: The oracle's golden section locates each maximum to about 1e-14 relative.
_ORACLE_RTOL = 1e-12
_EDGES = [(0.0, 0.0), (0.75, 1.5), (0.0, 1.5), (0.75, 0.0), (0.0, 0.5), (0.375, 0.0)]


def _cases(n: int, seed: int) -> list[tuple[float, float, float, Shaper]]:
    """Random shapes (box edges included), durations and shapers whose copies overlap
    a little, much, barely (gap ~ T) or not at all (separate copies)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        m_t, m_p = _EDGES[k] if k < len(_EDGES) else (rng.uniform(0, 0.75), rng.uniform(0, 1.5))
        xi = [0.0, 0.03, float(rng.uniform(0.0, 0.9))][k % 3]
        shaper = make_shaper(["zv", "zvd"][k % 2], 1.0, xi)
        gap = shaper.times[1]
        ratio = [1e-3, 0.05, 0.5, 0.999, 1.0, 1.001, 3.0][k % 7] * np.exp(rng.uniform(-0.1, 0.1))
        if k % 7 == 4:
            ratio = 1.0  # gap == T exactly: the separate-copies branch's edge
        out.append((float(m_t), float(m_p), float(gap / ratio), shaper))
    return out


@pytest.mark.parametrize("refine", [True, False])
def test_compiled_equals_numpy_reference(refine: bool) -> None:
    worst = 0.0
    for m_t, m_p, duration, shaper in _cases(600, 1300):
        ours = unit_shaped_peaks(m_t, m_p, duration, shaper, refine=refine)
        ref = reference_unit_shaped_peaks(m_t, m_p, duration, shaper, refine=refine)
        assert np.all(ref > 0.0)
        worst = max(worst, float(np.max(np.abs(ours - ref) / ref)))
    assert worst <= _SAME_ALGORITHM_RTOL, worst


@pytest.mark.parametrize("seed", range(3))
def test_certified_peaks_against_a_dense_sampling_oracle(seed: int) -> None:
    for m_t, m_p, duration, shaper in _cases(28, 1310 + seed):
        certified = unit_shaped_peaks(m_t, m_p, duration, shaper)
        fast = unit_shaped_peaks(m_t, m_p, duration, shaper, refine=False)
        oracle = shaped_oracle_peaks(m_t, m_p, duration, shaper.amplitudes, shaper.times)
        case = (m_t, m_p, duration, shaper)
        # A supremum: never below a value the motion attains ...
        assert np.all(certified >= oracle * (1.0 - _ORACLE_RTOL)), case
        # ... and attained itself (the oracle finds every maximum).
        assert np.all(certified <= oracle * (1.0 + _ORACLE_RTOL)), case
        # The search's fast variant is a lower bound.
        assert np.all(fast <= certified), case


def test_shaped_trajectory_uses_the_compiled_peaks() -> None:
    shaper = make_shaper("zvd", 150.8, 0.03)
    motion = BezierMotion([0.0, 1.0], [0.8, 0.2], [0.3, 0.5], [0.4, 1.1], 0.9)
    shaped = ShapedTrajectory(motion, shaper)
    for k, dist in enumerate([0.8, 0.8]):
        unit = unit_shaped_peaks(float(motion.m_t[k]), float(motion.m_p[k]), 0.9, shaper)
        assert np.array_equal(shaped.certified_peaks[:, k], dist * unit)


def test_duration_search_is_feasible_and_tight() -> None:
    """The search returns a feasible duration with an infeasible one just below."""
    rng = np.random.default_rng(1320)
    for _ in range(20):
        m_t, m_p = rng.uniform(0.0, 0.75), rng.uniform(0.0, 1.5)
        dist, v, a, j = np.exp(rng.uniform(np.log([0.1, 0.1, 0.1, 0.5]), np.log([10, 2, 2, 10])))
        shaper = make_shaper(["zv", "zvd"][int(rng.integers(2))], rng.uniform(0.3, 30.0), 0.02)
        limits = np.array([[v], [a], [j]])
        plain = float(kernel.duration_from_peaks(kernel.normalized_peaks(m_t, m_p), dist, v, a, j))
        found, trials = kernel.shortest_shaped_duration(
            [m_t], [m_p], [dist], limits, shaper.amplitudes, shaper.times, (0.0, plain), plain
        )
        assert 0.0 < found <= plain and 2 <= trials <= 100

        def ratio(duration: float) -> float:
            unit = unit_shaped_peaks(m_t, m_p, duration, shaper)  # noqa: B023 (used at once)
            return float(np.max(dist * unit / limits[:, 0]))  # noqa: B023

        assert ratio(found) <= 1.0
        # (The shaped peaks are not monotone in T everywhere, but they are near the
        # limit: a duration a few tolerances shorter exceeds it.)
        assert ratio(found * (1.0 - 4e-12)) > 1.0


def test_too_many_impulses_is_refused_naming_the_shaper() -> None:
    shaper = Shaper("custom", tuple([1.0 / 17] * 17), tuple(0.01 * i for i in range(17)), 1.0, 0.0)
    with pytest.raises(ValueError, match="^shaper:"):
        unit_shaped_peaks(0.3, 0.4, 1.0, shaper)
    assert issubclass(InputError, ValueError)


def test_compiled_nelder_mead_is_scipys_step_for_step() -> None:
    """The planner's compiled Nelder-Mead against scipy's on the same objective: the
    same best shape and value to the bit, and the same evaluations and iterations."""
    from scipy.optimize import minimize

    rng = np.random.default_rng(1330)
    bounds = ((0.0, 0.75), (0.0, 1.5))
    for k in range(12):
        shaper = make_shaper(["zv", "zvd"][k % 2], rng.uniform(0.5, 200.0), rng.uniform(0, 0.1))
        dist, v, a, j = rng.uniform(0.1, 3.0), rng.uniform(0.5, 10), rng.uniform(0.5, 20), 50.0
        # Two objectives with the same (empty) history: each remembers its last answer.
        ours, theirs = (
            kernel.shaped_objective(dist, [v, a, j], shaper.amplitudes, shaper.times, bounds)
            for _ in range(2)
        )
        x0 = np.array([rng.uniform(0.0, 0.75), rng.uniform(0.0, 1.5)])
        if k == 0:
            x0[0] = 0.0  # a zero coordinate: scipy's initial step 0.00025
        ref = minimize(
            theirs,
            x0,
            method="Nelder-Mead",
            options={"xatol": 1e-7, "fatol": 1e-11, "maxiter": 300},
        )
        x, value, iterations = ours.minimize(x0, 1e-7, 1e-11, 300)
        assert tuple(ref.x) == x and ref.fun == value
        assert (ref.nit, ref.nfev) == (iterations, ours.calls)


@pytest.mark.parametrize(
    ("amplitudes", "times"),
    [
        ((float("nan"), 1.0), (0.0, 0.1)),
        ((0.5, 0.5), (0.0, float("inf"))),
        ((0.7, 0.7), (0.0, 0.1)),
        ((1.5, -0.5), (0.0, 0.1)),
        ((0.5, 0.5), (0.1, 0.0)),
        ((0.5, 0.5), (0.0, 0.0)),
        ((1.0,), (0.0, 0.1)),
    ],
)
def test_a_hand_built_shaper_is_validated(amplitudes: tuple, times: tuple) -> None:
    """A NaN amplitude got finite 'certified' peaks from C (numpy gave NaN)."""
    with pytest.raises(InputError, match="^shaper:"):
        Shaper("custom", amplitudes, times, 1.0, 0.0)


def test_unit_shaped_peaks_refuses_a_bad_duration_or_shape() -> None:
    zv = make_shaper("zv", 150.8, 0.03)
    for duration in (-1.0, 0.0, float("nan"), float("inf")):
        with pytest.raises(InputError, match="^duration:"):
            unit_shaped_peaks(0.3, 0.4, duration, zv)
    with pytest.raises(InputError, match="^shape:"):
        unit_shaped_peaks(float("nan"), 0.4, 1.0, zv)
