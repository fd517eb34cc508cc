"""The few-joint fast paths agree with the general array paths they stand in for.

``make_problem`` (pure-float validation), ``solve_exact`` (the single-limit
certificate in float arithmetic), ``time_synchronize`` and ``frozen_array`` each have
a short path for a few joints; a single plan runs through all of them. Each is
checked here against the general path on the same input.
"""

import math

import numpy as np
import pytest
from _profiles import profile
from hypothesis import given
from hypothesis import strategies as st

from beztraj import _compat, plan, plan_batch, timing
from beztraj.motion import frozen_array
from beztraj.problem import (
    DISPLACEMENT_MIN,
    LIMIT_RANGE,
    POSITION_MAX,
    SMALL_DOF,
    TIME_SCALE_RANGE,
    make_problem,
)
from beztraj.solvers import exact, solve_exact
from beztraj.sync import time_synchronize
from beztraj.timing import JointMoves

FIELDS = ("start", "goal", "max_velocity", "max_acceleration", "max_jerk")


class Listish(list):
    """A list the fast path does not take (``type(x) is list`` fails): general checks."""


def general_problem(vectors):
    return make_problem(*(Listish(v) for v in vectors))


def outcome(fn):
    try:
        return fn(), None
    except ValueError as err:
        return None, str(err)


magnitude = st.floats(-12, 12).map(lambda e: 10.0**e)
signed = st.tuples(magnitude, st.booleans()).map(lambda p: p[0] if p[1] else -p[0])
edges = st.sampled_from(
    [
        LIMIT_RANGE[0],
        LIMIT_RANGE[1],
        LIMIT_RANGE[0] * (1 - 1e-12),
        LIMIT_RANGE[1] * (1 + 1e-12),
        POSITION_MAX,
        -POSITION_MAX,
        DISPLACEMENT_MIN,
        TIME_SCALE_RANGE[0],
        TIME_SCALE_RANGE[1],
        0.0,
        -0.0,
        math.nan,
        math.inf,
        -math.inf,
        1e308,
    ]
)
entry = st.one_of(signed, edges, st.integers(-(10**6), 10**6), st.just(0))


@st.composite
def vector_sets(draw):
    """Five vectors of one length; mostly valid, with edge values and bad entries mixed in."""
    n = draw(st.integers(1, 12))
    vectors = [draw(st.lists(entry, min_size=n, max_size=n)) for _ in FIELDS]
    if draw(st.booleans()):  # a valid problem: positive limits, some joints stationary
        vectors[2:] = [[abs(x) or 1.0 for x in v] for v in vectors[2:]]
        pairs = zip(vectors[1], vectors[0], strict=True)
        vectors[1] = [q if draw(st.booleans()) else s for q, s in pairs]
    return vectors


@profile(max_examples=400)
@given(vector_sets())
def test_small_problem_equals_the_general_checks(vectors):
    small, small_err = outcome(lambda: make_problem(*vectors))
    general, general_err = outcome(lambda: general_problem(vectors))
    assert small_err == general_err
    if small is not None:
        for field in FIELDS:
            np.testing.assert_array_equal(getattr(small, field), getattr(general, field))
            assert not getattr(small, field).flags.writeable
        assert small.joint_names == general.joint_names


def test_small_problem_refuses_at_every_edge():
    """At the range's edges the fast path defers; the general checks give the verdict."""
    ok = dict(start=[0.0], goal=[1.0], max_velocity=[1.0], max_acceleration=[1.0], max_jerk=[1.0])
    for changes in (
        {"max_jerk": [LIMIT_RANGE[0]], "goal": [1e-30]},
        {"max_velocity": [LIMIT_RANGE[1]]},
        {"start": [POSITION_MAX], "goal": [POSITION_MAX - 1e90]},
        {"goal": [DISPLACEMENT_MIN], "max_velocity": [1e-100], "max_acceleration": [1e-100]},
    ):
        vectors = [changes.get(f, ok[f]) for f in FIELDS]
        small, small_err = outcome(lambda v=vectors: make_problem(*v))
        general, general_err = outcome(lambda v=vectors: general_problem(v))
        assert small_err == general_err


def test_small_problem_takes_arrays_and_tuples_and_names():
    arrays = [np.array([0.0, 1.0]), (1, 3), np.array([1, 2]), [1.0, 2.0], (3.0, 4.0)]
    p = make_problem(*arrays, joint_names=["a", "b"])
    assert p.joint_names == ("a", "b")
    np.testing.assert_array_equal(p.displacement, [1.0, 2.0])
    with pytest.raises(ValueError, match="joint_names: names must be unique"):
        make_problem(*arrays, joint_names=["a", "a"])


def array_path(limits: JointMoves, n: int):
    """Solve the joints padded past SMALL_DOF, so the numpy solver takes the array path."""
    reps = SMALL_DOF // n + 1
    tiled = JointMoves(*(np.tile(x, reps) for x in vars_of(limits)))
    sol = exact.solve_exact_reference(tiled)
    return sol.m_t[:n], sol.m_p[:n], sol.durations[:n], sol.normalized_peaks[:, :n]


def vars_of(limits):
    return (limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk)


@profile(max_examples=300)
@given(
    st.integers(1, 12).flatmap(
        lambda n: st.lists(
            st.tuples(
                st.one_of(st.just(0.0), st.floats(-6, 6).map(lambda e: 10.0**e)),
                *(st.floats(-6, 6).map(lambda e: 10.0**e) for _ in range(3)),
            ),
            min_size=n,
            max_size=n,
        )
    )
)
def test_float_certificate_equals_the_array_path(joints):
    n = len(joints)
    limits = JointMoves(*(np.array(col) for col in zip(*joints, strict=True)))
    small = exact.certificate.certified_small(limits)
    m_t, m_p, durations, peaks = array_path(limits, n)
    if small is None:
        # Some moving joint is mixed: the array path searched it (no certificate shape).
        certified = {(r[0], r[1]) for r in exact.certificate.certificate_rows()[0][:3]}
        moving = limits.distance > 0
        found = {(float(a), float(b)) for a, b in zip(m_t[moving], m_p[moving], strict=True)}
        assert not found <= certified
        return
    np.testing.assert_array_equal(small.m_t, m_t)
    np.testing.assert_array_equal(small.m_p, m_p)
    np.testing.assert_array_equal(small.normalized_peaks, peaks)
    np.testing.assert_array_equal(small.durations, durations)  # to the bit
    # Certified as the array path is: the peaks at this duration are within the limits.
    moving = limits.distance > 0
    for r, limit in enumerate(vars_of(limits)[1:], start=1):
        peak = limits.distance[moving] * peaks[r - 1, moving] / small.durations[moving] ** r
        assert np.all(peak <= limit[moving])
    for array in (small.m_t, small.m_p, small.durations, small.normalized_peaks):
        assert not array.flags.writeable


def test_solve_exact_takes_the_float_certificate_for_a_few_joints():
    # (The numpy reference solver's fast path; at run time the compiled one runs.)
    one = np.ones(3)
    jerk_limited = (one, 10 * one, 10 * one, one)
    sol = exact.solve_exact_reference(JointMoves(*jerk_limited))
    assert not sol.durations.flags.writeable  # the float path's read-only table
    np.testing.assert_array_equal(sol.m_t, exact.single_term_minimizers()[0][2, 0])
    ref = timing.duration_from_peaks(sol.normalized_peaks, *jerk_limited)
    np.testing.assert_array_equal(sol.durations, ref)
    mixed = exact.solve_exact_reference(JointMoves(one, one, 2 * one, 5 * one))  # array path
    assert mixed.durations.flags.writeable


@pytest.mark.parametrize("n", [1, 64, 65, 200])
def test_time_synchronize_both_sizes(n):
    durations = np.random.default_rng(n).uniform(0.0, 3.0, n)
    duration, factors = time_synchronize(durations)
    assert duration == float(durations.max())
    np.testing.assert_array_equal(factors, durations / durations.max())


def test_frozen_array_shares_only_read_only_views_of_read_only_data():
    owned = np.array([0.0, 1.0, 2.0])
    owned.setflags(write=False)
    view = owned[1:]
    assert frozen_array(view) is view  # a read-only view of read-only data: shared
    # An array that owns its data can be made writable again by its owner: copied.
    kept = frozen_array(owned)
    assert kept is not owned
    owned.setflags(write=True)
    owned[0] = 5.0
    assert kept[0] == 0.0
    writable = np.arange(3.0)
    ro_view = writable[:]
    ro_view.setflags(write=False)
    assert frozen_array(ro_view) is not ro_view  # its base can still be written
    swapped = np.arange(3.0).astype(">f8")
    swapped.setflags(write=False)
    assert frozen_array(swapped[:]).dtype == np.dtype(np.float64)  # native, copied
    ints = np.arange(3)
    ints.setflags(write=False)
    assert frozen_array(ints).dtype == np.float64


def test_a_trajectory_keeps_the_planner_arrays_without_copies():
    traj = plan([0, 0], [1, 2], [10, 10], [10, 10], [1, 1])  # two certified joints
    assert traj.m_t is traj.solution.m_t and traj.start is traj.problem.start
    for array in (traj.m_t, traj.start, traj.sync_factors, traj.joint_durations):
        assert not array.flags.writeable
        with pytest.raises(ValueError):
            array.setflags(write=True)  # views of read-only data stay read-only


def test_near_ties_of_the_certificate_go_to_the_array_path():
    """At a tie the float path defers, so plan and plan_batch decide alike (bit for bit)."""
    one = np.ones(1)
    tie = JointMoves(one, 0.9287020701322124 * one, 1.6661639254099843 * one, 1000.0 * one)
    assert exact.certificate.certified_small(tie) is None
    single = plan([0.0], [1.0], [0.9287020701322124], [1.6661639254099843], [1000.0])
    batch = plan_batch(
        *(np.full((40, 1), x) for x in (0.0, 1.0, 0.9287020701322124)),
        np.full((40, 1), 1.6661639254099843),
        np.full((40, 1), 1000.0),
    )
    assert single.duration == batch.duration[0]
    assert single.m_t[0] == batch.m_t[0] and single.m_p[0] == batch.m_p[0]


def test_edge_cases_of_the_fast_paths():
    with pytest.raises(ValueError, match="start"):
        make_problem(np.array(1.0), [1.0], [1.0], [1.0], [1.0])  # 0-d: the general checks
    empty = JointMoves(*(np.zeros(0) for _ in range(4)))
    assert solve_exact(empty).durations.shape == (0,)
    assert exact.solve_exact_reference(empty).durations.shape == (0,)
    duration, factors = time_synchronize([0.0, 0.0])
    assert duration == 0.0 and not factors.flags.writeable and not factors.any()


def test_cube_root_shim_of_python_3_10():
    values = 10.0 ** np.linspace(-300, 300, 1001)
    ours = np.array([_compat._numpy_cbrt(float(x)) for x in values])
    np.testing.assert_allclose(ours**3, values, rtol=1e-15)
    both = np.array([_compat.cbrt(float(x)) for x in values])
    np.testing.assert_allclose(both, ours, rtol=1e-15)  # a few ulp, inside the 1e-14 margin


def test_a_joint_plans_to_the_bit_alone_in_a_batch_and_beside_a_mixed_joint():
    # Found in review: the float certificate's duration was 1-2 ulp off the array
    # path's on half of random joints. Now both compute eq 14's own term alike.
    rng = np.random.default_rng(11)
    n = 2000
    d = 10.0 ** rng.uniform(-3, 3, n)
    v, a, j = (10.0 ** rng.uniform(-3, 3, n) for _ in range(3))
    limits = JointMoves(d, v, a, j)
    batch = exact.solve_exact_reference(limits)  # > 32 joints: the array path
    alone = [
        exact.certificate.certified_small(JointMoves(*(np.array([x[k]]) for x in (d, v, a, j))))
        for k in range(n)
    ]
    taken = [k for k in range(n) if alone[k] is not None]
    assert len(taken) > n // 2
    for k in taken:
        assert alone[k].durations[0] == batch.durations[k], k
    # The reviewer's case, also through plan and plan_batch.
    case = (1.1774154985086274, 504.4082462406216, 0.007327531200248026, 491.9224950758322)
    single = plan([0.0], [case[0]], [case[1]], [case[2]], [case[3]])
    many = plan_batch(np.zeros((40, 1)), np.full((40, 1), case[0]), *([x] for x in case[1:]))
    assert np.all(many.duration == single.duration)
    beside_mixed = plan([0.0, 0.0], [case[0], 1.0], [case[1], 1.0], [case[2], 2.0], [case[3], 5.0])
    assert beside_mixed.joint_durations[0] == single.joint_durations[0]


@pytest.mark.parametrize("n", [2, 100])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, -1.0])
def test_time_synchronize_refuses_non_finite_or_negative_durations(n, bad):
    # Found in review: max() of floats skips a NaN depending on its position.
    for position in (0, n - 1):
        durations = np.ones(n)
        durations[position] = bad
        with pytest.raises(ValueError, match="joint_durations"):
            time_synchronize(durations)
