"""The shipped table of optimal shapes: reproducible, and the table path is exact.

The table only chooses where the local search starts; these tests check that the
result is the one of the full multi-start direct solve (to 1e-9 relative in
duration), also in cells crossed by a basin switch, and that the shipped file is
what ``benchmarks/build_exact_table.py`` produces.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from beztraj import bezier_profile
from beztraj.solvers import exact

#: Table path and direct solve converge to the same minimum; both stop far below
#: this (the SLP's stopping radius is 1e-9 in shape), so 1e-9 is a strict bound.
AGREE_RTOL = 1e-9
#: Shapes regenerated on the same code: identical up to rounding.
NODE_ATOL = 1e-9
BUILD_SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "build_exact_table.py"


def build_script():
    """The table's build script (a build-time tool, not part of the package)."""
    spec = importlib.util.spec_from_file_location("build_exact_table", BUILD_SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def mixed_mask(coeffs):
    """Columns of ``coeffs`` (3, M) where no single-limit certificate holds."""
    c = coeffs / coeffs.max(axis=0)
    terms = exact.data.single_term_powers()[:, :, None] * c[None]
    own = terms[[0, 1, 2], [0, 1, 2]]
    ok = (terms <= own[:, None, :]).all(axis=1) & (c > 0.0)
    return ~ok.any(axis=0)


def mixed(coeffs):
    return coeffs[:, mixed_mask(coeffs)]


def duration(coeffs, peaks):
    return exact.shape_costs(peaks, coeffs).max(axis=0)


def corner_spread(x, z):
    """Largest distance between the optimal shapes at the corners of each cell."""
    shapes = exact.data.table_shapes()
    nx, nz = exact.data.table_nodes()
    i = np.clip(np.searchsorted(nx, x, side="right") - 1, 0, nx.size - 2)
    k = np.clip(np.searchsorted(nz, z, side="right") - 1, 0, nz.size - 2)
    c = np.stack([shapes[i, k], shapes[i + 1, k], shapes[i, k + 1], shapes[i + 1, k + 1]], 1)
    return np.linalg.norm(c[:, :, None] - c[:, None], axis=-1).max(axis=(1, 2))


def test_shipped_table_is_reproducible():
    shapes = exact.data.table_shapes()
    nx, nz = exact.data.table_nodes()
    assert shapes.shape == (nx.size, nz.size, 2) and shapes.nbytes < 1_000_000
    rng = np.random.default_rng(11)
    # a sample of nodes, most of them mixed-regime (direct solve), a few certified
    xx, zz = np.meshgrid(np.arange(nx.size), np.arange(nz.size), indexing="ij")
    coeffs = exact.table_node_coefficients(nx[xx.ravel()], nz[zz.ravel()])
    is_mixed = mixed_mask(coeffs)
    pick = np.concatenate(
        [
            rng.choice(np.flatnonzero(is_mixed), 16, replace=False),
            rng.choice(np.flatnonzero(~is_mixed), 4, replace=False),
        ]
    )
    again, _ = exact.minimize_shapes(coeffs[:, pick], table=False)
    np.testing.assert_allclose(again, shapes.reshape(-1, 2)[pick], rtol=0, atol=NODE_ATOL)


@pytest.fixture(scope="module")
def sample():
    """Random mixed problems inside the table, a third of them in basin-switch cells."""
    rng = np.random.default_rng(2026)
    x = rng.uniform(0.0, 1.0, 6000)
    z = exact.data.TABLE_Z_MIN * rng.uniform(0.0, 1.0, 6000) ** 2
    c = exact.table_node_coefficients(x, z)
    keep = mixed_mask(c)
    c, x, z = c[:, keep], x[keep], z[keep]
    switch = corner_spread(x, z) > exact.table.SAME_BASIN
    # physical units as well: (|D|/v, sqrt(|D|/a), cbrt(|D|/j)) of random joints
    n = 3000
    d = np.abs(rng.uniform(-np.pi, np.pi, n) - rng.uniform(-np.pi, np.pi, n))
    v, a, j = rng.uniform(0.5, 10, n), rng.uniform(0.5, 20, n), rng.uniform(0.5, 100, n)
    phys = mixed(np.stack([d / v, np.sqrt(d / a), np.cbrt(d / j)]))[:, :100]
    return np.concatenate([c[:, ~switch][:, :150], c[:, switch][:, :100], phys], axis=1), switch


def test_table_path_agrees_with_the_direct_solve(sample):
    coeffs, switch = sample
    assert coeffs.shape[1] >= 300 and switch.sum() >= 100
    x, z = exact.table_coordinates(coeffs)
    assert np.all((z >= exact.data.TABLE_Z_MIN) & (z <= 0.0))  # all take the table path
    fast_shapes, fast_peaks = exact.minimize_shapes(coeffs)
    slow_shapes, slow_peaks = exact.minimize_shapes(coeffs, table=False)
    fast, slow = duration(coeffs, fast_peaks), duration(coeffs, slow_peaks)
    np.testing.assert_allclose(fast, slow, rtol=AGREE_RTOL, atol=0)
    # certified: the reported peaks are the kernel's at the returned shapes
    np.testing.assert_array_equal(
        fast_peaks, bezier_profile.normalized_peaks(fast_shapes[:, 0], fast_shapes[:, 1])
    )


def test_table_path_is_cheaper(sample, piece_rows):
    coeffs = sample[0][:, :120]
    rows = piece_rows
    exact.minimize_shapes(coeffs)
    fast = sum(rows)
    rows.clear()
    exact.minimize_shapes(coeffs, table=False)
    # deterministic work count (shape evaluations), not a timing: >= 3x fewer
    assert 3 * fast <= sum(rows)


def test_outside_the_table_is_the_direct_solve():
    # velocity+acceleration with a negligible jerk term: z < _TABLE_Z_MIN
    coeffs = np.array([[1.0, 1.0], [0.6, 0.62], [1e-3, 0.0]])
    _, z = exact.table_coordinates(coeffs)
    assert np.all(z < exact.data.TABLE_Z_MIN)
    assert mixed(coeffs).shape[1] == 2
    a = exact.minimize_shapes(coeffs)
    b = exact.minimize_shapes(coeffs, table=False)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


def test_shipped_single_term_minimizers_are_reproducible():
    """The shipped minimizers of S1, S2, S3 alone equal a fresh multi-start solve,
    and the peaks used with them are recomputed by the current kernel."""
    shipped, peaks = exact.single_term_minimizers()
    np.testing.assert_allclose(
        build_script().solve_single_term_minimizers(), shipped, rtol=0, atol=1e-9
    )
    np.testing.assert_array_equal(
        peaks, bezier_profile.normalized_peaks(shipped[:, 0], shipped[:, 1])
    )
