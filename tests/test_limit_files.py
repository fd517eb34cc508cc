"""MoveIt joint_limits.yaml and URDF inputs: parsing, merging, clean errors."""

from pathlib import Path

import numpy as np
import pytest

from beztraj import paper
from beztraj.cli import main
from beztraj.cli.plan import load_problem_with_limits
from beztraj.errors import InputError
from beztraj.io.moveit import load_joint_limits, parse_joint_limits
from beztraj.io.problem_file import MAX_FILE_BYTES
from beztraj.io.urdf import load_urdf_limits, parse_urdf_limits

EXAMPLES = Path(__file__).parent.parent / "examples"
YAML = EXAMPLES / "joint_limits.yaml"
URDF = EXAMPLES / "paper_6dof.urdf"
START_GOAL = EXAMPLES / "paper_6dof_start_goal.toml"
NAMES = tuple(f"joint{i}" for i in range(1, 7))


def _assert_table1(problem):
    ref = paper.table1_problem()
    for field in ("start", "goal", "max_velocity", "max_acceleration", "max_jerk"):
        np.testing.assert_array_equal(getattr(problem, field), getattr(ref, field))
    assert problem.joint_names == NAMES


def test_example_yaml_is_table1():
    lim = load_joint_limits(YAML)
    ref = paper.table1_problem()
    assert lim.joint_names == NAMES
    assert [lim.max_velocity[n] for n in NAMES] == ref.max_velocity.tolist()
    assert [lim.max_acceleration[n] for n in NAMES] == ref.max_acceleration.tolist()
    assert [lim.max_jerk[n] for n in NAMES] == ref.max_jerk.tolist()


def test_example_urdf_has_velocity_only():
    lim = load_urdf_limits(URDF)
    assert lim.joint_names == NAMES  # the fixed tool joint is skipped
    assert [lim.max_velocity[n] for n in NAMES] == [8.0, 10.0, 10.0, 5.0, 5.0, 5.0]
    assert lim.max_acceleration == {} and lim.max_jerk == {}


def test_problem_from_yaml():
    # the example names its joints, so the YAML is read by name
    _assert_table1(load_problem_with_limits(START_GOAL, joint_limits=YAML).problem)


def test_yaml_alone_without_joint_names_is_refused(tmp_path):
    prob = tmp_path / "p.toml"
    prob.write_text("start = [0, 0, 0, 0, 0, 0]\ngoal = [1, 1, 1, 1, 1, 1]\n")
    with pytest.raises(InputError, match=r"^joint_names: required with --joint-limits alone"):
        load_problem_with_limits(prob, joint_limits=YAML)


def test_problem_from_urdf_and_yaml():
    _assert_table1(load_problem_with_limits(START_GOAL, joint_limits=YAML, urdf=URDF).problem)


def test_urdf_needs_acceleration_and_jerk():
    with pytest.raises(
        InputError,
        match=r"^max_acceleration: no acceleration limit for joint "
        r"'joint1' .*URDF has none",
    ):
        load_problem_with_limits(START_GOAL, urdf=URDF)


def test_urdf_with_limits_in_problem_file(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text(
        START_GOAL.read_text() + "max_acceleration = [10, 12, 12, 8, 8, 8]\n"
        "max_jerk = [30, 40, 40, 20, 20, 20]\nmax_velocity = [1, 1, 1, 1, 1, 1]\n"
    )
    # the tightest limit wins: the problem file's 1 rad/s over the URDF's
    p = load_problem_with_limits(path, urdf=URDF).problem
    assert p.max_velocity.tolist() == [1.0] * 6


def test_yaml_flags_off_fall_back_to_problem_file(tmp_path):
    limits = tmp_path / "l.yaml"
    limits.write_text(
        "joint_limits:\n"
        "  b: {has_velocity_limits: true, max_velocity: 2, has_jerk_limits: false, max_jerk: 0}\n"
        "  a: {has_velocity_limits: true, max_velocity: 1, has_acceleration_limits: true,"
        " max_acceleration: 3, has_jerk_limits: true, max_jerk: 9}\n"
        "  gripper: {has_velocity_limits: true, max_velocity: 0.1}\n"
    )
    prob = tmp_path / "p.json"
    prob.write_text(
        '{"joint_names": ["a", "b"], "start": [0, 0], "goal": [1, 1],'
        ' "max_acceleration": [5, 6], "max_jerk": [7, 8]}'
    )
    p = load_problem_with_limits(prob, joint_limits=limits).problem
    assert p.joint_names == ("a", "b")  # the problem's names pick the joints, by name
    assert p.max_velocity.tolist() == [1.0, 2.0]  # the problem file gives none
    assert p.max_acceleration.tolist() == [3.0, 6.0]
    assert p.max_jerk.tolist() == [7.0, 8.0]  # the tighter problem limit beats the YAML's 9


def test_joint_count_mismatch(tmp_path):
    prob = tmp_path / "p.json"
    prob.write_text('{"start": [0, 0], "goal": [1, 1]}')
    with pytest.raises(InputError, match=r"lists 6 joints but the positions have 2 entries"):
        load_problem_with_limits(prob, joint_limits=YAML, urdf=URDF)


def test_named_joint_missing_from_files(tmp_path):
    prob = tmp_path / "p.json"
    prob.write_text('{"joint_names": ["joint1", "elbow"], "start": [0, 0], "goal": [1, 1]}')
    with pytest.raises(InputError, match=r"^joint_names\[1\]: 'elbow' is not a joint of"):
        load_problem_with_limits(prob, joint_limits=YAML)


@pytest.mark.parametrize(
    "text, message",
    [
        ("joint_limits: [1, 2", "invalid YAML at line"),
        ("- 1\n- 2\n", "no 'joint_limits' mapping"),
        ("joint_limits: {}\n", "joint_limits: must map joint names"),
        ("joint_limits:\n  a: 3\n", "joint_limits.a: must be a mapping"),
        (
            "joint_limits:\n  a: {has_velocity_limits: yes please}\n",
            "joint_limits.a.has_velocity_limits: must be true or false",
        ),
        (
            "joint_limits:\n  a: {has_velocity_limits: true}\n",
            "joint_limits.a.max_velocity: missing, but has_velocity_limits is true",
        ),
        (
            "joint_limits:\n  a: {has_jerk_limits: true, max_jerk: -1}\n",
            "joint_limits.a.max_jerk: must be a finite number > 0, got -1",
        ),
        (
            "joint_limits:\n  a: {has_jerk_limits: true, max_jerk: .nan}\n",
            "joint_limits.a.max_jerk: must be a finite number",
        ),
        (
            "joint_limits:\n  a: {has_jerk_limits: true, max_jerk: '5'}\n",
            "joint_limits.a.max_jerk: must be a number, got str",
        ),
        ("joint_limits: !!python/object:os.system {}\n", "invalid YAML"),
    ],
)
def test_malformed_yaml(text, message):
    with pytest.raises(InputError, match="^--joint-limits") as info:
        parse_joint_limits(text)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;">]>
<robot name="r">&lol2;</robot>"""

EXTERNAL = """<?xml version="1.0"?>
<!doctype robot SYSTEM "file:///etc/passwd"><robot name="r"/>"""


@pytest.mark.parametrize(
    "text, message",
    [
        (BILLION_LAUGHS, "DOCTYPE and ENTITY declarations are not allowed"),
        (EXTERNAL, "DOCTYPE and ENTITY declarations are not allowed"),
        ("<robot><joint name='a' type='revolute'>", "invalid XML"),
        ("<sdf/>", "root element must be <robot>, got <sdf>"),
        ("<robot><joint type='revolute'/></robot>", "a <joint> has no name"),
        ("<robot><joint name='a' type='hinge'/></robot>", "joint 'a': unknown type 'hinge'"),
        (
            "<robot><joint name='a' type='revolute'><limit velocity='fast'/></joint></robot>",
            "joint 'a': <limit velocity> must be a number, got 'fast'",
        ),
        (
            "<robot><joint name='a' type='revolute'><limit velocity='-2'/></joint></robot>",
            "joint 'a': <limit velocity> must be > 0",
        ),
        ("<robot><joint name='a' type='fixed'/></robot>", "no revolute, prismatic or continuous"),
        (
            "<robot><joint name='a' type='revolute'><limit velocity='1'/></joint>"
            "<joint name='a' type='prismatic'/></robot>",
            "joint 'a' appears twice",
        ),
        (
            "<robot><joint name='a' type='revolute'/></robot>",
            "joint 'a': a revolute joint needs a <limit>",
        ),
        (
            "<robot><joint name='a' type='revolute'><limit lower='1' upper='-1'/></joint></robot>",
            "joint 'a': <limit lower> 1.0 is above upper -1.0",
        ),
        (
            "<robot><joint name='a' type='revolute'><limit upper='x'/></joint></robot>",
            "joint 'a': <limit upper> must be a number, got 'x'",
        ),
    ],
)
def test_malformed_urdf(text, message):
    with pytest.raises(InputError, match="^--urdf") as info:
        parse_urdf_limits(text)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_urdf_skips_mimic_and_fixed_joints():
    lim = parse_urdf_limits(
        '<robot name="r">'
        '<joint name="slide" type="prismatic"><limit velocity="0.5"/></joint>'
        '<joint name="finger" type="prismatic"><mimic joint="slide"/><limit velocity="1"/></joint>'
        '<joint name="wheel" type="continuous"/>'
        '<joint name="flange" type="fixed"/>'
        "</robot>"
    )
    assert lim.joint_names == ("slide", "wheel")
    assert lim.max_velocity == {"slide": 0.5}  # a continuous joint may have no <limit>


def test_oversized_files_are_refused(tmp_path):
    big = tmp_path / "big.urdf"
    big.write_text("<robot>" + " " * MAX_FILE_BYTES + "</robot>")
    with pytest.raises(InputError, match="larger than"):
        load_urdf_limits(big)


@pytest.mark.parametrize(
    "option, name, content, message",
    [
        ("--joint-limits", "l.yaml", "joint_limits: [", "--joint-limits"),
        ("--urdf", "r.urdf", BILLION_LAUGHS, "DOCTYPE"),
        ("--urdf", "missing.urdf", None, "no such file"),
    ],
)
def test_cli_malformed_limit_files_exit_2(tmp_path, capsys, option, name, content, message):
    path = tmp_path / name
    if content is not None:
        path.write_text(content)
    out = tmp_path / "out.csv"
    code = main(["plan", str(START_GOAL), option, str(path), "--samples", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err and name in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


def test_cli_urdf_without_acceleration_exits_2(capsys):
    code = main(["plan", str(START_GOAL), "--urdf", str(URDF)])
    err = capsys.readouterr().err
    assert code == 2 and "max_acceleration: no acceleration limit" in err
    assert err.count("\n") == 1
