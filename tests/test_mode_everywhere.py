"""``Mode`` is the one description of a mode (issue 12 item 2): one validation, one range.

The optimal planner, the shapers, the flexible base of the simulation and the CLI all
build a :class:`beztraj.Mode`; a bad frequency or damping ratio gets the same one-line
message everywhere (on the CLI naming the option, exit 2).
"""

from __future__ import annotations

import json
import math

import pytest

import beztraj
from beztraj.cli import main
from beztraj.errors import InputError
from beztraj.modes import Mode
from beztraj.option_ranges import DAMPING_RATIO_MAX, NATURAL_FREQUENCY_RANGE
from beztraj.shapers import make_shaper
from beztraj.vibration import TABLE4_BASE, FlexibleBase

BAD = [
    ("natural_frequency", {"natural_frequency": 0.0}),
    ("natural_frequency", {"natural_frequency": -3.0}),
    ("natural_frequency", {"natural_frequency": math.inf}),
    ("natural_frequency", {"natural_frequency": math.nan}),
    ("natural_frequency", {"natural_frequency": 1e-31}),
    ("natural_frequency", {"natural_frequency": 1e31}),
    ("natural_frequency", {"natural_frequency": "10"}),
    ("damping_ratio", {"natural_frequency": 10.0, "damping_ratio": -0.01}),
    ("damping_ratio", {"natural_frequency": 10.0, "damping_ratio": 0.995}),
    ("damping_ratio", {"natural_frequency": 10.0, "damping_ratio": 1.0}),
    ("damping_ratio", {"natural_frequency": 10.0, "damping_ratio": math.nan}),
]


def _message(build) -> str:
    with pytest.raises(InputError) as err:
        build()
    assert isinstance(err.value, ValueError)
    return str(err.value)


@pytest.mark.parametrize(("field", "kw"), BAD)
def test_one_validation_everywhere(field: str, kw: dict[str, object]) -> None:
    w, xi = kw["natural_frequency"], kw.get("damping_ratio", 0.0)
    expected = _message(lambda: Mode(w, xi))  # type: ignore[arg-type]
    assert expected.startswith(f"{field}: ") and "\n" not in expected
    builders = [
        lambda: FlexibleBase(0.1, w, xi),  # type: ignore[arg-type]
        lambda: make_shaper("zv", w, xi),  # type: ignore[arg-type]
        lambda: make_shaper("zvd", w, xi),  # type: ignore[arg-type]
    ]
    if isinstance(w, float):
        builders.append(
            lambda: beztraj.plan(
                [0.0],
                [1.0],
                [1.0],
                [1.0],
                [1.0],
                shaper="zv",
                natural_frequency=w,
                damping_ratio=xi,
            )
        )
    for build in builders:
        assert _message(build) == expected


def test_the_range_is_the_documented_one() -> None:
    low, high = NATURAL_FREQUENCY_RANGE
    assert (low, high, DAMPING_RATIO_MAX) == (1e-30, 1e30, 0.99)
    for w, xi in ((low, 0.0), (high, DAMPING_RATIO_MAX)):
        mode = Mode(w, xi)
        base = FlexibleBase(0.1, w, xi)
        assert base.mode == mode and base.pole == mode.pole
        assert base.damped_period == mode.damped_period and math.isfinite(mode.damped_period)
        shaper = make_shaper("zvd", mode)
        assert min(shaper.amplitudes) > 0.0 and math.isfinite(shaper.delay)


def test_base_and_shaper_hold_a_mode() -> None:
    mode = Mode(150.8, 0.03)
    assert TABLE4_BASE.mode == mode
    assert FlexibleBase.from_mode(mode, 0.1) == TABLE4_BASE
    # A band mode gives its nominal frequency and damping to the base.
    assert FlexibleBase.from_mode(Mode(150.8, 0.03, 0.1)).mode == mode
    for name in ("zv", "zvd"):
        assert make_shaper(name, mode) == make_shaper(name, 150.8, 0.03)
        assert make_shaper(name, mode).mode == mode
    with pytest.raises(InputError, match=r"^mode: "):
        FlexibleBase.from_mode(150.8)  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"^damping_ratio: give the mode once"):
        make_shaper("zv", mode, 0.03)
    with pytest.raises(InputError, match=r"^mode: a ZV/ZVD shaper takes a nominal mode"):
        make_shaper("zv", Mode(150.8, 0.03, 0.1))


def run(capsys, *argv: object) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def problem_file(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text(
        "start = [0.0]\ngoal = [0.8]\nmax_velocity = [1.24]\n"
        "max_acceleration = [6.0]\nmax_jerk = [80.0]\n"
    )
    return path


@pytest.mark.parametrize(
    ("args", "prefix"),
    [
        (["--shaper", "zv", "--natural-frequency", "1e31"], "--natural-frequency: must be in"),
        (["--shaper", "zv", "--natural-frequency", "1e-31"], "--natural-frequency: must be in"),
        (["--shaper", "zv", "--natural-frequency", "-1"], "--natural-frequency: must be in"),
        (
            ["--shaper", "zv", "--natural-frequency", "10", "--damping-ratio", "0.995"],
            "--damping-ratio: must be in [0, 0.99]",
        ),
        (["--shaper", "zv", "--mode", "10:0.995"], "--mode: damping_ratio: must be in [0, 0.99]"),
        (["--shaper", "zv", "--mode", "10:0.03:0.1"], "--mode: a shaper takes one nominal mode"),
        (["--shaper", "zv", "--mode", "10", "--natural-frequency", "10"], "--mode: give the"),
        (["--shaper", "zv"], "--natural-frequency: required with --shaper"),
        (["--profile", "optimal", "--mode", "1e31"], "--mode: natural_frequency: must be in"),
        (["--profile", "optimal", "--mode", "10:1"], "--mode: damping_ratio: must be in"),
    ],
)
def test_cli_plan_mode_errors(capsys, problem_file, args: list[str], prefix: str) -> None:
    code, out, err = run(capsys, "plan", problem_file, *args)
    assert (code, out) == (2, "")
    assert err.count("\n") == 1 and err.startswith("beztraj: error: " + prefix), err


@pytest.mark.parametrize(
    ("args", "prefix"),
    [
        (["--damping", "0.995"], "--damping: must be in [0, 0.99]"),
        (["--natural-frequency", "1e31"], "--natural-frequency: must be in [1e-30, 1e+30]"),
        (["--natural-frequency", "-1"], "--natural-frequency: must be in [1e-30, 1e+30]"),
    ],
)
def test_cli_vibration_mode_errors(capsys, args: list[str], prefix: str) -> None:
    code, out, err = run(capsys, "vibration", *args)
    assert (code, out) == (2, "")
    assert err.count("\n") == 1 and err.startswith("beztraj: error: " + prefix), err


def test_cli_shaper_mode_two_ways(capsys, problem_file) -> None:
    docs = []
    for args in (
        ["--natural-frequency", "150.8", "--damping-ratio", "0.03"],
        ["--mode", "150.8:0.03"],
    ):
        code, out, _ = run(capsys, "plan", problem_file, "--shaper", "zv", "--json", *args)
        assert code == 0
        docs.append(json.loads(out))
    # The problem file's [[modes]] table is the third way.
    with_mode = problem_file.with_name("m.toml")
    with_mode.write_text(
        problem_file.read_text() + "[[modes]]\nnatural_frequency = 150.8\ndamping_ratio = 0.03\n"
    )
    code, out, _ = run(capsys, "plan", with_mode, "--shaper", "zv", "--json")
    assert code == 0
    docs.append(json.loads(out))
    assert docs[0] == docs[1] == docs[2]
    expected = beztraj.plan(
        [0.0], [0.8], [1.24], [6.0], [80.0], shaper="zv", modes=[Mode(150.8, 0.03)]
    )
    assert docs[0]["duration"] == expected.duration


@pytest.mark.parametrize("hz", [0.0, -1.0, math.nan, math.inf, 1e-32, 1e30])
def test_sensitivity_frequencies_in_the_range_of_a_mode(hz: float) -> None:
    from beztraj.baselines import SCurve
    from beztraj.vibration import sensitivity_curve

    move = SCurve([0.0], [0.8], [1.24], [6.0], [80.0])
    message = _message(lambda: sensitivity_curve(move, frequencies_hz=[24.0, hz]))
    assert message.startswith("frequencies_hz: ") and "[1e-30, 1e+30] rad/s" in message
