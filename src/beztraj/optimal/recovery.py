r"""From the grid LP's solution to exact segments: switching structure, then switch times.

The LP (:mod:`beztraj.optimal.lp`) returns the control (jerk, or snap) constant on a
fine grid; it is only a guess of the optimal structure. Here:

1. **Structure.** Every grid interval whose control is not at a level of
   ``{-U, 0, +U}`` is replaced by the two neighbouring levels with the same
   integral (a switch inside the interval); equal neighbours merge. The result is a
   bang-bang sequence of levels with approximate durations ``h``.
2. **Switch times.** With the levels fixed, the durations are the unknowns of a
   small nonlinear program solved by sequential linear programming (HiGHS, a trust
   region, an exact L1 penalty and a second-order correction): minimize ``sum(h)``
   (or, for a given duration, keep it) subject to the exact end state, the exact
   modal end states (:mod:`beztraj.optimal.residual`; zero for a nominal mode,
   inside the bound at every frequency of the band's set), and the limits at each
   segment's ends and at the closed-form interior extremum of each derivative,
   ``h >= 0`` (:class:`~beztraj.optimal.switch_program.SwitchProgram`). The
   sequential LP runs until its predicted decrease is below ``1e-2`` relative; a
   Newton iteration on the KKT conditions of the active set (null-space SQP with the
   reduced Hessian from differences of the exact Jacobians) then converges to the
   local optimum, which the sequential LP only approaches slowly when it is not a
   vertex; where that Newton iteration fails, the sequential LP resumes to its own
   stop.
3. **Polish.** Newton steps (least-norm, on the segments of positive length) on the
   equalities and the active limits make the end state and the nominal modes hold to
   ``1e-12`` relative; active limits are met at ``(1 - 1e-12)`` of the limit so the
   certified peaks never exceed it. The active set is the limits within ``1e-7`` of
   active whose gradients are independent (duplicates dropped), grown by any limit
   the polished point violates.

The caller certifies the peaks and a band at every frequency of it
(:mod:`beztraj.optimal.band`) and falls back to a shaped profile if anything fails
(:mod:`beztraj.optimal.vibration`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from beztraj.optimal.highs import solve_lp
from beztraj.optimal.lp import ITERATIONS_PER_SIZE, GridProfile, ModeRows
from beztraj.optimal.switch_program import SwitchProgram, own_scales

__all__ = ["Structure", "levels_from_grid", "solve_switch_times"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: A grid control within this fraction of a level counts as that level.
_LEVEL_ATOL = 1e-6
#: Relative accuracy of the polished equalities (the issue's 1e-12).
EQUALITY_RTOL = 1e-12
#: Active limits are polished to this fraction of the limit, so rounding in the
#: certified peaks cannot exceed the limit itself.
_LIMIT_MARGIN = 1e-12
#: A limit counts as active in the polish when within this relative slack.
_ACTIVE_RTOL = 1e-7
_POLISH_STEPS = 12
#: A segment shorter than this (relative to the duration) enters the polish at length 0.
_DROP_LENGTH = 1e-6
#: An active limit's gradient counts as independent of the others' when its
#: component outside their span is at least this fraction of its norm.
_INDEPENDENT_RTOL = 1e-6
#: Rounds of the polish, each adding the limits the last one violated.
_ACTIVE_ROUNDS = 4
#: Sequential LP: iterations, penalty on the L1 constraint violation (above any
#: multiplier of the scaled constraints), trust radius (in units of the starting
#: duration) first, largest and smallest, and the relative predicted decrease below
#: which it stops.
_SLP_ITERATIONS = 60
_SLP_PENALTY = 1e4
_SLP_FIRST_RADIUS = 1e-3
_SLP_MAX_RADIUS = 0.1
_SLP_MIN_RADIUS = 1e-7
_SLP_STOP = 1e-7
#: The first run of the sequential LP stops earlier, at this relative predicted
#: decrease; the KKT Newton (:func:`_kkt_point`) finishes from there, and when it does
#: not converge the sequential LP resumes, on the same path, down to ``_SLP_STOP``.
_SLP_EARLY_STOP = 1e-2
#: KKT Newton: iterations; a limit within this slack (of its scaled form) starts
#: active; the finite-difference step of the constraints' second derivatives (in the
#: scaled durations); the relative size below which a negative curvature counts as
#: zero (a flat direction: two neighbours of one level after the segment between them
#: vanished); the largest step and constraint residual of a converged point; the
#: largest convexified step of a point kept as stationary along a flat direction.
_KKT_ITERATIONS = 20
_KKT_ACTIVE = 1e-3
_KKT_FD_STEP = 1e-7
_KKT_FLAT = 1e-9
_KKT_STEP_TOL = 1e-12
_KKT_RESIDUAL_TOL = 1e-13
_KKT_SADDLE_STEP = 1e-8
#: The KKT Newton gives up when the active set's residual exceeds this (a jump to
#: another active set, which the sequential LP handles better).
_KKT_JUMP = 1e-2
#: The constraints' second derivatives are differenced again when the iterate has
#: moved this far (max-norm, scaled durations) from where they were taken.
_KKT_REFRESH = 1e-3
_TRACE: list[tuple[float, ...]] | None = None


@dataclass(frozen=True)
class Structure:
    """A bang-bang sequence: control level of each segment and its duration.

    Attributes
    ----------
    levels : ndarray, shape (n,)
        ``-1``, ``0`` or ``+1``: the control over its limit ``U``.
    h : ndarray, shape (n,)
        Durations, s.
    order : int
        3: the control is the jerk; 4: the snap (the jerk is continuous).
    """

    levels: FloatArray
    h: FloatArray
    order: int


def levels_from_grid(grid: GridProfile, control_limit: float) -> Structure:
    """The switching structure of the LP's solution (step 1 of the module docstring).

    Parameters
    ----------
    grid : GridProfile
        The LP's control on ``N`` equal intervals.
    control_limit : float
        ``U``: the jerk limit (order 3) or the snap limit (order 4).

    Returns
    -------
    Structure
    """
    u = grid.control / control_limit
    dt = grid.duration / u.size
    levels: list[float] = []
    lengths: list[float] = []

    def push(level: float, length: float) -> None:
        if length <= 0.0:
            return
        if levels and levels[-1] == level:
            lengths[-1] += length
        else:
            levels.append(level)
            lengths.append(length)

    for c in np.clip(u, -1.0, 1.0):
        nearest = float(np.round(c))
        if abs(c - nearest) <= _LEVEL_ATOL:
            push(nearest, dt)
            continue
        lo, hi = (0.0, 1.0) if c > 0.0 else (-1.0, 0.0)
        at_hi = (c - lo) / (hi - lo) * dt
        first_hi = bool(levels) and levels[-1] == hi
        if first_hi:
            push(hi, at_hi)
            push(lo, dt - at_hi)
        else:
            push(lo, dt - at_hi)
            push(hi, at_hi)
    return Structure(np.array(levels), np.array(lengths), grid.order)


def _independent_rows(
    problem: SwitchProgram, x: FloatArray, live: NDArray[np.bool_], candidates: NDArray[np.intp]
) -> NDArray[np.intp]:
    """The candidate limits (in order) whose gradients are independent of those before.

    Independent of the equalities' gradients and of the candidates already taken, on
    the live segments. A dependent one is a duplicate (a clipped interior extremum is
    its segment's knot) or degenerate: it is left to the check after the polish.
    """
    jg = problem.inequality_jacobian(x)[:, live]
    equalities = problem.equality_jacobian(x)[:, live]
    n_live = equalities.shape[1]
    # An orthonormal basis of the rows taken: the equalities' span by SVD (rank
    # revealing, with least squares' cutoff: dependent equality rows add nothing), then
    # each chosen row's component outside it, orthogonalized twice (classical
    # Gram-Schmidt with reorthogonalization stays orthogonal to rounding).
    basis = np.zeros((n_live, 0))
    if equalities.size:
        u, sv, _ = np.linalg.svd(equalities.T, full_matrices=False)
        cutoff = np.finfo(np.float64).eps * max(equalities.shape) * float(sv[0])
        basis = u[:, sv > cutoff]
    chosen: list[int] = []
    for k in candidates:
        if basis.shape[1] >= n_live:
            break
        row = jg[k]
        rest = row - basis @ (basis.T @ row)
        rest = rest - basis @ (basis.T @ rest)
        size = float(np.linalg.norm(rest))
        if size > _INDEPENDENT_RTOL * float(np.linalg.norm(row)):
            chosen.append(int(k))
            basis = np.column_stack([basis, rest / size])
    return np.array(chosen, dtype=np.intp)


def _newton(problem: SwitchProgram, x: FloatArray, active: NDArray[np.intp]) -> FloatArray:
    """Least-norm Newton steps on the equalities and the given limits (at the margin).

    A segment that a step would make negative is removed (its length fixed at 0).
    Returns the iterate with the smallest residual.
    """
    live = x > 0.0
    best, best_x = math.inf, x
    for _ in range(_POLISH_STEPS):
        r = np.concatenate([problem.equalities(x), problem.inequalities(x)[active] - _LIMIT_MARGIN])
        size = float(np.max(np.abs(r)))
        if size < best:
            best, best_x = size, x
        if size <= 0.25 * EQUALITY_RTOL:
            break
        jac = np.concatenate(
            [problem.equality_jacobian(x), problem.inequality_jacobian(x)[active]], axis=0
        )[:, live]
        delta, *_ = np.linalg.lstsq(jac, -r, rcond=None)
        x = x.copy()
        x[live] += delta
        live &= x > 0.0
        x = np.where(live, x, 0.0)
    return best_x


def _polish(problem: SwitchProgram, x: FloatArray) -> FloatArray:
    """Newton on the equalities and the active limits, the active set grown (step 3).

    Segments shorter than :data:`_DROP_LENGTH` start at length 0. The limits within
    :data:`_ACTIVE_RTOL` of active start the active set; a limit that the polished
    point violates joins it and the polish is repeated from ``x``.
    """
    x = np.where(x > _DROP_LENGTH, x, 0.0)
    live = x > 0.0
    g = problem.inequalities(x)
    order = np.argsort(g)
    candidates = order[g[order] < _ACTIVE_RTOL]
    out = x
    for _ in range(_ACTIVE_ROUNDS):
        active = _independent_rows(problem, x, live, candidates)
        out = _newton(problem, x, active)
        g_out = problem.inequalities(out)
        violated = np.nonzero(g_out < -_LIMIT_MARGIN)[0]
        violated = violated[~np.isin(violated, active)]
        if not violated.size:
            break
        candidates = np.concatenate([active, violated[np.argsort(g_out[violated])]])
    return out


def _violation(problem: SwitchProgram, x: FloatArray) -> float:
    return float(
        np.sum(np.abs(problem.equalities(x))) + np.sum(np.maximum(-problem.inequalities(x), 0.0))
    )


def _corrected(problem: SwitchProgram, x: FloatArray) -> FloatArray:
    """``x`` moved by the least-norm step that zeroes the linearized equalities."""
    live = x > 0.0
    delta, *_ = np.linalg.lstsq(
        problem.equality_jacobian(x)[:, live], -problem.equalities(x), rcond=None
    )
    out: FloatArray = x.copy()
    out[live] = np.maximum(out[live] + delta, 0.0)
    return out


def _sequential_lp(
    problem: SwitchProgram,
    x0: FloatArray,
    *,
    minimize_time: bool,
    radius: float = _SLP_FIRST_RADIUS,
    iterations: int = _SLP_ITERATIONS,
    stop: float = _SLP_STOP,
) -> tuple[FloatArray, float, int]:
    """Sequential linear programming with a trust region and an exact L1 penalty.

    Each step solves, with HiGHS, the linearized problem in the step ``d``:
    minimize ``sum(d) + mu (|e| + g-)`` subject to ``E + J_E d = e``,
    ``G + J_G d >= -g-``, ``|d| <= radius``, ``x + d >= 0`` (rows that cannot become
    active inside the trust region are left out). A step is accepted when the merit
    ``sum(x) + mu * violation`` falls by at least a tenth of the predicted decrease
    (a rejected step is first corrected by one least-norm Newton step onto the
    equalities, which removes most of the curvature error); the radius doubles after
    a step that gets three quarters of the predicted decrease and shrinks after a bad
    one. It stops when the predicted decrease is below ``1e-7`` relative (HiGHS's
    tolerance makes smaller steps noise) or the radius below ``1e-7``. The optimum of a
    time-optimal structure is a vertex (as many active constraints as segments), where
    these steps converge fast; the Newton polish then finishes the active set.

    ``radius``, ``iterations`` and ``stop`` (the relative predicted decrease) let a
    run that stopped early resume on the same path: it returns the iterate, the
    trust radius and the iterations left. A stop at ``stop`` returns the iterate
    before the last step, so that a resumed run repeats that step.
    """
    n = x0.size
    weight = 1.0 if minimize_time else 0.0
    x = np.maximum(x0, 0.0)
    merit = weight * float(np.sum(x)) + _SLP_PENALTY * _violation(problem, x)
    while iterations > 0:
        iterations -= 1
        e, je = problem.equalities(x), problem.equality_jacobian(x)
        g, jg = problem.inequalities(x), problem.inequality_jacobian(x)
        near = g - np.sum(np.abs(jg), axis=1) * radius <= 0.0
        g, jg = g[near], jg[near]
        m_e, m_i = e.size, g.size
        # Variables: d (n), e+ (m_e), e- (m_e), g- (m_i).
        cost = np.concatenate([np.full(n, weight), np.full(2 * m_e + m_i, _SLP_PENALTY)])
        # Dense: the program is small, and building sparse blocks costs more than it saves.
        eye_e = np.eye(m_e)
        a_eq = np.hstack([je, -eye_e, eye_e, np.zeros((m_e, m_i))])
        a_ub = np.hstack([-jg, np.zeros((m_i, 2 * m_e)), -np.eye(m_i)])
        lower = np.concatenate([np.maximum(-radius, -x), np.zeros(2 * m_e + m_i)])
        upper = np.concatenate([np.full(n, radius), np.full(2 * m_e + m_i, np.inf)])
        cap = ITERATIONS_PER_SIZE * (cost.size + m_i + e.size)  # as the grid LP's
        res = solve_lp(
            cost,
            a_ub if m_i else None,
            g if m_i else None,
            a_eq,
            -e,
            lower,
            upper,
            None,
            (),
            cap,
            presolve=False,
        )
        if res is None:
            radius *= 0.25
            if radius < _SLP_MIN_RADIUS:
                break
            continue
        step = np.asarray(res.x[:n], dtype=np.float64)
        predicted = merit - (weight * float(np.sum(x)) + float(res.fun))
        trial = np.maximum(x + step, 0.0)
        trial_merit = weight * float(np.sum(trial)) + _SLP_PENALTY * _violation(problem, trial)
        size = float(np.max(np.abs(step)))
        if predicted <= stop * max(1.0, merit) and stop > _SLP_STOP:
            return x, radius, iterations + 1
        if predicted <= _SLP_STOP * max(1.0, merit) or size <= _SLP_MIN_RADIUS:
            if trial_merit < merit:
                x = trial
            break
        if _TRACE is not None:
            _TRACE.append((merit, trial_merit, predicted, radius, size, m_i))
        if merit - trial_merit < 0.1 * predicted:
            # Second-order correction: the linearization missed the curvature of the
            # equalities; one least-norm Newton step back onto them, then judge again.
            corrected = _corrected(problem, trial)
            corrected_merit = weight * float(np.sum(corrected)) + _SLP_PENALTY * _violation(
                problem, corrected
            )
            if corrected_merit < trial_merit:
                trial, trial_merit = corrected, corrected_merit
        if merit - trial_merit >= 0.1 * predicted:
            good = merit - trial_merit >= 0.75 * predicted
            x, merit = trial, trial_merit
            if good and size >= 0.5 * radius:
                radius = min(2.0 * radius, _SLP_MAX_RADIUS)
        else:
            radius = 0.25 * size
            if radius < _SLP_MIN_RADIUS:
                break
    return x, radius, 0


def _kkt_point(problem: SwitchProgram, x: FloatArray) -> FloatArray | None:
    r"""The local optimum near ``x``: Newton on the KKT conditions of its active set.

    The limits within :data:`_KKT_ACTIVE` of active (independent ones,
    :func:`_independent_rows`) and the equalities are the active set ``c(x) = 0``,
    Jacobian ``J`` on the live segments; the multipliers solve ``J^T lambda = 1``
    (the gradient of ``sum(x)``) in the least-squares sense, and a limit with a
    negative multiplier leaves the set. With ``J^T = [Y Z] R`` (QR), a step is the
    null-space SQP step

    .. math:: d = Y p_Y + Z p_Z,\quad R^T p_Y = -c,\quad
              (Z^T H Z)\, p_Z = -Z^T (1 - J^T\lambda + H Y p_Y),

    with the Hessian of the Lagrangian ``H = -sum lambda_i grad^2 c_i``, the
    constraints' second derivatives from differences of their exact Jacobians
    (:func:`_curvature`, taken again after a move of :data:`_KKT_REFRESH`). A
    segment that a step makes negative is dropped; a limit that it violates joins the
    set. Where the optimum is not a vertex (fewer active constraints than segments)
    this converges quadratically, where the sequential LP only creeps.

    Returns
    -------
    ndarray or None
        The point where the step and the residual of the active set vanish (to
        :data:`_KKT_STEP_TOL`, :data:`_KKT_RESIDUAL_TOL`) with a positive
        semi-definite reduced Hessian and non-negative multipliers; else, after
        :data:`_KKT_ITERATIONS`, the last point where only a convexified step along a
        negative curvature below :data:`_KKT_SADDLE_STEP` remained (a flat direction
        whose differenced curvature came out negative: the steps cycle along it at
        no change of the duration); ``None`` when neither (the caller keeps ``x``).
    """
    stationary = None
    x = np.where(x > _DROP_LENGTH, x, 0.0)
    live = x > 0.0
    g = problem.inequalities(x)
    order = np.argsort(g)
    active = _independent_rows(problem, x, live, order[g[order] < _KKT_ACTIVE])
    m_e = problem.equalities(x).size
    curvature_at: FloatArray | None = None
    curvature = np.zeros(0)
    for _ in range(_KKT_ITERATIONS):
        jac = np.concatenate(
            [problem.equality_jacobian(x), problem.inequality_jacobian(x)[active]], axis=0
        )[:, live]
        c = np.concatenate([problem.equalities(x), problem.inequalities(x)[active]])
        m, n_live = jac.shape
        if m > n_live or float(np.max(np.abs(c))) > _KKT_JUMP:
            return None
        gradient = np.ones(n_live)
        lam, *_ = np.linalg.lstsq(jac.T, gradient, rcond=None)
        if m > m_e and float(np.min(lam[m_e:])) < 0.0:
            active = np.delete(active, int(np.argmin(lam[m_e:])))
            continue
        q, r = np.linalg.qr(jac.T, mode="complete")
        y, z = q[:, :m], q[:, m:]
        step = y @ np.linalg.solve(r[:m].T, -c)
        flat = True
        if z.shape[1]:
            if curvature_at is None or float(np.max(np.abs(x - curvature_at))) > _KKT_REFRESH:
                curvature, curvature_at = _curvature(problem, x), x
            rows = np.concatenate([np.arange(m_e), m_e + active])
            hessian = -np.tensordot(lam, curvature[rows][:, live][:, :, live], axes=1)
            hessian = 0.5 * (hessian + hessian.T)
            reduced = z.T @ hessian @ z
            eig = np.linalg.eigvalsh(reduced)
            scale = max(float(eig[-1]), 1.0)
            if eig[0] < -_KKT_FLAT * scale:
                # Negative curvature: a convexified step towards the next active set.
                flat = False
                reduced = reduced + (2.0 * abs(float(eig[0])) + 1e-6 * scale) * np.eye(z.shape[1])
            rhs = -(z.T @ (gradient - jac.T @ lam) + z.T @ (hessian @ step))
            step = step + z @ np.linalg.lstsq(reduced, rhs, rcond=1e-10)[0]
        if float(np.max(np.abs(c))) < _KKT_RESIDUAL_TOL:
            size = float(np.max(np.abs(step)))
            if flat and size < _KKT_STEP_TOL:
                return x
            if not flat and size < _KKT_SADDLE_STEP:
                feasible = float(np.min(problem.inequalities(x))) >= -_KKT_STEP_TOL
                stationary = x if feasible else stationary
        x = x.copy()
        x[live] += step
        if np.any(x[live] < 0.0):
            live &= x > 0.0
            x = np.where(live, x, 0.0)
            active = _independent_rows(problem, x, live, active)
        g = problem.inequalities(x)
        violated = np.setdiff1d(np.nonzero(g < -_KKT_STEP_TOL)[0], active)
        if violated.size:
            worst = violated[np.argsort(g[violated])]
            active = _independent_rows(problem, x, live, np.concatenate([active, worst]))
    return stationary


def _curvature(problem: SwitchProgram, x: FloatArray) -> FloatArray:
    """Second derivatives of every constraint at ``x``, shape (m_e + m_i, n, n).

    Differences of the exact Jacobians (equalities, then inequalities) along each
    live coordinate, step :data:`_KKT_FD_STEP`, evaluated together; zero for the dead
    ones. Entry ``[i, :, k]`` is ``d grad c_i / d x_k``.
    """
    live = np.nonzero(x > 0.0)[0]
    moved = np.repeat(x[None, :], live.size + 1, axis=0)
    moved[1 + np.arange(live.size), live] += _KKT_FD_STEP
    jac = np.concatenate(
        [problem.jacobians(part) for part in np.array_split(moved, 1 + x.size // 32)]
    )
    out = np.zeros((jac.shape[1], x.size, x.size))
    out[:, :, live] = np.moveaxis((jac[1:] - jac[0]) / _KKT_FD_STEP, 0, -1)
    return out


def solve_switch_times(
    structure: Structure,
    distance: float,
    limits: Sequence[float],
    constraints: Sequence[ModeRows],
    accel_limit: float,
    duration: float | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Exact switch times for a structure (steps 2 and 3 of the module docstring).

    Parameters
    ----------
    structure : Structure
        Levels and starting durations.
    distance : float
        ``D > 0``.
    limits : sequence of float
        ``(V, A, J)`` or ``(V, A, J, S)``.
    constraints : sequence of ModeRows
        The modes (a band with its frequency set).
    accel_limit : float
        ``A``: the scale of a nominal mode's residual (``A / omega^2``).
    duration : float, optional
        Keep ``sum(h)`` at this value instead of minimizing it.

    Returns
    -------
    h, jerk0, snap : ndarray, shape (n,)
        Segments of positive length.
    """
    scale_t = float(np.sum(structure.h))
    problem = SwitchProgram(
        structure.levels,
        structure.order,
        tuple(float(x) for x in limits),
        distance,
        tuple(constraints),
        accel_limit,
        scale_t,
        duration,
        own_scales(structure.levels, structure.h, structure.order, limits),
    )
    x0 = structure.h / scale_t
    if duration is None and constraints:
        # Minimal time under modes: the sequential LP to near the optimum, the KKT
        # Newton to it; where that fails, the sequential LP resumes to its own stop.
        # (A snap limit alone: the cascade's structure, whose optimum is a vertex
        # that the sequential LP reaches; the KKT Newton seldom converges there.)
        x, radius, left = _sequential_lp(problem, x0, minimize_time=True, stop=_SLP_EARLY_STOP)
        exact = _kkt_point(problem, x)
        if (exact is None or np.sum(exact) > np.sum(x)) and left > 0:
            x, _, _ = _sequential_lp(problem, x, minimize_time=True, radius=radius, iterations=left)
            exact = _kkt_point(problem, x)
        if exact is not None and np.sum(exact) <= np.sum(x):
            x = exact
    else:
        x, _, _ = _sequential_lp(problem, x0, minimize_time=duration is None)
    x = _polish(problem, x)
    h, j0, s = problem.segments(x)
    keep = h > 0.0
    return h[keep], j0[keep] + 0.0, s[keep] + 0.0
