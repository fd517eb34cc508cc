"""The random harness in CI: about 20,000 seeded problems over every family, solver,
sync mode and shaper, all checks at 0 failures (see ``tests/harness.py``)."""

from __future__ import annotations

import pytest
from harness import CI_CASES, Case, run_case


@pytest.mark.parametrize("case", CI_CASES, ids=lambda c: c.name)
def test_random_harness(case: Case) -> None:
    report = run_case(case, seed=2026)
    assert report.counts["problems"] == case.count
    assert report.bad == 0, (report.counts, report.examples[:3])
    assert report.worst_ratio <= 1.0 + 1e-12
