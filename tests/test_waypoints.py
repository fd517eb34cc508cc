"""Waypoint sequences, fixed-rate samples and the Python API's robot options (issue 10)."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

import beztraj
from beztraj.cli import main
from beztraj.errors import InputError
from beztraj.io.export import read_samples
from beztraj.waypoints import WaypointMotion

WAYPOINTS = [[0.0, 0.5, -1.0], [1.0, 0.5, 0.0], [0.2, -0.4, 0.3], [0.6, 0.0, -0.2]]
V, A, J = [1.0, 2.0, 1.5], [2.0, 3.0, 4.0], [5.0, 6.0, 30.0]


def run(capsys, *argv):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as stop:
        code = stop.code
    out, err = capsys.readouterr()
    return code, out, err


def test_three_segments_pass_each_waypoint_at_rest():
    motion = beztraj.plan_waypoints(WAYPOINTS, V, A, J, joint_names=["a", "b", "c"])
    assert isinstance(motion, WaypointMotion) and len(motion.segments) == 3
    assert motion.duration == pytest.approx(sum(s.duration for s in motion.segments), rel=1e-15)
    np.testing.assert_array_equal(motion.waypoints, WAYPOINTS)
    rests = np.append(motion.start_times, motion.duration)
    q, qd, qdd, qddd = motion.at_time(rests)
    np.testing.assert_array_equal(q, WAYPOINTS)  # exactly, at every rest point
    for x in (qd, qdd, qddd):
        np.testing.assert_array_equal(x, 0.0)
    # Each leg is the plan of its own two waypoints.
    for i, leg in enumerate(motion.segments):
        ref = beztraj.plan(WAYPOINTS[i], WAYPOINTS[i + 1], V, A, J)
        assert leg.duration == ref.duration
        t = np.linspace(0.0, leg.duration, 101)
        local = (motion.start_times[i] + t) - motion.start_times[i]  # rounds like the motion
        np.testing.assert_allclose(
            motion.at_time(motion.start_times[i] + t)[0], ref.at_time(local)[0], rtol=0, atol=1e-15
        )


def test_samples_are_continuous_across_the_joins():
    motion = beztraj.plan_waypoints(WAYPOINTS, V, A, J)
    for t0 in motion.start_times[1:]:
        # One-sided values converge to the same limit: a jump would not shrink with h.
        gaps = [
            np.abs(np.stack(motion.at_time(t0 - h)) - np.stack(motion.at_time(t0 + h)))
            for h in (1e-4, 1e-6)
        ]
        assert np.all(gaps[1] <= 0.02 * gaps[0] + 1e-15)
        assert np.all(np.stack(motion.at_time(t0))[1:] == 0.0)
    t, q, qd, qdd, qddd = motion.sample(0.001)
    assert t[0] == 0.0 and t[-1] == motion.duration
    # No jumps: the steps of q are bounded by the certified velocity peak times dt.
    steps = np.abs(np.diff(q, axis=0)).max(axis=0)
    assert np.all(steps <= motion.peak_velocity * 0.001 * (1 + 1e-9))


def test_peaks_are_the_worst_leg_and_within_limits():
    motion = beztraj.plan_waypoints(WAYPOINTS, V, A, J)
    peaks = np.stack([motion.peak_velocity, motion.peak_acceleration, motion.peak_jerk])
    legs = np.stack([[s.peak_velocity, s.peak_acceleration, s.peak_jerk] for s in motion.segments])
    np.testing.assert_array_equal(peaks, legs.max(axis=0))
    assert np.all(peaks <= np.array([V, A, J]) * (1 + 1e-12))
    # and an independent dense sampling never exceeds them
    _, _, qd, qdd, qddd = motion.sample(motion.duration / 20000)
    for got, peak in zip((qd, qdd, qddd), peaks, strict=True):
        assert np.all(np.abs(got).max(axis=0) <= peak * (1 + 1e-9))


def test_options_reach_every_leg():
    motion = beztraj.plan_waypoints(
        WAYPOINTS, V, A, J, sync="phase", velocity_scaling=0.5, solver="apso", seed=4
    )
    for i, leg in enumerate(motion.segments):
        assert leg.sync == "phase" and leg.solver == "apso"
        np.testing.assert_array_equal(leg.problem.max_velocity, np.array(V) * 0.5)
        ref = beztraj.plan(
            WAYPOINTS[i],
            WAYPOINTS[i + 1],
            V,
            A,
            J,
            sync="phase",
            velocity_scaling=0.5,
            solver="apso",
            seed=4,
        )
        assert leg.duration == ref.duration


@pytest.mark.parametrize(
    "rows, message",
    [
        ([[0.0, 1.0]], r"^waypoints: needs at least two rows"),
        ([[0.0, 1.0], [1.0]], r"^waypoints\[1\]: has 1 entries, expected 2"),
        ([[0.0, 1.0], [1.0, float("nan")]], r"^waypoints\[1\]\[1\]: must be finite"),
        ("abc", r"^waypoints: must be a list"),
    ],
)
def test_bad_waypoints(rows, message):
    with pytest.raises(InputError, match=message):
        beztraj.plan_waypoints(rows, 1.0, 1.0, 1.0)


def test_waypoint_bounds_name_the_row():
    with pytest.raises(InputError, match=r"^waypoints\[2\]\[0\]: joint 'x' at 1\.5 is above"):
        beztraj.plan_waypoints(
            [[0.0], [1.0], [1.5], [0.0]], 1.0, 1.0, 1.0, joint_names=["x"], max_position=1.2
        )


def waypoint_file(tmp_path):
    path = tmp_path / "w.toml"
    path.write_text(
        'joint_names = ["a", "b", "c"]\n'
        f"waypoints = {json.dumps(WAYPOINTS)}\n"
        f"max_velocity = {V}\nmax_acceleration = {A}\nmax_jerk = {J}\n"
    )
    return path


def test_cli_waypoints_json_and_exports(tmp_path, capsys):
    path = waypoint_file(tmp_path)
    csv_path, ros_path = tmp_path / "s.csv", tmp_path / "r.json"
    code, out, err = run(
        capsys, "plan", path, "--json", "--samples", csv_path, "--ros", ros_path, "--dt", "0.01"
    )
    assert code == 0, err
    doc = json.loads(out)
    ref = beztraj.plan_waypoints(WAYPOINTS, V, A, J)
    assert doc["duration"] == ref.duration
    assert [s["duration"] for s in doc["segments"]] == [s.duration for s in ref.segments]
    assert [j["peak_jerk"] for j in doc["joints"]] == ref.peak_jerk.tolist()
    samples = read_samples(csv_path)
    assert samples.t[-1] == ref.duration and samples.joint_names == ("a", "b", "c")
    for t0, row in zip(np.append(ref.start_times, ref.duration), WAYPOINTS, strict=True):
        k = int(np.argmin(np.abs(samples.t - t0)))
        if samples.t[k] == t0:
            np.testing.assert_array_equal(samples.position[k], row)
    msg = json.loads(ros_path.read_text())
    assert msg["points"][-1]["positions"] == WAYPOINTS[-1]
    assert msg["points"][-1]["time_from_start"] == beztraj.io.ros.duration_message(ref.duration)


def test_cli_waypoints_table_lists_the_segments(tmp_path, capsys):
    code, out, _ = run(capsys, "plan", waypoint_file(tmp_path))
    assert code == 0
    assert out.count("segment ") == 3


def test_waypoints_and_start_goal_are_exclusive(tmp_path, capsys):
    path = waypoint_file(tmp_path)
    path.write_text(path.read_text() + "start = [0, 0, 0]\n")
    code, _, err = run(capsys, "plan", path)
    assert code == 2 and err.startswith("beztraj: error: start: give either waypoints")


# ----------------------------------------------------------------- fixed-rate samples


def test_uniform_samples_end_on_the_grid_at_rest():
    traj = beztraj.plan([0.0, 1.0], [1.0, -0.5], [1.0, 2.0], [2.0, 3.0], [5.0, 6.0])
    dt = 0.003
    t, q, qd, qdd, qddd = traj.sample(dt, uniform=True)
    n = math.ceil(traj.duration / dt)
    np.testing.assert_array_equal(t, np.arange(n + 1) * dt)
    assert t[-1] >= traj.duration > t[-2]
    np.testing.assert_array_equal(q[-1], [1.0, -0.5])
    for x in (qd, qdd, qddd):
        np.testing.assert_array_equal(x[-1], 0.0)
    plain = traj.sample(dt)
    assert plain[0][-1] == traj.duration  # the default still ends exactly at T


def test_cli_uniform_ros(tmp_path, capsys):
    path = waypoint_file(tmp_path)
    ros_path, csv_path = tmp_path / "r.json", tmp_path / "s.csv"
    code, _, err = run(
        capsys,
        "plan",
        path,
        "--ros",
        ros_path,
        "--samples",
        csv_path,
        "--dt",
        "0.004",
        "--uniform",
    )
    assert code == 0, err
    points = json.loads(ros_path.read_text())["points"]
    ns = [p["time_from_start"]["sec"] * 10**9 + p["time_from_start"]["nanosec"] for p in points]
    assert set(np.diff(ns).tolist()) == {4_000_000}
    assert points[-1]["positions"] == WAYPOINTS[-1] and points[-1]["velocities"] == [0.0] * 3
    with open(csv_path) as fh:
        rows = list(csv.reader(fh))
    assert len(rows) - 1 == len(points)


@pytest.mark.parametrize("extra", [["--dt", "0.01"], ["--uniform"]])
def test_dt_and_uniform_need_an_output(tmp_path, capsys, extra):
    code, out, err = run(capsys, "plan", waypoint_file(tmp_path), *extra)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"{extra[0]}: only used with --samples or --ros" in err


# ----------------------------------------------------------------- Python API


def test_scalar_limits_broadcast():
    a = beztraj.plan([0.0, 0.0], [1.0, 2.0], 1.0, 2.0, 5.0)
    b = beztraj.plan([0.0, 0.0], [1.0, 2.0], [1.0, 1.0], [2.0, 2.0], [5.0, 5.0])
    assert a.duration == b.duration


def test_infinite_limit_means_no_limit():
    inf = math.inf
    # Against an independent route: a finite limit so large it cannot bind.
    cases = [(inf, 2.0, 5.0), (1.0, inf, 5.0), (1.0, 2.0, inf), (inf, inf, 5.0), (inf, 2.0, inf)]
    for v, a, j in cases:
        huge = [1e12 if x == inf else x for x in (v, a, j)]
        got = beztraj.plan([0.0], [1.5], v, a, j)
        ref = beztraj.plan([0.0], [1.5], *huge)
        assert got.duration == pytest.approx(ref.duration, rel=1e-9)
        assert np.isinf(got.limits).sum() == [v, a, j].count(inf)
        assert np.all(got.peak_velocity <= v) and np.all(got.peak_jerk <= j)


def test_all_limits_infinite_is_refused():
    with pytest.raises(InputError, match=r"^max_jerk\[1\]: .* all inf; give at least one finite"):
        beztraj.plan([0, 0], [1, 1], [1, math.inf], [1, math.inf], [1, math.inf])
    with pytest.raises(InputError, match=r"^max_velocity\[0\]: must be > 0, got -inf"):
        beztraj.plan([0], [1], [-math.inf], [1], [1])


def test_infinite_limit_in_toml(tmp_path, capsys):
    path = tmp_path / "p.toml"
    path.write_text(
        "start = [0, 0]\ngoal = [1, 2]\nmax_velocity = [inf, 1]\n"
        "max_acceleration = [2, 2]\nmax_jerk = [5, inf]\n"
    )
    code, out, err = run(capsys, "plan", path, "--json")
    assert code == 0, err
    joints = json.loads(out)["joints"]
    assert joints[0]["max_velocity"] is None and joints[1]["max_jerk"] is None
    code, out, _ = run(capsys, "plan", path)
    assert "none" in out


def test_missing_limit_stays_an_error(tmp_path, capsys):
    path = tmp_path / "p.toml"
    path.write_text("start = [0]\ngoal = [1]\nmax_velocity = [1]\nmax_acceleration = [2]\n")
    code, _, err = run(capsys, "plan", path)
    assert code == 2 and "max_jerk: missing required key" in err


@pytest.mark.parametrize("field", ["natural_frequency", "damping_ratio"])
def test_mode_without_shaper_is_an_error(field):
    with pytest.raises(InputError, match=f"^{field}: only used with shaper"):
        beztraj.plan([0.0], [1.0], 1.0, 2.0, 5.0, **{field: 0.1})


@pytest.mark.parametrize("options", [{"sync": "phase"}, {"solver": "apso", "seed": 2}])
def test_infinite_limit_with_every_route(options):
    inf = math.inf
    got = beztraj.plan([0.0, 0.0], [1.5, -0.4], [inf, 1.0], [2.0, inf], [5.0, 6.0], **options)
    ref = beztraj.plan([0.0, 0.0], [1.5, -0.4], [1e12, 1.0], [2.0, 1e12], [5.0, 6.0], **options)
    assert got.duration == pytest.approx(ref.duration, rel=1e-9)
    np.testing.assert_allclose(got.m_t, ref.m_t, rtol=1e-6, atol=1e-9)


def test_waypoint_motion_contract(tmp_path):
    motion = beztraj.plan_waypoints(WAYPOINTS, V, A, J)
    assert "segments=3" in repr(motion) and motion.jerk_is_bounded
    np.testing.assert_array_equal(motion.limits, [V, A, J])
    cuts = motion.breakpoints
    assert cuts[0] == 0.0 and cuts[-1] == motion.duration
    assert set(motion.start_times.tolist()) <= set(cuts.tolist())
    with pytest.raises(AttributeError):
        motion.segments = ()
    with pytest.raises(InputError, match="^segments"):
        WaypointMotion([], ["a"])
    with pytest.raises(InputError, match="^segments"):
        WaypointMotion(motion.segments, ["a"])
    pytest.importorskip("matplotlib")
    motion.plot(tmp_path / "w.svg")
    assert (tmp_path / "w.svg").stat().st_size > 0


@pytest.mark.parametrize(
    "lower, upper, message",
    [
        ([0.0, 2.0], [1.0, 1.0], r"^min_position\[1\]: 2\.0 is above max_position\[1\] = 1\.0$"),
        ([math.inf, 0.0], None, r"^min_position\[0\]: must not be inf$"),
        (None, [-math.inf, 0.0], r"^max_position\[0\]: must not be -inf$"),
        ([0.0, math.nan], None, r"^min_position\[1\]: must be finite"),
        (None, [0.0], r"^max_position: has 1 entries, expected 2"),
    ],
)
def test_bad_position_bounds(lower, upper, message):
    with pytest.raises(InputError, match=message):
        beztraj.plan([0.0, 0.0], [0.5, 0.5], 1.0, 1.0, 1.0, min_position=lower, max_position=upper)


@pytest.mark.parametrize("value", [True, "0.5", None, 10**400])
def test_bad_scaling_types(value):
    with pytest.raises(InputError, match=r"^acceleration_scaling: must be"):
        beztraj.plan([0.0], [1.0], 1.0, 1.0, 1.0, acceleration_scaling=value)


def test_plot_arguments_are_checked():
    pytest.importorskip("matplotlib")
    from beztraj import plots
    from beztraj.baselines import SCurve

    traj = beztraj.plan([0.0], [1.0], 1.0, 2.0, 5.0)
    with pytest.raises(InputError, match="^traj: must be a beztraj Motion"):
        plots.plot_trajectory("x")
    with pytest.raises(InputError, match="^joint_names: has 2 entries"):
        plots.plot_trajectory(traj, joint_names=["a", "b"])
    with pytest.raises(InputError, match=r"^limit_values: must have shape \(3, 1\)"):
        plots.plot_trajectory(traj, limit_values=[1.0, 2.0])
    with pytest.raises(InputError, match="^normalized: needs the limits"):
        plots.plot_trajectory(SCurve([0.0], [1.0], [1.0], [2.0], [5.0]), normalized=True)


def test_stand_in_bounds_hold_over_the_parameter_box():
    # finite_equivalent_limits relies on S_r's bounds over the whole box: check them on
    # a grid that includes the box's edges (the maxima sit on its boundary).
    from beztraj import bezier_profile, limits

    m_t, m_p = np.meshgrid(np.linspace(0.0, 0.75, 61), np.linspace(0.0, 1.5, 121))
    peaks = bezier_profile.normalized_peaks(m_t.ravel(), m_p.ravel())
    assert np.all(peaks.max(axis=1) <= np.array(limits._S_UPPER))
    assert np.all(peaks.min(axis=1) >= np.array(limits._S_LOWER))
