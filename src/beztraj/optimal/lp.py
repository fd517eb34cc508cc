r"""The fine-grid linear program: a guess of the optimal structure under vibration constraints.

On ``N`` intervals of ``dt = T / N`` the highest derivative (the *control*: jerk, or
snap for a snap-limited profile) is constant, and the lower derivatives follow the
exact zero-order-hold discretization (Taylor steps of the polynomial pieces, no
approximation at the knots):

.. math:: x^{(d)}_{i+1} = \sum_{m=0}^{r-1-d} x^{(d+m)}_i\,\frac{dt^m}{m!}
          + u_i \frac{dt^{r-d}}{(r-d)!},

``r = 3`` (jerk control) or ``4`` (snap control). Limits are bounds on the state and
control variables at the knots (exact for the control and, being piecewise linear,
the derivative just below it; the velocity is only bounded at the knots here, which
is why the product recovers exact switch times and certifies the peaks afterwards,
:mod:`beztraj.optimal.recovery`). Rest-to-rest end conditions are bounds too.

A mode enters through the modal end state of :mod:`beztraj.optimal.residual`, linear
in the variables: :math:`\lambda z(T) = \sum_i e^{\lambda(T - t_{i+1})}\,dt\,(j_i\varphi_1
+ u_i\,dt\,\varphi_2)` with :math:`a(T) = 0`. A nominal mode gives two equalities
(real and imaginary part zero); a band gives, at every frequency of a dense set, the
residual bound as a 16-gon inscribed in the disk :math:`|z| \le \varepsilon\omega_d`.

Every variable is normalized by its limit and every mode row by its bound, because
HiGHS's feasibility tolerance (about 1e-7) is absolute: an unscaled residual row of
1e-8 m would be ignored (GUIDE section 6).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from beztraj.modal import phi12
from beztraj.optimal.highs import WarmStart, solve_lp

__all__ = ["GridProfile", "ModeRows", "grid_lp"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Sides of the polygon inscribed in a band's residual disk: the polygon bound is
#: within ``1 - cos(pi / 16) = 1.9 %`` of the disk.
POLYGON_SIDES = 16
#: Relative margin on the knot bounds of velocity, acceleration (and jerk) and on a
#: band's residual bound: HiGHS meets them to about 1e-7 relative, and the exact
#: correction of the end state (:func:`beztraj.optimal.grid_profile.exact_grid_profile`)
#: moves the knots by about as much.
KNOT_MARGIN = 1e-6
BAND_MARGIN = 1e-5
#: Without a band, a grid duration is feasible when the phase-1 LP meets the nominal
#: mode rows (normalized to a largest coefficient of 1, variables normalized by their
#: limits) to this absolute amount: a hundredth of HiGHS's feasibility tolerance
#: (1e-7), which the plain feasibility LP would accept as met.
NOMINAL_EXCESS_TOL = 1e-9
#: With a band, the phase-1 ``rho`` is not pushed below this (feasible anyway).
EXCESS_FLOOR = 0.5
#: Most simplex iterations of one grid LP per row and column (cold solves of the
#: planner take at most 1.7, median 0.6: 704 LPs of Table 4 and 25 random stages).
#: On a badly scaled one (a move of 3e-5 at a snap of 2.4e-5, a band over 4.6 s) the
#: dual simplex was seen cycling for over a million iterations (80 s, memory
#: growing), where HiGHS's interior point method answered in 64 iterations; see
#: :func:`~beztraj.optimal.highs.solve_lp`'s ``iteration_cap``.
ITERATIONS_PER_SIZE = 10


@dataclass(frozen=True)
class ModeRows:
    """One mode's constraint on one joint, for the LP and the recovery.

    Attributes
    ----------
    poles : ndarray, complex, shape (m,)
        Modal poles, 1/s: one for a nominal mode, a dense set covering a band.
    bound : float or None
        Residual amplitude bound, position units (``|z| / omega_d``); ``None`` for a
        nominal mode (zero residual).
    """

    poles: ComplexArray
    bound: float | None


@dataclass(frozen=True)
class GridProfile:
    """The LP's solution: the control on the grid.

    Attributes
    ----------
    duration : float
        ``T``, s.
    control : ndarray, shape (N,)
        Jerk (units/s³, ``order == 3``) or snap (units/s⁴, ``order == 4``) per interval.
    order : int
        3 or 4.
    excess : float
        The phase-1 objective ``rho`` (objective ``"excess"``): the smallest factor of
        the band bounds that the grid can meet (``<= 1``: feasible), or without a band
        the smallest bound on the normalized nominal mode rows (``0``: feasible).
        ``0`` for the other objectives.
    """

    duration: float
    control: FloatArray
    order: int
    excess: float = 0.0


def _scales(distance: float, limits: Sequence[float], order: int) -> FloatArray:
    """State scales (position, velocity, acceleration[, jerk]) and the control's last."""
    return np.array([distance, *limits[:order]], dtype=np.float64)


def grid_lp(
    distance: float,
    limits: Sequence[float],
    constraints: Sequence[ModeRows],
    duration: float,
    intervals: int,
    objective: str = "time",
    warm: WarmStart | None = None,
) -> GridProfile | None:
    """Solve the grid LP at one duration; ``None`` when it is infeasible.

    Parameters
    ----------
    distance : float
        ``D > 0``, position units.
    limits : sequence of float
        ``(V, A, J)`` for jerk control, ``(V, A, J, S)`` for snap control.
    constraints : sequence of ModeRows
        The modes.
    duration : float
        ``T``, s.
    intervals : int
        ``N``.
    objective : {"time", "velocity", "effort", "excess", "none"}
        "time": maximize the sum of positions (reach the goal early: the structure of
        the time-optimal motion when ``T`` is just above the optimum); "velocity":
        minimize the peak velocity (a profile that uses the whole duration, for time
        synchronization); "effort": minimize the total control magnitude (removes the
        grid's chattering); "excess": the phase-1 LP, minimize ``rho`` (see
        :attr:`GridProfile.excess`; the band polygons scaled by ``rho``, or without a
        band ``|row| <= rho`` for each nominal mode row), feasible whenever the limits
        and the end state are; "none": feasibility only.
    warm : WarmStart, optional
        The basis of an earlier solve of the same layout (same ``intervals``,
        ``objective``, limits' count and constraint sizes) to start from, updated
        with this solve's (:mod:`beztraj.optimal.highs`).

    Returns
    -------
    GridProfile or None
    """
    order = len(limits)
    n = intervals
    dt = duration / n
    scale = _scales(distance, limits, order)  # length order + 1; last is the control's
    # States: velocity, acceleration (and jerk) at the knots. The position only
    # enters through its end value, one dense row (the sum of its Taylor steps).
    n_state = (order - 1) * (n + 1)
    ctrl0 = n_state
    n_base = n_state + n
    band = [c for c in constraints if c.bound is not None]
    # Phase 1 relaxes the band rows when there is a band, else the nominal rows.
    phase1 = objective == "excess"
    relax_nominal = phase1 and not band
    n_nominal = sum(2 * c.poles.size for c in constraints if c.bound is None)
    n_aux = 2 * sum(c.poles.size for c in band) + (n_nominal if relax_nominal else 0)
    n_obj = {"velocity": 1, "effort": n, "excess": 1}.get(objective, 0)
    n_var = n_base + n_aux + n_obj
    rho = n_var - 1  # the phase-1 variable (objective "excess")

    def state(d: int) -> NDArray[np.intp]:
        return (d - 1) * (n + 1) + np.arange(n + 1)

    rows: list[NDArray[np.intp]] = []
    cols: list[NDArray[np.intp]] = []
    vals: list[FloatArray] = []
    row = 0
    idx = np.arange(n)
    for d in range(1, order):
        r = row + idx
        rows.append(r)
        cols.append(state(d)[1:])
        vals.append(np.ones(n))
        for m in range(order - d):
            rows.append(r)
            cols.append(state(d + m)[:-1])
            vals.append(np.full(n, -scale[d + m] / scale[d] * dt**m / math.factorial(m)))
        rows.append(r)
        cols.append(ctrl0 + idx)
        k = order - d
        vals.append(np.full(n, -scale[order] / scale[d] * dt**k / math.factorial(k)))
        row += n
    # The position's Taylor step over interval i, per variable: (columns, coefficients).
    step_cols = [state(m)[:-1] for m in range(1, order)] + [ctrl0 + idx]
    step_coef = [
        np.full(n, scale[m] / scale[0] * dt**m / math.factorial(m)) for m in range(1, order + 1)
    ]
    for c_m, v_m in zip(step_cols, step_coef, strict=True):
        rows.append(np.full(n, row))
        cols.append(c_m)
        vals.append(v_m)
    row += 1
    eq_rows, eq_cols, eq_vals = [np.concatenate(x) for x in (rows, cols, vals)]
    b_eq = [np.zeros(row - 1), np.ones(1)]
    ub_parts: list[tuple[FloatArray, FloatArray, FloatArray]] = []
    b_ub: list[FloatArray] = []
    n_ub = 0
    aux = n_base
    # Dense mode rows, blocks of (columns (c,), values (r, c), aux column per row or -1).
    extra_eq: list[tuple[NDArray[np.intp], FloatArray, NDArray[np.intp]]] = []
    theta = 2.0 * np.pi * np.arange(POLYGON_SIDES) / POLYGON_SIDES
    inscribed = math.cos(math.pi / POLYGON_SIDES)
    for c in constraints:
        lam = c.poles
        q = lam.size
        x = lam * dt
        phi1, phi2 = phi12(x.astype(np.complex128))
        decay = np.exp(lam[:, None] * dt * (n - 1 - idx)[None, :])
        if order == 3:
            col_all = ctrl0 + idx
            coef_all = decay * (dt * phi1)[:, None] * scale[3]
        else:
            col_all = np.concatenate([state(3)[:-1], ctrl0 + idx])
            coef_all = np.concatenate(
                [
                    decay * (dt * phi1)[:, None] * scale[3],
                    decay * (dt * dt * phi2)[:, None] * scale[4],
                ],
                axis=1,
            )
        if c.bound is None:
            # Real parts' rows, then imaginary parts', each normalized to a largest 1.
            parts = np.concatenate([coef_all.real, coef_all.imag])
            values = parts / np.max(np.abs(parts), axis=1, keepdims=True)
            if not relax_nominal:
                extra_eq.append((col_all, values, np.full(2 * q, -1)))
                continue
            # row - aux = 0 and |aux| <= rho.
            auxes = aux + np.arange(2 * q)
            extra_eq.append((col_all, values, auxes))
            pairs = n_ub + np.arange(4 * q)  # two rows per aux
            ub_parts.append(
                (
                    np.concatenate([pairs, pairs]).astype(np.float64),
                    np.concatenate([np.repeat(auxes, 2), np.full(4 * q, rho)]).astype(np.float64),
                    np.concatenate([np.tile([1.0, -1.0], 2 * q), np.full(4 * q, -1.0)]),
                )
            )
            b_ub.append(np.zeros(4 * q))
            n_ub += 4 * q
            aux += 2 * q
        else:
            # |lambda z| <= bound * omega_d * |lambda|, with a margin for HiGHS; the rows
            # of each frequency's real and imaginary part in turn.
            radius = c.bound * (1.0 - BAND_MARGIN) * np.abs(lam) * lam.imag
            values = np.empty((2 * q, col_all.size))
            values[0::2] = coef_all.real / radius[:, None]
            values[1::2] = coef_all.imag / radius[:, None]
            extra_eq.append((col_all, values, aux + np.arange(2 * q)))
            # The 16-gon of frequency k: rows n_ub + 16 k + i, on its aux pair.
            r_idx = n_ub + np.arange(POLYGON_SIDES * q)
            pair = aux + 2 * np.repeat(np.arange(q), POLYGON_SIDES)
            ub_parts.append(
                (
                    np.concatenate([r_idx, r_idx]).astype(np.float64),
                    np.concatenate([pair, pair + 1]).astype(np.float64),
                    np.concatenate([np.tile(np.cos(theta), q), np.tile(np.sin(theta), q)]),
                )
            )
            if phase1:
                # cos x + sin y - cos(pi / 16) rho <= 0: the polygon scaled by rho.
                ub_parts.append(
                    (
                        r_idx.astype(np.float64),
                        np.full(r_idx.size, rho, dtype=np.float64),
                        np.full(r_idx.size, -inscribed),
                    )
                )
                b_ub.append(np.zeros(r_idx.size))
            else:
                b_ub.append(np.full(r_idx.size, inscribed))
            n_ub += r_idx.size
            aux += 2 * q
    dense_rows = []
    dense_cols = []
    dense_vals = []
    n_extra = 0
    for col, values, aux_cols in extra_eq:
        r_block = row + n_extra + np.arange(values.shape[0])
        dense_rows.append(np.repeat(r_block, col.size))
        dense_cols.append(np.tile(col, values.shape[0]))
        dense_vals.append(values.ravel())
        has = aux_cols >= 0
        dense_rows.append(r_block[has])
        dense_cols.append(aux_cols[has])
        dense_vals.append(np.full(int(np.sum(has)), -1.0))
        n_extra += values.shape[0]
    n_eq = row + n_extra
    b_eq.append(np.zeros(n_extra))
    if dense_rows:
        eq_rows = np.concatenate([eq_rows, *dense_rows])
        eq_cols = np.concatenate([eq_cols, *dense_cols])
        eq_vals = np.concatenate([eq_vals, *dense_vals])
    cost = np.zeros(n_var)
    if objective == "time":
        # The sum of the knot positions: step i counts at the n - i knots after it.
        for c_m, v_m in zip(step_cols, step_coef, strict=True):
            cost[c_m] -= v_m * (n - idx) / n
    elif objective == "excess":
        cost[rho] = 1.0
    elif objective == "effort":
        # The control split into its parts u = u+ - u-, both in [0, 1]: the control's
        # columns hold u+, the last n columns -u- (bounds, no rows: half the solve
        # time of |u| <= t as 2 n rows). Their sum is |u| at the optimum.
        cost[ctrl0 + idx] = 1.0 / n
        cost[n_base + n_aux + idx] = 1.0 / n
        part = (eq_cols >= ctrl0) & (eq_cols < ctrl0 + n)
        eq_rows = np.concatenate([eq_rows, eq_rows[part]])
        eq_cols = np.concatenate([eq_cols, eq_cols[part] - ctrl0 + n_base + n_aux])
        eq_vals = np.concatenate([eq_vals, -eq_vals[part]])
    elif objective == "velocity":
        w = n_var - 1
        cost[w] = 1.0
        v_idx = state(1)
        r_idx = n_ub + np.arange(2 * (n + 1))
        ub_parts.append(
            (
                np.concatenate([r_idx, r_idx]).astype(np.float64),
                np.concatenate([v_idx, v_idx, np.full(2 * (n + 1), w)]).astype(np.float64),
                np.concatenate([np.ones(n + 1), -np.ones(n + 1), -np.ones(2 * (n + 1))]),
            )
        )
        b_ub.append(np.zeros(2 * (n + 1)))
        n_ub += 2 * (n + 1)
    lower = np.full(n_var, -1.0)
    upper = np.full(n_var, 1.0)
    lower[n_base:] = -np.inf
    upper[n_base:] = np.inf
    # Knot bounds that hold between the knots too: a derivative whose next one is
    # bounded by B can exceed its knot values inside an interval by at most
    # B dt^2 / 8 (an extremum at the middle); HiGHS's tolerance gets a margin.
    for d in range(1, order):
        inner = scale[d + 2] * dt * dt / 8.0 if d + 2 <= order else 0.0
        bound = (1.0 - KNOT_MARGIN) - inner / scale[d]
        lower[state(d)] = -bound
        upper[state(d)] = bound
    for d in range(1, order):
        i0, i1 = state(d)[0], state(d)[-1]
        lower[i0] = upper[i0] = lower[i1] = upper[i1] = 0.0
    if objective == "velocity":
        lower[-1], upper[-1] = 0.0, 1.0
    if phase1:
        # rho's floor: far inside the bounds the phase-1 LP degenerates (HiGHS
        # measured: a solve error after 118 s at rho ~ 1e-7); only rho near its
        # threshold matters.
        lower[rho] = 0.5 * NOMINAL_EXCESS_TOL if relax_nominal else EXCESS_FLOOR
    if objective == "effort":
        lower[ctrl0 : ctrl0 + n] = 0.0
        lower[n_base + n_aux :], upper[n_base + n_aux :] = 0.0, 1.0
    # One matrix, the inequality rows first (solve_lp's stacked form).
    r_all = np.concatenate([*(p[0] for p in ub_parts), eq_rows + n_ub]).astype(np.intp)
    c_all = np.concatenate([*(p[1] for p in ub_parts), eq_cols]).astype(np.intp)
    v_all = np.concatenate([*(p[2] for p in ub_parts), eq_vals])
    matrix = sp.csc_array((v_all, (r_all, c_all)), shape=(n_ub + n_eq, n_var))
    ub = np.concatenate(b_ub) if b_ub else np.zeros(0)
    # The model's layout: which variables and rows mean what (the warm start's key).
    sizes = tuple((c.bound is not None, c.poles.size) for c in constraints)
    layout = (objective, order, n, relax_nominal, sizes)
    if warm is not None:
        _extend_warm(warm, layout, row, (n_var, n_ub + n_eq))
        if objective == "effort" and not band:
            _effort_warm(warm, layout, n_state, (n_var, n_ub + n_eq))
    b_eq_all = np.concatenate(b_eq)
    cap = ITERATIONS_PER_SIZE * (n_var + n_ub + b_eq_all.size)
    result = solve_lp(cost, matrix, ub, None, b_eq_all, lower, upper, warm, layout, cap)
    if result is None:
        return None
    control = np.asarray(result.x[ctrl0 : ctrl0 + n], dtype=np.float64)
    if objective == "effort":
        control = control - np.asarray(result.x[n_base + n_aux :], dtype=np.float64)
    control = control * scale[order]
    excess = float(result.x[rho]) if phase1 else 0.0
    return GridProfile(duration=float(duration), control=control, order=order, excess=excess)


def _blocks(layout: tuple[Any, ...], rows0: int) -> list[tuple[int, int, int]]:
    """Variables, inequality rows and equality rows of each block of a grid LP's layout.

    The blocks, in the order :func:`grid_lp` places them: the states and the control
    (``rows0`` dynamics and position rows), one per constraint, the objective's.
    """
    objective, order, n, relax_nominal, sizes = layout
    out = [((order - 1) * (n + 1) + n, 0, rows0)]
    for is_band, p in sizes:
        if is_band:
            out.append((2 * p, POLYGON_SIDES * p, 2 * p))
        else:
            out.append((2 * p, 4 * p, 2 * p) if relax_nominal else (0, 0, 2 * p))
    n_obj = {"velocity": 1, "effort": n, "excess": 1}.get(objective, 0)
    out.append((n_obj, 2 * (n + 1) if objective == "velocity" else 0, 0))
    return out


def _extend_warm(
    warm: WarmStart, layout: tuple[Any, ...], rows0: int, shape: tuple[int, int]
) -> None:
    """Carry ``warm``'s basis to ``layout`` when that only appends constraints to its own.

    The exchange appends band frequencies: their variables and polygon rows enter
    basic, their equality rows at their bound (as many basic entries as rows).
    """
    old: tuple[Any, ...] | None = None if warm.key is None else warm.key[:-2]
    if old is None or old == layout or old[:4] != layout[:4]:
        return
    if len(old) != len(layout) or layout[4][: len(old[4])] != old[4]:
        return
    new_blocks, old_blocks = _blocks(layout, rows0), _blocks(old, rows0)
    # Pad the old layout with empty constraint blocks before its objective block.
    missing = len(new_blocks) - len(old_blocks)
    old_blocks = old_blocks[:-1] + [(0, 0, 0)] * missing + old_blocks[-1:]
    columns: list[NDArray[np.intp]] = []
    ub_rows: list[NDArray[np.intp]] = []
    eq_rows: list[NDArray[np.intp]] = []
    n_ub = sum(b[1] for b in new_blocks)
    at = [0, 0, n_ub]  # next new variable, inequality row, equality row
    for (c_new, u_new, e_new), (c_old, u_old, e_old) in zip(new_blocks, old_blocks, strict=True):
        if (c_old, u_old, e_old) != (0, 0, 0) and (c_old, u_old, e_old) != (c_new, u_new, e_new):
            return
        if c_old or u_old or e_old:
            columns.append(at[0] + np.arange(c_old))
            ub_rows.append(at[1] + np.arange(u_old))
            eq_rows.append(at[2] + np.arange(e_old))
        at = [at[0] + c_new, at[1] + u_new, at[2] + e_new]
    basic = np.zeros(shape[1], dtype=bool)
    basic[:n_ub] = True
    old_rows = np.concatenate(ub_rows + eq_rows)
    warm.extend((*layout, *shape), np.concatenate(columns), old_rows, shape, basic)


def _effort_warm(
    warm: WarmStart, layout: tuple[Any, ...], n_state: int, shape: tuple[int, int]
) -> None:
    """Start the least-effort LP (nominal modes only) from the phase-1 LP's basis.

    The phase-1 LP at a duration near: the states and the control ``u`` keep their
    status (``u`` as its positive part ``u+``), its negative part ``u-`` enters at a
    bound, the relaxation's variables and rows are left out (the equality rows are
    the same, in the same order).
    """
    phase1 = ("excess", *layout[1:3], True, layout[4])
    if warm.key is None or warm.key[:-2] != phase1:
        return
    n, old_rows = layout[2], warm.key[-1]
    if not isinstance(old_rows, int) or old_rows < shape[1]:
        return
    n_ub_old = old_rows - shape[1]  # the relaxation's rows, before the equalities
    ctrl = n_state + np.arange(n)
    columns = np.concatenate([np.arange(n_state + n), ctrl])
    negative = np.zeros(shape[0], dtype=bool)
    negative[n_state + n :] = True
    rows = n_ub_old + np.arange(shape[1])
    warm.derive((*layout, *shape), columns, rows, negative)
