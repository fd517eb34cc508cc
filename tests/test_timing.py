"""Eq 14 in one place (timing) and time synchronization along an axis (sync)."""

import math

import numpy as np
import pytest

from beztraj import timing
from beztraj.errors import InputError
from beztraj.sync import time_synchronize


def test_time_scales_and_terms_are_eq14():
    rng = np.random.default_rng(14)
    d, v, a, j = (rng.uniform(0.1, 5.0, 20) for _ in range(4))
    s = rng.uniform(1.0, 30.0, (3, 20))
    scales = timing.time_scales(d, v, a, j)
    terms = timing.limit_terms(s, -d, v, a, j)  # the sign of D does not matter
    for k in range(20):
        c = (d[k] / v[k], math.sqrt(d[k] / a[k]), (d[k] / j[k]) ** (1.0 / 3.0))
        np.testing.assert_allclose(scales[:, k], c, rtol=1e-15)
        want = (c[0] * s[0, k], c[1] * math.sqrt(s[1, k]), c[2] * s[2, k] ** (1.0 / 3.0))
        np.testing.assert_allclose(terms[:, k], want, rtol=1e-14)
    durations = timing.duration_from_peaks(s, d, v, a, j)
    np.testing.assert_array_equal(durations, terms.max(axis=0) * timing.DURATION_ROUND_UP)
    assert np.all(durations > terms.max(axis=0))  # rounded up, never down


@pytest.mark.parametrize("n_dof", [3, 100])  # the float path and the array path
def test_time_synchronize_along_an_axis_equals_row_by_row(n_dof):
    rng = np.random.default_rng(n_dof)
    durations = rng.uniform(0.0, 2.0, (7, n_dof))
    durations[2] = 0.0  # a problem where no joint moves
    durations[4, 1] = 0.0  # a stationary joint
    duration, factors = time_synchronize(durations, axis=-1)
    for i in range(7):
        t_i, c_i = time_synchronize(durations[i])
        assert duration[i] == t_i
        np.testing.assert_array_equal(factors[i], c_i)
    t_cols, c_cols = time_synchronize(durations.T, axis=0)
    np.testing.assert_array_equal(t_cols, duration)
    np.testing.assert_array_equal(c_cols, factors.T)
    assert not factors.flags.writeable


@pytest.mark.parametrize("bad", [math.nan, math.inf, -1.0])
def test_time_synchronize_along_an_axis_refuses_bad_durations(bad):
    durations = np.ones((3, 4))
    durations[1, 2] = bad
    with pytest.raises(InputError, match="joint_durations"):
        time_synchronize(durations, axis=-1)
