r"""The switch-time program of a bang-bang structure: constraints and exact Jacobians.

With the control levels of the segments fixed (:class:`beztraj.optimal.recovery.
Structure`), the segment durations are the unknowns. :class:`SwitchProgram` gives, as
functions of the scaled durations, the equalities (end state, the nominal modes'
modal end states, optionally the total duration), the inequalities (the limits at
the knots and at the closed-form interior extrema, a band's residual at each
frequency of its set) and their exact Jacobians, for the sequential LP and the
Newton polish of :mod:`beztraj.optimal.recovery`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from beztraj.modal import phi12
from beztraj.optimal.lp import ModeRows
from beztraj.optimal.segments import float_knot_states, knot_times

__all__ = ["SwitchProgram", "profile_of"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


def profile_of(
    levels: FloatArray, h: FloatArray, order: int, control_limit: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Segments ``(h, jerk0, snap)`` of a level sequence with durations ``h``.

    Order 3: jerk ``levels * U``, no snap. Order 4: snap ``levels * U`` and the jerk
    continuous from 0.
    """
    levels, h = np.broadcast_arrays(levels, h)
    if order == 3:
        return h, levels * control_limit, np.zeros_like(h)
    snap = levels * control_limit
    jerk_end = np.cumsum(snap * h, axis=-1)
    jerk0 = np.concatenate([np.zeros(h.shape[:-1] + (1,)), jerk_end[..., :-1]], axis=-1)
    return h, jerk0, snap


def own_scales(
    levels: FloatArray, h: FloatArray, order: int, limits: Sequence[float]
) -> FloatArray:
    """Scales of the end ``v, a`` (and ``j``) equalities: the profile's own peaks.

    Clipped to ``[eps, 1]`` times the limits, shape (order - 1,). A joint that time
    synchronization stretches far below its limits must end at rest to rounding of
    its own motion, not of its limits: scaled by the limits, a snap-limited joint
    whose acceleration stayed 1e-12 of its limit ended with 2.7e-12 of the limit,
    more than its own peak (its jerk then jumped to 0 at the end).
    """
    states = float_knot_states(*profile_of(levels, h, order, limits[order - 1]))
    own = np.max(np.abs(np.stack(states[1:order])), axis=-1)
    scale = np.asarray(limits[: order - 1], dtype=np.float64)
    out: FloatArray = np.clip(own, scale * np.finfo(np.float64).eps, scale)
    return out


class SwitchProgram:
    """Constraint values and exact Jacobians of a level sequence, as functions of ``h``.

    The unknowns are ``x = h / scale_t``. Knot states follow :func:`float_knot_states`; a
    longer segment ``i`` shifts its end state by the next derivative (``v, a, j`` or
    the control) and the later segments carry the shift by their Taylor steps, so
    ``d x^(e)_m / d h_i = sum_{f >= e} D_f(i) tau^(f-e) / (f-e)!``, ``tau = t_m -
    t_{i+1}``. For a mode, with ``I = lambda z + a`` (the modal rate),
    ``d z(T) / d h_i = e^{lambda L} I_{i+1} + D_2(i) L phi_1(lambda L)
    + D_3(i) L^2 phi_2(lambda L)``, ``L = T - t_{i+1}``. Interior extrema of a
    derivative are where the next one vanishes, so their gradient is the one at a
    fixed local time (envelope theorem).
    """

    def __init__(
        self,
        levels: FloatArray,
        order: int,
        limits: tuple[float, ...],
        distance: float,
        constraints: tuple[ModeRows, ...],
        accel_limit: float,
        scale_t: float,
        duration: float | None,
        state_scales: FloatArray | None = None,
    ) -> None:
        self.levels = levels
        self.order = order
        self.limits = limits
        self.distance = distance
        self.constraints = constraints
        self.accel_limit = accel_limit
        self.scale_t = scale_t
        self.duration = duration
        # The end-state equalities' scales: distance, then v, a (j) (see own_scales).
        ends = limits[: order - 1] if state_scales is None else tuple(state_scales.tolist())
        self.state_scales = (distance, *ends)
        self._key = b""
        self._eq: tuple[FloatArray, FloatArray] = (np.zeros(0), np.zeros((0, 0)))
        self._ineq: tuple[FloatArray, FloatArray] = (np.zeros(0), np.zeros((0, 0)))

    @property
    def control_limit(self) -> float:
        """``U``: the limit of the control (jerk for order 3, snap for order 4)."""
        return self.limits[self.order - 1]

    def segments(self, x: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Segments ``(h, jerk0, snap)`` of the scaled durations ``x`` (negative ones as 0)."""
        h = np.maximum(x, 0.0) * self.scale_t
        return profile_of(self.levels, h, self.order, self.control_limit)

    def equalities(self, x: FloatArray) -> FloatArray:
        """The scaled equality residuals at ``x``, shape (m_e,); zero when met."""
        self._update(x)
        return self._eq[0]

    def equality_jacobian(self, x: FloatArray) -> FloatArray:
        """Their exact Jacobian in ``x``, shape (m_e, n)."""
        self._update(x)
        return self._eq[1]

    def inequalities(self, x: FloatArray) -> FloatArray:
        """The scaled inequality values at ``x``, shape (m_i,); ``>= 0`` when met."""
        self._update(x)
        return self._ineq[0]

    def inequality_jacobian(self, x: FloatArray) -> FloatArray:
        """Their exact Jacobian in ``x``, shape (m_i, n)."""
        self._update(x)
        return self._ineq[1]

    def jacobians(self, xs: FloatArray) -> FloatArray:
        """The equalities' and inequalities' Jacobians at each row of ``xs``, stacked.

        Shape (k, m_e + m_i, n) for ``xs`` of shape (k, n): one vectorized evaluation
        (the constraints' second derivatives difference ``k = n`` of them).
        """
        (_, eq_jac), (_, in_jac) = self._evaluate(np.atleast_2d(np.asarray(xs, dtype=np.float64)))
        out: FloatArray = np.concatenate([eq_jac, in_jac], axis=-2)
        return out

    def _update(self, x: FloatArray) -> None:
        key = np.asarray(x, dtype=np.float64).tobytes()
        if key == self._key:
            return
        self._key = key
        eq, ineq = self._evaluate(np.asarray(x, dtype=np.float64)[None, :])
        self._eq = (eq[0][0], eq[1][0])
        self._ineq = (ineq[0][0], ineq[1][0])

    def _evaluate(
        self, xs: FloatArray
    ) -> tuple[tuple[FloatArray, FloatArray], tuple[FloatArray, FloatArray]]:
        """Values (k, m) and Jacobians (k, m, n) of the equalities and inequalities at ``xs``."""
        order = self.order
        h, j0, snap = self.segments(xs)  # (k, n) each
        k_pts, n = h.shape
        p, v, a, j = float_knot_states(h, j0, snap)
        t = knot_times(h)
        ctrl = self.levels * self.control_limit
        states = np.stack([p, v, a, j][:order], axis=1)  # (k, order, n + 1)
        # D_f(i): rate of x^(f) at the end of segment i.
        rates = np.empty((k_pts, order, n))
        rates[:, : order - 1] = states[:, 1:, 1:]
        rates[:, order - 1] = ctrl
        tau = t[:, :, None] - t[:, None, 1:]  # (k, n + 1, n)
        later = np.arange(n)[None, :] < np.arange(n + 1)[:, None]
        tau = np.where(later, tau, 0.0)
        d_states = np.zeros((k_pts, order, n + 1, n))
        for e in range(order):
            for f in range(e, order):
                d_states[:, e] += rates[:, f, None, :] * tau ** (f - e) / math.factorial(f - e)
            d_states[:, e] *= later
        d_states *= self.scale_t
        # Equalities: end state, nominal modes, duration.
        eq_vals: list[FloatArray] = []
        eq_jacs: list[FloatArray] = []
        scales = self.state_scales
        for e in range(order):
            target = 1.0 if e == 0 else 0.0
            eq_vals.append(states[:, e, -1:] / scales[e] - target)
            eq_jacs.append(d_states[:, e, -1][:, None, :] / scales[e])
        # Inequalities: knots and interior extrema, as 1 - (x / X)^2 >= 0.
        in_vals: list[FloatArray] = []
        in_jacs: list[FloatArray] = []
        for e in range(1, order):
            limit = self.limits[e - 1]
            in_vals.append(1.0 - (states[:, e] / limit) ** 2)
            in_jacs.append(-2.0 * states[:, e, :, None] / limit**2 * d_states[:, e])
        diagonal = np.arange(n)
        for d, tau_star in self._interior(states, ctrl, h):
            val, grad = self._taylor(d, tau_star, states, d_states, ctrl)
            # A root beyond the segment is clipped to its end: the knot value, which
            # also moves with the segment's own length.
            at_end = (tau_star >= h) & (h > 0.0)
            grad[:, diagonal, diagonal] += np.where(at_end, rates[:, d] * self.scale_t, 0.0)
            limit = self.limits[d - 1]
            in_vals.append(1.0 - (val / limit) ** 2)
            in_jacs.append(-2.0 * val[..., None] / limit**2 * grad)
        for c in self.constraints:
            z, dz = self._modal(c.poles, h, j0, snap, t, states, rates)
            if c.bound is None:
                scale = np.abs(c.poles) ** 2 / (c.poles.imag * self.accel_limit)
                rel, drel = z * scale, dz * scale[:, None]
                eq_vals += [rel.real, rel.imag]
                eq_jacs += [drel.real, drel.imag]
            else:
                # |z| <= bound * omega_d, as 1 - |z| / radius >= 0: convex in z, and
                # its linearization is the supporting half-plane at z (one row per
                # frequency), accurate far from the bound unlike a squared form.
                radius = c.bound * c.poles.imag
                size = np.abs(z)
                unit = np.where(size > 0.0, np.conj(z) / np.where(size > 0.0, size, 1.0), 0.0)
                in_vals.append(1.0 - size / radius)
                in_jacs.append(-(unit[..., None] * dz).real / radius[:, None])
        if self.duration is not None:
            eq_vals.append(np.sum(h, axis=-1, keepdims=True) / self.duration - 1.0)
            eq_jacs.append(np.full((k_pts, 1, n), self.scale_t / self.duration))
        return (
            (np.concatenate(eq_vals, axis=-1), np.concatenate(eq_jacs, axis=-2)),
            (np.concatenate(in_vals, axis=-1), np.concatenate(in_jacs, axis=-2)),
        )

    def _interior(
        self, states: FloatArray, ctrl: FloatArray, h: FloatArray
    ) -> list[tuple[int, FloatArray]]:
        """(derivative order, local time clipped into each segment) of interior extrema."""
        order = self.order
        out = []
        if order == 3:
            ak = states[:, 2, :-1]
            with np.errstate(divide="ignore", invalid="ignore"):
                root = np.where(ctrl != 0.0, -ak / np.where(ctrl != 0.0, ctrl, 1.0), 0.0)
            out.append((1, np.clip(root, 0.0, h)))
            return out
        ak, jk = states[:, 2, :-1], states[:, 3, :-1]
        quad = ctrl != 0.0
        safe = np.where(quad, ctrl, 1.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            out.append((2, np.clip(np.where(quad, -jk / safe, 0.0), 0.0, h)))
            disc = jk * jk - 2.0 * ctrl * ak
            root = np.sqrt(np.maximum(disc, 0.0))
            linear = np.where(jk != 0.0, -ak / np.where(jk != 0.0, jk, 1.0), 0.0)
            r1 = np.where(quad, (-jk + root) / safe, linear)
            r2 = np.where(quad, (-jk - root) / safe, 0.0)
        for r in (r1, r2):
            r = np.where(np.isfinite(r) & (disc >= 0.0), r, 0.0)
            out.append((1, np.clip(r, 0.0, h)))
        return out

    def _taylor(
        self,
        d: int,
        tau: FloatArray,
        states: FloatArray,
        d_states: FloatArray,
        ctrl: FloatArray,
    ) -> tuple[FloatArray, FloatArray]:
        """x^(d) at local time ``tau`` (k, n) of each segment and its gradient (fixed ``tau``)."""
        order = self.order
        k_pts, n = tau.shape
        val = np.zeros((k_pts, n))
        grad = np.zeros((k_pts, n, n))
        for e in range(d, order):
            w = tau ** (e - d) / math.factorial(e - d)
            val += states[:, e, :-1] * w
            grad += d_states[:, e, :-1] * w[..., None]
        val += ctrl * tau ** (order - d) / math.factorial(order - d)
        return val, grad

    def _modal(
        self,
        lam: ComplexArray,
        h: FloatArray,
        j0: FloatArray,
        snap: FloatArray,
        t: FloatArray,
        states: FloatArray,
        rates: FloatArray,
    ) -> tuple[ComplexArray, ComplexArray]:
        """z(T) per point and pole and its gradient in ``x``; shapes (k, m) and (k, m, n)."""
        n = h.shape[-1]
        seg = h[:, None, :]
        x = (lam[None, :, None] * seg).astype(np.complex128)
        phi1, phi2 = phi12(x)
        pieces = seg * (j0[:, None, :] * phi1 + snap[:, None, :] * seg * phi2)
        growth = np.exp(x)
        rate = np.zeros(x.shape[:-1] + (n + 1,), dtype=np.complex128)  # I = lambda z + a
        for k in range(n):
            rate[..., k + 1] = growth[..., k] * rate[..., k] + pieces[..., k]
        z = (rate[..., -1] - states[:, 2, -1:]) / lam
        rest = (t[:, -1:] - t[:, 1:])[:, None, :]
        x = lam[None, :, None] * rest
        q1, q2 = phi12(x.astype(np.complex128))
        dz = np.exp(x) * rate[..., 1:] + rates[:, 2, None, :] * rest * q1
        if self.order == 4:
            dz = dz + rates[:, 3, None, :] * rest**2 * q2
        return z, dz * self.scale_t
