r"""A mode's state at the end of a move: an exact linear functional of the segments.

For the mode :math:`\ddot y + 2\xi\omega\dot y + \omega^2 y = a(t)` (see
:mod:`beztraj.modes`) driven from rest by the joint's acceleration, the modal variable
:math:`z' = \lambda z + a`, :math:`\lambda = -\xi\omega + i\omega_d`, gives
:math:`y = \mathrm{Im}(z)/\omega_d` and :math:`\dot y = \mathrm{Im}(\lambda z)/\omega_d`
(as in :mod:`beztraj.vibration`). Integrating the Duhamel integral by parts (``a(0) = 0``),

.. math::

    z(T) = \int_0^T e^{\lambda(T-\tau)} a(\tau)\,d\tau
         = \frac{1}{\lambda}\Big(\int_0^T e^{\lambda(T-\tau)} j(\tau)\,d\tau - a(T)\Big),

and on segment ``k`` (start ``t_k``, length ``h_k``, jerk ``j_{0,k} + \sigma_k u``):

.. math::

    \int_{t_k}^{t_{k+1}} e^{\lambda(T-\tau)} j\,d\tau
      = e^{\lambda(T - t_{k+1})}\, h_k\big(j_{0,k}\,\varphi_1(\lambda h_k)
        + \sigma_k h_k\,\varphi_2(\lambda h_k)\big),

with :math:`\varphi_1(x) = (e^x - 1)/x`, :math:`\varphi_2(x) = (e^x - 1 - x)/x^2`. No
sampling: the result is exact up to rounding, for any number of frequencies at once.
The residual amplitude is :math:`R = |z(T)|/\omega_d` (the module docstring of
:mod:`beztraj.modes`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from beztraj.modal import phi12
from beztraj.optimal.segments import knot_states

__all__ = ["modal_end_state", "mode_end_state", "poles", "residual_amplitude"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


def poles(natural_frequency: ArrayLike, damping_ratio: float) -> ComplexArray:
    r"""Modal poles :math:`\lambda = -\xi\omega + i\omega\sqrt{1-\xi^2}`, 1/s; shape of ``omega``.

    Examples
    --------
    >>> poles([2.0], 0.0).tolist()
    [2j]
    """
    w = np.asarray(natural_frequency, dtype=np.float64)
    out: ComplexArray = (-damping_ratio * w + 1j * w * np.sqrt(1.0 - damping_ratio**2)).astype(
        np.complex128
    )
    return out


def modal_end_state(
    h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike, pole: ArrayLike
) -> ComplexArray:
    r"""The modal state :math:`z(T)` of each pole at the end of the segments.

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (..., n)
        Segments (see :mod:`beztraj.optimal.segments`), s, units/s³, units/s⁴; any
        leading batch shape (broadcast).
    pole : array_like, shape (m,)
        Modal poles :math:`\lambda`, 1/s (:func:`poles`).

    Returns
    -------
    ndarray, complex, shape (..., m)
        :math:`z(T)`, units/s (the module docstring's closed form).

    Examples
    --------
    A jerk pulse whose acceleration is a triangle of base 2 s: against an undamped
    mode of period 1 s it leaves no residual.

    >>> z = modal_end_state([1.0, 1.0], [1.0, -1.0], [0.0, 0.0], poles([2 * np.pi], 0.0))
    >>> bool(abs(z[0]) < 1e-15)
    True
    """
    length = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    length, j0, s = np.broadcast_arrays(length, j0, s)
    lam = np.asarray(pole, dtype=np.complex128).ravel()
    _, _, acc, _ = knot_states(length, j0, s)
    seg = length[..., None, :]
    # The phi-functions and the growth e^{lambda h} depend on lambda h only: evaluate
    # them once per distinct length (a grid profile has one), then gather.
    lengths, where = np.unique(length, return_inverse=True)
    where = where.reshape(length.shape)
    x = lam[:, None] * lengths[None, :]
    phi1_u, phi2_u = phi12(x)
    growth_u = np.exp(x)

    def gather(values: ComplexArray) -> ComplexArray:
        if lengths.size == 1:  # broadcast, no copy
            return values[:, :1]
        out: ComplexArray = np.moveaxis(values[:, where], 0, -2)
        return out

    phi1, phi2, growth = gather(phi1_u), gather(phi2_u), gather(growth_u)
    jerk, ramp = j0[..., None, :], s[..., None, :]
    ramps = bool(np.any(s))  # else the snap terms are zeros
    # I_{k+1} = e^{lambda h_k} I_k + piece_k: the integral of e^{lambda (t - tau)} j,
    # piece_k = h_k (j0_k phi_1 + s_k h_k phi_2) formed in the loop (the array of all
    # pieces, frequencies x segments, cost five times the loop on a 200-interval grid).
    total = np.zeros(np.broadcast_shapes(seg.shape[:-1], phi1.shape[:-1]), dtype=np.complex128)
    for k in range(length.shape[-1]):
        c = min(k, growth.shape[-1] - 1)
        piece = jerk[..., k] * phi1[..., c]
        if ramps:
            piece = piece + ramp[..., k] * seg[..., k] * phi2[..., c]
        total = growth[..., c] * total + seg[..., k] * piece
    out: ComplexArray = (total - acc[..., -1:]) / lam
    return out


def mode_end_state(
    h: ArrayLike,
    jerk0: ArrayLike,
    snap: ArrayLike,
    natural_frequency: float,
    damping_ratio: float = 0.0,
) -> tuple[float, float]:
    r"""The mode's deflection and rate :math:`(y(T), \dot y(T))` at the end of the move.

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (n,)
        The segments.
    natural_frequency : float
        :math:`\omega`, rad/s.
    damping_ratio : float
        :math:`\xi`.

    Returns
    -------
    y, y_dot : float
        Position units and units/s.
    """
    lam = poles([natural_frequency], damping_ratio)
    z = modal_end_state(h, jerk0, snap, lam)[0]
    wd = float(lam[0].imag)
    return float(z.imag / wd), float((lam[0] * z).imag / wd)


def residual_amplitude(
    h: ArrayLike,
    jerk0: ArrayLike,
    snap: ArrayLike,
    natural_frequency: ArrayLike,
    damping_ratio: float = 0.0,
) -> FloatArray:
    r"""Residual amplitude :math:`R = |z(T)|/\omega_d` at each frequency, position units.

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (n,)
        The segments.
    natural_frequency : array_like, shape (m,)
        Frequencies :math:`\omega`, rad/s.
    damping_ratio : float
        :math:`\xi`, the same for every frequency.

    Returns
    -------
    ndarray, shape (m,)
        :math:`\sqrt{y^2 + ((\dot y + \xi\omega y)/\omega_d)^2}` at the end of the move.

    Examples
    --------
    >>> r = residual_amplitude([1.0, 1.0], [1.0, -1.0], [0.0, 0.0], [np.pi, 2 * np.pi])
    >>> bool(r[0] > 0.1), bool(r[1] < 1e-15)
    (True, True)
    """
    lam = poles(np.atleast_1d(np.asarray(natural_frequency, dtype=np.float64)), damping_ratio)
    out: FloatArray = np.abs(modal_end_state(h, jerk0, snap, lam)) / lam.imag
    return out
