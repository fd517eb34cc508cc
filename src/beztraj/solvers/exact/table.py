"""Table starts: the search of a mixed-regime problem from the shipped optimal shapes."""

from __future__ import annotations

import numpy as np

from beztraj._types import FloatArray
from beztraj.solvers.exact.data import single_term_powers, table_nodes, table_shapes
from beztraj.solvers.exact.pieces import shape_costs
from beztraj.solvers.exact.search import slp
from beztraj.solvers.exact.steps import RADIUS_START

__all__ = [
    "SAME_BASIN",
    "TABLE_RADIUS_MIN",
    "minimize_from_table",
    "table_coordinates",
    "table_node_coefficients",
]

#: Corners of a table cell closer than this in shape (``m_t``, ``m_p``) belong to
#: one basin and give one start; farther ones (a basin switch in the cell) each
#: give their own start. Within one basin neighbouring nodes differ by < 0.03
#: (the table's largest in-basin step); a basin switch jumps by > 0.05.
SAME_BASIN = 0.05

#: Smallest trust radius at a table start (its estimated error, see
#: :func:`minimize_from_table`); a radius too small only costs a few doublings.
TABLE_RADIUS_MIN = 1e-4


def table_coordinates(coeffs: FloatArray) -> tuple[FloatArray, FloatArray]:
    r"""Coordinates ``(x, z)`` of problems in the table of optimal shapes.

    The optimum depends on the ratios of the coefficients only. The table uses

    .. math:: x = \frac{c_2}{c_1 + c_2},
              \qquad z = \log_{10} \frac{c_3}{H}, \quad
              H = \max(c_1 P_{31}, c_2 P_{32}) / P_{33},

    where :math:`P_{3i}` is term ``i`` (unit coefficient) at the minimizer of
    ``S_3``: ``z >= 0`` is exactly the jerk certificate, and the mixed regimes
    lie in ``z < 0``. ``x in [0, 1]`` covers every ratio of ``c_1`` to ``c_2``
    (:math:`x = 1/(1 + \lambda_a^{-1/2})`), so the arms of the mixed region,
    which reach ``c_1 -> 0`` or ``c_2 -> 0``, stay inside the table; only ``z``
    is cut, at ``TABLE_Z_MIN``.

    Parameters
    ----------
    coeffs : ndarray, shape (3, M)
        Non-negative, ``c_1 + c_2 > 0`` (dimensionless or s: only ratios matter).

    Returns
    -------
    x, z : ndarray, shape (M,)
        Dimensionless; ``z = -inf`` when ``c_3 = 0``.

    Examples
    --------
    >>> x, z = table_coordinates(table_node_coefficients(np.array([0.25]), np.array([-0.5])))
    >>> [round(float(x[0]), 12), round(float(z[0]), 12)]
    [0.25, -0.5]
    """
    powers = single_term_powers()[2]
    h = np.maximum(coeffs[0] * powers[0], coeffs[1] * powers[1]) / powers[2]
    with np.errstate(divide="ignore"):
        z = np.log10(coeffs[2] / h)
    x: FloatArray = coeffs[1] / (coeffs[0] + coeffs[1])
    return x, z


def table_node_coefficients(x: FloatArray, z: FloatArray) -> FloatArray:
    """Coefficients with the table coordinates ``(x, z)`` (inverse of the map).

    Parameters
    ----------
    x, z : ndarray, shape (M,)
        ``x in [0, 1]``, ``z`` finite.

    Returns
    -------
    ndarray, shape (3, M)
        ``c_1 = 1 - x``, ``c_2 = x``, ``c_3`` from ``z`` (dimensionless).
    """
    powers = single_term_powers()[2]
    c1, c2 = 1.0 - x, x
    c3 = np.maximum(c1 * powers[0], c2 * powers[1]) / powers[2] * 10.0**z
    return np.stack([c1, c2, c3])


def minimize_from_table(
    coeffs: FloatArray, x: FloatArray, z: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """SLP from the optimal shapes at the corners of each problem's table cell.

    Corners within ``SAME_BASIN`` of an earlier corner join its group; each group
    starts once, from the bilinear interpolation of its corners. A cell crossed by a
    basin switch thus starts in every basin its corners hold. The best certified
    result wins (the first on ties). The trust radius of a start is its expected
    error: the cell's twist ``|S00 - S10 - S01 + S11|`` when one basin holds all
    four corners, otherwise the group's spread.
    """
    shapes = table_shapes()
    nx, nz = table_nodes()
    i = np.clip(np.searchsorted(nx, x, side="right") - 1, 0, nx.size - 2)
    k = np.clip(np.searchsorted(nz, z, side="right") - 1, 0, nz.size - 2)
    fx = (x - nx[i]) / (nx[i + 1] - nx[i])
    fz = (z - nz[k]) / (nz[k + 1] - nz[k])
    corners = np.stack(
        [shapes[i, k], shapes[i + 1, k], shapes[i, k + 1], shapes[i + 1, k + 1]], axis=1
    )  # (M, 4, 2)
    weight = np.stack([(1 - fx) * (1 - fz), fx * (1 - fz), (1 - fx) * fz, fx * fz], axis=1)
    # group[:, q]: the first corner within SAME_BASIN of corner q.
    dist = np.linalg.norm(corners[:, :, None] - corners[:, None, :], axis=-1)  # (M, 4, 4)
    group = np.argmax(dist < SAME_BASIN, axis=2)
    x0, r0, owner = [], [], []
    for q in range(4):
        lead = np.flatnonzero(group[:, q] == q)  # problems where corner q leads a group
        member = group[lead] == q  # (L, 4)
        w = weight[lead] * member + 1e-300 * member  # every member counts, even at w = 0
        start = np.einsum("lq,lqd->ld", w, corners[lead]) / w.sum(axis=1)[:, None]
        c = corners[lead]
        spread = np.where(member, np.linalg.norm(c - start[:, None], axis=-1), 0.0).max(axis=1)
        # One basin at all four corners: the bilinear error is of the order of
        # the cell's twist; otherwise of the group's spread.
        twist = np.linalg.norm(c[:, 0] - c[:, 1] - c[:, 2] + c[:, 3], axis=-1)
        x0.append(start)
        r0.append(
            np.clip(np.where(member.all(axis=1), twist, spread), TABLE_RADIUS_MIN, RADIUS_START)
        )
        owner.append(lead)
    who = np.concatenate(owner)
    order = np.argsort(who, kind="stable")  # by problem, each one's groups in corner order
    who = who[order]
    xs, peaks = slp(np.concatenate(x0)[order], coeffs[:, who], np.concatenate(r0)[order])
    total = shape_costs(peaks, coeffs[:, who]).max(axis=0)
    # First minimum of each problem's segment: the stable lexsort puts the lowest
    # cost first and, among equal costs, the earliest corner group.
    first = np.lexsort((total, who))
    pick = first[np.r_[0, np.flatnonzero(np.diff(who[first])) + 1]]
    return xs[pick], peaks[:, pick]
