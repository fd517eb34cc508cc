r"""A band's frequency sets: the rows of the LP and the program, the certificate, the exchange.

A band enters the grid LP (:mod:`beztraj.optimal.lp`) and the switch-time program
(:mod:`beztraj.optimal.switch_program`) at :data:`BAND_POINTS` frequencies
(:func:`mode_rows`). A profile is certified over the whole band
(:func:`band_excess`, :func:`beztraj.optimal.band.band_certificate`); where it is
not, :func:`add_worst` adds the local maxima of its residual over a set about 130
times denser (the exchange of :mod:`beztraj.optimal.vibration`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from beztraj._types import FloatArray, Profile
from beztraj.modes import Mode
from beztraj.optimal.band import band_certificate
from beztraj.optimal.lp import ModeRows
from beztraj.optimal.residual import poles, residual_amplitude

__all__ = [
    "BAND_CERTIFICATE_POINTS",
    "BAND_CHECK_POINTS",
    "BAND_POINTS",
    "add_worst",
    "band_excess",
    "mode_rows",
]


#: Frequencies per band in the LP and the nonlinear program.
BAND_POINTS = 31
#: Frequencies per band where the exchange looks for the worst ones (about 130 times
#: denser than the program's set; spacing 5e-5 of the band for +-10 %).
BAND_CHECK_POINTS = 4001
#: Evenly spaced frequencies the band certificate starts from; it halves the gaps
#: it cannot certify yet (:mod:`beztraj.optimal.band`).
BAND_CERTIFICATE_POINTS = 1001
#: The exchange adds every local maximum of the residual over the dense set within
#: this relative distance of the bound (or above it).
EXCHANGE_NEAR = 0.05
#: A band's residual may exceed its bound by this relative amount (rounding only).
BAND_RTOL = 1e-9


def mode_rows(modes: Sequence[Mode], max_acceleration: float, points: int) -> list[ModeRows]:
    """Each mode's rows: a nominal mode's pole, or a band's ``points`` poles and its bound.

    ``max_acceleration`` (``A``) scales a band's bound
    (:meth:`beztraj.modes.Mode.residual_bound`).
    """
    rows = []
    for m in modes:
        lam = poles(m.band_frequencies(points), m.damping_ratio)
        bound = None if m.is_nominal else m.residual_bound(max_acceleration)
        rows.append(ModeRows(lam, bound))
    return rows


def band_excess(
    profile: Profile, modes: Sequence[Mode], max_acceleration: float
) -> list[FloatArray]:
    """Per band mode: frequencies where the residual is not certified below the bound.

    Empty arrays when every band holds at every frequency, not only at samples
    (:func:`beztraj.optimal.band.band_certificate`).
    """
    out = []
    for m in modes:
        if m.is_nominal:
            continue
        low, high = m.band
        cert = band_certificate(
            *profile,
            low,
            high,
            m.damping_ratio,
            m.residual_bound(max_acceleration),
            BAND_CERTIFICATE_POINTS,
            BAND_RTOL,
        )
        out.append(cert.excess)
    return out


def add_worst(
    rows: list[ModeRows],
    profile: Profile,
    modes: Sequence[Mode],
    excess: list[FloatArray],
    a_max: float,
) -> list[ModeRows]:
    """Rows for the worst violating check frequencies of each band (the exchange)."""
    band_modes = [m for m in modes if not m.is_nominal]
    out = list(rows)
    for m, freqs in zip(band_modes, excess, strict=True):
        if freqs.size:
            dense = m.band_frequencies(BAND_CHECK_POINTS)
            r = residual_amplitude(*profile, dense, m.damping_ratio)
            bound = m.residual_bound(a_max)
            peak = np.r_[False, (r[1:-1] >= r[:-2]) & (r[1:-1] >= r[2:]), False]
            peak[[0, -1]] = [r[0] >= r[1], r[-1] >= r[-2]]
            worst = dense[peak & (r > bound * (1.0 - EXCHANGE_NEAR))]
            out.append(ModeRows(poles(worst, m.damping_ratio), bound))
    return out
