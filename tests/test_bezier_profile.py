import numpy as np
import oracle
import pytest

from beztraj import bezier_profile, timing

BOX_T = np.linspace(*bezier_profile.M_T_BOUNDS, 16)
BOX_P = np.linspace(*bezier_profile.M_P_BOUNDS, 16)


def test_position_matches_de_casteljau():
    t = np.linspace(0, 1, 257)
    for m_t, m_p in [(0.0, 0.0), (0.3, 0.5), (0.75, 1.5), (0.1, 1.2)]:
        np.testing.assert_allclose(
            bezier_profile.shape_derivatives(m_t, m_p, t, 0)[0],
            oracle.position(m_t, m_p, t),
            atol=1e-14,
        )


@pytest.mark.parametrize("m_t, m_p", [("1/5", "3/10"), ("3/5", "7/5"), ("3/4", "0"), ("0", "3/2")])
def test_chain_rule_against_exact_rational_polynomial(m_t, m_p):
    """Eq 11 (and Faa di Bruno to order 5) against exact rational arithmetic."""
    from fractions import Fraction

    poly = oracle.exact_position_poly(Fraction(m_t), Fraction(m_p))
    assert len(poly) - 1 <= 30  # u(t) is cubic: s(u(t)) has degree 30
    t = [Fraction(i, 40) for i in range(41)]
    ours = bezier_profile.shape_derivatives(
        float(Fraction(m_t)), float(Fraction(m_p)), [float(x) for x in t], 5
    )
    for order in range(6):
        ref = np.array([oracle.exact_derivative(poly, x, order) for x in t])
        # rounding of the Bernstein evaluation only: 1e-12 of the largest value
        np.testing.assert_allclose(ours[order], ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_end_conditions_are_exact():
    d = bezier_profile.shape_derivatives(
        BOX_T[:, None], BOX_P[None, :], np.array([[[0.0]], [[1.0]]])
    )
    assert np.all(d[0][0] == 0.0) and np.all(d[0][1] == 1.0)
    assert np.all(d[1:] == 0.0)


def test_symmetry_used_by_the_peak_search():
    t = np.linspace(0, 0.5, 50)
    d0 = bezier_profile.shape_derivatives(0.4, 0.9, t)
    d1 = bezier_profile.shape_derivatives(0.4, 0.9, 1 - t)
    np.testing.assert_allclose(d1[0], 1 - d0[0], atol=1e-14)
    for r, sign in ((1, 1), (2, -1), (3, 1)):
        np.testing.assert_allclose(d1[r], sign * d0[r], atol=1e-10 * np.abs(d0[r]).max())


def test_certified_peaks_equal_oracle_over_the_whole_box():
    """S1, S2, S3 equal the root-finding oracle to 1e-9 relative at 256 shapes."""
    mt, mp = np.meshgrid(BOX_T, BOX_P, indexing="ij")
    ours = bezier_profile.normalized_peaks(mt, mp)
    ref = np.array(
        [
            [oracle.peaks(a, b) for a, b in zip(ra, rb, strict=True)]
            for ra, rb in zip(mt, mp, strict=True)
        ]
    )
    ref = np.moveaxis(ref, -1, 0)
    # 1e-9: the certification tolerance; observed agreement is ~1e-10,
    # limited by the Chebyshev oracle's own rounding.
    np.testing.assert_allclose(ours, ref, rtol=1e-9)


def test_certified_peaks_never_below_dense_samples():
    rng = np.random.default_rng(7)
    m_t = rng.uniform(*bezier_profile.M_T_BOUNDS, 40)
    m_p = rng.uniform(*bezier_profile.M_P_BOUNDS, 40)
    ours = bezier_profile.normalized_peaks(m_t, m_p)
    t = np.linspace(0, 1, 20_001)
    dense = np.abs(bezier_profile.shape_derivatives(m_t[:, None], m_p[:, None], t)[1:]).max(axis=-1)
    assert np.all(ours >= dense * (1 - 1e-14))
    # and the grid is not hiding anything: samples get within 1e-6 of the supremum
    assert np.all(dense >= ours * (1 - 1e-6))


def test_monotone_inside_the_box_and_not_beyond():
    t = np.linspace(0, 1, 2001)
    for m_t in BOX_T:
        for m_p in BOX_P:
            assert bezier_profile.shape_derivatives(m_t, m_p, t, 1)[1].min() >= -1e-12
    # beyond the bounds of GUIDE erratum 3 the time law runs backwards
    assert bezier_profile.shape_derivatives(0.8, 0.5, 0.5, 1)[1] < 0.0


def test_duration_from_peaks_is_eq14():
    S = bezier_profile.normalized_peaks(0.27, 0.16)
    D, v, a, j = 2.0943951023931953, 5.0, 8.0, 20.0
    expected = max(D * S[0] / v, np.sqrt(D * S[1] / a), np.cbrt(D * S[2] / j))
    T = timing.duration_from_peaks(S, -D, v, a, j)
    assert T == pytest.approx(expected, rel=1e-13)
    assert T >= expected
    assert D * S[2] / T**3 <= j


def test_bracketing_grid_misses_no_maximum(monkeypatch):
    """The 32-cell grid gives the same suprema as an 8x finer grid on random shapes.

    A maximum the coarse grid failed to bracket would show up as a lower value.
    (Also checked offline on 206,000 shapes against 512 cells: within 3.4e-15.)
    """
    rng = np.random.default_rng(11)
    m_t = np.concatenate([rng.uniform(*bezier_profile.M_T_BOUNDS, 4000), [0.394158613815039]])
    m_p = np.concatenate([rng.uniform(*bezier_profile.M_P_BOUNDS, 4000), [0.25059706559655376]])
    coarse = bezier_profile.normalized_peaks(m_t, m_p)
    monkeypatch.setattr(bezier_profile, "_GRID_CELLS", 8 * bezier_profile._GRID_CELLS)
    bezier_profile._grid_time_law.cache_clear()
    try:
        fine = bezier_profile.normalized_peaks(m_t, m_p)
    finally:
        monkeypatch.undo()
        bezier_profile._grid_time_law.cache_clear()
    # rounding only: both refine the same maxima to machine precision
    np.testing.assert_allclose(coarse, fine, rtol=1e-13)


def test_two_maxima_near_the_middle_are_refined():
    """Velocity maxima at 1/2 +- 0.011 (inside the last cell): the start of the
    refinement must not sit on t = 1/2, where the slope vanishes by symmetry."""
    m_t, m_p = 0.394158613815039, 0.25059706559655376
    np.testing.assert_allclose(
        bezier_profile.normalized_peaks(m_t, m_p), oracle.peaks(m_t, m_p), rtol=1e-9
    )
