"""`renderer stress` prints its table and exits 1 exactly when a judged row fails."""
from __future__ import annotations

import dataclasses

import pytest

from renderer.cli import main
from renderer.stress import cases

pytestmark = pytest.mark.stress


def test_exit_status_follows_the_verdict(monkeypatch, capsys):
    argv = ["stress", "--case", "radiance-1e8", "--no-self-hits"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "radiance-1e8" in out and "0 failed" in out
    wrong = [dataclasses.replace(c, expected=2 * c.expected) if c.name == "radiance-1e8" else c
             for c in cases.CASES]
    monkeypatch.setattr("renderer.stress.run.CASES", wrong)
    assert main(argv) == 1
    captured = capsys.readouterr()
    assert "FAIL" in captured.out and "FAILED radiance-1e8" in captured.err


def test_no_matching_case_is_a_one_line_error(capsys):
    assert main(["stress", "--case", "no-such-case"]) == 2
    assert capsys.readouterr().err.startswith("error: no stress case matches")
