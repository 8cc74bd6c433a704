"""A chapter's render, made with the code being graded, beside its Mitsuba reference.

Used by the HTML report (a chapter's `render = {...}` in its checklist: the student sees what
their code made even when every test passes) and by the autograder's leaderboard (the
estimator's efficiency 1/(MSE·time)).

    render_reference("cornell-box", integrator="path_recursive", spp=16, out_dir=folder)
    -> {"ours": png, "reference": png, "diff": png, "mse": ..., "seconds": ..., "spp": 16}
"""
from __future__ import annotations

import os
import time
from pathlib import Path

__all__ = ["render_reference"]


def render_reference(reference: str, integrator: str | None = None, spp: int = 16,
                     out_dir: str | os.PathLike | None = None, seed: int = 1) -> dict:
    """Render the committed reference `reference`'s scene with the imported `renderer` (the
    graded code) and measure it against the reference: MSE over all pixels and channels, wall
    seconds of the render. With `out_dir`, also writes REFERENCE-{ours,reference,diff}.png.
    Raises what the render raises (a stub's ExerciseNotImplemented, for one)."""
    import numpy as np

    import renderer
    from renderer.reference import load_reference

    ref = load_reference(reference)
    scene = ref.scene()
    start = time.perf_counter()
    result = renderer.render(scene, spp=spp, seed=seed, integrator=integrator)
    seconds = time.perf_counter() - start
    image = np.asarray(result.image, np.float64)[..., :3]
    mse = float(np.mean((image - ref.image) ** 2))
    figures = {"mse": mse, "seconds": seconds, "spp": spp,
               "integrator": integrator or scene.integrator.type}
    if out_dir is not None:
        from renderer.compare import write_comparison_images

        paths = write_comparison_images(image.astype(np.float32), ref.image, out_dir, reference,
                                        ours_and_reference=True)
        figures.update({k: str(paths[k]) for k in ("ours", "reference", "diff")})
    return figures
