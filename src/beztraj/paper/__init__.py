"""The reproduction of the paper (Han, Song & Pak 2026): cases, tables, figures, report.

* :mod:`beztraj.paper.cases` -- the inputs (Tables 1 and 4), the printed results
  and the errata, each stored once (re-exported here);
* :mod:`beztraj.paper.tables` -- Tables 2 and 3 and the solver comparison as text;
* :mod:`beztraj.paper.comparison` -- §4.2: every profile on the Table 4 stage and
  the residual vibration of its base;
* :mod:`beztraj.paper.report` -- the figures and the self-contained HTML report.

The planner never reads anything here; ``beztraj paper`` and ``beztraj vibration``
only parse their arguments and print what these modules compute.
"""

from __future__ import annotations

from beztraj.paper.cases import (
    CITATION,
    ERRATA,
    TABLE2_PRINTED,
    TABLE3_PRESENT,
    TABLE4,
    TABLE4_BASE,
    VIBRATION_PRINTED_UM,
    table1_problem,
    table4_move,
)

__all__ = [
    "CITATION",
    "ERRATA",
    "TABLE2_PRINTED",
    "TABLE3_PRESENT",
    "TABLE4",
    "TABLE4_BASE",
    "VIBRATION_PRINTED_UM",
    "table1_problem",
    "table4_move",
]
