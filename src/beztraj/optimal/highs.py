r"""One linear program solved by HiGHS, optionally warm-started from an earlier basis.

The optimal family's LPs (:mod:`beztraj.optimal.lp`'s grid LP, the switch-time
recovery's sequential LP) come in sequences of one layout whose data change a little
from one solve to the next (the duration search: the same grid at a nearby duration).
HiGHS's dual simplex restarted from the previous optimal basis then needs tens of
iterations instead of hundreds (Table 4, nominal mode: 17-112 instead of 436-544 per
200-interval LP). :func:`scipy.optimize.linprog` cannot pass a basis, so this module
drives the HiGHS copy bundled with scipy (``scipy.optimize._highspy``) directly, with
the options :func:`~scipy.optimize.linprog` uses for ``method="highs"``; where that
private module is missing (another scipy), it falls back to
:func:`~scipy.optimize.linprog` without warm starts (same optimum, slower).

The problem is

.. math:: \min c^T x \quad\text{s.t.}\quad A_{ub} x \le b_{ub},\; A_{eq} x = b_{eq},\;
          l \le x \le u.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.optimize import linprog

try:  # scipy's own HiGHS binding (private, present in scipy >= 1.15)
    from scipy.optimize._highspy import _core as _highs
except ImportError:  # pragma: no cover - depends on the scipy build
    _highs = None

__all__ = ["LPSolution", "LPStalled", "WarmStart", "solve_lp"]

FloatArray = NDArray[np.float64]

#: Whether the direct HiGHS binding is available (else :func:`scipy.optimize.linprog`).
DIRECT = _highs is not None
#: HiGHS's ``simplex_dual_edge_weight_strategy`` for devex pricing.
_DEVEX = 1
#: :func:`scipy.optimize.linprog`'s status for an iteration limit.
_LINPROG_ITERATION_LIMIT = 1


class WarmStart:
    """The last optimal basis of a sequence of LPs, to start the next solve from.

    A basis applies only to a model of the same layout (the same variables and rows
    in the same order, data possibly changed): :func:`solve_lp` uses it only when the
    caller's ``layout`` key and the model's shape match those it was saved with.
    Mutable by design: one object follows one sequence of solves (one duration
    search), never shared between unrelated problems.
    """

    __slots__ = ("basis", "key")

    def __init__(self) -> None:
        self.basis: Any = None
        self.key: tuple[object, ...] | None = None

    def extend(
        self,
        key: tuple[object, ...],
        columns: NDArray[np.intp],
        rows: NDArray[np.intp],
        shape: tuple[int, int],
        basic_rows: NDArray[np.bool_],
    ) -> None:
        """Carry the saved basis over to a larger model (rows and variables added).

        Parameters
        ----------
        key : tuple
            The new model's key (``(*layout, n_col, n_row)`` as :func:`solve_lp` forms it).
        columns, rows : ndarray of int, shapes (n_col_old,), (n_row_old,)
            The new indices of the old variables and rows (rows in HiGHS's order: the
            inequalities, then the equalities).
        shape : (int, int)
            The new model's numbers of variables and rows.
        basic_rows : ndarray of bool, shape (n_row,)
            Which new rows are basic (their slack in the basis); a new variable is
            basic, a new row not so marked is at its bound. The caller keeps the
            count of basic entries equal to the number of rows.
        """
        if self.basis is None or _highs is None:
            return
        status = _highs.HighsBasisStatus
        col = np.full(shape[0], int(status.kBasic))
        row = np.where(basic_rows, int(status.kBasic), int(status.kLower))
        col[columns] = [int(x) for x in self.basis.col_status]
        row[rows] = [int(x) for x in self.basis.row_status]
        basis = _highs.HighsBasis()
        basis.col_status = [status(int(x)) for x in col]
        basis.row_status = [status(int(x)) for x in row]
        basis.valid = True
        self.basis, self.key = basis, key

    def derive(
        self,
        key: tuple[object, ...],
        columns: NDArray[np.intp],
        rows: NDArray[np.intp],
        negative: NDArray[np.bool_],
    ) -> None:
        """Start a model of another layout from the saved basis (HiGHS repairs it).

        Parameters
        ----------
        key : tuple
            The new model's key (as :func:`solve_lp` forms it).
        columns, rows : ndarray of int, shapes (n_col,), (n_row,)
            For each new variable and row, the old one whose status it takes.
        negative : ndarray of bool, shape (n_col,)
            New variables that are the negative part ``x-`` of their old variable
            ``x = x+ - x-`` (``x`` in ``[-1, 1]``, ``x+`` taking ``x``'s status): at their
            upper bound where ``x`` is at its lower one, else at their lower bound.
        """
        if self.basis is None or _highs is None:
            return
        status = _highs.HighsBasisStatus
        old_col = np.array([int(x) for x in self.basis.col_status])
        old_row = np.array([int(x) for x in self.basis.row_status])
        col = old_col[columns]
        lower = col == int(status.kLower)
        col[negative] = np.where(lower[negative], int(status.kUpper), int(status.kLower))
        basis = _highs.HighsBasis()
        basis.col_status = [status(int(x)) for x in col]
        basis.row_status = [status(int(x)) for x in old_row[rows]]
        basis.valid = True
        basis.alien = True  # the count of basic entries need not match
        self.basis, self.key = basis, key


class LPStalled(ArithmeticError):
    """An LP reached its iteration cap with both HiGHS methods (no answer)."""


@dataclass(frozen=True)
class LPSolution:
    """An optimal solution.

    Attributes
    ----------
    x : ndarray, shape (n,)
        The variables.
    fun : float
        The objective ``c^T x``.
    """

    x: FloatArray
    fun: float


def solve_lp(
    cost: FloatArray,
    a_ub: Any,
    b_ub: FloatArray | None,
    a_eq: Any,
    b_eq: FloatArray | None,
    lower: FloatArray,
    upper: FloatArray,
    warm: WarmStart | None = None,
    layout: tuple[object, ...] = (),
    iteration_cap: int | None = None,
    presolve: bool = True,
) -> LPSolution | None:
    """Solve the LP of the module docstring; ``None`` unless HiGHS reports it optimal.

    Parameters
    ----------
    cost : ndarray, shape (n,)
        ``c``.
    a_ub, a_eq : array_like or sparse array, shape (m_ub, n), (m_eq, n), or None
        Constraint matrices (dense or scipy.sparse). Stacked form: ``a_eq`` None
        with ``b_eq`` given, and ``a_ub`` both blocks, shape (m_ub + m_eq, n), the
        inequality rows first (one sparse conversion instead of three).
    b_ub, b_eq : ndarray, shape (m_ub,), (m_eq,), or None
        Right-hand sides (``None`` with a ``None`` matrix).
    lower, upper : ndarray, shape (n,)
        Bounds (``-inf`` / ``inf`` for none).
    warm : WarmStart, optional
        Start from its basis when it was saved for the same ``layout`` and shape;
        the optimal basis of this solve is saved in it.
    layout : tuple
        The caller's key of the model's layout (which variables and rows mean what).
    iteration_cap : int, optional
        Most iterations of the dual simplex; a solve that reaches it is repeated by
        HiGHS's interior point method (with crossover) under the same cap. A cap is
        deterministic, unlike a time limit.
    presolve : bool
        HiGHS's presolve; off for small dense LPs, where it costs more than it saves
        (about 0.2 of a 0.5 ms solve of the switch-time program's steps, the same
        iterations and optimum).

    Returns
    -------
    LPSolution or None

    Raises
    ------
    LPStalled
        If both methods reach ``iteration_cap``.

    Examples
    --------
    Minimize ``x0 + x1`` with ``x0 + 2 x1 = 2`` and ``0 <= x <= 10``:

    >>> sol = solve_lp(np.ones(2), None, None, np.array([[1.0, 2.0]]), np.array([2.0]),
    ...                np.zeros(2), np.full(2, 10.0))
    >>> sol.x.round(12).tolist(), round(sol.fun, 12)
    ([0.0, 1.0], 1.0)
    """
    n = cost.size
    bub = np.zeros(0) if b_ub is None else np.asarray(b_ub, dtype=np.float64)
    beq = np.zeros(0) if b_eq is None else np.asarray(b_eq, dtype=np.float64)
    blocks = [m for m, b in ((a_ub, bub), (a_eq, beq)) if b.size]
    if a_eq is None and beq.size:  # the stacked form
        a = sp.csc_array(a_ub)
    elif not blocks:
        a = sp.csc_array((0, n))
    elif any(sp.issparse(m) for m in blocks):
        a = sp.vstack(blocks, format="csc")
    else:
        a = sp.csc_array(np.vstack(blocks))
    if _highs is None:  # another scipy (tests/test_optimal_highs.py forces this path)
        for method in ("highs", "highs-ipm"):
            res = linprog(
                cost,
                A_ub=a[: bub.size] if bub.size else None,
                b_ub=bub if bub.size else None,
                A_eq=a[bub.size :] if beq.size else None,
                b_eq=beq if beq.size else None,
                bounds=np.stack([lower, upper], axis=1),
                method=method,
                options=({} if iteration_cap is None else {"maxiter": iteration_cap})
                | ({} if presolve else {"presolve": False}),
            )
            if res.status != _LINPROG_ITERATION_LIMIT:
                break
        else:
            raise LPStalled(f"LP: no answer in {iteration_cap} iterations of either method")
        if res.status != 0:
            return None
        return LPSolution(np.asarray(res.x, dtype=np.float64), float(res.fun))
    for method in ("simplex", "ipm"):
        solver = _model(cost, a, bub, beq, lower, upper, iteration_cap, method)
        if solver is not None and not presolve:
            solver.setOptionValue("presolve", "off")
        if solver is None:
            return None
        key = (*layout, n, a.shape[0])
        if method == "simplex" and warm is not None and warm.basis is not None:
            if warm.key == key:
                solver.setBasis(warm.basis)  # an invalid basis is refused: a cold start
        solver.run()
        if solver.getModelStatus() != _highs.HighsModelStatus.kIterationLimit:
            break
    else:
        raise LPStalled(f"LP: no answer in {iteration_cap} iterations of either method")
    if solver.getModelStatus() != _highs.HighsModelStatus.kOptimal:
        return None
    if warm is not None:
        warm.basis, warm.key = solver.getBasis(), key
    x = np.array(solver.getSolution().col_value, dtype=np.float64)
    return LPSolution(x, float(solver.getInfo().objective_function_value))


def _model(
    cost: FloatArray,
    a: Any,
    bub: FloatArray,
    beq: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    iteration_cap: int | None,
    method: str,
) -> Any:
    """A HiGHS solver holding the model, its options set; ``None`` if HiGHS refuses it."""
    assert _highs is not None
    n = cost.size
    inf = _highs.kHighsInf
    m = a.shape[0]
    solver = _highs._Highs()
    solver.setOptionValue("output_flag", False)
    if method == "ipm":
        solver.setOptionValue("solver", "ipm")
    solver.setOptionValue("simplex_strategy", 1)  # dual simplex, as linprog's "highs"
    if iteration_cap is not None:
        solver.setOptionValue("simplex_iteration_limit", iteration_cap)
        solver.setOptionValue("ipm_iteration_limit", iteration_cap)
    # Devex pricing, not dual steepest edge: DSE's weights are computed afresh for a
    # given basis (about 7 ms of a 9 ms warm solve of the band's grid LP that needs 5
    # iterations); devex needs none, and cold solves take no more iterations' time.
    solver.setOptionValue("simplex_dual_edge_weight_strategy", _DEVEX)
    # The arrays' overload (the HighsLp fields copy element by element: 0.7 ms for a
    # 200-interval grid LP, five times the transfer here).
    status = solver.passModel(
        n,
        m,
        a.nnz,
        int(_highs.MatrixFormat.kColwise),
        int(_highs.ObjSense.kMinimize),
        0.0,
        np.asarray(cost, dtype=np.float64),
        np.clip(lower, -inf, inf),
        np.clip(upper, -inf, inf),
        np.concatenate([np.full(bub.size, -inf), beq]),
        np.concatenate([bub, beq]),
        a.indptr[:-1].astype(np.int32),
        a.indices.astype(np.int32),
        np.asarray(a.data, dtype=np.float64),
        np.zeros(n, dtype=np.int32),  # every variable continuous
    )
    if status == _highs.HighsStatus.kError:
        return None
    return solver
