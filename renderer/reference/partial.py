"""Chunks of a reference build kept on disk, so that an interrupted build resumes where it
stopped: `FOLDER/.partial-NAME/` holds plan.json (what is being built: scene hashes, parameters,
spp per chunk, seeds, Mitsuba variant) and one `seed-S.npy` per finished chunk (H, W, 3 float32),
each written under a temporary name and renamed. A build whose plan differs starts afresh; a
finished build removes the folder.
"""
from __future__ import annotations

import json
import os
import shutil
import uuid
from pathlib import Path

import numpy as np


class ChunkStore:
    """The finished chunk images of one reference build, by seed."""

    def __init__(self, folder: Path, name: str, plan: dict):
        self.path = Path(folder) / f".partial-{name}"
        self.plan = json.loads(json.dumps(plan))  # as it reads back from plan.json
        plan_file = self.path / "plan.json"
        if self.path.exists():
            try:
                same = json.loads(plan_file.read_text()) == self.plan
            except (OSError, ValueError):
                same = False
            if not same:
                shutil.rmtree(self.path)
        if not self.path.exists():
            self.path.mkdir(parents=True)
            self._atomic(plan_file, lambda tmp: tmp.write_text(json.dumps(self.plan, indent=1)))

    def _file(self, seed: int) -> Path:
        return self.path / f"seed-{int(seed)}.npy"

    @staticmethod
    def _atomic(path: Path, write) -> None:
        tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
        try:
            write(tmp)
            os.replace(tmp, path)
        finally:
            if tmp.exists():
                tmp.unlink()

    def done(self) -> list[int]:
        """Seeds whose chunk is stored."""
        return sorted(int(p.stem[len("seed-"):]) for p in self.path.glob("seed-*.npy"))

    def load(self, seed: int) -> np.ndarray | None:
        f = self._file(seed)
        return np.load(f) if f.exists() else None

    def save(self, seed: int, image: np.ndarray) -> None:
        def write(tmp):
            with open(tmp, "wb") as fh:
                np.save(fh, np.asarray(image, np.float32))
        self._atomic(self._file(seed), write)

    def remove(self) -> None:
        shutil.rmtree(self.path, ignore_errors=True)
