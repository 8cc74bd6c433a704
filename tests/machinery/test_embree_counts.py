"""A chunk's rays and seconds inside Embree count every BVH its thread traces: the scene's and
the sphere emitters' own, against which a sphere light's cone directions are cast (so the
bench's embree_share includes them)."""
from __future__ import annotations

from pathlib import Path

import pytest

import renderer
from renderer.engine.chunks import RenderJob, render_chunk
from renderer.integrators import from_scene, with_film_channels

#: four sphere lights of different sizes over glossy plates
VEACH_MIS = Path(__file__).resolve().parents[2] / "reference" / "scenes" / "veach-mis.xml"


def test_a_chunk_counts_the_rays_cast_against_the_sphere_emitters():
    scene = renderer.load_file(str(VEACH_MIS), resx=8, resy=8).build()
    spheres = scene.emitter_triangles.shapes.spheres.accel
    tracer = with_film_channels(scene, from_scene(scene.integrator, "path"))
    before = (scene.accel.rays_traced, scene.accel.seconds, spheres.rays_traced, spheres.seconds)
    sums = render_chunk(RenderJob(scene, tracer, 4, None), 0, 256)
    scene_rays = scene.accel.rays_traced - before[0]
    sphere_rays = spheres.rays_traced - before[2]
    assert sphere_rays > 0 and scene_rays > 0
    assert sums.rays == scene_rays + sphere_rays
    seconds = (scene.accel.seconds - before[1]) + (spheres.seconds - before[3])
    assert sums.embree_s == pytest.approx(seconds, rel=1e-9, abs=1e-12)
