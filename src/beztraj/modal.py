r"""Exact response of one complex modal coordinate to a piecewise-linear input.

The kernels of :mod:`beztraj.vibration` (the flexible base, eq 21-22) and of the
optimal family's residual computations: the phi-functions of exponential integrators
and the first-order-hold recurrence of :math:`z' = \lambda z + f`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from beztraj._types import FloatArray

__all__ = ["modal_response_foh", "phi12"]

#: Largest decay ``-log |P|`` inside one block of the summation (``exp(-500)`` is far
#: from the underflow of ``exp(-745)``; its inverse far from overflow).
_BLOCK_DECAY = 500.0

ComplexArray = NDArray[np.complex128]

#: Below this |x|, phi-functions use their Taylor series (no cancellation).
_PHI_SERIES_RADIUS = 0.5
#: Most terms of that series: at ``|x| = 0.5`` the 16th term is below 2**-60.
_PHI_SERIES_TERMS = 20


def phi12(x: ComplexArray) -> tuple[ComplexArray, ComplexArray]:
    r"""The phi-functions :math:`\varphi_1 = (e^x - 1)/x`, :math:`\varphi_2 = (e^x - 1 - x)/x^2`.

    Taylor series near 0 (no cancellation), direct formula elsewhere; shape of ``x``.
    """
    small = np.abs(x) < _PHI_SERIES_RADIUS
    xs = np.where(small, x, 0.0)
    phi1 = np.zeros_like(x)
    phi2 = np.zeros_like(x)
    term1 = np.ones_like(x)  # x^n / (n + 1)!
    term2 = np.full_like(x, 0.5)  # x^n / (n + 2)!
    for n in range(_series_terms(float(np.max(np.abs(xs), initial=0.0)))):
        phi1 = phi1 + term1
        phi2 = phi2 + term2
        term1 = term1 * xs / (n + 2)
        term2 = term2 * xs / (n + 3)
    xl = np.where(small, 1.0, x)
    with np.errstate(all="ignore"):
        em1 = np.exp(xl) - 1.0
        phi1 = np.where(small, phi1, em1 / xl)
        phi2 = np.where(small, phi2, (em1 - xl) / xl**2)
    return phi1, phi2


def _series_terms(radius: float) -> int:
    """Terms of the phi series for ``|x| <= radius``: the first omitted term < 2**-60.

    The omitted tail is below twice that term (its ratio is ``|x| / (n + 2) <= 1/4``),
    so the sum is exact to rounding; at most :data:`_PHI_SERIES_TERMS` terms.

    Examples
    --------
    >>> _series_terms(0.0), _series_terms(0.006), _series_terms(0.5)
    (1, 7, 16)
    """
    term = 1.0  # radius**n / (n + 1)!
    for n in range(_PHI_SERIES_TERMS):
        if term < 2.0**-60:
            return max(n, 1)
        term *= radius / (n + 2)
    return _PHI_SERIES_TERMS


def modal_response_foh(t: FloatArray, f: FloatArray, pole: complex) -> ComplexArray:
    r"""Exact solution of :math:`z' = \lambda z + f`, ``z(t[0]) = 0``, for piecewise-linear ``f``.

    On each step ``h`` the first-order hold gives
    :math:`z_{k+1} = e^{\lambda h} z_k + h(\varphi_1 - \varphi_2) f_k + h\varphi_2 f_{k+1}`,
    exact when ``f`` is linear on the step. The recurrence is solved in closed form
    with a cumulative product (``z_n = P_n \sum_k w_k / P_{k+1}``), so the whole
    response is vectorized.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Nondecreasing times, s; equal neighbours carry a jump of ``f``.
    f : ndarray, shape (n,)
        Forcing at ``t`` (m/s² for the base model).
    pole : complex
        :math:`\lambda`, 1/s, with ``Re <= 0``.

    Returns
    -------
    ndarray, shape (n,)
        ``z`` at ``t``.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> z = modal_response_foh(t, np.ones(11), -2.0 + 0.0j)   # z' = -2 z + 1
    >>> bool(abs(z[-1] - (1 - np.exp(-2.0)) / 2) < 1e-14)
    True
    """
    h = np.diff(t)
    # A grid has few distinct steps (a uniform one and the pieces at breakpoints):
    # the per-step coefficients are computed once per distinct step, bit for bit the same.
    steps, which = np.unique(h, return_inverse=True)
    x = (pole * steps).astype(np.complex128)
    phi1_u, phi2_u = phi12(x)
    hold_lo, hold_hi = steps * (phi1_u - phi2_u), steps * phi2_u
    step = np.exp(x)[which]
    w = hold_lo[which] * f[:-1] + hold_hi[which] * f[1:]
    # z_{k+1} = step_k z_k + w_k, summed as z = P cumsum(w / P) with P the running
    # product of the steps. |P| decays like exp(-xi omega_n t), so w / P would overflow
    # past about 700 / (xi omega_n) s: the sum restarts from the last z in blocks over
    # which |P| falls by at most exp(-_BLOCK_DECAY) (one block for most horizons).
    decay = np.cumsum(x.real[which])  # log |P|, nonincreasing
    block = np.floor(-decay / _BLOCK_DECAY).astype(np.int64)
    ends = np.flatnonzero(np.diff(block)) + 1
    z = np.empty(t.size, dtype=np.complex128)
    z[0] = 0.0
    for lo, hi in zip(np.r_[0, ends], np.r_[ends, h.size], strict=True):
        growth = np.cumprod(step[lo:hi])
        z[lo + 1 : hi + 1] = growth * (z[lo] + np.cumsum(w[lo:hi] / growth))
    return z
