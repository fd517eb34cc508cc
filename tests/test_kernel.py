"""The compiled kernel (beztraj.kernel, beztraj._ckernel) against the numpy reference
(beztraj.profile) and the independent oracle (tests/oracle.py)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import oracle
import pytest

from beztraj import _ckernel, kernel, timing
from beztraj import bezier_profile as profile

#: The issue's agreement of the compiled peaks with the numpy reference. Both locate
#: each maximum to 1e-9 in time (a value error ~1e-18) and evaluate it with a few
#: ulp of rounding, in different bases (Bernstein vs centred power form): ~1e-14.
PEAK_RTOL = 1e-12


def _box_edges(n=41):
    e = np.linspace(0.0, 1.0, n)
    t_hi, p_hi = profile.M_T_BOUNDS[1], profile.M_P_BOUNDS[1]
    m_t = np.concatenate([t_hi * e, t_hi * e, np.zeros(n), np.full(n, t_hi)])
    m_p = np.concatenate([np.zeros(n), np.full(n, p_hi), p_hi * e, p_hi * e])
    return m_t, m_p


def test_peaks_agree_with_numpy_on_random_shapes():
    rng = np.random.default_rng(20261215)
    m_t = rng.uniform(*profile.M_T_BOUNDS, 4000)
    m_p = rng.uniform(*profile.M_P_BOUNDS, 4000)
    np.testing.assert_allclose(
        kernel.normalized_peaks(m_t, m_p), profile.normalized_peaks(m_t, m_p), rtol=PEAK_RTOL
    )


def test_peaks_agree_with_numpy_on_the_box_edges_and_corners():
    m_t, m_p = _box_edges()
    np.testing.assert_allclose(
        kernel.normalized_peaks(m_t, m_p), profile.normalized_peaks(m_t, m_p), rtol=PEAK_RTOL
    )


def test_peaks_near_the_box_ends_where_grid_slopes_vanish():
    # Large m_t puts the jerk's maximum in the first grid cell (t < 1/64), where
    # s''' = 0 at t = 0 by eq 12; a rounding sign there once hid the bracket.
    m_t = np.linspace(0.70, 0.75, 60)
    m_p = np.linspace(0.7, 1.5, 60)
    grid_t, grid_p = np.meshgrid(m_t, m_p)
    np.testing.assert_allclose(
        kernel.normalized_peaks(grid_t, grid_p),
        profile.normalized_peaks(grid_t, grid_p),
        rtol=PEAK_RTOL,
    )


@pytest.mark.parametrize(
    "m_t, m_p", [(0.0, 0.0), (0.75, 1.5), (0.3, 0.5), (0.7355, 0.9564), (0.0048, 0.3464)]
)
def test_peaks_against_the_independent_oracle(m_t, m_p):
    # The oracle's roots come from a colleague matrix: ~1e-10 relative.
    np.testing.assert_allclose(kernel.normalized_peaks(m_t, m_p), oracle.peaks(m_t, m_p), rtol=1e-9)


def test_peaks_broadcast_and_keep_the_shape():
    out = kernel.normalized_peaks(np.full((2, 3), 0.3), 0.5)
    assert out.shape == (3, 2, 3)
    assert np.all(out == out[:, :1, :1])


def test_local_maxima_are_attained_and_below_the_peaks():
    peaks, orders, times, values = _ckernel.local_maxima(0.3, 0.5)
    assert orders[:3] == [1, 2, 3]
    for order, t, value in zip(orders, times, values, strict=True):
        d = profile.shape_derivatives(0.3, 0.5, t, 3)[order]
        assert value == pytest.approx(abs(float(d)), rel=1e-13)
        assert value <= peaks[order - 1]


def test_shape_derivatives_agree_with_exact_rational_arithmetic():
    poly = oracle.exact_position_poly(Fraction(3, 5), Fraction(7, 5))
    t = np.linspace(0.0, 1.0, 41)
    out = np.empty((6, t.size))
    _ckernel.shape_derivatives(np.full(t.size, 0.6), np.full(t.size, 1.4), t, 5, out)
    for order in range(6):
        ref = np.array([oracle.exact_derivative(poly, Fraction(x), order) for x in t.tolist()])
        np.testing.assert_allclose(out[order], ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_cbrt_is_faithful():
    rng = np.random.default_rng(7)
    x = np.concatenate([10.0 ** rng.uniform(-30, 30, 2000), rng.uniform(0.5, 4.0, 2000)])
    y = kernel.cbrt(x)
    for xi, yi in zip(x.tolist(), y.tolist(), strict=True):
        below, above = np.nextafter(yi, 0.0), np.nextafter(yi, np.inf)
        # x lies strictly between the cubes of y's neighbours: error < 1 ulp.
        assert Fraction(below) ** 3 < Fraction(xi) < Fraction(above) ** 3


def test_cbrt_is_exact_under_scaling_by_powers_of_eight():
    rng = np.random.default_rng(8)
    x = rng.uniform(1e-3, 1e3, 5000)
    y = kernel.cbrt(x)
    for k in (-40, -7, -1, 1, 5, 40):
        assert np.array_equal(kernel.cbrt(x * 8.0**k), y * 2.0**k), k
    assert np.array_equal(kernel.cbrt(-x), -y)
    assert kernel.cbrt([0.0, 27.0]).tolist() == [0.0, 3.0]


def test_duration_matches_eq_14_in_numpy_and_scales_by_powers_of_two():
    rng = np.random.default_rng(9)
    peaks = profile.normalized_peaks(rng.uniform(0, 0.75, 500), rng.uniform(0, 1.5, 500))
    d, v, a, j = (10.0 ** rng.uniform(-2, 2, 500) for _ in range(4))
    ours = kernel.duration_from_peaks(peaks, d, v, a, j)
    terms = [d * peaks[0] / v, np.sqrt(d * peaks[1] / a), np.cbrt(d * peaks[2] / j)]
    ref = np.maximum.reduce(terms) * (1.0 + 1e-14)
    # Only the cube roots may differ, by < 1 ulp each.
    np.testing.assert_allclose(ours, ref, rtol=4e-16)
    k, s = 2.0**5, 2.0**-3
    scaled = kernel.duration_from_peaks(peaks, d * k, v * k / s, a * k / s**2, j * k / s**3)
    assert np.array_equal(scaled, ours * s)
    assert kernel.duration_from_peaks(peaks[:, :1], 0.0, 1.0, 1.0, 1.0).tolist() == [0.0]


def test_eq_14_has_one_implementation():
    # timing (every runtime path's eq 14) computes its terms in the kernel, and its
    # duration equals the compiled solver's C routine to the bit.
    rng = np.random.default_rng(10)
    peaks = kernel.normalized_peaks(rng.uniform(0, 0.75, 300), rng.uniform(0, 1.5, 300))
    d, v, a, j = (10.0 ** rng.uniform(-3, 3, 300) for _ in range(4))
    terms = timing.limit_terms(peaks, d, v, a, j)
    assert np.array_equal(terms[2], kernel.cbrt(d * peaks[2] / j))
    assert np.array_equal(terms[:2], np.stack([d * peaks[0] / v, np.sqrt(d * peaks[1] / a)]))
    assert np.array_equal(
        timing.duration_from_peaks(peaks, d, v, a, j), kernel.duration_from_peaks(peaks, d, v, a, j)
    )
    assert np.array_equal(timing.time_scales(d, v, a, j)[2], kernel.cbrt(d / j))


def test_round_up_is_one_constant():
    assert kernel.DURATION_ROUND_UP == timing.DURATION_ROUND_UP == 1.0 + 1e-14


def test_shaped_peaks_agree_with_the_numpy_formula():
    from beztraj.shapers import make_shaper, shaped_peaks

    for name in ("zv", "zvd"):
        shaper = make_shaper(name, 150.8, 0.03)
        for m_t, m_p, duration in [(0.3, 0.4, 1.0), (0.7, 1.2, 0.35), (0.05, 0.1, 2.5)]:
            t = np.linspace(0.0, duration + shaper.delay, 1500)
            total = np.zeros((3, t.size))
            for amp, shift in zip(shaper.amplitudes, shaper.times, strict=True):
                t_r = (t - shift) / duration
                inside = (t_r > 0.0) & (t_r < 1.0)
                d = profile.shape_derivatives(m_t, m_p, np.clip(t_r, 0.0, 1.0), max_order=3)[1:]
                total += amp * np.where(inside, d, 0.0)
            ref = np.abs(total).max(axis=1) * duration ** -np.arange(1.0, 4.0)
            ours = shaped_peaks(m_t, m_p, duration, shaper, n_samples=1500)
            np.testing.assert_allclose(ours, ref, rtol=1e-12)


def test_motion_derivatives_agree_with_numpy_and_rest_exactly_outside():
    rng = np.random.default_rng(13)
    m_t, m_p = rng.uniform(0, 0.75, 7), rng.uniform(0, 1.5, 7)
    t = np.concatenate([[-0.5, 0.0, 1.0, 1.5], rng.uniform(0, 1, 200)])[:, None]
    ours = kernel.motion_derivatives(m_t, m_p, t)
    ref = profile.shape_derivatives(m_t, m_p, np.clip(t, 0.0, 1.0), max_order=3)
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    assert np.all(ours[0, :2] == 0.0) and np.all(ours[0, 2:4] == 1.0)
    assert np.all(ours[1:, :4] == 0.0)
