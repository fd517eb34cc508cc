"""Reliability of the snap-limited and vibration-constrained ``optimal`` family.

Faults found by the long property run's ``optimal-snap``, ``optimal-modes`` and
``optimal-smooth`` families (``scripts/long_property_run.py --family ...``), each
with a test that failed before its fix.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from oracle import modal_residual

import beztraj
from beztraj import Mode

OPTIONS = [
    {"max_snap": [1.0]},
    {"modes": [Mode(3.0, 0.05)]},
    {"max_snap": [1.0], "modes": [Mode(3.0, 0.0, tolerance=0.1)]},
]


@pytest.mark.parametrize("sync", ["time", "phase"])
@pytest.mark.parametrize("options", OPTIONS, ids=["snap", "mode", "snap+band"])
def test_a_joint_that_stays_put(options: dict[str, object], sync: str) -> None:
    """Every joint at its goal: a motion of duration 0 at rest (it raised ValueError)."""
    m = beztraj.plan(
        [-1.25], [-1.25], [49.5], [4.02], [0.846], profile="optimal", sync=sync, **options
    )
    assert m.duration == 0.0
    assert m.peak_velocity.tolist() == [0.0]
    q = m.at_time([0.0])[0]
    assert q.tolist() == [[-1.25]]
    assert m.position_range.tolist() == [[-1.25], [-1.25]]


def test_synchronized_duration_is_the_slowest_joints() -> None:
    """``T == max_k T_k`` to the bit: the re-solved joint's segment sum was 2 ulp longer."""
    start = [-51.6341460048077, -0.0713874631399571]
    goal = [-53.10850406592693, -3.4270937281848424]
    v = [0.05289986560904723, 0.08828899516829099]
    a = [0.12988242888561083, 49.046342504179904]
    j = [1.3163176536034706, 2.3908558263540214]
    for factor in (0.13, 0.5, 1.0, 4.7, 9.0):
        snap = (np.array(j) ** 2 / np.array(a) * factor).tolist()
        m = beztraj.plan(start, goal, v, a, j, profile="optimal", max_snap=snap)
        assert m.duration == float(np.max(m.joint_durations))
        expected = np.asarray(m.joint_durations) / m.duration
        assert np.all(np.abs(np.asarray(m.sync_factors) - expected) <= 1e-15)
        q = m.at_time([0.0, m.duration])[0]
        assert np.all(np.abs(q - np.array([start, goal])) <= 1e-12 * 60.0)


def test_modal_residual_oracle_matches_the_closed_form() -> None:
    """The harness's quadrature oracle against the package's closed-form residual."""
    from beztraj.optimal.residual import residual_amplitude

    m = beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0], profile="optimal")
    seg = m.segments(0)
    for w in (50.0, 135.72, 150.8, 400.0):
        amp, err = modal_residual(m, 0, w, 0.03)
        closed = float(residual_amplitude(seg.h, seg.jerk0, seg.snap, [w], 0.03)[0])
        assert math.isclose(amp, closed, rel_tol=1e-9), (w, amp, closed)
        assert err < 1e-9 * amp


#: Snap-limited joints whose certified peaks were up to 2.7e-12 above a limit (the
#: moving average's knot states, the recovery's aim at 1 - 1e-12 of a limit):
#: (start, goal, v, a, j, snap).
OVER_THE_LIMIT = [
    ([30.861231670941617], [39.96097753472879], [9.809800078973703], [0.05608099255478495],
     [19.223760386376316], [27573.3560415015]),
    ([-0.022795002260781703, -0.019452275938050215], [4.448175830882773, -0.038575353244061375],
     [0.5609071706503553, 0.01023071795054187], [68.498149236359, 0.02223073804987913],
     [0.18456600489611036, 82.74963376905396], [5.8002507764363844e-05, 604643.4907847502]),
    ([-51.6341460048077, -0.0713874631399571], [-53.10850406592693, -3.4270937281848424],
     [0.05289986560904723, 0.08828899516829099], [0.12988242888561083, 49.046342504179904],
     [1.3163176536034706, 2.3908558263540214], [60.49945797665368, 0.8630409249159237]),
    ([-0.9589882271820708], [6.55839303548199], [0.14894875239732835], [0.0751821870623773],
     [1.235531458890901], [146.2290927008487]),
]  # fmt: skip


@pytest.mark.parametrize("sync", ["time", "phase"])
@pytest.mark.parametrize("case", OVER_THE_LIMIT, ids=range(len(OVER_THE_LIMIT)))
def test_certified_peaks_never_exceed_a_limit(case: tuple[list[float], ...], sync: str) -> None:
    """No slack at all: every certified peak <= its limit, and dense samples agree."""
    *problem, snap = case
    m = beztraj.plan(*problem, profile="optimal", sync=sync, max_snap=snap)
    peaks = np.stack([m.peak_velocity, m.peak_acceleration, m.peak_jerk, m.peak_snap])
    limits = np.array([*problem[2:], snap])
    assert np.all(peaks <= limits), peaks / limits - 1.0
    t = np.linspace(0.0, m.duration, 20_001)
    dense = np.stack([np.abs(x).max(axis=0) for x in m.at_time(t)[1:]])
    assert np.all(dense <= peaks[:3] * (1.0 + 1e-12) + 1e-300)


def test_modes_peaks_never_exceed_a_limit() -> None:
    """The vibration-constrained plan of Table 4's stage, nominal and band: no slack."""
    for mode in (Mode(150.8, 0.03), Mode(150.8, 0.03, tolerance=0.1)):
        m = beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0], profile="optimal", modes=[mode])
        peaks = np.array([m.peak_velocity[0], m.peak_acceleration[0], m.peak_jerk[0]])
        assert np.all(peaks <= np.array([1.24, 6.0, 80.0])), peaks


def test_a_band_too_wide_for_the_solver_is_refused_in_one_line() -> None:
    """A +-10 % band at 1e5 rad/s spans ~3000 oscillations: it ran out of memory."""
    from beztraj.errors import InputError

    for omega in (3e3, 1e5, 1e30):
        with pytest.raises(InputError, match=r"^modes\[0\]\.tolerance: the band spans"):
            beztraj.plan(
                [0.0], [0.8], [1.24], [6.0], [80.0], profile="optimal",
                modes=[Mode(omega, 0.0, tolerance=0.1)],
            )  # fmt: skip
    # A nominal mode at any frequency of the range plans (zero residual at omega).
    m = beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0], profile="optimal", modes=[Mode(1e30)])
    fastest = beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0], profile="optimal").duration
    assert fastest <= m.duration <= fastest * (1.0 + 1e-6)


def test_band_certificate_bounds_its_samples(monkeypatch: pytest.MonkeyPatch) -> None:
    """A bound the gaps cannot meet within the sample budget: the certificate stops at
    MAX_SAMPLES (the doubling ran out of memory) and reports the open gaps' middles."""
    from beztraj.optimal import band

    m = beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0], profile="optimal")
    seg = m.segments(0)
    low, high = 1e5, 1.2e5
    loose = band.band_certificate(seg.h, seg.jerk0, seg.snap, low, high, 0.0, 1e-9, 1001)
    monkeypatch.setattr(band, "MAX_SAMPLES", 4000)
    tight = band.band_certificate(
        seg.h, seg.jerk0, seg.snap, low, high, 0.0, loose.upper * 0.999, 1001
    )
    assert tight.samples <= 4000
    assert not tight.certified and tight.excess.size
    assert np.all((tight.excess > low) & (tight.excess < high))


#: Multi-joint problems whose nominal mode is slow for some joint's own move (found by
#: ``--family optimal-modes --n 200 --max-dof 3 --decades 2 --seed 28``): those joints
#: got the ZV-shaped fallback, whose shifted knots were computed in absolute time and
#: left 2e-12 to 5e-11 of the static deflection ``a_max / w^2`` ringing (confirmed in
#: 60-digit arithmetic on the returned segments).
SLOW_MODE_CASES = [
    (
        [-0.0, 0.6727111783093614],
        [-13.922848719397631, -31.869759428951635],
        [16.572932754125205, 1.4060371994066099],
        [0.02492512440666612, 0.02050392667764133],
        [1.5620511545110565, 49.29456491380254],
        Mode(0.41843073012889426, 0.0864728877674949),
    ),
    (
        [11.112991073407162, -0.0, 0.017822502748590017],
        [-44.145288201456296, -2.703507312131032, -13.65776816797473],
        [0.012457072532753589, 0.14275239123579955, 90.55807969399196],
        [6.277528768301995, 0.08631114306300733, 17.213237382665415],
        [9.527122215398817, 69.59181707126817, 0.7052842833314025],
        Mode(0.006170480591865473, 0.0395860234451563),
    ),
    (
        [0.03951401196507681, -0.5835509259929502, -0.028070957479216226],
        [-0.5736003561942866, -6.423055846006261, -8.710566288892737],
        [0.4251293749815035, 68.12265796610856, 21.156356189692314],
        [0.012377756569347349, 0.047242785120133676, 0.02887203910718366],
        [39.625330079471645, 0.3506448409185569, 0.012105986150628757],
        Mode(0.030307582542189865, 0.0600819826739388),
    ),
]


@pytest.mark.parametrize("case", SLOW_MODE_CASES, ids=["0.42", "0.0062", "0.030"])
def test_nominal_residual_of_a_slow_mode_is_below_1e12(case: tuple[object, ...]) -> None:
    """Every joint leaves the nominal mode at rest to 1e-12 of its static deflection."""
    start, goal, v, a, j, mode = case
    m = beztraj.plan(start, goal, v, a, j, profile="optimal", modes=[mode])
    w = mode.natural_frequency
    for k in range(len(start)):
        amplitude, error = modal_residual(m, k, w, mode.damping_ratio)
        assert amplitude <= 1e-12 * a[k] / w**2 + error, k


#: Snap-limited problems with a joint stretched far below its limits by time
#: synchronization (found by ``--family optimal-snap --n 1000 --max-dof 3 --seed 33``,
#: limits over 1e+-6): that joint's fixed-duration grid profile ended its jerk at rest
#: to rounding of the jerk *limit*, 1e-7 to 5e-7 of its own peak jerk, so the motion
#: counted as bang-bang and ``peak_snap`` raised.
STRETCHED_SNAP_CASES = [
    (
        [-0.0, 2.179616759081534e-06],
        [1185.8702913180227, -0.02602536731001404],
        [0.042816885341254704, 1694.3657976211791],
        [90867.23069482815, 114.89093410762884],
        [0.6267303311679888, 0.028086061450305774],
        [2.985570083736262e-05, 2.4600517936642513e-05],
    ),
    (
        [-0.2540018081452156, 22.458629640159185],
        [-43959.97516459443, 22.27595388380407],
        [0.05419528167089937, 3019.9234604347407],
        [1523.6907892683319, 15.775814392599626],
        [47428.78924210351, 6.734529571615909e-05],
        [566936.2812871124, 2.159397557659865e-09],
    ),
]


@pytest.mark.parametrize("case", STRETCHED_SNAP_CASES, ids=["42x", "26x"])
def test_a_stretched_snap_limited_joint_ends_at_rest(case: tuple[list[float], ...]) -> None:
    start, goal, v, a, j, snap = case
    m = beztraj.plan(start, goal, v, a, j, profile="optimal", max_snap=snap)
    assert m.jerk_is_continuous
    assert np.all(np.asarray(m.peak_snap) <= np.asarray(snap))
    end_jerk = (m.jerk0 + m.snap * m.h)[:, -1]
    assert np.all(np.abs(end_jerk) <= 1e-12 * np.asarray(m.peak_jerk))


#: A snap limit whose ``J / S`` (100 s) dwarfs the 7-segment (0.74 s), with a band
#: (``--family optimal-smooth --n 100 --max-dof 3 --seed 34``, limits over 1e+-6):
#: one of the band LPs of the duration search at 4.6 s made HiGHS's dual simplex
#: cycle for over a million iterations, its memory growing until the worker was
#: killed at 24 GB.
CYCLING_BAND_CASE = (
    [0.0],
    [2.9854403270498144e-05],
    [215388.9178892969],
    [0.526775016137809],
    [0.002359800843899196],
    [2.3587333166013264e-05],
    Mode(9.275917976827479, 0.012169096072636177, tolerance=0.13620188010499476),
)


def test_a_band_lp_that_makes_the_simplex_cycle_is_capped() -> None:
    from beztraj.optimal.vibration import solve_joint_detailed

    start, goal, v, a, j, snap, mode = CYCLING_BAND_CASE
    m = beztraj.plan(start, goal, v, a, j, profile="optimal", max_snap=snap, modes=[mode])
    shaped = solve_joint_detailed(goal[0], v[0], a[0], j[0], snap[0], [mode], None)
    # Planned by the LP (well below the 101 s snap cascade) within every limit.
    assert m.duration < 5.0
    limits = [v, a, j, snap]
    peaks = [m.peak_velocity, m.peak_acceleration, m.peak_jerk, m.peak_snap]
    assert all(float(p[0]) <= lim[0] for p, lim in zip(peaks, limits, strict=True))
    assert shaped.segments.duration == m.duration
    # The band holds at its edges and centre (independent quadrature).
    bound = mode.residual_bound(a[0])
    low, high = mode.band
    for w in (low, mode.natural_frequency, high):
        amplitude, error = modal_residual(m, 0, w, mode.damping_ratio)
        assert amplitude <= bound * (1.0 + 1e-9) + error, w


@pytest.mark.parametrize("direct", [True, False], ids=["highs", "linprog"])
def test_a_grid_lp_without_an_answer_leaves_the_shaped_profile(
    monkeypatch: pytest.MonkeyPatch, direct: bool
) -> None:
    """Both HiGHS methods at their iteration cap: the planner's shaped profile, certified."""
    import beztraj.optimal.highs as highs
    import beztraj.optimal.lp as lp
    from beztraj.optimal.vibration import _own_solution, solve_joint_detailed

    if not direct:
        monkeypatch.setattr(highs, "_highs", None)
    monkeypatch.setattr(lp, "ITERATIONS_PER_SIZE", 0)
    _own_solution.cache_clear()
    with pytest.raises(highs.LPStalled, match=r"^LP: no answer in 0 iterations"):
        lp.grid_lp(0.8, (1.24, 6.0, 80.0), [], 1.0, 50, "none")
    mode = Mode(150.8, 0.03)
    solution = solve_joint_detailed(0.8, 1.24, 6.0, 80.0, None, [mode], None)
    _own_solution.cache_clear()
    assert solution.method == "shaped"
    m = beztraj.plan([0.0], [0.8], [1.24], [6.0], [80.0], profile="optimal", modes=[mode])
    _own_solution.cache_clear()
    assert m.duration == solution.segments.duration
    amplitude, error = modal_residual(m, 0, 150.8, 0.03)
    assert amplitude <= 1e-12 * 6.0 / 150.8**2 + error


#: Snap-limited problems whose recovered profiles did not end at rest to 1e-12 of the
#: limits (``--family optimal-snap --n 1000 --max-dof 3 --seed 33``, limits over
#: 1e+-6, found once the harness integrated each profile's own end state exactly):
#: a joint that synchronization stretched 8.5 times ended with an acceleration of
#: 2.7e-12 of its limit, above its own peak, its end state scaled by the limits (its
#: jerk then jumped to 0 at ``T``: a sampled jerk slope 1.4e-9 above the snap limit);
#: and a move whose snap ramps of 5 ms bracket an acceleration plateau of 2326 s,
#: whose recovered ramp lengths cannot resolve the end acceleration better than
#: 1.5e-12 of the limit (the cascade it started from closes exactly).
UNCLOSED_SNAP_CASES = [
    (
        [-0.2035191786474364, 127526.91370189139],
        [-28672.10118297155, 126726.89894162561],
        [0.009900614406668114, 10862.68118121045],
        [967577.946952831, 127758.5696959174],
        [4.683400988874555e-05, 1.6067059445121097e-06],
        [7.631742313105971e-15, 3.445522979866062e-17],
    ),
    (
        [917065.1580369214, -0.049250833951570865],
        [918851.3712167442, -0.04935152681928692],
        [4.74779323545616, 3.408519650627142e-05],
        [0.0003299876043087506, 2829.6390069241947],
        [0.07947227084903719, 74206.9522914069],
        [12.862693288443163, 1293545.1406490416],
    ),
]


@pytest.mark.parametrize("case", UNCLOSED_SNAP_CASES, ids=["stretched", "plateau"])
def test_snap_limited_profiles_end_at_rest_exactly(case: tuple[list[float], ...]) -> None:
    from oracle import exact_end_state

    start, goal, v, a, j, snap = case
    m = beztraj.plan(start, goal, v, a, j, profile="optimal", max_snap=snap)
    scale = np.max(np.abs(np.asarray(m.position_range)), axis=0)
    for k in range(len(start)):
        p, vel, acc, jerk = exact_end_state(m.h[k], m.jerk0[k], m.snap[k])
        assert abs(p - abs(goal[k] - start[k])) <= 1e-12 * scale[k], k
        assert abs(vel) <= 1e-12 * v[k] and abs(acc) <= 1e-12 * a[k], k
        assert abs(jerk) <= 1e-12 * j[k], k
    t = np.linspace(0.0, m.duration, 20_001)
    slopes = np.abs(np.diff(m.at_time(t)[3], axis=0)).max(axis=0) / (t[1] - t[0])
    assert np.all(slopes <= np.asarray(snap) * (1.0 + 1e-9))


def test_a_joint_no_margin_re_solves_at_the_common_duration_rests_after_its_optimum() -> None:
    """``--family optimal-snap --n 3000 --max-dof 3 --seed 35``: DurationTooShortError.

    With the switch-time program's end rows scaled by the limits, joint 1's own
    optimum (1725 s) ended with an acceleration of -1.9e-10, five times its own peak,
    its re-solve at the common 1853.6 s was certified at no margin, and the wider
    margins' own optima (the cascade, 2181 s) were longer: the re-solve raised. The
    end rows are scaled by the own peaks; a margin whose own optimum is longer is
    skipped, and the last resort is rest followed by the own optimum.
    """
    from oracle import exact_end_state

    start = [-0.36688344593228955, 846137.6864658004]
    goal = [-4.547104014455433, 846137.68659662]
    v, a = [0.013304392076781095, 205.2110962046461], [468.3219878442078, 111224.48895598909]
    j = [0.00045947362778769163, 2.1535359439150125e-05]
    snap = [2.148667426695065e-10, 3.506632655214038e-15]
    m = beztraj.plan(start, goal, v, a, j, profile="optimal", max_snap=snap)
    assert m.duration == float(np.max(m.joint_durations))
    peaks = np.stack([m.peak_velocity, m.peak_acceleration, m.peak_jerk, m.peak_snap])
    assert np.all(peaks <= np.array([v, a, j, snap]))
    for k in range(2):
        p, vel, acc, jerk = exact_end_state(m.h[k], m.jerk0[k], m.snap[k])
        assert abs(p - abs(goal[k] - start[k])) <= 1e-12 * max(abs(start[k]), abs(goal[k]))
        assert abs(vel) <= 1e-12 * v[k] and abs(acc) <= 1e-12 * a[k] and abs(jerk) <= 1e-12 * j[k]


def test_a_joint_padded_to_the_common_duration_rests_first() -> None:
    """``--family optimal-smooth --n 150 --max-dof 3 --decades 2 --seed 54``: end error.

    Joint 1's band (0.001 rad/s, +-12.5 %) cannot be met at the common 2713 s by a
    shaped profile, so it keeps its own optimum (365 s) and rests the remaining 2348 s.
    Resting after it carried the optimum's end acceleration of 4e-16 units/s² over the
    rest: the joint ended 1e-9 off its goal and 9.3e-13 units/s from rest (1.5e-12 of
    its limit). It now rests first: its end state is its own optimum's.
    """
    from oracle import exact_end_state

    start = [0.4757126143148494, -0.42659386697000856]
    goal = [83.86953898174998, 1.804360318020764]
    v, a = [0.03073899611831715, 0.6235812126153177], [57.89031473355642, 0.018265067017352678]
    j = [70.99702054414834, 0.011090281208282291]
    snap = [262.86088778351944, 0.0006882887570160782]
    mode = beztraj.Mode(0.001024396084803566, 0.08494281630597164, tolerance=0.1252017249624402)
    m = beztraj.plan(start, goal, v, a, j, profile="optimal", max_snap=snap, modes=[mode])
    assert m.joint_durations[1] < 0.2 * m.duration
    rest = m.h[1][0]
    assert m.jerk0[1][0] == 0.0 and rest == pytest.approx(m.duration - m.joint_durations[1])
    q = m.at_time(np.linspace(0.0, rest, 5))[0][:, 1]
    assert np.all(q == start[1])
    for k in range(2):
        p, vel, acc, jerk = exact_end_state(m.h[k], m.jerk0[k], m.snap[k])
        assert abs(p - abs(goal[k] - start[k])) <= 1e-12 * max(abs(start[k]), abs(goal[k]))
        assert abs(vel) <= 1e-12 * v[k] and abs(acc) <= 1e-12 * a[k] and abs(jerk) <= 1e-12 * j[k]


def test_no_margin_re_solves_a_common_duration_then_the_joint_is_padded(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The last resort of ``solve_joint_detailed`` at a given duration (never seen in runs).

    Where every margin's re-solve at the duration fails, the joint rests, then runs its
    own optimum at the given limits: exactly the duration, its goal and rest reached,
    its residual its own optimum's, every certified peak within the given limits.
    """
    from oracle import exact_end_state

    import beztraj.optimal.vibration as vib
    from beztraj.optimal.segments import certified_peaks

    limits = (1.24, 6.0, 80.0)
    mode = Mode(150.8, 0.03)
    own = vib.solve_joint(0.8, *limits, modes=[mode])
    solve = vib._solve

    def failing(*args: object, **kwargs: object) -> vib.JointSolution:
        if args[-1] is not None:  # a given duration: as if every margin's peak were over
            raise vib.DurationTooShortError("planted")
        return solve(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(vib, "_solve", failing)
    found = vib.solve_joint_detailed(0.8, *limits, modes=[mode], duration=1.5)
    assert found.method == "padded"
    seg = found.segments
    assert seg.duration == pytest.approx(1.5, rel=1e-15)
    assert seg.jerk0[0] == 0.0 and seg.h[0] == pytest.approx(1.5 - own.duration, rel=1e-12)
    p, vel, acc, jerk = exact_end_state(seg.h, seg.jerk0, seg.snap)
    assert abs(p - 0.8) <= 1e-12 * 0.8
    assert abs(vel) <= 1e-12 * limits[0] and abs(acc) <= 1e-12 * limits[1]
    pk = certified_peaks(seg.h, seg.jerk0, seg.snap)
    assert pk.velocity <= limits[0] and pk.acceleration <= limits[1] and pk.jerk <= limits[2]
    motion = beztraj.plan([0.0], [0.8], *([x] for x in limits), profile="optimal", modes=[mode])
    padded = beztraj.optimal.trajectory.OptimalMotion(
        motion.problem,
        seg.h[None, :],
        seg.jerk0[None, :],
        seg.snap[None, :],
        [1.5],
        modes=motion.modes,
    )
    amplitude, rounding = modal_residual(padded, 0, mode.natural_frequency, mode.damping_ratio)
    assert amplitude <= 4e-12 * limits[1] / mode.natural_frequency**2 + rounding


@pytest.mark.parametrize("snap", [1e-100, 1e-80, 1e-50])
def test_a_snap_limit_far_below_the_others_still_ends_at_rest(snap: float) -> None:
    """A snap limit out of all proportion (1e-80 against a jerk limit of 1e4).

    The switch-time program's rows, scaled by the limits, all sat below rounding: it
    returned one ramp of snap (end velocity equal to its own peak, the jerk jumping to
    0) and the limit-relative check called it at rest. At rest is now also judged on
    the motion's own peaks; the snap cascade is returned.
    """
    from oracle import exact_end_state

    from beztraj.optimal.segments import certified_peaks

    limits = ([10.0], [100.0], [1e4])
    m = beztraj.plan([0.0], [1e-3], *limits, profile="optimal", max_snap=[snap])
    h, jerk0, rate = m.h[0], m.jerk0[0], m.snap[0]
    pk = certified_peaks(h, jerk0, rate)
    p, v, a, j = exact_end_state(h, jerk0, rate)
    assert abs(p - 1e-3) <= 1e-12 * 1e-3
    assert abs(v) <= 1e-9 * pk.velocity and abs(a) <= 1e-9 * pk.acceleration
    assert abs(j) <= 1e-9 * pk.jerk and m.jerk_is_continuous
    assert pk.snap <= snap and pk.jerk <= 1e4


@pytest.mark.parametrize("options", OPTIONS[:2] + [{"modes": [Mode(150.8, 0.03, tolerance=0.1)]}])
def test_a_goal_on_a_position_bound_is_reached(options: dict[str, object]) -> None:
    """Bounds equal to the goals (a move to a joint limit): refused before by rounding.

    The certified range put a monotone joint 1 ulp past its goal (a knot rounded, the
    end closed to 1e-14), and the plan was refused as leaving ``max_position``.
    """
    start, goal = [0.0, 0.1], [0.8, -0.2]
    limits = ([1.24, 1.0], [6.0, 5.0], [80.0, 60.0])
    kwargs = {**options}
    if "max_snap" in kwargs:
        kwargs["max_snap"] = [5287.0, 5287.0]
    m = beztraj.plan(
        start,
        goal,
        *limits,
        profile="optimal",
        min_position=[0.0, -0.2],
        max_position=[0.8, 0.1],
        **kwargs,
    )
    assert m.position_range.tolist() == [[0.0, -0.2], [0.8, 0.1]]
    q = m.at_time(np.linspace(0.0, m.duration, 20_001))[0]
    assert np.all(q >= [0.0, -0.2]) and np.all(q <= [0.8, 0.1])
    assert q[-1].tolist() == goal


@pytest.mark.parametrize("sync", ["time", "phase"])
def test_a_joint_whose_optimum_overshoots_a_bound_takes_the_shaped_profile(sync: str) -> None:
    """A band over a short move: the optimum passes the goal (0.0118195 > 0.0118).

    With the goal on ``max_position`` the plan was refused; the joint is now planned
    with the shaped profile, which never moves backwards, and the other joint is
    re-solved at the new common duration. Checked independently: positions sampled,
    the end state exact, the band by the oracle's Duhamel integral.
    """
    from oracle import exact_end_state

    mode = Mode(46.9516, 0.0244, tolerance=0.2)
    start, goal = [0.0, 0.3], [0.0118, 0.5]
    limits = ([0.7235, 1.0], [1.4556, 3.0], [314.9225, 40.0])
    if sync == "phase":  # joint 1 a scaled copy of joint 0: the shared path is joint 0's
        goal[1] = 0.3 + 2.0 * 0.0118
        limits = tuple([x[0], 2.0 * x[0]] for x in limits)
    free = beztraj.plan(start, goal, *limits, profile="optimal", modes=[mode], sync=sync)
    assert free.position_range[1, 0] > 0.0118  # the optimum overshoots
    bounded = beztraj.plan(
        start,
        goal,
        *limits,
        profile="optimal",
        modes=[mode],
        sync=sync,
        min_position=[0.0, 0.3],
        max_position=goal,
    )
    assert bounded.position_range.tolist() == [[0.0, 0.3], goal]
    t = np.linspace(0.0, bounded.duration, 40_001)
    q, qd, qdd, qddd = bounded.at_time(t)
    assert np.all(q >= [0.0, 0.3]) and np.all(q <= goal) and q[-1].tolist() == goal
    for k in range(2):
        assert np.abs(qd[:, k]).max() <= limits[0][k] and np.abs(qdd[:, k]).max() <= limits[1][k]
        p, v, a, _ = exact_end_state(bounded.h[k], bounded.jerk0[k], bounded.snap[k])
        assert abs(p - abs(goal[k] - start[k])) <= 1e-12 * abs(goal[k] - start[k])
        assert abs(v) <= 1e-12 * limits[0][k] and abs(a) <= 1e-12 * limits[1][k]
        bound = mode.residual_bound(limits[1][k])
        for w in mode.band_frequencies(41):
            amplitude, rounding = modal_residual(bounded, k, float(w), mode.damping_ratio)
            assert amplitude <= bound * (1 + 1e-9) + rounding


def test_a_monotone_joint_stretched_to_a_slower_joint_keeps_its_band() -> None:
    """The overshooting joint is not the slowest: its shaped profile is stretched.

    Stretched, the ZV stack chosen at its own duration left the band 5.3 times over
    its bound (the stretched profile was not certified); now it is certified, else
    the joint rests before its own shaped profile.
    """
    mode = Mode(61.235, 0.0625, tolerance=0.2819, joints=(0,))
    start, goal = [0.0, 0.0], [0.0359, 0.3]
    limits = ([1.2625, 1.0], [1.6175, 1.0], [456.86, 10.0])
    free = beztraj.plan(start, goal, *limits, profile="optimal", modes=[mode])
    assert free.position_range[1, 0] > goal[0]
    m = beztraj.plan(
        start,
        goal,
        *limits,
        profile="optimal",
        modes=[mode],
        min_position=[0.0, 0.0],
        max_position=goal,
    )
    assert m.position_range.tolist() == [start, goal] and m.joint_durations[0] < m.duration
    bound = mode.residual_bound(limits[1][0])
    for w in mode.band_frequencies(61):
        amplitude, rounding = modal_residual(m, 0, float(w), mode.damping_ratio)
        assert amplitude <= bound * (1 + 1e-9) + rounding


def test_monotone_profile_takes_its_own_duration_back() -> None:
    """Its own duration (closed, a few ulps below the raw sum) is not 'too short'."""
    from beztraj.optimal.monotone import solve_joint_monotone

    rng = np.random.default_rng(5)
    for _ in range(40):
        d = 10 ** rng.uniform(-2, 0.5)
        v, a, j = 10 ** rng.uniform(-0.5, 0.5), 10 ** rng.uniform(0, 1), 10 ** rng.uniform(1, 2.5)
        mode = Mode(10 ** rng.uniform(1.3, 2.3), rng.uniform(0, 0.08), tolerance=0.1)
        own = solve_joint_monotone(d, v, a, j, modes=[mode])
        again = solve_joint_monotone(d, v, a, j, modes=[mode], duration=own.duration)
        assert again.duration == own.duration


def test_a_snap_cascade_with_half_levels_gives_its_exact_structure() -> None:
    """The cascade's moving average has segments at exactly half the snap limit.

    Rounded to even they became 0: the switch-time program got a structure it could
    not solve and the cascade (166.62 s) was kept instead of the exact 153.13 s.
    """
    m = beztraj.plan(
        [0.0],
        [53.86745700074602],
        [0.6583507561105387],
        [231.58718763829316],
        [0.46390502927528965],
        profile="optimal",
        max_snap=5.829855669320544e-05,
    )
    assert m.duration < 153.2
