"""profile="optimal" through the public edges: plan, plan_problem, plan_batch, the CLI, files."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import beztraj
from beztraj import cli
from beztraj.errors import InputError
from beztraj.optimal import plan_optimal
from beztraj.problem import make_problem
from beztraj.shapers import make_shaper
from beztraj.shaping import ShapedTrajectory

TABLE4 = ([0.0], [0.8], [1.24], [6.0], [80.0])
GOOD = {
    "start": [0.0, 0.5],
    "goal": [1.0, -0.5],
    "max_velocity": [1.0, 2.0],
    "max_acceleration": [2.0, 3.0],
    "max_jerk": [5.0, 6.0],
}


def test_plan_dispatches_to_the_optimal_family() -> None:
    m = beztraj.plan(*TABLE4, profile="optimal", joint_names=["x"])
    assert isinstance(m, beztraj.OptimalMotion)
    assert m.joint_names == ("x",)
    assert m.duration == plan_optimal(make_problem(*TABLE4)).duration
    p = make_problem(*GOOD.values())
    assert beztraj.plan_problem(p, profile="optimal").duration == plan_optimal(p).duration
    assert beztraj.plan_problem(p).duration == beztraj.plan(*GOOD.values()).duration
    phase = beztraj.plan(*GOOD.values(), profile="optimal", sync="phase")
    timed = beztraj.plan(*GOOD.values(), profile="optimal")
    assert phase.sync == "phase" and phase.duration >= timed.duration


def test_plan_with_a_mode_and_a_snap_limit() -> None:
    mode = beztraj.Mode(150.8, 0.03)
    m = beztraj.plan(*TABLE4, profile="optimal", modes=[mode])
    assert m.modes == (mode,) and m.duration <= 0.9275
    smooth = beztraj.plan(*TABLE4, profile="optimal", max_snap=5287.0)
    assert smooth.jerk_is_continuous
    assert float(smooth.peak_snap[0]) <= 5287.0 * (1 + 1e-9)


def test_a_shaper_takes_its_mode_from_modes() -> None:
    shaped = beztraj.plan(*TABLE4, shaper="zv", modes=[beztraj.Mode(150.8, 0.03)])
    assert isinstance(shaped, ShapedTrajectory)
    expected = make_shaper("zv", 150.8, 0.03)
    assert shaped.shaper == expected


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"profile": "fast"}, "profile"),
        ({"profile": "optimal", "shaper": "zv"}, "shaper"),
        ({"profile": "optimal", "natural_frequency": 10.0}, "natural_frequency"),
        ({"max_snap": 100.0}, "max_snap"),
        ({"modes": [beztraj.Mode(10.0)]}, "modes"),
        ({"shaper": "zv", "modes": [beztraj.Mode(10.0), beztraj.Mode(20.0)]}, "modes"),
        ({"shaper": "zv", "modes": [beztraj.Mode(10.0, tolerance=0.1)]}, "modes[0]"),
        ({"profile": "optimal", "max_snap": [1.0, 0.0]}, "max_snap[1]"),
        ({"profile": "optimal", "max_snap": [1.0, float("inf")]}, "max_snap[1]"),
        ({"profile": "optimal", "max_snap": float("inf")}, "max_snap[0]"),
        ({"profile": "optimal", "max_snap": [1e-120, 1.0]}, "max_snap[0]"),
        ({"profile": "optimal", "max_snap": [1.0, 1e120]}, "max_snap[1]"),
        ({"profile": "optimal", "modes": np.array([])}, "modes"),
        ({"profile": "optimal", "modes": ["10"]}, "modes"),
        ({"profile": "optimal", "sync": "none"}, "sync"),
    ],
)
def test_bad_options_name_the_field(kwargs: dict, field: str) -> None:
    args = GOOD.values() if "max_snap" in kwargs and kwargs.get("profile") else TABLE4
    with pytest.raises(InputError) as info:
        beztraj.plan(*args, **kwargs)
    message = str(info.value)
    assert message.startswith(f"{field}: ") and "\n" not in message


def test_plan_batch_optimal_equals_plan() -> None:
    rng = np.random.default_rng(8)
    start = rng.uniform(-1, 1, (20, 3))
    goal = rng.uniform(-1, 1, (20, 3))
    v, a, j = [1.0, 2.0, 3.0], [2.0, 3.0, 4.0], [5.0, 6.0, 30.0]
    res = beztraj.plan_batch(start, goal, v, a, j, profile="optimal")
    for i in range(20):
        single = beztraj.plan(start[i], goal[i], v, a, j, profile="optimal")
        assert res.duration[i] == pytest.approx(single.duration, rel=1e-15)
        np.testing.assert_allclose(res.motion(i).peak_velocity, single.peak_velocity, rtol=1e-13)
    with pytest.raises(InputError, match="^profile: "):
        beztraj.plan_batch(start, goal, v, a, j, profile="fast")


# --- the command line ---------------------------------------------------------------------


def _write(folder: Path, doc: dict, name: str = "problem.json") -> Path:
    path = folder / name
    path.write_text(json.dumps(doc))
    return path


def test_cli_json_of_an_optimal_plan(tmp_path: Path, capsys, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.chdir(tmp_path)
    problem = _write(tmp_path, GOOD)
    argv = ["plan", str(problem), "--profile", "optimal", "--json", "--samples", "s.npz"]
    assert cli.main(argv + ["--ros", "r.json"]) == 0
    out, err = capsys.readouterr()
    doc = json.loads(out)
    assert err == "" and doc["profile"] == "optimal" and doc["modes"] == []
    joint = doc["joints"][0]
    assert joint["m_t"] is None and joint["m_p"] is None and joint["peak_snap"] is None
    expected = beztraj.plan(*GOOD.values(), profile="optimal")
    assert doc["duration"] == expected.duration
    assert [j["peak_jerk"] for j in doc["joints"]] == expected.peak_jerk.tolist()
    with np.load(tmp_path / "s.npz") as data:
        keys = list(data.keys())
        q = next(data[k] for k in keys if k in ("q", "position", "positions"))
    np.testing.assert_array_equal(q[-1], GOOD["goal"])
    ros = json.loads((tmp_path / "r.json").read_text())
    assert ros["points"][-1]["positions"] == GOOD["goal"]
    # The Bezier plan's document names its profile too.
    assert cli.main(["plan", str(problem), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["profile"] == "bezier"


def test_problem_file_keys(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    toml = tmp_path / "stage.toml"
    toml.write_text(
        "start = [0.0]\ngoal = [0.8]\nmax_velocity = [1.24]\nmax_acceleration = [6.0]\n"
        'max_jerk = [80.0]\nprofile = "optimal"\nmax_snap = 5287.0\n\n'
        "[[modes]]\nnatural_frequency = 150.8\ndamping_ratio = 0.03\n"
    )
    assert cli.main(["plan", str(toml), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["max_snap"] == [5287.0]
    mode = {"natural_frequency": 150.8, "damping_ratio": 0.03, "tolerance": 0.0}
    assert doc["modes"] == [{**mode, "max_residual": None, "joints": None}]
    assert doc["joints"][0]["peak_snap"] <= 5287.0 * (1 + 1e-9)
    # --mode replaces the file's modes; --profile overrides the file's.
    assert cli.main(["plan", str(toml), "--json", "--mode", "100", "--max-snap", "1e4"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [m["natural_frequency"] for m in doc["modes"]] == [100.0]
    assert doc["max_snap"] == [1e4]


@pytest.mark.parametrize(
    "doc, extra, field",
    [
        (GOOD, ["--profile", "optimal", "--mode", "0"], "--mode"),
        (GOOD, ["--profile", "optimal", "--mode", "10:1.0"], "--mode"),
        (GOOD, ["--profile", "optimal", "--mode", "10:0.1:0.5"], "--mode"),
        (GOOD, ["--profile", "optimal", "--mode", "10:x"], "--mode"),
        (GOOD, ["--profile", "optimal", "--mode", "1:2:3:4"], "--mode"),
        (GOOD, ["--mode", "10"], "--mode"),
        (GOOD, ["--max-snap", "10"], "--max-snap"),
        (GOOD, ["--profile", "optimal", "--max-snap", "-1"], "--max-snap"),
        (GOOD, ["--profile", "fast"], "--profile"),
        ({**GOOD, "profile": "fast"}, [], "profile"),
        ({**GOOD, "profile": "optimal", "max_snap": [1.0, "x"]}, [], "max_snap[1]"),
        ({**GOOD, "modes": [{"natural_frequency": -1}]}, [], "modes[0].natural_frequency"),
        ({**GOOD, "modes": [{"frequency": 10}]}, [], "modes[0].frequency"),
        ({**GOOD, "modes": [{"damping_ratio": 0.1}]}, [], "modes[0].natural_frequency"),
        ({**GOOD, "modes": 3}, [], "modes"),
        ({**GOOD, "modes": [{"natural_frequency": 10}]}, [], "modes"),
        ({**GOOD, "modes": [{"natural_frequency": 10**400}]}, [], "modes[0]"),
        ({**GOOD, "profile": "optimal", "max_snap": 10**400}, [], "max_snap"),
        (GOOD, ["--profile", "optimal", "--max-snap", "1e-300"], "--max-snap[0]"),
        (GOOD, ["--profile", "optimal", "--max-snap", "1e300"], "--max-snap[0]"),
        (GOOD, ["--profile", "optimal", "--max-snap", "1", "2", "3"], "--max-snap"),
        ({**GOOD, "profile": "optimal", "max_snap": 1e-300}, [], "max_snap[0]"),
        (
            {
                **GOOD,
                "profile": "optimal",
                "modes": [{"natural_frequency": 10, "joints": {"a": 1}}],
            },
            [],
            "joints",
        ),
        (
            {**GOOD, "profile": "optimal", "modes": [{"natural_frequency": 10, "joints": [1, 1]}]},
            [],
            "joints",
        ),
    ],
)
def test_cli_bad_input_exits_2(tmp_path: Path, capsys, monkeypatch, doc, extra, field) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.chdir(tmp_path)
    problem = _write(tmp_path, doc)
    try:
        code = cli.main(["plan", str(problem), "--samples", "s.csv", *extra])
    except SystemExit as stop:  # argparse usage errors exit from the parser
        code = stop.code
    assert code == 2
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("beztraj: error: "), err
    assert field in lines[0], err
    assert "Traceback" not in err and out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["problem.json"]


def test_json_names_each_modes_joints_and_bound(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """A mode on one joint with its own bound reads back as such (it read as every joint's)."""
    doc = {**GOOD, "joint_names": ["x", "y"], "profile": "optimal"}
    doc["modes"] = [{"natural_frequency": 150.8, "joints": ["y"], "max_residual": 1e-7}]
    assert cli.main(["plan", str(_write(tmp_path, doc)), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["modes"][0]["joints"] == ["y"] and out["modes"][0]["max_residual"] == 1e-7


def test_waypoints_of_the_optimal_family_report_its_keys(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    doc = {key: GOOD[key] for key in ("max_velocity", "max_acceleration", "max_jerk")}
    doc |= {"waypoints": [[0.0, 0.0], [0.5, 0.1], [0.8, -0.2]], "profile": "optimal"}
    doc |= {"max_snap": [500.0, 500.0], "modes": [{"natural_frequency": 30.0}]}
    path = _write(tmp_path, doc)
    assert cli.main(["plan", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["max_snap"] == [500.0, 500.0] and out["modes"][0]["natural_frequency"] == 30.0
    motion = beztraj.plan_waypoints(
        doc["waypoints"],
        *(doc[k] for k in ("max_velocity", "max_acceleration", "max_jerk")),
        profile="optimal",
        max_snap=[500.0, 500.0],
        modes=[beztraj.Mode(30.0)],
    )
    for k, joint in enumerate(out["joints"]):
        legs = [float(leg.peak_snap[k]) for leg in motion.segments]
        assert joint["peak_snap"] == max(legs) <= 500.0 and joint["m_t"] is None
    assert cli.main(["plan", str(path)]) == 0
    assert "profile optimal" in capsys.readouterr().out.splitlines()[0]


@pytest.mark.parametrize("joints", [(0, 0), ("x", "x"), {"x": 1}])
def test_a_mode_refuses_repeated_or_mapped_joints(joints: object) -> None:
    with pytest.raises(InputError, match="^joints: "):
        beztraj.Mode(10.0, joints=joints)  # type: ignore[arg-type]


def test_a_joint_named_twice_by_index_and_name_is_refused() -> None:
    mode = beztraj.Mode(10.0, joints=(0, "x"))
    with pytest.raises(InputError, match=r"^modes\[0\]\.joints: joint 'x' is given twice"):
        beztraj.plan(*GOOD.values(), joint_names=["x", "y"], profile="optimal", modes=[mode])
