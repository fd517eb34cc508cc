"""The direct global solve: basins of a coarse shape grid, then a trust-region SLP.

Each iteration solves the minimax LP of the linearized pieces (:mod:`.steps`) in
the trust box and tries a Newton step on the pieces that bind there; a step is kept
only if the *certified* duration decreases.
"""

from __future__ import annotations

import functools

import numpy as np

from beztraj import bezier_profile
from beztraj._types import FloatArray
from beztraj.solvers.exact.data import single_term_minimizers
from beztraj.solvers.exact.pieces import LOWER, UPPER, evaluate_pieces, pad_pieces, shape_costs
from beztraj.solvers.exact.steps import RADIUS_START, minimax_lp, newton_steps

__all__ = [
    "GRID_SHAPE",
    "RADIUS_STOP",
    "minimize_direct",
    "next_radius",
    "shape_grid",
    "slp",
]

#: Coarse shape grid (spacing 0.025 in both parameters): only the starting point of
#: the local search comes from it; the tests check the global optimum against a
#: grid 10x finer.
GRID_SHAPE = (31, 61)

RADIUS_STOP = 1e-9

#: SLP iterations; every problem of a batch runs the same count (converged ones
#: are masked), so results do not depend on the batch they are in.
MAX_ITERATIONS = 200

#: A piece binds at the LP's step when its linear model is this close (relative)
#: to the model's maximum there; one or two binding pieces get a Newton step.
BINDING_RTOL = 1e-9

#: Local minima of the coarse grid used as starting points of the local search.
BASIN_STARTS = 3


@functools.cache
def shape_grid() -> tuple[FloatArray, FloatArray]:
    """The coarse grid of shapes, shape (G, 2), and its certified peaks, shape (3, G)."""
    mt = np.linspace(*bezier_profile.M_T_BOUNDS, GRID_SHAPE[0])
    mp = np.linspace(*bezier_profile.M_P_BOUNDS, GRID_SHAPE[1])
    grid = np.stack(np.meshgrid(mt, mp, indexing="ij"), axis=-1).reshape(-1, 2)
    peaks = bezier_profile.normalized_peaks(grid[:, 0], grid[:, 1])
    grid.setflags(write=False)
    peaks.setflags(write=False)
    return grid, peaks


def minimize_direct(coeffs: FloatArray, starts: FloatArray | None) -> tuple[FloatArray, FloatArray]:
    """Grid start plus SLP; with ``starts`` also from the best of those shapes."""
    grid, grid_peaks = shape_grid()
    m = coeffs.shape[1]
    cost = shape_costs(grid_peaks[:, None, :], coeffs[:, :, None]).max(axis=0)  # (M, G)
    # Every basin deep enough to hold a grid local minimum gets a start: the best
    # BASIN_STARTS of them (two basins can swap order between grid and optimum).
    box = cost.reshape((m,) + GRID_SHAPE)
    padded = np.pad(box, ((0, 0), (1, 1), (1, 1)), constant_values=np.inf)
    minimum = np.ones(box.shape, dtype=bool)
    for di in (0, 1, 2):
        for dj in (0, 1, 2):
            if (di, dj) != (1, 1):
                minimum &= box <= padded[:, di : di + box.shape[1], dj : dj + box.shape[2]]
    ranked = np.argsort(np.where(minimum, box, np.inf).reshape(m, -1), axis=1, kind="stable")
    best = ranked[:, :BASIN_STARTS]
    # Fewer local minima than starts: repeat the best one (same result, harmless).
    best = np.where(minimum.reshape(m, -1)[np.arange(m)[:, None], best], best, best[:, :1])
    x0 = [grid[best[:, k]] for k in range(BASIN_STARTS)]
    if starts is not None:
        _, start_peaks = single_term_minimizers()
        own = shape_costs(start_peaks[:, None, :], coeffs[:, :, None]).max(axis=0)  # (M, 3)
        x0.append(starts[np.argmin(own, axis=1)])
    n_starts = len(x0)
    x, peaks = slp(np.concatenate(x0), np.tile(coeffs, n_starts))
    total = shape_costs(peaks, np.tile(coeffs, n_starts)).max(axis=0).reshape(n_starts, m)
    # The first start wins ties: a deterministic choice.
    pick = np.argmin(total, axis=0) * m + np.arange(m)
    return x[pick], peaks[:, pick]


def slp(
    x: FloatArray, coeffs: FloatArray, radius: FloatArray | None = None
) -> tuple[FloatArray, FloatArray]:
    """Trust-region SLP on the pieces from shapes ``x`` (K, 2); returns shapes, peaks.

    ``radius`` (K,) is the initial trust radius of each start (``RADIUS_START``
    by default); it never grows beyond ``RADIUS_START``. Each iteration also tries
    a second-order step on the pieces that bind at the LP's step
    (:func:`newton_steps`); of the two trial shapes the one with the lower
    *certified* duration is kept if it lowers the duration. Newton converges
    quadratically along a valley, where the LP alone zig-zags; after a Newton trial
    that lost, the next one is at most half as long. A full Newton step shorter
    than the stopping radius ends the search of that start.
    """
    x = np.clip(x, LOWER, UPPER)
    cost, peaks, value, grad, hess = evaluate_pieces(x, coeffs)
    cap = np.full(x.shape[0], np.inf)  # longest Newton step of the next iteration
    if radius is None:
        radius = np.full(x.shape[0], RADIUS_START)
    else:
        radius = np.array(radius, dtype=np.float64)
    for _ in range(MAX_ITERATIONS):
        active = np.flatnonzero(radius >= RADIUS_STOP)
        if active.size == 0:
            break
        m = active.size
        xa = x[active]
        r = radius[active, None]
        lo = np.maximum(-r, LOWER - xa)
        hi = np.minimum(r, UPPER - xa)
        step, model = minimax_lp(value[active], grad[active], lo, hi)
        with np.errstate(invalid="ignore"):  # -inf padding
            at_step = value[active] + np.einsum("kpd,kd->kp", grad[active], step)
        binding = at_step >= (model - BINDING_RTOL * np.abs(model))[:, None]
        newton, has_newton = newton_steps(value[active], grad[active], hess[active], binding)
        # Backtracking across iterations: after a Newton trial that lost, the next
        # one is at most half as long (a step that overshoots into a new piece is
        # often good shorter).
        length = np.abs(newton).max(axis=1)
        # (A zero step stays zero: no 0/0 when the cap is zero too.)
        scale = np.divide(cap[active], length, out=np.ones_like(length), where=length > 0.0)
        newton *= np.minimum(1.0, scale)[:, None]
        second = np.flatnonzero(has_newton)
        trials = np.clip(np.concatenate([xa + step, xa[second] + newton[second]]), LOWER, UPPER)
        t_cost, t_peaks, t_value, t_grad, t_hess = evaluate_pieces(
            trials, coeffs[:, np.concatenate([active, active[second]])]
        )
        predicted = cost[active] - model
        gain = cost[active] - t_cost[:m]
        accept = gain > 0.0
        radius[active] = next_radius(r[:, 0], np.abs(step).max(axis=1), predicted, gain)
        # A model that predicts no decrease means a stationary point: stop there.
        radius[active[predicted <= 1e-15 * cost[active]]] = 0.0
        # Where the Newton trial is certified better than the LP's and than the
        # current shape, it wins; its step's length sets the next radius (the next
        # step is far shorter), and a step below the stopping radius ends the search.
        n_cost = t_cost[m:]
        wins = second[(n_cost < t_cost[second]) & (n_cost < cost[active[second]])]
        cap[active[second]] = 0.5 * np.abs(newton[second]).max(axis=1)
        cap[active[wins]] = np.inf
        pick = np.arange(m)
        pick[wins] = m + np.flatnonzero(np.isin(second, wins))
        accept[wins] = True
        # A winning step, however short (capped), never shrinks the LP's radius.
        radius[active[wins]] = np.minimum(
            np.maximum(2.0 * np.abs(newton[wins]).max(axis=1), radius[active[wins]]),
            RADIUS_START,
        )
        # Converged: the binding pieces are the maximum here (their values are the
        # duration), their full Newton step is below the stopping radius (their KKT
        # conditions hold here) and the LP's step found no decrease. Done, whether
        # or not the tiny Newton step still lowered the duration by rounding.
        at_top = value[active] >= (cost[active] * (1.0 - BINDING_RTOL))[:, None]
        converged = (
            has_newton & (length < RADIUS_STOP) & np.all(~binding | at_top, axis=1) & (gain <= 0.0)
        )
        radius[active[converged]] = 0.0
        keep = active[accept]
        chosen = pick[accept]
        x[keep] = trials[chosen]
        cost[keep] = t_cost[chosen]
        peaks[:, keep] = t_peaks[:, chosen]
        width = max(value.shape[1], t_value.shape[1])
        value, grad, hess = pad_pieces(value, grad, hess, width)
        t_value, t_grad, t_hess = pad_pieces(t_value, t_grad, t_hess, width)
        value[keep] = t_value[chosen]
        grad[keep] = t_grad[chosen]
        hess[keep] = t_hess[chosen]
    return x, peaks


def next_radius(
    radius: FloatArray, step: FloatArray, predicted: FloatArray, gain: FloatArray
) -> FloatArray:
    r"""Trust radius after a step, from a parabola along the step direction.

    Along the step :math:`\alpha d` (:math:`\alpha \in [0, 1]`) the cost is
    modelled as :math:`f_0 - \alpha p + \alpha^2 (p - g)` with ``p`` the
    predicted and ``g`` the actual decrease; the next radius is its minimizer
    :math:`\alpha^* = p / (2 (p - g))` times the step's length, kept within
    ``[0.1, 0.5]`` of the radius after a rejected step and ``[0.25, 2]`` after an
    accepted one. Halving or doubling blindly makes a linear model zig-zag across
    the minimum of a smooth piece or a valley; the parabola lands near it.

    Parameters
    ----------
    radius, step, predicted, gain : ndarray, shape (K,)
        Current radius and the step's max-norm (shape units); predicted and
        actual decrease of the cost (its unit).

    Returns
    -------
    ndarray, shape (K,)
        The new radius, at most ``RADIUS_START``.
    """
    curvature = predicted - gain
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = np.where(curvature > 0.0, predicted / (2.0 * curvature), np.inf)
        target = np.where(step > 0.0, alpha * step, radius)
    accepted = np.clip(target, 0.25 * radius, 2.0 * radius)
    rejected = np.clip(target, 0.1 * radius, 0.5 * radius)
    out: FloatArray = np.minimum(np.where(gain > 0.0, accepted, rejected), RADIUS_START)
    return out
