"""`renderer reference build` resumes at chunk granularity: an interrupted build keeps every
chunk it finished, and the next build renders only the missing ones — its reference is the one
an uninterrupted build writes, bit for bit."""
from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import numpy as np
import pytest

from renderer.cli import main
from renderer.imageio import read_exr
from renderer.reference.partial import ChunkStore

FOLDER = Path(__file__).resolve().parents[2] / "reference"

pytestmark = [pytest.mark.mitsuba,
              pytest.mark.skipif(importlib.util.find_spec("mitsuba") is None,
                                 reason="Mitsuba 3 is not installed (the `reference` extra)")]


def _folder(path: Path) -> Path:
    (path / "scenes").mkdir(parents=True)
    shutil.copy(FOLDER / "scenes" / "furnace-box.xml", path / "scenes" / "furnace-box.xml")
    (path / "references.toml").write_text(
        '[mini-furnace]\nscene = "scenes/furnace-box.xml"\nparams = { res = 8 }\nspp = 32\n')
    return path


BUILD = ["reference", "build", "--quiet", "--chunks", "16", "--variant", "scalar_rgb"]


def test_an_interrupted_build_resumes_from_its_chunks(tmp_path, monkeypatch, capsys):
    import mitsuba

    whole, broken = _folder(tmp_path / "whole"), _folder(tmp_path / "broken")
    assert main(BUILD + ["--dir", str(whole)]) == 0

    real_save = ChunkStore.save

    def save_then_ctrl_c(self, seed, image):
        real_save(self, seed, image)
        if len(self.done()) == 5:
            raise KeyboardInterrupt

    monkeypatch.setattr(ChunkStore, "save", save_then_ctrl_c)
    assert main(BUILD + ["--dir", str(broken)]) == 130
    assert "chunks finished so far are kept" in capsys.readouterr().err
    partial = broken / ".partial-mini-furnace"
    assert len(list(partial.glob("seed-*.npy"))) == 5 and not (broken / "mini-furnace.exr").exists()
    monkeypatch.undo()

    calls = []
    real_render = mitsuba.render

    def counting(*args, **kwargs):
        calls.append(kwargs.get("seed"))
        return real_render(*args, **kwargs)

    monkeypatch.setattr(mitsuba, "render", counting)
    assert main(BUILD + ["--dir", str(broken)]) == 0
    assert len(calls) == 11 and "resuming, 5 of 16 chunks" in capsys.readouterr().out
    assert not partial.exists()
    a, va = read_exr(whole / "mini-furnace.exr")
    b, vb = read_exr(broken / "mini-furnace.exr")
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(va, vb)


def test_a_changed_plan_starts_afresh(tmp_path):
    store = ChunkStore(tmp_path, "x", {"spp_per_chunk": 2})
    store.save(7, np.zeros((2, 2, 3)))
    assert ChunkStore(tmp_path, "x", {"spp_per_chunk": 2}).done() == [7]
    assert ChunkStore(tmp_path, "x", {"spp_per_chunk": 4}).done() == []
