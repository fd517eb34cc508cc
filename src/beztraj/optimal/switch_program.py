r"""The switch-time program of a bang-bang structure: constraints and exact Jacobians.

With the control levels of the segments fixed (:class:`beztraj.optimal.recovery.
Structure`), the segment durations are the unknowns. :class:`SwitchProgram` gives, as
functions of the scaled durations, the equalities (end state, the nominal modes'
modal end states, optionally the total duration), the inequalities (the limits at
the knots and at the closed-form interior extrema, a band's residual at each
frequency of its set) and their exact Jacobians, for the sequential LP and the
Newton polish of :mod:`beztraj.optimal.recovery`. The rows are evaluated by the
compiled kernel (``csrc/bz_switch.c``, about 4 us for a dozen segments and a mode);
``tests/test_switch_program.py`` checks them against the exact knot states, the modal
end state, a dense sampling of the motion and finite differences.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

import beztraj._ckernel as _ckernel
from beztraj.optimal.lp import ModeRows
from beztraj.optimal.segments import float_knot_states

__all__ = ["SwitchProgram", "profile_of"]

FloatArray = NDArray[np.float64]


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
        if duration is not None and not duration > 0.0:
            raise ValueError(f"duration: must be > 0 s, got {duration!r}")
        if any(c.bound is not None and not c.bound > 0.0 for c in constraints):
            raise ValueError("constraints: a band's bound must be > 0")
        nominal = math.nan  # a constraint's bound slot: a band's positive bound, or this
        self._kernel = _ckernel.SwitchProgram(
            order,
            np.ascontiguousarray(levels, dtype=np.float64),
            float(limits[order - 1]),
            np.array(limits[:order], dtype=np.float64),
            np.array(self.state_scales, dtype=np.float64),
            float(scale_t),
            0.0 if duration is None else float(duration),
            float(accel_limit),
            np.array([c.poles.size for c in constraints], dtype=np.intc),
            np.concatenate([np.zeros(0), *(c.poles.real for c in constraints)]),
            np.concatenate([np.zeros(0), *(c.poles.imag for c in constraints)]),
            np.array([nominal if c.bound is None else c.bound for c in constraints]),
        )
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

        Shape (k, m_e + m_i, n) for ``xs`` of shape (k, n): one call of the compiled
        kernel for all points (the constraints' second derivatives difference
        ``k = n`` of them).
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
        """Values (k, m) and Jacobians (k, m, n) of the equalities and inequalities at ``xs``.

        Computed by the compiled kernel (``csrc/bz_switch.c``), rows in this order:
        equalities the end state (p, v, a[, j]), each
        nominal mode's real then imaginary rows, the duration; inequalities the
        knots of each derivative ``v, a[, j]``, the interior extrema (order 3: ``v``
        where ``a`` vanishes; order 4: ``a`` where ``j`` vanishes, then ``v`` at each
        of the two roots of ``a``), each band frequency's residual.
        """
        xs = np.ascontiguousarray(xs, dtype=np.float64)
        k_pts, n = xs.shape
        kernel = self._kernel
        eq = np.empty((k_pts, kernel.n_eq))
        eq_jac = np.empty((k_pts, kernel.n_eq, n))
        ineq = np.empty((k_pts, kernel.n_in))
        in_jac = np.empty((k_pts, kernel.n_in, n))
        kernel.evaluate(xs, eq, eq_jac, ineq, in_jac)
        return (eq, eq_jac), (ineq, in_jac)
