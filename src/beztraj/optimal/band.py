r"""A certified bound on a profile's residual over a whole frequency band, not only at samples.

The residual amplitude of a mode at frequency :math:`\omega` is :math:`R(\omega) =
|z(\omega)|/\omega_d` with :math:`z(\omega) = \int_0^T e^{\lambda (T-\tau)} a(\tau)\,d\tau`
and :math:`\lambda = \omega\mu`, :math:`\mu = -\xi + i\sqrt{1-\xi^2}`
(:mod:`beztraj.optimal.residual`; the damping ratio is the same across the band).
With ``s = T - tau``,

.. math:: \Big|\frac{d^2 z}{d\omega^2}\Big| = \Big|\mu^2\int_0^T s^2 e^{\lambda s}
          a(T - s)\,ds\Big| \le \int_0^T s^2 e^{-\xi\omega_{lo} s}\,|a(T-s)|\,ds = M_2

at every :math:`\omega \ge \omega_{lo}` (``|mu| = 1``, ``Re lambda = -xi omega``).
Between two samples :math:`\omega_k < \omega_{k+1}` (gap :math:`\Delta`), ``z`` differs
from its linear interpolant by at most :math:`M_2\Delta^2/8` (the interpolation error
of a vector-valued function, from its Green's function representation), and the
interpolant's modulus is at most :math:`\max(|z_k|, |z_{k+1}|)`; :math:`\omega_d` is
smallest at :math:`\omega_k`. Hence, for every :math:`\omega` of the gap,

.. math:: R(\omega) \le U_k = \frac{\max(|z_k|, |z_{k+1}|) + M_2\Delta^2/8}
          {\omega_k\sqrt{1-\xi^2}}.

Rounding in the evaluated ``|z_k|``: the closed form sums per-segment pieces of
modulus at most :math:`h_k(|j_{0,k}| + |\sigma_k| h_k/2)` (``|phi_1| <= 1``,
``|phi_2| <= 1/2`` when ``Re lambda <= 0``), so each ``|z_k|`` is raised by
``1e-9`` relative plus ``16 n eps`` times their sum over ``|lambda|``.

:math:`M_2` is bounded on :data:`SUBDIVISIONS` sub-intervals of every segment by the
largest ``|a|`` there (its ends and, with a snap, the extremum where the jerk crosses
zero) times the sub-interval's length times the largest weight :math:`s^2 e^{-cs}`
on it. :func:`band_certificate` starts from evenly spaced samples and
halves only the gaps whose :math:`U_k` exceeds the bound, until every gap is
certified or a sample itself exceeds the bound (a true violation, returned for the
planner's exchange of frequencies).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from beztraj.optimal.residual import modal_end_state, poles
from beztraj.optimal.segments import knot_states, knot_times

__all__ = ["BandCertificate", "band_certificate", "curvature_bound"]

FloatArray = NDArray[np.float64]

#: Sub-intervals per segment in the bound of :math:`M_2` (``|a|`` and the weight
#: ``s^2 e^{-cs}`` are taken at their largest on each).
SUBDIVISIONS = 16
#: Most halvings of a gap; each divides its interpolation term by 4.
MAX_HALVINGS = 30
#: Most frequencies one certificate evaluates (memory and time bound): a band that
#: needs more (a mode whose band spans thousands of the residual's oscillations,
#: with the residual close to its bound) is reported as not certified, and the
#: planner treats its open gaps as excess.
MAX_SAMPLES = 1 << 17
#: Relative allowance for rounding in ``M_2`` and in the evaluated ``|z|``.
_ROUNDING = 1e-9


@dataclass(frozen=True)
class BandCertificate:
    """The result of :func:`band_certificate`.

    Attributes
    ----------
    upper : float
        A certified upper bound of the residual amplitude over the whole band when
        ``excess`` is empty (else the largest sampled residual), position units.
    excess : ndarray, shape (k,)
        Sampled frequencies (rad/s) whose residual exceeds the bound; empty when the
        band is certified.
    samples : int
        Frequencies evaluated in all.
    """

    upper: float
    excess: FloatArray
    samples: int

    @property
    def certified(self) -> bool:
        """``True`` when the residual is below the bound at every frequency of the band."""
        return self.excess.size == 0


#: The last ``(arguments, certificate)`` of :func:`band_certificate`.
_LAST: list[tuple[tuple[object, ...], BandCertificate]] = []


def _weight_max(s0: FloatArray, s1: FloatArray, c: float) -> FloatArray:
    """``max s^2 e^{-c s}`` over ``[s0, s1]`` (increasing up to ``s = 2 / c``)."""
    if c <= 0.0:
        return s1 * s1
    peak = np.clip(2.0 / c, s0, s1)
    out: FloatArray = peak * peak * np.exp(-c * peak)
    return out


def curvature_bound(h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike, decay: float) -> float:
    r"""An upper bound :math:`M_2` of :math:`|d^2 z / d\omega^2|` over the band.

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (n,)
        The segments (:mod:`beztraj.optimal.segments`).
    decay : float
        :math:`c = \xi\omega_{lo} \ge 0`, 1/s: the smallest modal decay rate of the band.

    Returns
    -------
    float
        :math:`\int_0^T s^2 e^{-cs}|a(T - s)|\,ds`, bounded above (units/s · s²).

    Examples
    --------
    A jerk of 1 for 1 s (``a = t``), undamped: the integral is
    :math:`\int_0^1 s^2 (1 - s)\,ds = 1/12`.

    >>> m2 = curvature_bound([1.0], [1.0], [0.0], 0.0)
    >>> bool(1 / 12 <= m2 < 1.5 / 12)
    True
    """
    length = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    _, _, a, _ = knot_states(length, j0, s)
    frac = np.linspace(0.0, 1.0, SUBDIVISIONS + 1)
    tau = length[:, None] * frac[None, :]  # local times of the sub-interval ends
    acc = a[:-1, None] + j0[:, None] * tau + s[:, None] * tau * tau / 2.0
    peak = np.maximum(np.abs(acc[:, :-1]), np.abs(acc[:, 1:]))
    # |a| may peak inside a sub-interval where the jerk crosses zero (snap != 0).
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.where(s != 0.0, -j0 / np.where(s != 0.0, s, 1.0), -1.0)
    a_root = np.abs(a[:-1] + j0 * root + s * root * root / 2.0)
    holds = (root[:, None] > tau[:, :-1]) & (root[:, None] < tau[:, 1:])
    peak = np.where(holds, np.maximum(peak, a_root[:, None]), peak)
    t = knot_times(length)
    # Sub-interval k of segment i spans s in [T - t_i - tau_{k+1}, T - t_i - tau_k].
    start = np.maximum(t[-1] - t[:-1, None] - tau[:, 1:], 0.0)
    end = np.maximum(t[-1] - t[:-1, None] - tau[:, :-1], 0.0)
    weight = _weight_max(start, end, decay) * (end - start)
    return float(np.sum(peak * weight) * (1.0 + _ROUNDING))


def band_certificate(
    h: ArrayLike,
    jerk0: ArrayLike,
    snap: ArrayLike,
    low: float,
    high: float,
    damping_ratio: float,
    bound: float,
    points: int,
    rtol: float = 0.0,
) -> BandCertificate:
    r"""Certify ``R(omega) <= bound (1 + rtol)`` at every frequency of ``[low, high]``.

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (n,)
        The segments.
    low, high : float
        The band, rad/s, ``0 < low <= high``.
    damping_ratio : float
        :math:`\xi`, the same across the band.
    bound : float
        Residual amplitude bound, position units.
    points : int
        Evenly spaced samples to start from (``>= 2``).
    rtol : float
        Relative allowance on the bound.

    Returns
    -------
    BandCertificate

    Examples
    --------
    A jerk pulse whose acceleration is a triangle of base 2 s leaves no residual at
    1 Hz and little close to it:

    >>> cert = band_certificate([1.0, 1.0], [1.0, -1.0], [0.0, 0.0],
    ...                         0.99 * 2 * np.pi, 1.01 * 2 * np.pi, 0.0, 1e-3, 11)
    >>> cert.certified, bool(cert.upper <= 1e-3)
    (True, True)
    """
    length = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    # The last answer is kept (frozen): the planner certifies a grid profile when it
    # finds it and again as its result.
    key: tuple[object, ...] = (length.tobytes(), j0.tobytes(), s.tobytes())
    key += (low, high, damping_ratio, bound, points, rtol)
    if _LAST and _LAST[0][0] == key:
        return _LAST[0][1]
    cert = _certify(length, j0, s, low, high, damping_ratio, bound, points, rtol)
    cert.excess.flags.writeable = False
    _LAST[:] = [(key, cert)]
    return cert


def _certify(
    length: FloatArray,
    j0: FloatArray,
    s: FloatArray,
    low: float,
    high: float,
    damping_ratio: float,
    bound: float,
    points: int,
    rtol: float,
) -> BandCertificate:
    """:func:`band_certificate` (uncached)."""
    xi = float(damping_ratio)
    root = math.sqrt(1.0 - xi * xi)
    m2 = curvature_bound(length, j0, s, xi * low)
    limit = bound * (1.0 + rtol)
    pieces = float(np.sum(length * (np.abs(j0) + np.abs(s) * length / 2.0)))
    slack = 16.0 * length.size * np.finfo(np.float64).eps * pieces / low

    def modulus(w: FloatArray) -> FloatArray:
        """``|z|`` at the frequencies ``w``, raised by its rounding allowance."""
        out: FloatArray = (
            np.abs(modal_end_state(length, j0, s, poles(w, xi))) * (1.0 + _ROUNDING) + slack
        )
        return out

    freqs = np.linspace(low, high, max(int(points), 2))
    size = modulus(freqs)
    samples = freqs.size
    for _ in range(MAX_HALVINGS + 1):
        residual = size / (freqs * root)
        over = residual > limit
        if np.any(over):
            return BandCertificate(float(np.max(residual)), freqs[over], samples)
        gap = np.diff(freqs)
        upper = (np.maximum(size[:-1], size[1:]) + m2 * gap * gap / 8.0) / (freqs[:-1] * root)
        bad = np.nonzero(upper > limit)[0]
        if not bad.size:
            return BandCertificate(float(np.max(upper)), np.zeros(0), samples)
        mid = 0.5 * (freqs[bad] + freqs[bad + 1])
        if samples + mid.size > MAX_SAMPLES:
            break
        mid_size = modulus(mid)
        samples += mid.size
        freqs = np.insert(freqs, bad + 1, mid)
        size = np.insert(size, bad + 1, mid_size)
    # Not resolved: the middles of the gaps still open are the excess (the planner
    # adds them to its frequencies).
    return BandCertificate(float(np.max(upper)), mid, samples)
