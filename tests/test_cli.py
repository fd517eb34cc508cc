import csv
import json
from pathlib import Path

import numpy as np
import pytest

import beztraj
from beztraj import paper
from beztraj.cli import main
from beztraj.io.problem_file import load_problem_file

EXAMPLES = Path(__file__).parent.parent / "examples"
PAPER_TOML = EXAMPLES / "paper_6dof.toml"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_example_file_is_table1():
    loaded = load_problem_file(PAPER_TOML)
    ref = paper.table1_problem()
    for field in ("start", "goal", "max_velocity", "max_acceleration", "max_jerk"):
        np.testing.assert_array_equal(getattr(loaded.problem, field), getattr(ref, field))


def test_plan_json_matches_python_api(capsys):
    code, out, err = run(capsys, "plan", str(PAPER_TOML), "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    traj = beztraj.plan_problem(paper.table1_problem())
    assert doc["duration"] == traj.duration
    assert doc["solver"] == traj.solver
    assert [j["name"] for j in doc["joints"]] == [f"joint{i}" for i in range(1, 7)]
    for k, joint in enumerate(doc["joints"]):
        assert joint["duration"] == traj.joint_durations[k]
        assert joint["peak_jerk"] == traj.peak_jerk[k]
        assert joint["regime"] in {"velocity", "acceleration", "jerk", "mixed", "none"}
        assert set(joint) == {
            "regime",
            "name",
            "duration",
            "m_t",
            "m_p",
            "sync_factor",
            "peak_velocity",
            "peak_acceleration",
            "peak_jerk",
        }


def test_plan_table(capsys):
    code, out, _ = run(capsys, "plan", str(PAPER_TOML))
    assert code == 0
    assert "joint4" in out and "duration" in out


def test_plan_samples_csv(tmp_path, capsys):
    target = tmp_path / "traj.csv"
    code, _, _ = run(
        capsys, "plan", str(EXAMPLES / "two_axis.json"), "--samples", str(target), "--dt", "0.01"
    )
    assert code == 0
    with target.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == [
        "t",
        "x_pos",
        "x_vel",
        "x_acc",
        "x_jerk",
        "y_pos",
        "y_vel",
        "y_acc",
        "y_jerk",
    ]
    table = np.array(rows[1:], dtype=float)
    traj = beztraj.plan([0.0, 0.1], [0.8, -0.2], [1.24, 1.0], [6.0, 5.0], [80.0, 60.0], seed=1)
    assert table[0, 0] == 0.0 and table[-1, 0] == traj.duration
    assert table[-1, 1] == 0.8 and table[-1, 5] == -0.2
    assert table[0, 1] == 0.0 and table[0, 5] == 0.1
    np.testing.assert_allclose(np.diff(table[:-1, 0]), 0.01, rtol=1e-9)


def test_seed_and_solver_override(tmp_path, capsys):
    code, out, _ = run(
        capsys, "plan", str(EXAMPLES / "two_axis.json"), "--json", "--seed", "3", "--solver", "apso"
    )
    assert code == 0
    traj = beztraj.plan(
        [0.0, 0.1], [0.8, -0.2], [1.24, 1.0], [6.0, 5.0], [80.0, 60.0], seed=3, solver="apso"
    )
    assert json.loads(out)["duration"] == traj.duration


@pytest.mark.parametrize(
    "content, suffix, message",
    [
        (
            "start = [0]\ngoal = [1]\nmax_velocity = [1]\nmax_acceleration = [1]\nmax_jerk = [1]\n"
            "max_jrek = [1]\n",
            ".toml",
            "max_jrek: unknown key",
        ),
        (
            "start = [0]\ngoal = [1]\nmax_velocity = [1]\nmax_acceleration = [1]\n",
            ".toml",
            "max_jerk: missing required key",
        ),
        (
            '{"start": [0], "goal": [1], "max_velocity": [NaN], "max_acceleration": [1], '
            '"max_jerk": [1]}',
            ".json",
            "NaN is not a finite number",
        ),
        (
            '{"start": [0], "goal": [1, 2], "max_velocity": [1], "max_acceleration": [1], '
            '"max_jerk": [1]}',
            ".json",
            "goal: has 2 entries, expected 1",
        ),
        ("start = [0", ".toml", "invalid TOML"),
        ("[1, 2]", ".json", "top level must be"),
        ("start: [0]", ".yaml", "unknown file type"),
    ],
)
def test_bad_problem_files_exit_2(tmp_path, capsys, content, suffix, message):
    path = tmp_path / f"problem{suffix}"
    path.write_text(content)
    target = tmp_path / "out.csv"
    code, out, err = run(capsys, "plan", str(path), "--samples", str(target))
    assert code == 2
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not target.exists()
    assert list(tmp_path.iterdir()) == [path]


def test_bad_dt_writes_nothing(tmp_path, capsys):
    target = tmp_path / "out.csv"
    with pytest.raises(SystemExit) as info:
        main(["plan", str(PAPER_TOML), "--samples", str(target), "--dt", "-1"])
    assert info.value.code == 2
    assert "--dt" in capsys.readouterr().err
    assert not target.exists()


def test_missing_file(capsys):
    code, _, err = run(capsys, "plan", "does-not-exist.toml")
    assert code == 2 and "no such file" in err


def test_paper_prints_tables(capsys):
    code, out, _ = run(capsys, "paper")
    assert code == 0
    traj = beztraj.plan_problem(paper.table1_problem())
    assert "Table 2" in out and "Table 3" in out
    assert f"{traj.duration:.5f}" in out
    assert "1.6594" in out and "20.00" in out


def test_written_file_has_the_umask_mode(tmp_path, capsys):
    import os

    target = tmp_path / "traj.csv"
    old = os.umask(0o022)
    try:
        code, _, _ = run(capsys, "plan", str(PAPER_TOML), "--samples", str(target), "--dt", "0.1")
    finally:
        os.umask(old)
    assert code == 0
    assert target.stat().st_mode & 0o777 == 0o644  # readable by a ROS node of another user
