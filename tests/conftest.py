import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import pytest  # noqa: E402


@pytest.fixture
def piece_rows(monkeypatch):
    """Shape rows of every certified piece evaluation of the exact solver, in order.

    A deterministic count of the search's work (not a timing).
    """
    from beztraj.solvers.exact import search

    rows: list[int] = []
    pieces = search.evaluate_pieces

    def counting(x, coeffs):
        rows.append(x.shape[0])
        return pieces(x, coeffs)

    monkeypatch.setattr(search, "evaluate_pieces", counting)
    return rows
