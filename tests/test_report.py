"""``beztraj paper --out``: every figure is a valid PNG, the report embeds them all."""

import base64
import re

import pytest

import beztraj
from beztraj import paper

pytest.importorskip("matplotlib")

from beztraj.paper.report import ERRATA, FIGURES, write_paper_outputs  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """One run of ``beztraj paper --out DIR``, shared by the tests of this module."""
    from beztraj.cli import main

    out = tmp_path_factory.mktemp("paper") / "out"
    assert main(["paper", "--out", str(out)]) == 0
    names = [name for name, _ in FIGURES] + ["report.html"]
    return out, [out / name for name in names]


def test_at_least_eight_pngs_and_a_report(outputs):
    out, written = outputs
    pngs = [p for p in written if p.suffix == ".png"]
    assert len(pngs) >= 8
    assert [p.name for p in pngs] == [name for name, _ in FIGURES]
    assert written[-1] == out / "report.html"
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in written)


def test_each_figure_is_a_valid_png(outputs):
    for path in outputs[1][:-1]:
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
    files = {p.read_bytes() for p in written[:-1]}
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
