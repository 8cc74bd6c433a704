"""`renderer bench SCENE --plans`: what skipping the absent features saves, scene by scene.

For each integrator that uses a `BouncePlan` (path, path_nee, path_bsdf), the scene is rendered
with the general plan (every step on) and with the scene's own plan, alternating A B A B so that
a drifting machine load hits both alike; the table gives the median wall time of each, their
ratio, Embree's share of the wall time, the steps skipped, and whether the two images are the
same bit for bit (they must be: a skip never changes the numbers drawn).
"""
from __future__ import annotations

import statistics
import time

import numpy as np


def _one(scene, name, plan, spp, seed, threads):
    from . import render
    from .integrators import from_scene

    integrator = from_scene(scene.integrator, name)
    integrator.plan = plan
    start = time.perf_counter()
    result = render(scene, spp=spp, seed=seed, integrator=integrator, threads=threads,
                    sampler="independent")
    wall = time.perf_counter() - start
    # the engine's share: Embree's seconds summed over the workers, over workers x wall time
    return wall, float(result.stats["embree_share"]), np.asarray(result.image)


def plan_table(scene, integrators, spp: int, repeats: int = 3, seed: int = 0, threads: int = 1,
               log=print) -> list[dict]:
    """Rows {integrator, skipped, general_s, plan_s, ratio, embree_general, embree_plan, same}."""
    from .integrators.plan import BouncePlan

    scene.build()
    own = BouncePlan.for_scene(scene)
    rows = []
    for name in integrators:
        times = {"general": [], "plan": []}
        embree = {"general": [], "plan": []}
        images = {}
        for _ in range(repeats):
            for key, plan in (("general", BouncePlan.general()), ("plan", None)):
                wall, share, image = _one(scene, name, plan, spp, seed, threads)
                times[key].append(wall)
                embree[key].append(share)
                images[key] = image
        row = {"integrator": name, "skipped": ", ".join(own.skipped()) or "nothing",
               "general_s": statistics.median(times["general"]),
               "plan_s": statistics.median(times["plan"]),
               "ratio": statistics.median(p / g for p, g in zip(times["plan"], times["general"])),
               "embree_general": statistics.median(embree["general"]),
               "embree_plan": statistics.median(embree["plan"]),
               "same": bool(np.array_equal(images["general"], images["plan"]))}
        rows.append(row)
        if log:
            log(f"  {name:10s} general {row['general_s']:.2f} s, specialised {row['plan_s']:.2f} s "
                f"(ratio {row['ratio']:.2f}, median of {repeats} pairs), Embree "
                f"{row['embree_general']:.0%} -> {row['embree_plan']:.0%}, "
                f"same image: {'yes' if row['same'] else 'NO'}; skipped: {row['skipped']}")
    return rows
