"""A Ruckig-style random harness: random valid problems, every solver, sync mode and shaper.

Each :class:`Case` names a profile family, a solver, a sync mode and a shaper; the
harness draws seeded random problems (:func:`random_problem`), plans them and
checks every result independently of the package's own peak kernels:

* **failures**: a valid input raised (every problem drawn is in the numerical range);
* **nonfinite**: NaN or inf in the duration, the peaks or the sampled states;
* **violations**: a true peak above its limit by more than ``LIMIT_RTOL``. The true
  peak of a Bezier joint is ``|D| S_r / T**r`` with ``S_r`` from the vectorized
  oracle of ``tests/oracle.py``; a shaped motion's is bounded below by dense
  samples of the motion;
* **mismatches**: a reported peak differing from the oracle's by more than
  ``MATCH_RTOL`` (an under- or over-estimated certificate);
* **end errors**: ``q(0) != start`` or ``q(T) != goal`` beyond ``END_RTOL``, or a
  derivative at either end beyond ``END_RTOL`` of its limit; for a segment profile
  (the ``optimal`` families) also its own end state, integrated exactly
  (:func:`oracle.exact_end_state`): the motion snaps to the goal at ``T``, so a
  profile that does not close would jump there;
* **range errors**: a sampled position outside ``[min(start, goal), max(start, goal)]``
  or a step backwards (to the bit);
* **sync errors**: ``T != max T_k``, ``c_k != T_k / T``, or (phase) joints whose
  normalized progress differs.

A profile family is one entry of :data:`FAMILIES`: a function planning one
problem for a case. The long run (``scripts/long_property_run.py``) uses the same
cases, problems and checks.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from oracle import exact_end_state, modal_residual, oracle_peaks

import beztraj
from beztraj.solvers import APSOSettings

#: True peaks may exceed a limit by this relative amount (rounding of the oracle).
LIMIT_RTOL = 1e-12
#: The ``optimal`` families plan inside their limits (the 7-segment by 16 ulps, the
#: others by ``SOLVE_MARGIN``): their reported peaks and dense samples never exceed one.
OPTIMAL_LIMIT_RTOL = 0.0
#: Reported versus oracle peak: the oracle resolves a supremum to about 1e-14.
MATCH_RTOL = 1e-9
#: End states: positions and derivatives at t = 0 and T.
END_RTOL = 1e-12
#: Samples per problem for the range, monotonicity and phase checks.
SAMPLES = 65
#: A small swarm: the harness checks certificates, not APSO's optimality.
HARNESS_APSO = APSOSettings(n_particles=8, n_iterations=4)
COUNTERS = (
    "problems",
    "joints",
    "failures",
    "nonfinite",
    "violations",
    "mismatches",
    "end_errors",
    "range_errors",
    "sync_errors",
    "residual_errors",
)
#: Frequencies per band at which the residual oracle checks a band's bound.
BAND_CHECKS = 129
#: A nominal mode's residual: at most this fraction of the static deflection a_max / w^2.
NOMINAL_RTOL = 1e-12
#: A band's residual bound holds to this relative rounding.
BAND_RTOL = 1e-9

Problem = tuple[list[float], list[float], list[float], list[float], list[float]]


def random_problem(rng: np.random.Generator, max_dof: int, decades: float = 6.0) -> Problem:
    """One random valid problem ``(start, goal, v, a, j)`` of 1 to ``max_dof`` joints.

    Start positions and displacements log-uniform in ``10**-decades .. 10**decades``
    with random signs (10 % of joints stationary, 10 % of starts at 0), limits
    log-uniform in the same range, independently, so limit ratios reach
    ``10**(2 * decades)``.
    """
    n = int(rng.integers(1, max_dof + 1))

    def mag() -> np.ndarray:
        return 10.0 ** rng.uniform(-decades, decades, n)

    start = rng.choice([-1.0, 1.0], n) * mag() * (rng.random(n) >= 0.1)
    disp = rng.choice([-1.0, 1.0], n) * mag() * (rng.random(n) >= 0.1)
    goal = start + disp
    return (start.tolist(), goal.tolist(), mag().tolist(), mag().tolist(), mag().tolist())


@dataclass(frozen=True)
class Case:
    """One configuration of the harness.

    Attributes
    ----------
    family : str
        Key of :data:`FAMILIES`.
    solver, sync : str
        As ``beztraj.plan``.
    shaper : str or None
        ``"zv"``, ``"zvd"`` or ``None``.
    count : int
        Problems per run.
    max_dof : int
        Joints per problem, at most.
    decades : float
        Magnitudes drawn (see :func:`random_problem`).
    """

    family: str
    solver: str = "exact"
    sync: str = "time"
    shaper: str | None = None
    count: int = 100
    max_dof: int = 6
    decades: float = 6.0

    @property
    def name(self) -> str:
        return "/".join([self.family, self.solver, self.sync, self.shaper or "unshaped"])


def _plan_bezier(problem: Problem, case: Case, rng: np.random.Generator) -> Any:
    if case.shaper is not None:
        # A mode between a tenth and ten times the move's own frequency scale (a
        # move that stays at rest has none: 1 rad/s, inside the valid range).
        plain = beztraj.plan(*problem)
        scale = 2.0 * math.pi / plain.duration if plain.duration > 0.0 else 1.0
        omega = scale * 10.0 ** rng.uniform(-1.0, 1.0)
        return beztraj.plan(
            *problem,
            shaper=case.shaper,
            natural_frequency=omega,
            damping_ratio=float(rng.uniform(0.0, 0.2)),
        )
    apso = HARNESS_APSO if case.solver == "apso" else None
    return beztraj.plan(*problem, solver=case.solver, sync=case.sync, apso=apso, rng=rng)


def _plan_optimal(problem: Problem, case: Case, rng: np.random.Generator) -> Any:
    return beztraj.plan(*problem, profile="optimal", sync=case.sync)


def _random_snap(problem: Problem, rng: np.random.Generator) -> list[float]:
    """A snap limit per joint: ``j^2 / a`` (a jerk ramp as long as the acceleration ramp)
    times ``10**U(-1, 1)``."""
    a, j = np.array(problem[3]), np.array(problem[4])
    return (j * j / a * 10.0 ** rng.uniform(-1.0, 1.0, a.size)).tolist()


def _random_mode(problem: Problem, rng: np.random.Generator) -> beztraj.Mode:
    """One mode for every joint: a frequency between a tenth and ten times the move's own
    frequency scale, damping 0-0.1, nominal or a band of 2-15 %, half and half."""
    plain = beztraj.plan(*problem, profile="optimal")
    scale = 2.0 * math.pi / plain.duration if plain.duration > 0.0 else 1.0
    omega = scale * 10.0 ** rng.uniform(-1.0, 1.0)
    tolerance = 0.0 if rng.random() < 0.5 else float(rng.uniform(0.02, 0.15))
    return beztraj.Mode(omega, float(rng.uniform(0.0, 0.1)), tolerance=tolerance)


def _plan_optimal_snap(problem: Problem, case: Case, rng: np.random.Generator) -> Any:
    snap = _random_snap(problem, rng)
    return beztraj.plan(*problem, profile="optimal", sync=case.sync, max_snap=snap)


def _plan_optimal_modes(problem: Problem, case: Case, rng: np.random.Generator) -> Any:
    mode = _random_mode(problem, rng)
    return beztraj.plan(*problem, profile="optimal", sync=case.sync, modes=[mode])


def _plan_optimal_smooth(problem: Problem, case: Case, rng: np.random.Generator) -> Any:
    mode = _random_mode(problem, rng)
    snap = _random_snap(problem, rng)
    return beztraj.plan(*problem, profile="optimal", sync=case.sync, max_snap=snap, modes=[mode])


#: Profile families: how to plan one problem of a case. A new family is one more
#: entry here and one more line in the case lists.
FAMILIES: dict[str, Callable[[Problem, Case, np.random.Generator], Any]] = {
    "bezier": _plan_bezier,
    "optimal": _plan_optimal,
    "optimal-snap": _plan_optimal_snap,
    "optimal-modes": _plan_optimal_modes,
    "optimal-smooth": _plan_optimal_smooth,
}


def _plan_batch(problems: list[Problem]) -> list[Any] | None:
    """Exact, time-synchronized plans of equal-size problems by ``plan_batch``, or None."""
    by_dof: dict[int, list[int]] = {}
    for i, problem in enumerate(problems):
        by_dof.setdefault(len(problem[0]), []).append(i)
    out: list[Any] = [None] * len(problems)
    for rows in by_dof.values():
        arrays = [np.array([problems[i][f] for i in rows]) for f in range(5)]
        try:
            result = beztraj.plan_batch(*arrays)
        except Exception:  # noqa: BLE001 - the one-by-one path finds the culprit
            return None
        for pos, i in enumerate(rows):
            out[i] = result.trajectory(pos)
    return out


@dataclass
class Report:
    """Counters of one run and a few examples of each failure kind."""

    counts: dict[str, int] = field(default_factory=lambda: dict.fromkeys(COUNTERS, 0))
    worst_ratio: float = 0.0
    examples: list[tuple[str, str, Any, str]] = field(default_factory=list)

    def add(self, other: Report) -> None:
        for key in COUNTERS:
            self.counts[key] += other.counts[key]
        self.worst_ratio = max(self.worst_ratio, other.worst_ratio)
        self.examples.extend(other.examples[: max(0, 10 - len(self.examples))])

    def flag(self, kind: str, case: Case, problem: Problem, detail: str = "") -> None:
        self.counts[kind] += 1
        if len(self.examples) < 10:
            self.examples.append((kind, case.name, problem, detail))

    @property
    def bad(self) -> int:
        return sum(v for k, v in self.counts.items() if k not in ("problems", "joints"))


def run_case(case: Case, seed: int, index: int = 0, count: int | None = None) -> Report:
    """Plan and check ``count`` (default ``case.count``) problems of ``case``."""
    rng = np.random.default_rng([seed, index, len(case.name), *map(ord, case.name)])
    n = case.count if count is None else count
    problems = [random_problem(rng, case.max_dof, case.decades) for _ in range(n)]
    report = Report()
    motions: list[Any] | None = None
    if case.family == "bezier" and case.solver == "exact" and case.sync == "time":
        if case.shaper is None:
            motions = _plan_batch(problems)
    if motions is None:
        motions = []
        for problem in problems:
            try:
                motions.append(FAMILIES[case.family](problem, case, rng))
            except Exception as err:  # noqa: BLE001 - counted and reported
                motions.append(err)
    bezier_rows = []
    for problem, motion in zip(problems, motions, strict=True):
        report.counts["problems"] += 1
        report.counts["joints"] += len(problem[0])
        if isinstance(motion, Exception):
            report.flag("failures", case, problem, repr(motion))
            continue
        checked = _check_motion(motion, problem, case, report)
        if checked and case.shaper is None and case.family == "bezier":
            bezier_rows.append((problem, motion))
    _check_bezier_peaks(bezier_rows, case, report)
    return report


def _profiles_close(motion: Any, problem: Problem) -> bool:
    """Each joint's segments end at ``|D|`` at rest, exactly integrated (to ``END_RTOL``).

    The position to ``END_RTOL`` of the largest position the joint reaches (its
    certified range, which holds start and goal): a joint stretched by
    synchronization may swing far beyond its distance (0.057 units/s over a move of
    9.5e-6), and any float data of such a profile end ``eps`` times its swing off.
    The derivatives to ``END_RTOL`` of their limits.
    """
    start, goal = np.array(problem[0]), np.array(problem[1])
    distance = np.abs(goal - start)
    scale = np.max(np.abs(np.asarray(motion.position_range)), axis=0)
    limits = np.array(problem[2:])
    continuous = getattr(motion, "jerk_is_continuous", False)
    for k in np.flatnonzero(distance > 0.0):
        p, v, a, j = exact_end_state(motion.h[k], motion.jerk0[k], motion.snap[k])
        ends = [abs(v) / limits[0, k], abs(a) / limits[1, k]]
        if continuous:
            ends.append(abs(j) / limits[2, k])
        if abs(p - distance[k]) > END_RTOL * scale[k] or max(ends) > END_RTOL:
            return False
    return True


def _check_motion(motion: Any, problem: Problem, case: Case, report: Report) -> bool:
    """Finite values, end states, positions in range and monotone, synchronization."""
    start, goal = np.array(problem[0]), np.array(problem[1])
    limits = np.array(problem[2:])
    T = motion.duration
    peaks = np.stack([motion.peak_velocity, motion.peak_acceleration, motion.peak_jerk])
    t = np.linspace(0.0, T, SAMPLES)
    q, qd, qdd, qddd = motion.at_time(t)
    states = np.concatenate([x.ravel() for x in (q, qd, qdd, qddd)])
    if not (math.isfinite(T) and np.all(np.isfinite(peaks)) and np.all(np.isfinite(states))):
        report.flag("nonfinite", case, problem)
        return False
    scale = np.maximum(np.abs(goal - start), np.maximum(np.abs(start), np.abs(goal)))
    # Rest at both ends; the jerk too where it is continuous (a 7-segment profile's
    # jerk jumps to its limit at t = 0 and from it at t = T).
    rest = (qd, qdd, qddd) if getattr(motion, "jerk_is_continuous", True) else (qd, qdd)
    derivs = [x[[0, -1]] for x in rest]
    if (
        np.any(np.abs(q[0] - start) > END_RTOL * scale)
        or np.any(np.abs(q[-1] - goal) > END_RTOL * scale)
        or any(
            np.any(np.abs(d) > END_RTOL * lim)
            for d, lim in zip(derivs, limits[: len(derivs)], strict=True)
        )
    ):
        report.flag("end_errors", case, problem)
    elif hasattr(motion, "jerk0") and not _profiles_close(motion, problem):
        report.flag("end_errors", case, problem, "the profile's own end state")
    lo, hi = np.minimum(start, goal), np.maximum(start, goal)
    steps = np.diff(q, axis=0) * np.sign(goal - start)
    if case.family in ("bezier", "optimal"):
        if np.any(q < lo) or np.any(q > hi) or np.any(steps < 0.0):
            report.flag("range_errors", case, problem)
    else:
        # Snap-limited and vibration-constrained motions need not be monotone: the
        # samples stay inside the certified range, which holds start and goal.
        low, high = np.asarray(motion.position_range)
        ulp = 4.0 * np.spacing(np.maximum(np.abs(low), np.abs(high)))
        if np.any(q < low - ulp) or np.any(q > high + ulp) or np.any(low > lo) or np.any(high < hi):
            report.flag("range_errors", case, problem, "outside the certified position range")
    slack = OPTIMAL_LIMIT_RTOL if case.family.startswith("optimal") else LIMIT_RTOL
    if np.any(peaks > limits * (1.0 + slack)):
        report.flag("violations", case, problem, "reported peak above its limit")
    if case.shaper is not None or case.family != "bezier":
        # No Bezier shape to hand the oracle: dense samples check the certificate.
        _check_dense(motion, limits, peaks, case, problem, report)
    if getattr(motion, "max_snap", None) is not None:
        _check_snap(motion, case, problem, report)
    if getattr(motion, "modes", ()):
        _check_residuals(motion, problem, case, report)
    if case.shaper is not None:
        return True
    durations = np.asarray(motion.joint_durations)
    factors = np.asarray(motion.sync_factors)
    with np.errstate(divide="ignore", invalid="ignore"):
        expected = np.where(T > 0.0, durations / T, 0.0)
    # Phase sync of the optimal family: one normalized path for all joints, at least
    # as long as the slowest joint's own optimum in exact arithmetic; the normalized
    # limits v/|D|, a/|D|, j/|D| are rounded, so it may fall short by a few ulp.
    shared_path = case.family.startswith("optimal") and case.sync == "phase"
    longest = durations.max(initial=0.0)
    path_rtol = 8.0 * np.finfo(float).eps
    if (T < longest * (1.0 - path_rtol) if shared_path else T != longest) or np.any(
        np.abs(factors - expected) > 1e-15
    ):
        worst = float(np.max(np.abs(factors - expected), initial=0.0))
        report.flag(
            "sync_errors", case, problem, f"T {T!r}, max T_k {longest!r}, c_k off {worst:.3g}"
        )
    if case.sync == "phase":
        moving = goal != start
        if moving.sum() > 1:
            d = (goal - start)[moving]
            progress = (q[:, moving] - start[moving]) / d
            # Each position is correctly rounded: its progress is known to an ulp of
            # the position over |D| (start 1e6, D 1e-6 leaves 1e-4), plus 1e-12.
            tol = 1e-12 + 4.0 * np.finfo(float).eps * scale[moving] / np.abs(d)
            if np.any((progress - tol).max(axis=1) > (progress + tol).min(axis=1)):
                report.flag("sync_errors", case, problem, "phase progress differs")
    return True


def _check_dense(
    motion: Any,
    limits: np.ndarray,
    peaks: np.ndarray,
    case: Case,
    problem: Problem,
    report: Report,
) -> None:
    """Dense samples never beat the certified peaks nor the limits (shaped, optimal)."""
    t = np.linspace(0.0, motion.duration, 20_001)
    dense = np.stack([np.abs(x).max(axis=0) for x in motion.at_time(t)[1:]])
    ratio = float(np.max(dense / limits))
    report.worst_ratio = max(report.worst_ratio, ratio)
    slack = OPTIMAL_LIMIT_RTOL if case.family.startswith("optimal") else LIMIT_RTOL
    if np.any(dense > limits * (1.0 + slack)):
        report.flag("violations", case, problem, "dense sample above a limit")
    if np.any(dense > peaks * (1.0 + LIMIT_RTOL) + 1e-300):
        report.flag("mismatches", case, problem, "dense sample above the certified peak")


def _check_snap(motion: Any, case: Case, problem: Problem, report: Report) -> None:
    """The jerk's slopes on a dense grid stay within ``max_snap`` and the certified snap.

    The jerk of a snap-limited motion is piecewise linear, so each difference quotient
    is a convex combination of segment snaps: it never exceeds the true peak. The
    quotient's rounding is about ``eps * J / dt``, hence the ``1e-9`` allowance.
    """
    limit = np.asarray(motion.max_snap, dtype=float)
    if motion.duration == 0.0:
        return
    if not motion.jerk_is_continuous:
        report.flag("violations", case, problem, "snap-limited motion whose jerk jumps")
        return
    t = np.linspace(0.0, motion.duration, 20_001)
    jerk = motion.at_time(t)[3]
    slopes = np.abs(np.diff(jerk, axis=0)).max(axis=0) / (t[1] - t[0])
    peak = np.asarray(motion.peak_snap)
    if np.any(peak > limit * (1.0 + OPTIMAL_LIMIT_RTOL)) or np.any(slopes > limit * (1.0 + 1e-9)):
        report.flag("violations", case, problem, "snap above its limit")
    if np.any(slopes > peak * (1.0 + 1e-9) + 1e-300):
        report.flag("mismatches", case, problem, "jerk slope above the certified snap")


def _check_residuals(motion: Any, problem: Problem, case: Case, report: Report) -> None:
    """Every mode is left at rest by every joint it applies to (an independent quadrature).

    Nominal mode: residual amplitude at most ``NOMINAL_RTOL`` of the static deflection
    ``a_max / w^2``. Band: at most the mode's bound at ``BAND_CHECKS`` frequencies across
    the band, ends included, and at the nominal frequency (the package certifies the
    whole band; these samples are the oracle's own).
    """
    a_max = np.array(problem[3])
    moving = np.array(problem[1]) != np.array(problem[0])
    for mode in motion.modes:
        for k in np.flatnonzero(moving):
            if not mode.applies_to(int(k)):
                continue
            if mode.is_nominal:
                freqs = np.array([mode.natural_frequency])
                bound = NOMINAL_RTOL * a_max[k] / mode.natural_frequency**2
            else:
                low, high = mode.band
                freqs = np.append(np.linspace(low, high, BAND_CHECKS), mode.natural_frequency)
                bound = mode.residual_bound(float(a_max[k])) * (1.0 + BAND_RTOL)
            for w in freqs:
                amplitude, error = modal_residual(motion, int(k), float(w), mode.damping_ratio)
                if amplitude > bound + error:
                    report.flag(
                        "residual_errors",
                        case,
                        problem,
                        f"joint {k} at {w:.6g} rad/s: {amplitude:.3g} > {bound:.3g}",
                    )
                    return


def _check_bezier_peaks(rows: list[tuple[Problem, Any]], case: Case, report: Report) -> None:
    """True peaks ``|D| S_r / T**r`` from the oracle, for every moving joint at once."""
    mt, mp, dist, dur, lims, reps, owner = [], [], [], [], [], [], []
    for i, (problem, traj) in enumerate(rows):
        start, goal = np.array(problem[0]), np.array(problem[1])
        d = np.abs(goal - start)
        moving = d > 0.0
        if not moving.any():
            continue
        mt.append(np.asarray(traj.m_t)[moving])
        mp.append(np.asarray(traj.m_p)[moving])
        dist.append(d[moving])
        dur.append(np.full(int(moving.sum()), traj.duration))
        lims.append(np.array(problem[2:])[:, moving])
        reps.append(
            np.stack([traj.peak_velocity, traj.peak_acceleration, traj.peak_jerk])[:, moving]
        )
        owner.append(np.full(int(moving.sum()), i))
    if not mt:
        return
    m_t, m_p = np.concatenate(mt), np.concatenate(mp)
    # Many joints share a shape (the jerk-limited optimum, say): ask the oracle once each.
    shapes, inverse = np.unique(np.stack([m_t, m_p]), axis=1, return_inverse=True)
    S = oracle_peaks(shapes[0], shapes[1])[:, inverse.ravel()]
    D, T = np.concatenate(dist), np.concatenate(dur)
    limit = np.concatenate(lims, axis=1)
    reported = np.concatenate(reps, axis=1)
    who = np.concatenate(owner)
    truth = np.stack([D * S[r] / T ** (r + 1) for r in range(3)])
    ratio = truth / limit
    report.worst_ratio = max(report.worst_ratio, float(ratio.max()))
    bad = (ratio > 1.0 + LIMIT_RTOL).any(axis=0)
    off = (np.abs(reported - truth) > MATCH_RTOL * truth).any(axis=0)
    for mask, kind in ((bad, "violations"), (off, "mismatches")):
        for i in np.unique(who[mask]):
            report.flag(kind, case, rows[int(i)][0])


#: The CI run: about 20,000 problems over every family, solver, sync mode and
#: shaper (shaped plans are slow, so few).
CI_CASES = (
    Case("bezier", "exact", "time", count=16_000),
    Case("bezier", "exact", "phase", count=2_000),
    Case("bezier", "apso", "time", count=1_400),
    Case("bezier", "apso", "phase", count=600),
    Case("bezier", "exact", "time", "zv", count=4, max_dof=2, decades=2.0),
    Case("bezier", "exact", "time", "zvd", count=4, max_dof=2, decades=2.0),
    Case("optimal", "exact", "time", count=400),
    Case("optimal", "exact", "phase", count=200),
    # Snap limits and vibration modes: the LP-based solver takes 0.1-5 s per plan.
    Case("optimal-snap", "exact", "time", count=10, max_dof=2, decades=2.0),
    Case("optimal-snap", "exact", "phase", count=4, max_dof=2, decades=2.0),
    Case("optimal-modes", "exact", "time", count=6, max_dof=2, decades=2.0),
    Case("optimal-modes", "exact", "phase", count=2, max_dof=2, decades=2.0),
    Case("optimal-smooth", "exact", "time", count=2, max_dof=2, decades=2.0),
)
