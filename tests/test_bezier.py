import numpy as np
import pytest
from oracle import de_casteljau

from beztraj import bezier


@pytest.mark.parametrize("degree", [1, 4, 10])
def test_basis_partition_of_unity_and_de_casteljau(degree):
    rng = np.random.default_rng(degree)
    control = rng.normal(size=degree + 1)
    x = np.linspace(0.0, 1.0, 101)
    np.testing.assert_allclose(bezier.bernstein_basis(degree, x).sum(axis=-1), 1.0, atol=1e-14)
    np.testing.assert_allclose(bezier.evaluate(control, x), de_casteljau(control, x), atol=1e-13)


@pytest.mark.parametrize("order", [1, 2, 3, 4, 5])
def test_derivatives_match_finite_differences(order):
    rng = np.random.default_rng(order)
    control = rng.normal(size=11)
    x = np.linspace(0.1, 0.9, 9)
    h = 1e-3
    # central difference of the (order - 1)-th derivative: O(h^2) error
    lower = lambda y: bezier.evaluate(control, y, order - 1)  # noqa: E731
    fd = (lower(x + h) - lower(x - h)) / (2 * h)
    exact = bezier.evaluate(control, x, order)
    scale = np.abs(exact).max()
    # error bound: h^2/6 * max|f'''| of the lower derivative, a few times scale here
    np.testing.assert_allclose(fd, exact, atol=1e-4 * scale)


def test_elevation_keeps_the_curve():
    control = np.array([0.3, -1.0, 2.0, 0.5])
    x = np.linspace(0, 1, 33)
    np.testing.assert_allclose(
        bezier.evaluate(bezier.elevate(control, 9), x), bezier.evaluate(control, x), atol=1e-14
    )


def test_many_curves_at_once():
    rng = np.random.default_rng(3)
    control = rng.normal(size=(7, 5))
    x = rng.random((7, 12))
    out = bezier.evaluate(control, x, 2)
    assert out.shape == (7, 12)
    for i in range(7):
        np.testing.assert_allclose(out[i], bezier.evaluate(control[i], x[i], 2), atol=1e-12)
    stacked = bezier.derivatives(control, x, 6)
    assert stacked.shape == (7, 7, 12)
    assert np.all(stacked[5:] == 0.0)


def test_not_the_paper_matrix():
    """The monomial form rebuilt from binomials has +3150 where eq 7 prints -3150."""
    n = 10
    from math import comb

    # coefficient of u^6 (row 4 of M) multiplying P_4: C(10,4) C(6,2) (-1)^2
    assert comb(n, 4) * comb(n - 4, 2) * (-1) ** 2 == 3150
    x = np.linspace(0, 1, 11)
    control = np.zeros(11)
    control[4] = 1.0
    expected = comb(10, 4) * x**4 * (1 - x) ** 6
    np.testing.assert_allclose(bezier.evaluate(control, x), expected, atol=1e-14)
