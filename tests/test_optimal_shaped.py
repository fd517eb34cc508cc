"""Shaped profiles in segment form against exact rational arithmetic.

The oracle builds the same convolutions with :class:`fractions.Fraction`: the input
profile's float segment lengths are taken as exact rationals, the shifted knots are
sorted exactly, and the jerk at each piece's start is the exact mean (moving average)
or the exact weighted sum (impulse train) of the input jerk. Long moves with short
kernels are the hard case: absolute knot times of 1e5 s carry ``eps * 1e5`` s of
rounding, which a piece of 1e-4 s turns into a jerk error of 1e-7 of the peak.
"""

from fractions import Fraction

import numpy as np
import pytest

from beztraj.optimal.seven_segment import seven_segment
from beztraj.optimal.shaped import convolve_impulses, moving_average, zv_impulses

# A long, velocity-limited move with short jerk and snap ramps (seen in the
# snap-limited long run: D / V = 1e5 s, A / J = 2.5e-4 s, J / S = 1.6e-4 s).
LONG = (103950.76, 1.0, 0.76512, 3108.7)
LONG_RAMP = 1.5987e-4
# A window far shorter than its segments (a 7-segment at a jerk of 1.2e-4, ramps of
# 2.07 s, moving-averaged over 1.8e-9 s): the part of a window left in a segment,
# taken as the segment's length minus the window's start in it, lost ``eps * h / L``
# (1.2e-7) of the window's mean.
SHORT_WINDOW = (0.00214046002395863, 10.085183860919916, 2253.0078152914994, 1.2046825809009983e-4)
SHORT_WINDOW_RAMP = 1.8267563107755847e-09


def _exact_jerk(h, jerk0, snap, t):
    """The input jerk at exact time ``t`` (0 outside), right-continuous."""
    start = Fraction(0)
    for length, j, s in zip(h, jerk0, snap, strict=True):
        end = start + Fraction(length)
        if start <= t < end:
            return Fraction(j) + Fraction(s) * (t - start)
        start = end
    return Fraction(0)


def _exact_window_mean(h, jerk0, t, length):
    """(1/L) * integral of a bang-bang jerk over [t - L, t], exactly."""
    total = Fraction(0)
    start = Fraction(0)
    lo = t - length
    for seg, j in zip(h, jerk0, strict=True):
        end = start + Fraction(seg)
        overlap = min(end, t) - max(start, lo)
        if overlap > 0:
            total += Fraction(j) * overlap
        start = end
    return total / length


def _exact_events(h, shifts):
    knots = [Fraction(0)]
    for seg in h:
        knots.append(knots[-1] + Fraction(seg))
    return sorted({k + Fraction(s) for k in knots for s in shifts})


def _continuity(profile):
    h, j0, s = profile
    ends = j0 + s * h
    left = np.r_[0.0, ends]
    right = np.r_[j0, 0.0]
    return float(np.max(np.abs(left - right)))


@pytest.mark.parametrize(
    ("limits", "ramp"),
    [
        (LONG, LONG_RAMP),
        (SHORT_WINDOW, SHORT_WINDOW_RAMP),
        ((0.8, 1.24, 6.0, 80.0), 80.0 / 5287.0),
        ((2.0, 1.0, 1.0, 1.0), 3.0),
    ],
)
def test_moving_average_matches_exact_rationals(limits, ramp):
    seven = seven_segment(*limits)
    keep = seven[0] > 0.0
    h, j0 = seven[0][keep], seven[1][keep]
    out = moving_average(h, j0, ramp)
    J = limits[3]
    events = _exact_events(h, [0.0, ramp])
    lengths = [b - a for a, b in zip(events[:-1], events[1:], strict=True)]
    assert out[0].size == len(lengths)
    L = Fraction(ramp)
    for k, (start, length) in enumerate(zip(events[:-1], lengths, strict=True)):
        assert abs(Fraction(out[0][k]) - length) <= 4 * np.finfo(float).eps * length
        exact = _exact_window_mean(h, j0, start, L)
        assert abs(Fraction(out[1][k]) - exact) <= Fraction(1e-14) * J
    # The jerk is continuous and ends at rest to rounding of the peak jerk.
    assert _continuity(out) <= 1e-14 * J


@pytest.mark.parametrize(
    ("wn", "xi", "stack"),
    [(150.8, 0.03, 1), (2e4, 0.0, 1), (0.5, 0.1, 1), (7.893e-4, 0.059, 2), (0.5, 0.1, 3)],
)
def test_impulse_train_on_a_smooth_profile_matches_exact_rationals(wn, xi, stack):
    """Stacked shapers (a band's fallback) put copies' knots within ``eps * T`` of each
    other: a piece of 2.4e-13 s at 9000 s into the move must find its own segments."""
    seven = seven_segment(*LONG)
    keep = seven[0] > 0.0
    smooth = moving_average(seven[0][keep], seven[1][keep], LONG_RAMP)
    amplitudes, times = zv_impulses(wn, xi)
    for _ in range(stack - 1):
        smooth = convolve_impulses(*smooth, amplitudes, times)
    out = convolve_impulses(*smooth, amplitudes, times)
    J = LONG[3]
    events = _exact_events(smooth[0], times)
    lengths = [b - a for a, b in zip(events[:-1], events[1:], strict=True)]
    nonzero = [(s, x) for s, x in zip(events[:-1], lengths, strict=True) if x > 0]
    assert out[0].size == len(nonzero)
    for k, (start, length) in enumerate(nonzero):
        assert abs(Fraction(out[0][k]) - length) <= 4 * np.finfo(float).eps * length
        exact = sum(
            Fraction(a) * _exact_jerk(*smooth, start - Fraction(t))
            for a, t in zip(amplitudes, times, strict=True)
        )
        assert abs(Fraction(out[1][k]) - exact) <= Fraction(1e-13) * J
    assert _continuity(out) <= 1e-13 * J
