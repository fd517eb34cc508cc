import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import pytest  # noqa: E402


@pytest.fixture
def piece_rows(monkeypatch):
    """Shape rows of every certified piece evaluation of the exact solver, in order.

    A deterministic count of the search's work (not a timing).
    """
    from beztraj.solvers import exact

    rows: list[int] = []
    pieces = exact._pieces

    def counting(x, coeffs):
        rows.append(x.shape[0])
        return pieces(x, coeffs)

    monkeypatch.setattr(exact, "_pieces", counting)
    return rows
