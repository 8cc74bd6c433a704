"""Every stress case against its closed form: no NaN/Inf sample, and agreement (z-test, α = 0.01
Šidák-corrected over every judged row of the table, or float32 resolution without noise).

The fast cases run by default; the rest with `-m slow` (all of them: `renderer stress`).
"""
from __future__ import annotations

import pytest

from renderer.stress.cases import CASES
from renderer.stress.run import judged_rows, run_case

pytestmark = pytest.mark.stress

#: one family: every judged row of the whole table
M = judged_rows(CASES)


@pytest.mark.parametrize("case", [pytest.param(c, id=c.name, marks=() if c.fast else pytest.mark.slow)
                                  for c in CASES])
def test_case_agrees_with_its_closed_form(case, tmp_path):
    rows = run_case(case, tmp_path, alpha=0.01, m=M)
    assert all(r.non_finite == 0 for r in rows), [r.line() for r in rows]
    bad = [r.line() for r in rows if r.judged and not r.passed]
    assert not bad, "\n".join(bad)
