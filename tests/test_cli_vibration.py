"""``beztraj vibration`` through ``beztraj.cli.main``."""

from __future__ import annotations

import json
import math

import pytest

from beztraj.cli import main

NAMES = [
    "bezier",
    "bezier-zv",
    "bezier-zvd",
    "scurve",
    "sine-jerk",
    "quintic",
    "septic",
    "trapezoid",
    "optimal",
    "optimal-band",
    "optimal-smooth",
    "scurve-zv",
    "scurve-zvd",
]


@pytest.fixture(scope="module")
def json_doc() -> dict[str, list[dict[str, object]]]:
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["vibration", "--json"]) == 0
    doc: dict[str, list[dict[str, object]]] = json.loads(buf.getvalue())
    return doc


def test_json_schema_and_values(json_doc: dict[str, list[dict[str, object]]]) -> None:
    rows = json_doc["profiles"]
    assert [r["name"] for r in rows] == NAMES
    keys = {
        "name",
        "duration",
        "peak_velocity",
        "peak_acceleration",
        "peak_jerk",
        "residual_p2p",
        "residual_p2p_low",
        "residual_p2p_high",
        "residual_p2p_band_max",
    }
    by_name = {r["name"]: r for r in rows}
    for r in rows:
        assert set(r) == keys
        for k in keys - {"name", "peak_jerk"}:
            assert isinstance(r[k], float) and math.isfinite(r[k])  # type: ignore[arg-type]
        assert r["peak_velocity"] <= 1.24 and r["peak_acceleration"] <= 6.0  # type: ignore[operator]
    assert by_name["trapezoid"]["peak_jerk"] is None
    assert all(
        isinstance(r["peak_jerk"], float) and r["peak_jerk"] <= 80.0  # type: ignore[operator]
        for r in rows
        if r["name"] != "trapezoid"
    )
    # SI units: residuals in metres (micrometre scale), durations in seconds.
    assert 1e-7 < by_name["bezier"]["residual_p2p"] < 1e-5  # type: ignore[operator]
    assert by_name["bezier-zv"]["residual_p2p"] < 1e-8  # type: ignore[operator]
    assert 0.9 < by_name["bezier"]["duration"] < 1.0  # type: ignore[operator]
    # Issue 12's targets on this stage (residual peak-to-peak over 1 s, metres).
    opt, band, smooth = by_name["optimal"], by_name["optimal-band"], by_name["optimal-smooth"]
    assert opt["duration"] <= 0.9275 and opt["residual_p2p"] <= 0.003e-6  # type: ignore[operator]
    assert band["duration"] <= 0.940  # type: ignore[operator]
    assert smooth["duration"] <= 0.955  # type: ignore[operator]
    for row in (band, smooth):
        for key in ("residual_p2p", "residual_p2p_low", "residual_p2p_high"):
            assert row[key] <= 0.01e-6  # type: ignore[operator]
        assert row["residual_p2p_band_max"] <= 0.01e-6  # type: ignore[operator]
    for r in rows:  # the band's ends are among its samples
        assert r["residual_p2p_band_max"] >= max(r["residual_p2p_low"], r["residual_p2p_high"])  # type: ignore[operator]
    # The shaped S-curves of the table (0.94766 s there, truncated; 0.947670 s),
    # +2.25 % and +4.50 % over Ruckig's 0.92683 s.
    assert abs(by_name["scurve-zv"]["duration"] - 0.94767) < 1e-5  # type: ignore[operator]
    assert abs(by_name["scurve-zvd"]["duration"] - 0.96851) < 1e-5  # type: ignore[operator]
    assert opt["duration"] < by_name["scurve-zv"]["duration"]  # type: ignore[operator]


def test_text_tables(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["vibration", "--distance", "0.5", "--window", "0.5"]) == 0
    out = capsys.readouterr().out
    assert "Each profile at its own minimal time" in out
    assert "stretched to the paper's 1 s" in out
    assert "2.6" in out and "4.8" in out and "not specified" in out
    for name in NAMES:
        assert out.count(f"\n{name} ") == 2


@pytest.mark.parametrize(
    ("option", "value"),
    [
        ("--natural-frequency", "-3"),
        ("--damping", "1.5"),
        ("--mass-ratio", "nan"),
        ("--distance", "0"),
        ("--max-jerk", "inf"),
        ("--window", "-1"),
        ("--mass-ratio", "inf"),
        # The optimal-band rows' +-10 % band would span 59 oscillations (at most 40).
        ("--natural-frequency", "2000"),
    ],
)
def test_bad_options_exit_2(option: str, value: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["vibration", option, value]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and option in err
    assert "inf]" not in err and "modes[" not in err  # no contradictory range, no hidden field
