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
from beztraj.optimal.shaped import (
    cascade_jerk,
    convolve_impulses,
    moving_average,
    snap_cascade,
    zv_impulses,
)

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
# A window of 1.1e-10 s after a cruise of 1.5e11 s (ratio 1.4e21): double-double
# knot times (106 bits) lost 7e-12 of the last piece, and its jerk ended 7e-12 of
# the peak off zero.
FAR_WINDOW = (623380.740664182, 4.047531002453489e-06, 5.904264248536708e-05, 2.381048099679102e-05)
FAR_WINDOW_RAMP = 1.1083771349786795e-10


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
        (FAR_WINDOW, FAR_WINDOW_RAMP),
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


def _four_stage_cascade_time(d, v, a, j, s):
    """The 7-segment at the jerk limit moving-averaged over J/S (2J/S if its snap is over S)."""
    h, j0, _ = seven_segment(d, v, a, j)
    keep = h > 0.0
    for length in (j / s, 2.0 * j / s):
        out = moving_average(h[keep], j0[keep], length)
        if float(np.max(np.abs(out[2]))) <= s * (1.0 + 1e-12):
            return float(np.sum(out[0]))
    raise AssertionError("2 J / S exceeds the snap limit")


def _cascade_cases(count, seed):
    rng = np.random.default_rng(seed)
    return [tuple(10.0 ** rng.uniform(-6.0, 6.0, 5)) for _ in range(count)]


@pytest.mark.parametrize("case", _cascade_cases(150, 41))
def test_snap_cascade_is_within_its_limits_and_never_slower_than_the_four_stage_one(case):
    """The cascade at its best jerk: limits, rest to rest, no slower than at ``g = J``.

    The peaks are read off the segments (jerk piecewise linear: its extremes at the
    knots; snap constant per segment) and, for velocity and acceleration, integrated
    exactly in rationals at the knots and between them (acceleration piecewise
    quadratic: its extreme inside a segment where the jerk crosses zero).
    """
    d, v, a, j, s = case
    h, j0, sn = snap_cascade(d, v, a, j, s)
    assert np.all(h > 0.0)
    assert float(np.sum(h)) <= _four_stage_cascade_time(d, v, a, j, s) * (1.0 + 1e-15)
    assert float(np.max(np.abs(sn))) <= s * (1.0 + 1e-12)
    assert float(np.max(np.abs(np.r_[j0, j0 + sn * h]))) <= j * (1.0 + 1e-12)
    pos, vel, acc = Fraction(0), Fraction(0), Fraction(0)
    peak_v = peak_a = Fraction(0)
    for length, jerk, snap in zip(h.tolist(), j0.tolist(), sn.tolist(), strict=True):
        t, j_, s_ = Fraction(length), Fraction(jerk), Fraction(snap)
        if snap != 0.0 and 0.0 < -jerk / snap < length:
            peak_a = max(peak_a, abs(acc + j_ * (-j_ / s_) + s_ * (-j_ / s_) ** 2 / 2))
        pos += vel * t + acc * t**2 / 2 + j_ * t**3 / 6 + s_ * t**4 / 24
        vel += acc * t + j_ * t**2 / 2 + s_ * t**3 / 6
        acc += j_ * t + s_ * t**2 / 2
        peak_v, peak_a = max(peak_v, abs(vel)), max(peak_a, abs(acc))
    # Velocity never falls inside a move: its peak is at a knot where the
    # acceleration changes sign, or the cruise.
    assert float(peak_v) <= v * (1.0 + 1e-12)
    assert float(peak_a) <= a * (1.0 + 1e-12)
    assert abs(float(pos) - d) <= 1e-12 * d
    assert abs(float(vel)) <= 1e-12 * v and abs(float(acc)) <= 1e-12 * a


def test_snap_cascade_jerk_below_the_limit_when_j_over_s_is_long():
    """3e-5 at ``J / S = 100`` s: the cascade at ``g = J`` lasts 101 s, the best 5.26 s."""
    case = (2.9854403270498144e-05, 215388.9178892969, 0.526775016137809, 0.002359800843899196)
    snap = 2.3587333166013264e-05
    assert _four_stage_cascade_time(*case, snap) > 100.0
    g = cascade_jerk(*case, snap)
    assert g < case[3] / 10.0
    assert float(np.sum(snap_cascade(*case, snap)[0])) < 5.3
    # Where J / S is short the cascade keeps the jerk limit (Table 4's stage).
    assert cascade_jerk(0.8, 1.24, 6.0, 80.0, 5287.0) == 80.0


@pytest.mark.parametrize("stretch", [1.0, 1.5, 40.0])
def test_snap_cascade_of_a_duration_lasts_it_within_the_limits(stretch):
    d, v, a, j, s = 0.8, 1.24, 6.0, 80.0, 5287.0
    own = float(np.sum(snap_cascade(d, v, a, j, s)[0]))
    h, j0, sn = snap_cascade(d, v, a, j, s, own * stretch)
    assert abs(float(np.sum(h)) - own * stretch) <= 1e-15 * own * stretch * h.size
    assert float(np.max(np.abs(sn))) <= s * (1.0 + 1e-12)
    assert float(np.max(np.abs(np.r_[j0, j0 + sn * h]))) <= j * (1.0 + 1e-12)
    with pytest.raises(ValueError, match="below the cascade"):
        snap_cascade(d, v, a, j, s, own * (1.0 - 1e-9))
