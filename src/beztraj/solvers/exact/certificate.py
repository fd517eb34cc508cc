r"""Certificate of a single active limit: the global optimum without a search.

If, at the global minimizer of term ``r`` of eq 14 alone, the other two terms are
not larger, that shape is the global optimum (:math:`T \\ge c_r S_r^{1/r}` everywhere).
:func:`certify` decides it for arrays of problems; :func:`certified_small` is the same
decision for a few joints in float arithmetic (no numpy call per joint).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import NDArray

from beztraj import bezier_profile, kernel
from beztraj._types import FloatArray, IntArray
from beztraj.solvers.exact.data import single_term_minimizers, single_term_powers
from beztraj.solvers.solution import REACHED_RTOL, STATIONARY_SHAPE, Regime, ShapeSolution
from beztraj.timing import DURATION_ROUND_UP, JointMoves

__all__ = [
    "SMALL_DOF",
    "TIE_RTOL",
    "certificate_rows",
    "certified_small",
    "certify",
    "stationary_peaks",
]

#: Joints up to which :func:`solve_exact` first tries :func:`certified_small`.
SMALL_DOF = 32

#: :func:`certified_small` takes a certificate decision only when it is clear by
#: this much (relative); closer calls go to the array path, whose products differ
#: from the float path's by a few ulp (it divides the coefficients by their largest).
TIE_RTOL = 1e-12


def certify(coeffs: FloatArray) -> tuple[NDArray[np.bool_], IntArray]:
    """Which problems a single active limit certifies, and which limit.

    Certificate ``r``: term ``r`` is active (positive) and, at the global minimizer
    of term ``r`` alone, no other term of eq 14 exceeds it.

    Parameters
    ----------
    coeffs : ndarray, shape (3, M)
        Coefficients of eq 14 divided by their largest (dimensionless).

    Returns
    -------
    certified : ndarray of bool, shape (M,)
        Where a certificate holds.
    first : ndarray of int, shape (M,)
        The first certificate that holds (0 where none does).

    Examples
    --------
    >>> ok, first = certify(np.array([[0.0], [0.0], [1.0]]))
    >>> bool(ok[0]), int(first[0])
    (True, 2)
    """
    # terms[r, i]: term i at the minimizer of term r, shape (3, 3, M).
    terms = single_term_powers()[:, :, None] * coeffs[None, :, :]
    own = terms[[0, 1, 2], [0, 1, 2]]  # (3, M): each term at its own minimizer
    ok = (terms <= own[:, None, :]).all(axis=1) & (coeffs > 0.0)
    first: IntArray = np.argmax(ok, axis=0)
    certified: NDArray[np.bool_] = np.asarray(ok.any(axis=0))
    return certified, first


@functools.cache
def stationary_peaks() -> FloatArray:
    """Certified peaks of :data:`STATIONARY_SHAPE`, shape (3,)."""
    out: FloatArray = bezier_profile.normalized_peaks(*STATIONARY_SHAPE)
    out.setflags(write=False)
    return out


@functools.cache
def certificate_rows() -> tuple[
    FloatArray, tuple[tuple[float, ...], ...], tuple[tuple[float, ...], ...]
]:
    """The certificate shapes, and the terms of eq 14 at them for unit coefficients.

    Returns the rows ``(m_t, m_p, S_1, S_2, S_3)`` (rows 0-2 the single-term
    minimizers with their certified peaks, row 3 the stationary shape) as a
    read-only ``(4, 5)`` array and as tuples of floats; and
    :func:`single_term_powers` as floats, with its jerk column divided by the
    jerk term at row 2 (so that ``terms[r][2] * T_3`` is row ``r``'s jerk term
    when ``T_3`` is row 2's).
    """
    single, single_peaks = single_term_minimizers()
    rows = np.vstack(
        [np.hstack([single, single_peaks.T]), np.hstack([STATIONARY_SHAPE, stationary_peaks()])]
    )
    rows.setflags(write=False)
    terms = single_term_powers().copy()
    terms[:, 2] /= terms[2, 2]
    return rows, tuple(map(tuple, rows.tolist())), tuple(map(tuple, terms.tolist()))


def certified_small(limits: JointMoves) -> ShapeSolution | None:
    """Step 1 of :func:`solve_exact` for a few joints, in float arithmetic.

    The certificate of :func:`minimize_shapes` (the first single-term minimizer
    that no other term exceeds; near ties are left to it, so both decide alike)
    without its ~30 numpy calls. A certified joint's duration (eq 14) is its own
    term, computed as :func:`beztraj.timing.duration_from_peaks` computes it,
    operation by operation (one kernel ``cbrt`` for all jerk terms), so it equals the
    array path's to the bit: the other two terms are smaller by at least
    ``TIE_RTOL``, far more than the few ulp by which the terms of the decision
    differ. ``None`` when a joint needs the search (mixed regime): the array
    version then solves all joints.

    Parameters
    ----------
    limits : JointMoves
        Arrays of shape (n,).

    Returns
    -------
    ShapeSolution or None
        Read-only arrays of shape (n,) and (3, n).
    """
    rows, row_values, terms = certificate_rows()
    (p00, p01, p02), (p10, p11, p12), (p20, p21, _) = terms
    s1_velocity, s2_acceleration, s3_jerk = row_values[0][2], row_values[1][3], row_values[2][4]
    sqrt, round_up = math.sqrt, DURATION_ROUND_UP
    below, above = 1.0 - TIE_RTOL, 1.0 + TIE_RTOL
    distance = limits.distance
    # The jerk term at the jerk minimizer, for all joints in one call of the kernel's
    # cube root, as in the array path (timing.limit_terms): math.cbrt and np.cbrt
    # differ from it in the last bit, and only it is exact under scaling by powers
    # of 8 on every machine (tests/test_scale_invariance).
    jerk_terms = kernel.cbrt(distance * s3_jerk / limits.max_jerk).tolist()
    picks, durations = [], []  # per joint: the row of rows, the duration
    regimes = []  # per joint: its Regime (decided as regimes_from_terms does)
    stationary, mixed, reached_share = int(Regime.NONE), int(Regime.MIXED), 1.0 - REACHED_RTOL
    for d, v, a, c3 in zip(
        distance.tolist(),
        limits.max_velocity.tolist(),
        limits.max_acceleration.tolist(),
        jerk_terms,
        strict=True,
    ):
        if d == 0.0:
            picks.append(3)
            durations.append(0.0)
            regimes.append(stationary)
            continue
        c1, c2 = d / v, sqrt(d / a)
        # Certificate r: at the minimizer of term r the other two terms are not
        # larger. minimize_shapes decides on coefficients divided by their largest,
        # which moves each term by an ulp or so; so only decisions clear by
        # TIE_RTOL are taken here, and a near tie goes to the array path.
        own, x, y = p00 * c1, p01 * c2, p02 * c3
        if x <= own * below and y <= own * below:
            pick, duration = 0, d * s1_velocity / v
        elif x <= own * above and y <= own * above:
            return None  # a near tie
        else:
            own, x, y = p11 * c2, p10 * c1, p12 * c3
            if x <= own * below and y <= own * below:
                pick, duration = 1, sqrt(d * s2_acceleration / a)
            elif x <= own * above and y <= own * above:
                return None
            else:
                own, x, y = c3, p20 * c1, p21 * c2
                if x <= own * below and y <= own * below:
                    pick, duration = 2, c3
                else:
                    return None  # a near tie, or no certificate: the search
        if not 0.0 < own < math.inf:  # a zero or infinite term: the array path
            return None
        picks.append(pick)
        durations.append(duration * round_up)
        reached = own * reached_share
        regimes.append(mixed if x >= reached or y >= reached else pick)
    table = rows.take(picks, axis=0)  # (n, 5): m_t, m_p, S_1, S_2, S_3
    table.setflags(write=False)
    duration_array = np.array(durations)
    duration_array.setflags(write=False)
    columns = table.T  # read-only views of read-only data: the trajectory keeps them
    regime_array = np.array(regimes, dtype=np.int8)
    regime_array.setflags(write=False)
    return ShapeSolution(
        columns[0],
        columns[1],
        duration_array[...],
        columns[2:],
        evaluations=0,
        regimes=regime_array,
    )
