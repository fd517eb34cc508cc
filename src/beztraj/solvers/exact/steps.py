"""The steps of the search: the exact 2-D minimax LP and the Newton step on binding pieces."""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import NDArray

from beztraj._types import FloatArray, IntArray

__all__ = [
    "RADIUS_START",
    "combinations",
    "minimax_lp",
    "newton_steps",
    "reachable_pieces",
]

#: Trust radius at the start (a little over one grid cell) and the radius at which
#: the search stops: a valley's curvature error is then far below 1e-12 relative.
RADIUS_START = 0.04


def newton_steps(
    value: FloatArray, grad: FloatArray, hess: FloatArray, binding: NDArray[np.bool_]
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Second-order step to the minimum of the max of the binding pieces of eq 14.

    One binding piece: Newton on its gradient. Two (a valley): Newton on the KKT
    conditions of ``min max(f_a, f_b)``, ``lam g_a + (1 - lam) g_b = 0`` and
    ``f_a = f_b``, with the Lagrangian's Hessian at the multiplier that best
    cancels the gradients. Three or more binding pieces are a vertex, which the
    LP step already solves.

    Parameters
    ----------
    value : ndarray, shape (K, P)
    grad : ndarray, shape (K, P, 2)
    hess : ndarray, shape (K, P, 2, 2)
    binding : ndarray of bool, shape (K, P)

    Returns
    -------
    step : ndarray, shape (K, 2)
        The step (0 where there is none).
    ok : ndarray of bool, shape (K,)
        Where a step exists: one or two binding pieces, a positive definite
        Hessian (one piece) or a positive curvature along the valley and
        ``0 <= lam <= 1`` (two), and a finite step no longer than ``RADIUS_START``.
    """
    k = value.shape[0]
    rows = np.arange(k)
    # The same maximum can be a piece twice (the grid's largest value and its
    # refined bracket): a later binding piece equal to an earlier one is dropped.
    with np.errstate(invalid="ignore"):
        same = (
            np.abs(value[:, :, None] - value[:, None, :]) <= 1e-12 * np.abs(value[:, :, None])
        ) & (
            np.abs(grad[:, :, None] - grad[:, None, :]).max(axis=3)
            <= 1e-9 * np.abs(grad[:, :, None]).max(axis=3)
        )
    earlier = np.tril(np.ones(value.shape[1:] * 2, dtype=bool), -1)  # [j, i]: i < j
    binding = binding & ~(same.transpose(0, 2, 1) & earlier & binding[:, None, :]).any(axis=2)
    count = binding.sum(axis=1)
    first = np.argsort(~binding, axis=1, kind="stable")
    a = first[:, 0]
    b = first[:, 1] if value.shape[1] > 1 else first[:, 0]
    g_a, g_b = grad[rows, a], grad[rows, b]
    h_a, h_b = hess[rows, a], hess[rows, b]
    step = np.zeros((k, 2))
    ok = np.zeros(k, dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # One piece: d = -H^-1 g with H positive definite.
        det = h_a[:, 0, 0] * h_a[:, 1, 1] - h_a[:, 0, 1] * h_a[:, 1, 0]
        one = np.flatnonzero((count == 1) & (det > 0.0) & (h_a[:, 0, 0] > 0.0))
        ha, ga, dt = h_a[one], g_a[one], det[one]
        step[one, 0] = -(ha[:, 1, 1] * ga[:, 0] - ha[:, 0, 1] * ga[:, 1]) / dt
        step[one, 1] = -(ha[:, 0, 0] * ga[:, 1] - ha[:, 1, 0] * ga[:, 0]) / dt
        ok[one] = True
        # Two pieces: [[W, q], [q^T, 0]] [d; lam] = [-g_b; f_b - f_a], q = g_a - g_b.
        two = np.flatnonzero(count == 2)
        if two.size:
            q = g_a[two] - g_b[two]
            qq = np.einsum("kd,kd->k", q, q)
            lam0 = np.clip(-np.einsum("kd,kd->k", g_b[two], q) / qq, 0.0, 1.0)
            w = lam0[:, None, None] * h_a[two] + (1.0 - lam0)[:, None, None] * h_b[two]
            system = np.zeros((two.size, 3, 3))
            system[:, :2, :2] = w
            system[:, :2, 2] = q
            system[:, 2, :2] = q
            rhs = np.concatenate(
                [-g_b[two], (value[two, b[two]] - value[two, a[two]])[:, None]], axis=1
            )
            tangent = np.stack([-q[:, 1], q[:, 0]], axis=1)
            curvature = np.einsum("kd,kde,ke->k", tangent, w, tangent)
            det3 = np.linalg.det(system)
            good = np.isfinite(det3) & (det3 != 0.0) & (curvature > 0.0) & (qq > 0.0)
            sol = np.zeros((two.size, 3))
            if good.any():
                sol[good] = np.linalg.solve(system[good], rhs[good][:, :, None])[:, :, 0]
            good &= np.all(np.isfinite(sol), axis=1) & (sol[:, 2] >= 0.0) & (sol[:, 2] <= 1.0)
            step[two[good]] = sol[good, :2]
            ok[two[good]] = True
        ok &= np.all(np.isfinite(step), axis=1) & (np.abs(step).max(axis=1) <= RADIUS_START)
    step[~ok] = 0.0
    return step, ok


@functools.cache
def combinations(p: int) -> tuple[IntArray, IntArray]:
    """All pairs (n, 2) and triples (n, 3) of ``range(p)``."""
    i, j = np.triu_indices(p, 1)
    pairs = np.stack([i, j], axis=1)
    tri = [(a, b, c) for a in range(p) for b in range(a + 1, p) for c in range(b + 1, p)]
    triples = np.array(tri, dtype=np.intp).reshape(-1, 3)
    return pairs, triples


def reachable_pieces(
    value: FloatArray, grad: FloatArray, reach: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Drop the pieces that cannot be the maximum anywhere in the trust box.

    Over a box of half-widths ``reach`` (K, 2) piece ``i`` stays within
    ``value_i +- |grad_i| . reach``; if its upper bound is below the largest lower
    bound, another piece is above it everywhere, so it never affects the model.
    The kept pieces come first (in their order) and the width shrinks to the
    largest count kept, which makes the vertex enumeration small once the trust
    radius is.

    Parameters
    ----------
    value : ndarray, shape (K, P)
    grad : ndarray, shape (K, P, 2)
    reach : ndarray, shape (K, 2)

    Returns
    -------
    value, grad : ndarray, shapes (K, P') and (K, P', 2), ``P' <= P``
        ``-inf`` padding, as the input.
    """
    bound = np.abs(grad) @ reach[:, :, None]  # (K, P, 1)
    with np.errstate(invalid="ignore"):  # -inf padding: -inf - 0
        upper = value + bound[..., 0]
        floor = (value - bound[..., 0]).max(axis=1, keepdims=True)
    keep = upper >= floor
    width = max(int(keep.sum(axis=1).max()) if keep.size else 0, 1)
    if width == value.shape[1]:
        return value, grad
    order = np.argsort(~keep, axis=1, kind="stable")[:, :width]
    rows = np.arange(value.shape[0])[:, None]
    kept_value = np.where(keep[rows, order], value[rows, order], -np.inf)
    return kept_value, grad[rows, order]


def minimax_lp(
    value: FloatArray, grad: FloatArray, lo: FloatArray, hi: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Exact minimum of ``max_i value_i + grad_i . d`` over the box ``lo <= d <= hi``.

    A 2-D LP: the optimum is at a box corner, where two planes cross on a box edge,
    or where three planes meet; all of them are enumerated.

    Parameters
    ----------
    value : ndarray, shape (K, P)
    grad : ndarray, shape (K, P, 2)
    lo, hi : ndarray, shape (K, 2)

    Returns
    -------
    d : ndarray, shape (K, 2)
        Minimizing step.
    model : ndarray, shape (K,)
        The model's value there.
    """
    value, grad = reachable_pieces(value, grad, np.maximum(-lo, hi))
    k, p = value.shape
    pairs, triples = combinations(p)
    cands = [
        np.stack([lo, np.stack([lo[:, 0], hi[:, 1]], 1), np.stack([hi[:, 0], lo[:, 1]], 1), hi], 1)
    ]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if pairs.size:
            fi, fj = value[:, pairs[:, 0]], value[:, pairs[:, 1]]
            gi, gj = grad[:, pairs[:, 0]], grad[:, pairs[:, 1]]
            dg = gi - gj  # (K, n, 2): planes equal where dg . d = fj - fi
            df = fj - fi
            for axis in (0, 1):
                other = 1 - axis
                for bound in (lo, hi):
                    fixed = bound[:, axis, None]
                    free = (df - dg[..., axis] * fixed) / dg[..., other]
                    pt = np.empty(free.shape + (2,))
                    pt[..., axis] = fixed
                    pt[..., other] = free
                    cands.append(pt)
        if triples.size:
            a, b, c = (triples[:, n] for n in range(3))
            g1 = grad[:, a] - grad[:, b]
            g2 = grad[:, a] - grad[:, c]
            r1 = value[:, b] - value[:, a]
            r2 = value[:, c] - value[:, a]
            det = g1[..., 0] * g2[..., 1] - g1[..., 1] * g2[..., 0]
            pt = np.stack(
                [
                    (r1 * g2[..., 1] - r2 * g1[..., 1]) / det,
                    (g1[..., 0] * r2 - g2[..., 0] * r1) / det,
                ],
                axis=-1,
            )
            cands.append(pt)
        pts = np.concatenate(cands, axis=1)  # (K, C, 2)
        inside = np.all((pts >= lo[:, None]) & (pts <= hi[:, None]) & np.isfinite(pts), axis=2)
        pts = np.where(inside[..., None], pts, 0.0)
        model = (value[:, None, :] + np.einsum("kcd,kpd->kcp", pts, grad)).max(axis=2)
    model = np.where(inside, model, np.inf)
    best = np.argmin(model, axis=1)
    rows = np.arange(k)
    return pts[rows, best], model[rows, best]
