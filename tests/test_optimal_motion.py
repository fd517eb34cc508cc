"""The optimal family's multi-joint motion and its dispatch, checked against independent oracles.

Oracles: the segments' certified peaks (for the closed-form 7-segment peaks), dense
sampling of ``at_time`` with finite differences, and Ruckig's synchronized duration.
"""

from __future__ import annotations

import numpy as np
import pytest

from beztraj.errors import InputError
from beztraj.modes import Mode
from beztraj.optimal import OptimalMotion, plan_optimal
from beztraj.optimal import segments as sg
from beztraj.optimal.trajectory import UnboundedSnapError
from beztraj.problem import make_problem

#: Certified peaks against the limits: closed forms round in the last bits.
_LIMIT_RTOL = 1e-12
#: The issue's requirement against Ruckig.
_RUCKIG_RTOL = 1e-9


def _random_problem(rng: np.random.Generator, n: int):  # type: ignore[no-untyped-def]
    start = rng.uniform(-2.0, 2.0, n)
    goal = start + rng.uniform(-3.0, 3.0, n) * (rng.random(n) < 0.9)
    return make_problem(
        start,
        goal,
        10 ** rng.uniform(-1, 1, n),
        10 ** rng.uniform(-1, 1.5, n),
        10 ** rng.uniform(-1, 2.5, n),
    )


def _within_limits(m: OptimalMotion) -> None:
    p = m.problem
    assert np.all(m.peak_velocity <= p.max_velocity * (1.0 + _LIMIT_RTOL))
    assert np.all(m.peak_acceleration <= p.max_acceleration * (1.0 + _LIMIT_RTOL))
    assert np.all(m.peak_jerk <= p.max_jerk * (1.0 + _LIMIT_RTOL))


@pytest.mark.parametrize("sync", ["time", "phase"])
def test_seven_segment_plans_are_certified_and_rest_to_rest(sync: str) -> None:
    rng = np.random.default_rng(5 if sync == "time" else 6)
    for _ in range(40):
        problem = _random_problem(rng, int(rng.integers(1, 7)))
        m = plan_optimal(problem, sync=sync)
        _within_limits(m)
        # The closed-form peaks equal the suprema computed from the segments.
        pk = sg.certified_peaks(m.h, m.jerk0, m.snap)
        np.testing.assert_allclose(m.peak_velocity, pk.velocity, rtol=1e-12, atol=0.0)
        np.testing.assert_allclose(m.peak_acceleration, pk.acceleration, rtol=1e-12, atol=0.0)
        np.testing.assert_array_equal(m.peak_jerk, pk.jerk)
        # Every moving joint ends with the common duration (time sync re-solves it).
        moving = problem.displacement != 0.0
        np.testing.assert_allclose(m.h.sum(axis=-1)[moving], m.duration, rtol=1e-13)
        if sync == "time":
            assert m.duration == pytest.approx(float(m.joint_durations.max()), rel=1e-15)
        q, qd, qdd, _ = m.at_time([0.0, m.duration, m.duration + 1.0])
        np.testing.assert_array_equal(q[0], problem.start)
        np.testing.assert_array_equal(q[1], problem.goal)
        np.testing.assert_array_equal(q[2], problem.goal)
        assert not np.any(qd[1:]) and not np.any(qdd[1:])
        # Dense samples stay below the certified peaks.
        t = np.linspace(0.0, m.duration, 3001)
        _, qd, qdd, qddd = m.at_time(t)
        assert np.all(np.abs(qd).max(axis=0) <= m.peak_velocity * (1 + 1e-12))
        assert np.all(np.abs(qdd).max(axis=0) <= m.peak_acceleration * (1 + 1e-12))
        assert np.all(np.abs(qddd).max(axis=0) <= m.peak_jerk * (1 + 1e-12))
        # A 7-segment move never overshoots: its certified range is [start, goal] up to
        # the rounding of the integrated end position (a few ulp).
        low, high = m.position_range
        scale = 1e-13 * (1.0 + float(np.abs(problem.goal).max()))
        np.testing.assert_allclose(low, np.minimum(problem.start, problem.goal), atol=scale)
        np.testing.assert_allclose(high, np.maximum(problem.start, problem.goal), atol=scale)
        assert np.all(low <= np.minimum(problem.start, problem.goal))
        assert np.all(high >= np.maximum(problem.start, problem.goal))


def test_phase_sync_is_a_straight_line() -> None:
    rng = np.random.default_rng(11)
    problem = _random_problem(rng, 4)
    m = plan_optimal(problem, sync="phase")
    t = np.linspace(0.0, m.duration, 501)
    q = m.at_time(t)[0]
    dist = problem.displacement
    k = int(np.argmax(np.abs(dist)))
    s = (q[:, k] - problem.start[k]) / dist[k]
    np.testing.assert_allclose(q, problem.start + s[:, None] * dist, rtol=0.0, atol=1e-12)
    # The phase-synchronized motion is no faster than the time-synchronized one.
    assert m.duration >= plan_optimal(problem).duration * (1.0 - 1e-12)


def test_velocity_is_the_derivative_of_position() -> None:
    """Finite differences of the evaluated position recover velocity and acceleration."""
    problem = make_problem([0.0, 1.0], [0.8, -0.5], [1.24, 2.0], [6.0, 5.0], [80.0, 30.0])
    m = plan_optimal(problem)
    step = 1e-6
    t = np.linspace(0.01, m.duration - 0.01, 97)
    q_hi, qd_hi, _, _ = m.at_time(t + step)
    q_lo, qd_lo, _, _ = m.at_time(t - step)
    _, qd, qdd, _ = m.at_time(t)
    np.testing.assert_allclose((q_hi - q_lo) / (2 * step), qd, atol=1e-7)
    np.testing.assert_allclose((qd_hi - qd_lo) / (2 * step), qdd, atol=1e-5)


def test_time_synchronized_duration_equals_ruckig() -> None:
    ruckig = pytest.importorskip("ruckig")
    rng = np.random.default_rng(2027)
    worst = 0.0
    for _ in range(200):
        n = int(rng.integers(1, 7))
        problem = _random_problem(rng, n)
        m = plan_optimal(problem)
        otg = ruckig.Ruckig(n)
        inp = ruckig.InputParameter(n)
        inp.current_position = problem.start.tolist()
        inp.target_position = problem.goal.tolist()
        inp.max_velocity = problem.max_velocity.tolist()
        inp.max_acceleration = problem.max_acceleration.tolist()
        inp.max_jerk = problem.max_jerk.tolist()
        out = ruckig.Trajectory(n)
        otg.calculate(inp, out)
        if out.duration > 0:
            worst = max(worst, abs(out.duration - m.duration) / out.duration)
    assert worst <= _RUCKIG_RTOL


def test_table4_stage_and_motion_interface() -> None:
    problem = make_problem([0.0], [0.8], [1.24], [6.0], [80.0], joint_names=["x"])
    m = plan_optimal(problem)
    assert m.duration == pytest.approx(0.92682795698924, rel=1e-12)
    assert m.joint_names == ("x",)
    assert m.n_dof == 1 and not m.jerk_is_continuous
    with pytest.raises(UnboundedSnapError):
        _ = m.peak_snap
    with pytest.raises(AttributeError):
        m.h = np.zeros(1)  # type: ignore[misc]
    assert not m.peak_velocity.flags.writeable
    t, q, qd, qdd, qddd = m.sample(0.001)
    assert t[-1] == m.duration and q.shape == (t.size, 1)
    assert q[-1, 0] == 0.8
    assert m.at_time(0.3)[0].shape == (1,)
    cuts = m.breakpoints
    assert cuts[0] == 0.0 and cuts[-1] == m.duration and cuts.size == 8


def test_all_joints_at_rest() -> None:
    m = plan_optimal(make_problem([1.0, 2.0], [1.0, 2.0], [1, 1], [1, 1], [1, 1]))
    assert m.duration == 0.0
    q = m.at_time([0.0, 1.0])[0]
    np.testing.assert_array_equal(q, [[1.0, 2.0], [1.0, 2.0]])


def test_bad_input_names_the_field() -> None:
    problem = make_problem([0.0, 0.0], [1.0, 1.0], [1, 1], [1, 1], [1, 1], joint_names=["a", "b"])
    with pytest.raises(InputError, match="^sync: "):
        plan_optimal(problem, sync="none")
    with pytest.raises(InputError, match=r"^max_snap\[1\]: "):
        plan_optimal(problem, max_snap=[1.0, -1.0])
    with pytest.raises(InputError, match=r"^modes\[0\]\.joints: 'c' is not a joint name"):
        plan_optimal(problem, modes=[Mode(10.0, joints=("c",))])
    with pytest.raises(InputError, match=r"^modes\[0\]\.joints: index 2 "):
        plan_optimal(problem, modes=[Mode(10.0, joints=(2,))])
    with pytest.raises(InputError, match="^modes: "):
        plan_optimal(problem, modes=[3.0])  # type: ignore[list-item]


def test_single_plans_equal_the_batch_plans() -> None:
    """A single 7-segment plan and the batch plan of the same problems give one motion."""
    from beztraj.optimal.batch import plan_seven_segment_batch
    from beztraj.optimal.planner import plan_optimal

    rng = np.random.default_rng(21)
    for n_dof in (1, 3, 8, 12):
        problems = [_random_problem(rng, n_dof) for _ in range(25)]
        batch = plan_seven_segment_batch(
            *(np.stack([getattr(p, k) for p in problems]) for k in _PROBLEM_FIELDS)
        )
        for i, problem in enumerate(problems):
            one, other = plan_optimal(problem), batch.motion(i)
            assert one.duration == other.duration
            np.testing.assert_array_equal(one.h, other.h)
            np.testing.assert_array_equal(one.jerk0, other.jerk0)
            np.testing.assert_array_equal(one._peaks, other._peaks)
            np.testing.assert_array_equal(one.joint_durations, other.joint_durations)


_PROBLEM_FIELDS = ("start", "goal", "max_velocity", "max_acceleration", "max_jerk")


def _residual_by_simulation(motion: OptimalMotion, joint: int, mode: Mode) -> float:
    """Residual peak-to-peak of ``mode`` over 1 s after the move, simulated by vibration.py.

    Independent of the planner's functional (:mod:`beztraj.optimal.residual`): the
    base model's simulation samples the motion's acceleration (exact for the
    piecewise-linear acceleration of bang-bang jerk) and also gives the amplitude by
    Gauss-Legendre quadrature of the Duhamel integral; both must agree.
    """
    from beztraj.vibration import FlexibleBase, residual_vibration

    base = FlexibleBase(1.0, mode.natural_frequency, mode.damping_ratio)
    result = residual_vibration(motion, base, joint=joint)
    return max(result.peak_to_peak, result.peak_to_peak_closed_form)


def test_synchronized_plan_with_a_mode_leaves_it_at_rest() -> None:
    """Both joints, the slowest and the one re-solved at the common duration."""
    mode = Mode(150.8, 0.03)
    problem = make_problem([0.0, 0.0], [0.8, -0.3], [1.24, 1.0], [6.0, 6.0], [80.0, 80.0])
    m = plan_optimal(problem, modes=[mode])
    plain = plan_optimal(problem)
    _within_limits(m)
    assert m.duration <= 0.9275  # the target on this stage
    np.testing.assert_allclose(m.h.sum(axis=-1), m.duration, rtol=1e-12)
    for joint in (0, 1):
        unshaped = _residual_by_simulation(plain, joint, mode)
        assert _residual_by_simulation(m, joint, mode) <= 1e-4 * unshaped


def test_phase_sync_with_a_mode_is_a_straight_line_at_rest() -> None:
    mode = Mode(150.8, 0.03)
    problem = make_problem([0.0, 1.0], [0.8, 0.7], [1.24, 1.0], [6.0, 6.0], [80.0, 80.0])
    m = plan_optimal(problem, modes=[mode], sync="phase")
    _within_limits(m)
    t = np.linspace(0.0, m.duration, 301)
    q = m.at_time(t)[0]
    s = q[:, 0] / 0.8
    np.testing.assert_allclose(q[:, 1], 1.0 - 0.3 * s, atol=1e-12)
    plain = plan_optimal(problem, sync="phase")
    for joint in (0, 1):
        assert _residual_by_simulation(m, joint, mode) <= 1e-4 * _residual_by_simulation(
            plain, joint, mode
        )


def test_plot_writes_an_image(tmp_path) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("matplotlib")
    m = plan_optimal(make_problem([0.0, 0.1], [0.8, -0.2], [1.24, 1.0], [6.0, 5.0], [80.0, 60.0]))
    path = tmp_path / "optimal.png"
    fig = m.plot(str(path))
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(fig.axes) >= 4
