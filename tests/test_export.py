"""Sample exports (CSV, JSON, NPZ) and the ROS document: round trips, ends, derivatives."""

import json
import os

import numpy as np
import pytest
import yaml

import beztraj
from beztraj import paper
from beztraj.errors import InputError
from beztraj.io import atomic
from beztraj.io.export import SAMPLE_SUFFIXES, read_samples, sample_motion, write_samples
from beztraj.io.ros import duration_message, joint_trajectory, write_joint_trajectory

DT = 0.001


@pytest.fixture(scope="module")
def traj():
    return beztraj.plan_problem(paper.table1_problem())


@pytest.mark.parametrize("suffix", SAMPLE_SUFFIXES)
def test_samples_round_trip_bit_for_bit(tmp_path, traj, suffix):
    path = tmp_path / f"traj{suffix}"
    n = write_samples(path, traj, DT, traj.joint_names)
    back = read_samples(path)
    t, q, qd, qdd, qddd = traj.sample(DT)
    assert n == t.size
    assert back.joint_names == traj.joint_names
    # repr / binary precision: the file holds exactly the sampled floats
    for ours, ref in zip(
        (back.t, back.position, back.velocity, back.acceleration, back.jerk),
        (t, q, qd, qdd, qddd),
        strict=True,
    ):
        np.testing.assert_array_equal(ours, ref)


@pytest.mark.parametrize("suffix", SAMPLE_SUFFIXES)
def test_samples_exact_end_states(tmp_path, traj, suffix):
    path = tmp_path / f"traj{suffix}"
    write_samples(path, traj, DT, traj.joint_names)
    s = read_samples(path)
    assert s.t[0] == 0.0 and s.t[-1] == traj.duration
    np.testing.assert_array_equal(s.position[0], traj.problem.start)
    np.testing.assert_array_equal(s.position[-1], traj.problem.goal)
    for arr in (s.velocity, s.acceleration, s.jerk):
        np.testing.assert_array_equal(arr[0], 0.0)
        np.testing.assert_array_equal(arr[-1], 0.0)


def _central_difference_error(f, df, h, next3):
    """max |central difference of f - df| and its bound h²/6·sup|f'''| + rounding."""
    fd = (f[2:] - f[:-2]) / (2 * h)
    err = np.abs(fd - df[1:-1]).max(axis=0)
    rounding = 4 * np.finfo(float).eps * np.abs(f).max(axis=0) / h
    return err, h**2 / 6 * next3 + rounding


def test_samples_derivatives_are_consistent(traj):
    s = sample_motion(traj, DT, traj.joint_names)
    # uniform interior grid only: the last interval may be shorter
    cut = slice(0, -1)
    q, qd, qdd, qddd = (a[cut] for a in (s.position, s.velocity, s.acceleration, s.jerk))
    h = DT
    # sup |q'''| is the certified peak jerk; sup of the 4th and 5th derivatives are
    # bounded from the samples of jerk (divided differences), with a factor 2 for
    # the sample grid missing the true supremum.
    snap = 2 * np.abs(np.diff(qddd, axis=0)).max(axis=0) / h
    crackle = 2 * np.abs(np.diff(qddd, 2, axis=0)).max(axis=0) / h**2
    for f, df, bound3 in ((q, qd, traj.peak_jerk), (qd, qdd, snap), (qdd, qddd, crackle)):
        err, tol = _central_difference_error(f, df, h, bound3)
        assert np.all(err <= tol), (err, tol)
    # and the check has teeth: the velocity column is not the acceleration column
    err, tol = _central_difference_error(q, qdd, h, traj.peak_jerk)
    assert np.any(err > 100 * tol)


def test_json_layout_is_time_by_joint(tmp_path, traj):
    path = tmp_path / "traj.json"
    write_samples(path, traj, 0.01, traj.joint_names)
    doc = json.loads(path.read_text())
    assert set(doc) == {
        "joint_names",
        "dt",
        "duration",
        "t",
        "position",
        "velocity",
        "acceleration",
        "jerk",
    }
    assert doc["duration"] == traj.duration and doc["dt"] == 0.01
    assert len(doc["position"]) == len(doc["t"]) and len(doc["position"][0]) == 6


def test_npz_loads_without_pickle(tmp_path, traj):
    path = tmp_path / "traj.npz"
    write_samples(path, traj, 0.01, traj.joint_names)
    with np.load(path, allow_pickle=False) as data:
        assert data["position"].shape == (data["t"].size, 6)
        assert tuple(data["joint_names"].tolist()) == traj.joint_names


def test_unknown_sample_suffix(tmp_path, traj):
    with pytest.raises(InputError, match=r"path: unknown file type '\.txt'"):
        write_samples(tmp_path / "x.txt", traj, DT, traj.joint_names)
    assert list(tmp_path.iterdir()) == []


def test_malformed_sample_files(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"t": [0]}')
    with pytest.raises(InputError, match="has no key 'joint_names'"):
        read_samples(bad)
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(InputError, match="cannot read"):
        read_samples(bad)
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n")
    with pytest.raises(InputError, match="header"):
        read_samples(bad)


# --- ROS ---------------------------------------------------------------------------


def test_duration_message():
    assert duration_message(2.5) == {"sec": 2, "nanosec": 500_000_000}
    assert duration_message(0.9999999999) == {"sec": 1, "nanosec": 0}
    with pytest.raises(InputError, match="time_from_start"):
        duration_message(2.0**31 + 1)


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_ros_document_round_trip(tmp_path, traj, suffix):
    path = tmp_path / f"traj{suffix}"
    n = write_joint_trajectory(path, traj, 0.002, traj.joint_names)
    doc = yaml.safe_load(path.read_text()) if suffix == ".yaml" else json.loads(path.read_text())
    assert doc == joint_trajectory(traj, 0.002, traj.joint_names)  # floats survive exactly
    assert doc["joint_names"] == list(traj.joint_names)
    points = doc["points"]
    assert len(points) == n
    t, q, qd, qdd, _ = traj.sample(0.002)
    assert n == t.size
    for i in (0, 1, n // 2, n - 1):
        assert points[i]["positions"] == q[i].tolist()
        assert points[i]["velocities"] == qd[i].tolist()
        assert points[i]["accelerations"] == qdd[i].tolist()
    last = points[-1]
    assert last["positions"] == traj.problem.goal.tolist()
    assert last["velocities"] == [0.0] * 6 and last["accelerations"] == [0.0] * 6
    assert last["time_from_start"] == duration_message(traj.duration)
    ns = [p["time_from_start"]["sec"] * 10**9 + p["time_from_start"]["nanosec"] for p in points]
    assert ns[0] == 0 and all(b > a for a, b in zip(ns, ns[1:], strict=False))
    # the exact nanoseconds of the last point: duration to within half a nanosecond
    assert abs(ns[-1] * 1e-9 - traj.duration) <= 0.5e-9 + 1e-15
    for p in points:
        assert set(p) == {"positions", "velocities", "accelerations", "time_from_start"}
        tfs = p["time_from_start"]
        assert type(tfs["sec"]) is int and type(tfs["nanosec"]) is int
        assert 0 <= tfs["nanosec"] < 10**9


def test_ros_drops_points_closer_than_a_nanosecond(traj):
    from beztraj.io.export import Samples
    from beztraj.io.ros import joint_trajectory_from_samples

    t = np.array([0.0, 0.5, 1.0 - 2e-10, 1.0])
    z = np.zeros((4, 1))
    doc = joint_trajectory_from_samples(Samples(t, z, z, z, z, ("a",), 0.5))
    assert [p["time_from_start"]["nanosec"] for p in doc["points"]] == [0, 500_000_000, 0]
    assert doc["points"][-1]["time_from_start"] == {"sec": 1, "nanosec": 0}


# --- atomic writes -----------------------------------------------------------------


def _failing_fsync(monkeypatch):
    def fail(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "fsync", fail)


@pytest.mark.parametrize("suffix", SAMPLE_SUFFIXES)
def test_failed_write_leaves_no_file(tmp_path, traj, monkeypatch, suffix):
    _failing_fsync(monkeypatch)
    with pytest.raises(OSError, match="No space"):
        write_samples(tmp_path / f"traj{suffix}", traj, DT, traj.joint_names)
    assert list(tmp_path.iterdir()) == []


def test_failed_write_keeps_old_file(tmp_path, traj, monkeypatch):
    path = tmp_path / "traj.yaml"
    path.write_text("old\n")
    real_fdopen = os.fdopen

    class Interrupted(Exception):
        pass

    class HalfWriter:
        """A file that writes half of the data to disk, then fails."""

        def __init__(self, fh):
            self.fh = fh

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return self.fh.__exit__(*exc)

        def write(self, data):
            self.fh.write(data[: len(data) // 2])
            self.fh.flush()
            raise Interrupted

    monkeypatch.setattr(atomic.os, "fdopen", lambda *a, **k: HalfWriter(real_fdopen(*a, **k)))
    with pytest.raises(Interrupted):
        write_joint_trajectory(path, traj, DT, traj.joint_names)
    assert path.read_text() == "old\n"
    assert list(tmp_path.iterdir()) == [path]
