"""Real robot files used safely (issue 10): joint order, position limits, precedence,
MoveIt scaling, xacro tags, and the bad inputs a robot file can hold (issue 14).

The fixtures in tests/data mimic the real files (not copies): ros-industrial's
alphabetical UR5e joint_limits.yaml, a UR5e URDF in kinematic order, UR's official
YAML with ``!degrees``, and a Panda URDF / joint_limits.yaml with MoveIt's default
scaling factors of 0.1.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import beztraj
from beztraj.cli import main
from beztraj.errors import InputError
from beztraj.io.moveit import parse_joint_limits

DATA = Path(__file__).parent / "data"
UR_YAML = DATA / "ur5e_joint_limits.yaml"
UR_URDF = DATA / "ur5e.urdf"
UR_OFFICIAL = DATA / "ur_official_joint_limits.yaml"
PANDA_URDF = DATA / "panda.urdf"
PANDA_YAML = DATA / "panda_joint_limits.yaml"
UR_NAMES = [
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
]
PANDA_NAMES = [f"panda_joint{i}" for i in range(1, 8)]
#: A Panda move inside every joint's bounds (joint 4 lives in [-3.1416, -0.0698]).
PANDA_START = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
PANDA_GOAL = [1.0, -0.3, 0.5, -1.8, 0.4, 2.0, -0.5]


def run(capsys, *argv):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as stop:  # argparse's usage errors exit 2 themselves
        code = stop.code
    out, err = capsys.readouterr()
    return code, out, err


def assert_bad_input(capsys, argv, *needles, folder=None):
    """Exit 2, exactly one line on stderr naming every needle, nothing on stdout, no file."""
    before = sorted(p.name for p in folder.iterdir()) if folder is not None else None
    code, out, err = run(capsys, *argv)
    assert code == 2, err
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("beztraj: error: "), err
    for needle in needles:
        assert needle in err, err
    if folder is not None:
        assert sorted(p.name for p in folder.iterdir()) == before
    return err


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text)
    return path


def toml_list(values) -> str:
    items = (repr(float(v)) if isinstance(v, float) else json.dumps(v) for v in values)
    return "[" + ", ".join(items) + "]"


def ur_problem(folder: Path, names: bool = False, **extra) -> Path:
    # Distinct targets, so that a joint mix-up cannot go unnoticed.
    lines = [
        "start = [0.0, -1.57, 0.0, -1.57, 0.0, 0.0]",
        "goal = [0.5, -1.2, 1.1, -1.0, 0.3, -0.7]",
        "max_jerk = [40.0, 40.0, 40.0, 60.0, 60.0, 60.0]",
    ]
    if names:
        lines.insert(0, f"joint_names = {toml_list(UR_NAMES)}")
    lines += [f"{k} = {toml_list(v)}" for k, v in extra.items()]
    return write(folder, "ur.toml", "\n".join(lines) + "\n")


# ----------------------------------------------------------------- 1. joint order


def test_alphabetical_yaml_with_urdf_follows_the_urdf_order(tmp_path, capsys):
    problem = ur_problem(tmp_path)
    ros = tmp_path / "traj.json"
    code, out, err = run(
        capsys,
        "plan",
        problem,
        "--joint-limits",
        UR_YAML,
        "--urdf",
        UR_URDF,
        "--json",
        "--ros",
        ros,
        "--dt",
        "0.01",
    )
    assert code == 0, err
    doc = json.loads(out)
    assert [j["name"] for j in doc["joints"]] == UR_NAMES  # URDF order, not the YAML's
    msg = json.loads(ros.read_text())
    assert msg["joint_names"] == UR_NAMES
    goal = [0.5, -1.2, 1.1, -1.0, 0.3, -0.7]
    assert msg["points"][-1]["positions"] == goal  # elbow_joint (3rd) gets its own 1.1
    # The YAML's limits are looked up by name: wrists have 6.0, the others 4.0.
    assert [j["max_acceleration"] for j in doc["joints"]] == [4.0, 4.0, 4.0, 6.0, 6.0, 6.0]


def test_yaml_alone_needs_joint_names(tmp_path, capsys):
    problem = ur_problem(tmp_path)
    out = tmp_path / "s.csv"
    assert_bad_input(
        capsys,
        ["plan", problem, "--joint-limits", UR_YAML, "--samples", out],
        "joint_names: required with --joint-limits",
        folder=tmp_path,
    )


def test_yaml_alone_with_joint_names_reads_by_name(tmp_path, capsys):
    problem = ur_problem(tmp_path, names=True, max_velocity=[3.0] * 6)
    code, out, err = run(capsys, "plan", problem, "--joint-limits", UR_YAML, "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert [j["name"] for j in doc["joints"]] == UR_NAMES
    assert [j["max_acceleration"] for j in doc["joints"]] == [4.0, 4.0, 4.0, 6.0, 6.0, 6.0]


def test_table_shows_the_names_used(tmp_path, capsys):
    problem = ur_problem(tmp_path)
    code, out, _ = run(capsys, "plan", problem, "--joint-limits", UR_YAML, "--urdf", UR_URDF)
    assert code == 0
    rows = [line.split()[0] for line in out.splitlines()[3:9]]
    assert rows == UR_NAMES


def test_named_joint_must_be_in_every_robot_file(tmp_path, capsys):
    names = UR_NAMES[:5] + ["wrist3"]
    problem = write(
        tmp_path,
        "p.toml",
        f"joint_names = {toml_list(names)}\nstart = [0.0, 0, 0, 0, 0, 0]\n"
        "goal = [1.0, 0, 0, 0, 0, 0]\nmax_jerk = [40.0, 40, 40, 40, 40, 40]\n",
    )
    assert_bad_input(
        capsys,
        ["plan", problem, "--urdf", UR_URDF, "--joint-limits", UR_YAML],
        "joint_names[5]",
        "'wrist3'",
        "is not a joint of",
    )


def test_panda_urdf_order_includes_the_finger_so_seven_entries_need_names(tmp_path, capsys):
    problem = write(
        tmp_path,
        "p.toml",
        f"start = {toml_list(PANDA_START)}\ngoal = {toml_list(PANDA_GOAL)}\n",
    )
    assert_bad_input(
        capsys,
        ["plan", problem, "--urdf", PANDA_URDF, "--joint-limits", PANDA_YAML],
        "lists 8 joints but the positions have 7",
        "set joint_names",
    )


# ----------------------------------------------------------------- 2. position limits


def panda_problem(folder: Path, start=PANDA_START, goal=PANDA_GOAL, **extra) -> Path:
    lines = [
        f"joint_names = {toml_list(PANDA_NAMES)}",
        f"start = {toml_list(start)}",
        f"goal = {toml_list(goal)}",
    ]
    lines += [f"{k} = {toml_list(v)}" for k, v in extra.items()]
    return write(folder, "panda.toml", "\n".join(lines) + "\n")


def test_panda_move_inside_bounds_plans(tmp_path, capsys):
    problem = panda_problem(tmp_path)
    code, out, err = run(
        capsys, "plan", problem, "--urdf", PANDA_URDF, "--joint-limits", PANDA_YAML, "--json"
    )
    assert code == 0, err
    joints = json.loads(out)["joints"]
    assert joints[0]["max_position"] == 2.9671 and joints[0]["min_position"] == -2.9671
    assert joints[3]["max_position"] == -0.0698


@pytest.mark.parametrize("field", ["start", "goal"])
def test_panda_position_out_of_bounds_is_refused(tmp_path, capsys, field):
    positions = {"start": list(PANDA_START), "goal": list(PANDA_GOAL)}
    positions[field][0] = 4.0  # URDF upper of panda_joint1: 2.9671
    problem = panda_problem(tmp_path, **positions)
    out = tmp_path / "s.csv"
    assert_bad_input(
        capsys,
        ["plan", problem, "--urdf", PANDA_URDF, "--joint-limits", PANDA_YAML, "--samples", out],
        f"{field}[0]",
        "'panda_joint1'",
        "4.0",
        "max_position 2.9671",
        folder=tmp_path,
    )


def test_panda_waypoint_out_of_bounds_is_refused(tmp_path, capsys):
    middle = list(PANDA_GOAL)
    middle[3] = 0.1  # panda_joint4 must stay below -0.0698
    text = (
        f"joint_names = {toml_list(PANDA_NAMES)}\n"
        f"waypoints = [{toml_list(PANDA_START)}, {toml_list(middle)}, {toml_list(PANDA_GOAL)}]\n"
    )
    problem = write(tmp_path, "w.toml", text)
    ros = tmp_path / "r.yaml"
    assert_bad_input(
        capsys,
        ["plan", problem, "--urdf", PANDA_URDF, "--joint-limits", PANDA_YAML, "--ros", ros],
        "waypoints[1][3]",
        "'panda_joint4'",
        "0.1",
        "max_position -0.0698",
        folder=tmp_path,
    )


def test_position_limits_in_python():
    above = r"^goal\[1\]: joint 'b' at 2\.0 is above its max_position 1\.5$"
    with pytest.raises(InputError, match=above):
        beztraj.plan([0, 0], [1, 2], 1.0, 2.0, 5.0, joint_names=["a", "b"], max_position=[3, 1.5])
    below = r"^start\[0\]: joint 'j1' at -1\.0 is below its min_position"
    with pytest.raises(InputError, match=below):
        beztraj.plan([-1.0], [1.0], 1.0, 2.0, 5.0, min_position=-0.5)
    traj = beztraj.plan([0.0], [1.0], 1.0, 2.0, 5.0, min_position=0.0, max_position=1.0)
    assert traj.duration > 0  # endpoints exactly on the bounds are inside


def test_yaml_position_limits_with_degrees(tmp_path, capsys):
    # UR's official YAML gives elbow_joint +-180 degrees: 3.5 rad is outside.
    problem = ur_problem(tmp_path, names=True, max_acceleration=[4.0] * 6)
    text = problem.read_text().replace("goal = [0.5, -1.2, 1.1,", "goal = [0.5, -1.2, 3.5,")
    problem.write_text(text)
    assert_bad_input(
        capsys,
        ["plan", problem, "--joint-limits", UR_OFFICIAL],
        "goal[2]",
        "'elbow_joint'",
        "3.5",
        f"max_position {math.pi!r}",
    )


def test_monotone_between_rest_points_so_endpoints_bound_the_motion():
    # The Bezier family is monotone in each joint for m_t in [0, 0.75] and
    # m_p in [0, 1.5]: check the extreme corners and random shapes on a dense grid.
    from beztraj.trajectory import BezierMotion

    rng = np.random.default_rng(7)
    corners = np.array([[0, 0], [0.75, 0], [0, 1.5], [0.75, 1.5], [0.375, 0.75]])
    shapes = np.vstack([corners, rng.uniform([0, 0], [0.75, 1.5], size=(60, 2))])
    t = np.linspace(0.0, 1.0, 4001)
    rounding = 4 * np.finfo(float).eps * 1.5  # a few ulps of |D| = 1.5
    for m_t, m_p in shapes:
        q, qd, _, _ = BezierMotion([0.2], [-1.3], [m_t], [m_p], 1.0).at_time(t)
        assert np.all(np.diff(q[:, 0]) <= rounding)  # moving down: never up
        assert np.all(qd[:, 0] <= rounding)  # the velocity never changes sign
        assert q.min() == -1.3 and q.max() == 0.2  # never beyond the end points


def test_shaped_plan_stays_between_its_rest_points():
    # A shaper is a convex combination of shifted copies: monotone stays monotone.
    traj = beztraj.plan(
        [0.0, 1.0],
        [0.8, -0.5],
        [1.24, 1.0],
        [6.0, 5.0],
        [80.0, 60.0],
        shaper="zv",
        natural_frequency=60.0,
        damping_ratio=0.05,
        min_position=[0.0, -0.5],
        max_position=[0.8, 1.0],
    )
    q = traj.at_time(np.linspace(0.0, traj.duration, 5001))[0]
    assert np.all(np.diff(q[:, 0]) >= 0.0) and np.all(np.diff(q[:, 1]) <= 0.0)
    assert q[:, 0].max() <= 0.8 and q[:, 1].min() >= -0.5


# ----------------------------------------------------------------- 3. precedence


def test_tighter_problem_limit_wins_and_a_looser_one_never_widens(tmp_path, capsys):
    # elbow: problem 1.0 < YAML 3.14 < URDF pi; shoulder_pan: problem 9.0 is looser.
    problem = ur_problem(tmp_path, max_velocity=[9.0, 3.14, 1.0, 3.14, 3.14, 3.14])
    code, out, err = run(
        capsys, "plan", problem, "--joint-limits", UR_YAML, "--urdf", UR_URDF, "--json"
    )
    assert code == 0, err
    joints = json.loads(out)["joints"]
    assert [j["max_velocity"] for j in joints] == [3.14, 3.14, 1.0, 3.14, 3.14, 3.14]
    assert all(j["peak_velocity"] <= j["max_velocity"] for j in joints)


def test_position_bounds_tightest_of_urdf_yaml_and_problem(tmp_path, capsys):
    problem = ur_problem(
        tmp_path, max_acceleration=[4.0] * 6, max_position=[1.0, 6.0, 6.0, 6.0, 6.0, 6.0]
    )
    code, out, err = run(
        capsys, "plan", problem, "--joint-limits", UR_OFFICIAL, "--urdf", UR_URDF, "--json"
    )
    assert code == 0, err
    joints = json.loads(out)["joints"]
    assert [j["max_position"] for j in joints] == [1.0, 6.0, math.pi, 6.0, 6.0, 6.0]
    assert joints[0]["min_position"] == -2 * math.pi


# ----------------------------------------------------------------- 4. scaling


def test_yaml_default_scaling_applies_and_the_option_overrides_it(tmp_path, capsys):
    problem = panda_problem(tmp_path)
    base = ["plan", problem, "--urdf", PANDA_URDF, "--joint-limits", PANDA_YAML, "--json"]
    code, out, _ = run(capsys, *base)
    assert code == 0
    doc = json.loads(out)
    assert doc["velocity_scaling"] == 0.1 and doc["acceleration_scaling"] == 0.1
    j1 = doc["joints"][0]
    assert j1["max_velocity"] == pytest.approx(0.2175, rel=1e-15)
    assert j1["max_acceleration"] == pytest.approx(0.375, rel=1e-15)
    assert j1["max_jerk"] == 7500.0  # jerk is not scaled
    ref = beztraj.plan(
        PANDA_START,
        PANDA_GOAL,
        [2.175] * 4 + [2.61] * 3,
        [3.75, 1.875, 2.5, 3.125, 3.75, 5, 5],
        [7500, 3750, 5000, 6250, 7500, 10000, 10000],
        velocity_scaling=0.1,
        acceleration_scaling=0.1,
    )
    assert doc["duration"] == ref.duration
    code, out, _ = run(capsys, *base, "--velocity-scaling", "0.5", "--acceleration-scaling", "1")
    doc = json.loads(out)
    assert doc["velocity_scaling"] == 0.5 and doc["acceleration_scaling"] == 1.0
    assert doc["joints"][0]["max_velocity"] == pytest.approx(1.0875, rel=1e-15)
    assert doc["duration"] < ref.duration


def test_python_scaling_equals_scaled_limits():
    v, a, j = [2.0, 3.0], [4.0, 5.0], [30.0, 40.0]
    scaled = beztraj.plan([0, 0], [1, -2], v, a, j, velocity_scaling=0.5, acceleration_scaling=0.25)
    by_hand = beztraj.plan([0, 0], [1, -2], [1.0, 1.5], [1.0, 1.25], j)
    assert scaled.duration == by_hand.duration
    np.testing.assert_array_equal(scaled.problem.max_jerk, j)


@pytest.mark.parametrize("value", ["0", "1.5", "-0.1", "nan", "x"])
def test_bad_scaling_option(tmp_path, capsys, value):
    problem = panda_problem(tmp_path)
    assert_bad_input(
        capsys,
        [
            "plan",
            problem,
            "--urdf",
            PANDA_URDF,
            "--joint-limits",
            PANDA_YAML,
            "--velocity-scaling",
            value,
        ],
        "--velocity-scaling",
    )


def test_bad_scaling_in_yaml():
    with pytest.raises(InputError, match=r"default_velocity_scaling_factor: must be in \(0, 1\]"):
        parse_joint_limits(
            "default_velocity_scaling_factor: 2\njoint_limits:\n  a: {has_velocity_limits: false}\n"
        )
    with pytest.raises(InputError, match=r"^velocity_scaling: must be in \(0, 1\], got 0\.0$"):
        beztraj.plan([0], [1], 1.0, 1.0, 1.0, velocity_scaling=0.0)


# ----------------------------------------------------------------- 5. xacro tags


def test_degrees_and_radians_tags():
    lim = parse_joint_limits(
        "joint_limits:\n"
        "  a: {has_velocity_limits: true, max_velocity: !degrees 90,\n"
        "      has_position_limits: true, min_position: !degrees -180,\n"
        "      max_position: !radians 1.5}\n"
    )
    assert lim.max_velocity == {"a": math.pi / 2}
    assert lim.min_position == {"a": -math.pi} and lim.max_position == {"a": 1.5}


def test_official_ur_yaml_reads_as_radians():
    lim = parse_joint_limits(UR_OFFICIAL.read_text())
    assert set(lim.max_velocity.values()) == {math.pi}
    assert lim.max_acceleration == {}


@pytest.mark.parametrize(
    "text, needle",
    [
        ("max_velocity: !degrees fast", "!degrees needs a number"),
        ("max_velocity: !degrees [1, 2]", "invalid YAML"),
        ("max_velocity: !radians .inf", "!radians needs a number"),
        ("max_velocity: !feet 3", "invalid YAML"),
        ("max_velocity: !!python/object/apply:os.system [ls]", "invalid YAML"),
    ],
)
def test_only_the_two_tags_are_known(text, needle):
    with pytest.raises(InputError, match="^--joint-limits") as info:
        parse_joint_limits(f"joint_limits:\n  a: {{has_velocity_limits: true, {text}}}\n")
    assert needle in str(info.value) and "\n" not in str(info.value)


# ----------------------------------------------------------------- issue 14: hostile values


@pytest.mark.parametrize("digits", [401, 5001])
def test_huge_integer_in_yaml_is_bad_input(tmp_path, capsys, digits):
    limits = write(
        tmp_path,
        "l.yaml",
        f"joint_limits:\n  a:\n    has_velocity_limits: true\n    max_velocity: {'9' * digits}\n",
    )
    problem = write(
        tmp_path,
        "p.toml",
        'joint_names = ["a"]\nstart = [0]\ngoal = [1]\nmax_acceleration = [1]\nmax_jerk = [1]\n',
    )
    assert_bad_input(
        capsys,
        ["plan", problem, "--joint-limits", limits],
        "joint_limits.a.max_velocity",
        f"integer of {digits} digits",
    )


def test_duplicate_json_key_is_refused(tmp_path, capsys):
    problem = write(
        tmp_path,
        "p.json",
        '{"start": [0], "goal": [1], "goal": [5], "max_velocity": [1],'
        ' "max_acceleration": [1], "max_jerk": [1]}',
    )
    assert_bad_input(capsys, ["plan", problem], "goal: key given twice")


@pytest.mark.parametrize("name", ["a\x00b", "tab\there", "bell\x07", "del\x7f"])
def test_control_characters_in_joint_names_are_refused(tmp_path, capsys, name):
    with pytest.raises(InputError, match=r"^joint_names\[0\]: must not contain control"):
        beztraj.plan([0], [1], 1.0, 1.0, 1.0, joint_names=[name])
    problem = write(
        tmp_path,
        "p.json",
        json.dumps(
            {
                "joint_names": [name],
                "start": [0],
                "goal": [1],
                "max_velocity": [1],
                "max_acceleration": [1],
                "max_jerk": [1],
            }
        ),
    )
    assert_bad_input(capsys, ["plan", problem], "joint_names[0]")


def test_shaped_extremes_are_checked_against_the_bounds(monkeypatch):
    # The api checks a shaped plan's certified extremes: simulate a profile that
    # overshoots its goal and see it refused, naming the joint and the bound.
    from beztraj import shaping

    real = shaping.ShapedTrajectory.position_extremes

    def overshooting(self):
        low, high = real.fget(self)
        return np.stack([low, high + 0.1])

    monkeypatch.setattr(shaping.ShapedTrajectory, "position_extremes", property(overshooting))
    with pytest.raises(InputError, match=r"^motion\[0\]: joint 'j1' reaches 0\.9.* above its max"):
        beztraj.plan(
            [0.0], [0.8], 1.24, 6.0, 80.0, shaper="zv", natural_frequency=150.8, max_position=0.85
        )
