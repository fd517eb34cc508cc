"""``beztraj paper --out``: every figure is a valid PNG, the report embeds them all."""

import base64
import json
import re

import numpy as np
import pytest

import beztraj
from beztraj import paper

pytest.importorskip("matplotlib")

from beztraj.paper.comparison import BAND_SAMPLES, PROFILE_NAMES, pareto_front  # noqa: E402
from beztraj.paper.report import ERRATA, FIGURES, PARETO_DATA, write_paper_outputs  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """One run of ``beztraj paper --out DIR``, shared by the tests of this module."""
    from beztraj.cli import main

    out = tmp_path_factory.mktemp("paper") / "out"
    assert main(["paper", "--out", str(out)]) == 0
    names = [name for name, _ in FIGURES] + [PARETO_DATA, "report.html"]
    return out, [out / name for name in names]


def test_at_least_eight_pngs_and_a_report(outputs):
    out, written = outputs
    pngs = [p for p in written if p.suffix == ".png"]
    assert len(pngs) >= 9 and "pareto_duration_residual.png" in [p.name for p in pngs]
    assert [p.name for p in pngs] == [name for name, _ in FIGURES]
    assert written[-1] == out / "report.html"
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in written)


def test_each_figure_is_a_valid_png(outputs):
    for path in outputs[1][:-2]:
        data = path.read_bytes()
        assert data[:8] == PNG_MAGIC, path
        assert data[12:16] == b"IHDR" and data[-8:-4] == b"IEND", path
        width = int.from_bytes(data[16:20], "big")
        assert width >= 700, path  # legible at 100 %: no thumbnails


def test_report_embeds_every_figure(outputs):
    out, written = outputs
    text = (out / "report.html").read_text(encoding="utf-8")
    embedded = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', text)
    assert len(embedded) == len(FIGURES)
    files = {p.read_bytes() for p in written[:-2]}
    assert {base64.b64decode(e) for e in embedded} == files
    # self-contained: no external resources
    assert not re.search(r'(src|href)="(https?:)?//', text)
    assert "<link" not in text and "<script" not in text


def test_report_shows_duration_tables_and_errata(outputs):
    text = (outputs[0] / "report.html").read_text(encoding="utf-8")
    traj = beztraj.plan_problem(paper.table1_problem())
    assert f"{traj.duration:.5f}" in text
    assert str(paper.TABLE3_PRESENT["execution_time"]) in text
    for heading in ("Table 1", "Table 2", "Table 3", "Table 4", "Errata"):
        assert heading in text
    # the paper's printed Table 2 values stand beside ours
    assert "29.99" in text and "7.52" in text
    assert "2.6" in text and "4.8" in text
    import html

    for erratum in ERRATA:
        assert html.escape(erratum, quote=True) in text


def test_out_must_be_a_folder(tmp_path):
    from beztraj.errors import InputError

    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(InputError, match="not a folder"):
        write_paper_outputs(blocker)
    with pytest.raises(InputError, match="parent folder does not exist"):
        write_paper_outputs(tmp_path / "a" / "b")


def test_pareto_data_matches_beztraj_vibration_json(outputs, capsys):
    """The figure's numbers are ``beztraj vibration --json``'s, and its front is the front."""
    from beztraj.cli import main

    doc = json.loads((outputs[0] / PARETO_DATA).read_text(encoding="utf-8"))
    assert doc["band"] == [0.9, 1.1] and doc["band_samples"] == BAND_SAMPLES
    capsys.readouterr()
    assert main(["vibration", "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)["profiles"]
    rows = doc["profiles"]
    assert [r["name"] for r in rows] == [r["name"] for r in cli] == list(PROFILE_NAMES)
    fronts = []
    for ours, theirs in zip(rows, cli, strict=True):
        fronts.append(ours.pop("pareto_front"))
        assert isinstance(fronts[-1], bool)
        # The same computation on the same inputs: equal to rounding (the optimal rows'
        # LP solves are deterministic; 1e-12 leaves room for a BLAS summation order).
        assert ours.keys() == theirs.keys()
        for key, value in ours.items():
            if isinstance(value, float):
                assert value == pytest.approx(theirs[key], rel=1e-12, abs=1e-21), key
            else:
                assert value == theirs[key], key
    durations = [r["duration"] for r in rows]
    worst = [r["residual_p2p_band_max"] for r in rows]
    # An independent oracle for the front: a point is on it iff no other point is at
    # least as good in both and better in one.
    naive = [
        not any(
            dj <= di and rj <= ri and (dj < di or rj < ri)
            for j, (dj, rj) in enumerate(zip(durations, worst, strict=True))
            if j != i
        )
        for i, (di, ri) in enumerate(zip(durations, worst, strict=True))
    ]
    assert fronts == naive == pareto_front(durations, worst).tolist()
    # The band's worst residual bounds its ends, and the time-optimal 7-segment and the
    # band-limited optimal profile are on the front on this stage.
    assert all(r["residual_p2p_band_max"] >= r["residual_p2p_high"] for r in rows)
    on = {r["name"] for r, f in zip(rows, naive, strict=True) if f}
    assert {"scurve", "optimal-band"} <= on


def test_pareto_front_oracle():
    rng = np.random.default_rng(7)
    for _ in range(200):
        n = int(rng.integers(1, 12))
        d = rng.integers(0, 5, n).astype(float)  # ties on purpose
        r = rng.integers(0, 5, n).astype(float)
        naive = [
            not any(
                d[j] <= d[i] and r[j] <= r[i] and (d[j] < d[i] or r[j] < r[i]) for j in range(n)
            )
            for i in range(n)
        ]
        assert pareto_front(d, r).tolist() == naive
