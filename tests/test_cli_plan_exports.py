"""``beztraj plan`` exports: --samples by extension, --ros, validation before planning."""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

import beztraj
from beztraj import paper
from beztraj.cli import main
from beztraj.io import atomic
from beztraj.io.export import read_samples
from beztraj.io.ros import duration_message

EXAMPLES = Path(__file__).parent.parent / "examples"
PAPER_TOML = EXAMPLES / "paper_6dof.toml"


@pytest.fixture(scope="module")
def traj():
    return beztraj.plan_problem(paper.table1_problem())


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_ros_yaml_as_in_the_issue(tmp_path, capsys, traj):
    target = tmp_path / "traj.yaml"
    code, _, err = run(capsys, "plan", PAPER_TOML, "--ros", target, "--dt", "0.002")
    assert code == 0 and err == ""
    doc = yaml.safe_load(target.read_text())
    assert set(doc) == {"header", "joint_names", "points"}
    assert doc["joint_names"] == [f"joint{i}" for i in range(1, 7)]
    assert doc["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}
    first, last = doc["points"][0], doc["points"][-1]
    assert first["positions"] == traj.problem.start.tolist()
    assert first["time_from_start"] == {"sec": 0, "nanosec": 0}
    assert last["positions"] == traj.problem.goal.tolist()
    assert last["velocities"] == [0.0] * 6 and last["accelerations"] == [0.0] * 6
    assert last["time_from_start"] == duration_message(traj.duration)
    second = doc["points"][1]["time_from_start"]
    assert second == {"sec": 0, "nanosec": 2_000_000}
    assert len(doc["points"]) == int(np.ceil(traj.duration / 0.002)) + 1


def test_ros_json_and_samples_together(tmp_path, capsys, traj):
    ros, samples = tmp_path / "traj.json", tmp_path / "traj.npz"
    code, _, _ = run(capsys, "plan", PAPER_TOML, "--ros", ros, "--samples", samples)
    assert code == 0
    doc = json.loads(ros.read_text())
    s = read_samples(samples)
    assert len(doc["points"]) == s.t.size  # one clock serves both files (dt 1 ms)
    assert doc["points"][-1]["positions"] == s.position[-1].tolist()
    np.testing.assert_array_equal(s.t, traj.sample(0.001)[0])


@pytest.mark.parametrize("suffix", [".csv", ".json", ".npz"])
def test_samples_by_extension(tmp_path, capsys, suffix):
    target = tmp_path / f"traj{suffix}"
    code, _, _ = run(
        capsys, "plan", EXAMPLES / "two_axis.json", "--samples", target, "--dt", "0.01"
    )
    assert code == 0
    s = read_samples(target)
    assert s.joint_names == ("x", "y")
    assert s.position[-1].tolist() == [0.8, -0.2]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--samples", "{d}/x.txt"], "--samples: unknown file type '.txt'"),
        (["--ros", "{d}/x.csv"], "--ros: unknown file type '.csv'"),
        (["--ros", "{d}/nowhere/x.yaml"], "--ros: folder does not exist"),
        (["--samples", "{d}"], "--samples: unknown file type"),
        (["--samples", "{d}/a.json", "--ros", "{d}/a.json"], "--ros: same file as --samples"),
        (["--ros", "{d}/x.yaml", "--dt", "1e-10"], "below the 1 ns resolution"),
        (["--samples", "{d}/x.csv", "--joint-limits", "{d}/none.yaml"], "no such file"),
    ],
)
def test_bad_outputs_fail_before_planning(tmp_path, capsys, monkeypatch, argv, message):
    def no_planning(*args, **kwargs):
        raise AssertionError("planned before validating the outputs")

    monkeypatch.setattr("beztraj.cli.plan.plan", no_planning)
    code, out, err = run(capsys, "plan", PAPER_TOML, *[a.format(d=tmp_path) for a in argv])
    assert code == 2, err
    assert message in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_failure_while_writing_leaves_no_files(tmp_path, capsys, monkeypatch):
    samples, ros = tmp_path / "s.csv", tmp_path / "r.yaml"
    samples.write_text("old samples\n")
    calls = []
    real_fsync = atomic.os.fsync

    def fail_second(fd):
        calls.append(fd)
        if len(calls) == 1:
            raise OSError(28, "No space left on device")
        real_fsync(fd)

    monkeypatch.setattr(atomic.os, "fsync", fail_second)
    code, _, err = run(capsys, "plan", PAPER_TOML, "--samples", samples, "--ros", ros)
    assert code == 2 and err.count("\n") == 1
    assert (
        err.startswith("beztraj: error: --samples/--ros: cannot write") and "No space left" in err
    )
    # neither output is written: the old file is intact, no temporary file is left
    assert sorted(tmp_path.iterdir()) == [samples]
    assert samples.read_text() == "old samples\n"


def test_limits_from_files_give_the_same_plan(capsys, traj):
    code, out, _ = run(
        capsys,
        "plan",
        EXAMPLES / "paper_6dof_start_goal.toml",
        "--json",
        "--urdf",
        EXAMPLES / "paper_6dof.urdf",
        "--joint-limits",
        EXAMPLES / "joint_limits.yaml",
    )
    assert code == 0
    doc = json.loads(out)
    assert doc["duration"] == traj.duration
    assert [j["name"] for j in doc["joints"]] == list(traj.joint_names)
