"""The band certificate: a bound on the residual between frequency samples, checked densely.

The oracle is the residual amplitude evaluated on a frequency set far denser than the
certificate's (and, for the curvature bound, second differences of the modal end
state): a certified upper bound must never be below a dense sample, and a profile
that exceeds its bound only between coarse samples must not be certified.
"""

import numpy as np
import pytest

from beztraj.modes import Mode
from beztraj.optimal.band import band_certificate, curvature_bound
from beztraj.optimal.residual import modal_end_state, poles, residual_amplitude
from beztraj.optimal.seven_segment import seven_segment
from beztraj.optimal.shaped import convolve_impulses, moving_average, zv_impulses
from beztraj.optimal.vibration import solve_joint_detailed

D, V, A, J = 0.8, 1.24, 6.0, 80.0
WN, XI = 150.8, 0.03


def _dense_residual(profile, low, high, count, xi):
    """The residual amplitude on ``count`` even frequencies, in chunks (memory)."""
    freqs = np.linspace(low, high, count)
    return np.concatenate(
        [
            residual_amplitude(*profile, part, xi)
            for part in np.array_split(freqs, count // 5000 + 1)
        ]
    )


def _profiles():
    """Bang-bang, shaped and snap-limited profiles (jerk linear inside segments)."""
    seven = seven_segment(D, V, A, J)
    shaped = convolve_impulses(*seven, *zv_impulses(WN, XI))
    smooth = moving_average(seven[0], seven[1], J / 5287.0)
    return {"seven": seven, "zv": shaped, "smooth": smooth}


@pytest.mark.parametrize("name", ["seven", "zv", "smooth"])
@pytest.mark.parametrize("xi", [0.0, 0.03, 0.1])
def test_curvature_bound_exceeds_second_differences(name, xi):
    profile = _profiles()[name]
    low, high = 0.9 * WN, 1.1 * WN
    m2 = curvature_bound(*profile, xi * low)
    freqs = np.linspace(low, high, 20001)
    z = modal_end_state(*profile, poles(freqs, xi))
    step = freqs[1] - freqs[0]
    second = np.abs(z[2:] - 2.0 * z[1:-1] + z[:-2]) / step**2
    # Loose (it bounds |a| under an oscillating integral) but a bound.
    assert second.max() <= m2 < np.inf


@pytest.mark.parametrize("name", ["seven", "zv", "smooth"])
@pytest.mark.parametrize("xi", [0.0, 0.05])
def test_certified_upper_bound_is_above_every_dense_sample(name, xi):
    profile = _profiles()[name]
    low, high = 0.9 * WN, 1.1 * WN
    dense = _dense_residual(profile, low, high, 200001, xi).max()
    # A bound just above the true supremum: certified only by refining near the peaks.
    cert = band_certificate(*profile, low, high, xi, dense * (1.0 + 1e-4), 11)
    assert cert.certified
    assert dense <= cert.upper <= dense * (1.0 + 1e-4)
    assert cert.samples > 11


def test_excess_between_coarse_samples_is_found():
    # A band around one lobe of the 7-segment's residual, sampled at its two ends
    # only; the bound sits above both yet below the lobe's peak: a sampled check
    # would pass.
    profile = _profiles()["seven"]
    wide = np.linspace(0.5 * WN, 1.5 * WN, 100001)
    r = residual_amplitude(*profile, wide, XI)
    inner = np.nonzero((r[1:-1] > r[:-2]) & (r[1:-1] > r[2:]))[0] + 1
    peak = inner[np.argmax(r[inner])]
    low, high = wide[peak] - 0.02 * WN, wide[peak] + 0.02 * WN
    ends = residual_amplitude(*profile, [low, high], XI)
    bound = 0.5 * (ends.max() + r[peak])
    assert ends.max() < bound < r[peak]
    cert = band_certificate(*profile, low, high, XI, bound, 2)
    assert not cert.certified
    assert np.all(residual_amplitude(*profile, cert.excess, XI) > bound)


def test_table4_band_solution_is_certified_over_the_whole_band():
    mode = Mode(WN, XI, tolerance=0.1)
    seg = solve_joint_detailed(D, V, A, J, modes=[mode]).segments
    bound = mode.residual_bound(A)
    low, high = mode.band
    cert = band_certificate(seg.h, seg.jerk0, seg.snap, low, high, XI, bound, 1001)
    assert cert.certified and cert.upper <= bound
    dense = _dense_residual((seg.h, seg.jerk0, seg.snap), low, high, 400001, XI)
    assert dense.max() <= cert.upper


def test_certificate_remembers_only_the_same_question():
    """The last certificate is reused only for the same profile and band arguments."""
    profile = seven_segment(D, V, A, J)
    args = (0.9 * WN, 1.1 * WN, XI)
    bound = 2e-6  # the 7-segment leaves 15 um at 0.9 wn: not certified
    first = band_certificate(*profile, *args, bound, 1001, 1e-9)
    assert not first.certified
    assert band_certificate(*profile, *args, bound, 1001, 1e-9) is first
    loose = band_certificate(*profile, *args, 1.0, 1001, 1e-9)  # another bound
    assert loose.certified and loose is not first
    moved = (profile[0] * (1.0 + 1e-15), *profile[1:])  # another profile
    assert band_certificate(*moved, *args, 1.0, 1001, 1e-9) is not loose
    with pytest.raises(ValueError):
        first.excess[0] = 0.0  # frozen: a caller cannot change the kept answer
