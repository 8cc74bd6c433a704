"""A batch of roughplastic coatings shaded in one call (`RoughPlastic.gather`, the dispatch's
groups) computes for every ray exactly what that ray's own coating computes: the same floats,
to the bit, for eval, pdf, eval_pdf, sample and the albedo, in float32 (α ≥ 0.05) and float64
(narrower lobes), GGX and Beckmann, with and without visible-normal sampling."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.bsdfs.roughplastic import RoughPlastic
from renderer.integrators.dispatch import make_groups


def _coatings(kind, alphas, **options):
    # each member with its own albedo and specular weight (so w_s differs too)
    colours = ([0.6, 0.35, 0.05], [0.1, 0.2, 0.6], [0.6, 0.55, 0.5], 0.3)
    return [RoughPlastic(kind, a, diffuse_reflectance=colours[j % 4], specular_reflectance=1.0 - 0.1 * j,
                         **options) for j, a in enumerate(alphas)]


def _directions(rng, n):
    """Unit directions (3, n) float32, a tenth of them below the surface."""
    w = rng.standard_normal((3, n))
    w[2] = np.abs(w[2]) * np.where(rng.random(n) < 0.1, -1, 1)
    return (w / np.linalg.norm(w, axis=0)).astype(np.float32)


CASES = {
    "ggx-float32": ("ggx", (0.15, 0.25, 0.1), {}),
    "beckmann-float32": ("beckmann", (0.3, 0.08), {}),
    "ggx-float64": ("ggx", (0.02, 0.03, 0.01), {}),
    "ggx-nonlinear-no-visible": ("ggx", (0.2, 0.4), {"nonlinear": True, "sample_visible": False}),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_gathered_batch_of_coatings_computes_each_rays_own_numbers(case):
    kind, alphas, options = CASES[case]
    coatings = _coatings(kind, alphas, **options)
    (group,) = make_groups(coatings)
    assert group.holds_all
    rng = np.random.default_rng(11)
    n = 3000
    ids = rng.integers(0, len(coatings), n)
    wo, wi = _directions(rng, n), _directions(rng, n)
    u = rng.random((3, n)).astype(np.float32)
    batch = RoughPlastic.gather(coatings, ids)
    f, pdf = batch.eval_pdf(wo, wi)
    f_only, pdf_only = batch.eval(wo, wi), batch.pdf(wo, wi)
    s = batch.sample(wo, u[1:], u[0])
    albedo = np.broadcast_to(batch.albedo(), (3, n))
    for j, coating in enumerate(coatings):
        rays = np.flatnonzero(ids == j)
        own_f, own_pdf = coating.eval_pdf(wo[:, rays], wi[:, rays])
        np.testing.assert_array_equal(f[:, rays], own_f)
        np.testing.assert_array_equal(pdf[rays], own_pdf)
        np.testing.assert_array_equal(f_only[:, rays], coating.eval(wo[:, rays], wi[:, rays]))
        np.testing.assert_array_equal(pdf_only[rays], coating.pdf(wo[:, rays], wi[:, rays]))
        own = coating.sample(wo[:, rays], u[1:, rays], u[0, rays])
        for name in ("wi", "weight", "pdf", "is_delta"):
            np.testing.assert_array_equal(getattr(s, name)[..., rays], getattr(own, name), err_msg=name)
        np.testing.assert_array_equal(albedo[:, rays], np.broadcast_to(coating.albedo(), (3, rays.size)))
    # the batch really mixes its members: the sampled weights differ between them
    assert len({float(np.mean(s.weight[:, ids == j])) for j in range(len(coatings))}) == len(coatings)


def test_coatings_of_different_kinds_or_textures_are_not_gathered():
    from renderer.textures.checkerboard import Checkerboard

    groups = make_groups([RoughPlastic("ggx", 0.2), RoughPlastic("beckmann", 0.2),
                          RoughPlastic("ggx", 0.2, int_ior=1.6), RoughPlastic("ggx", 0.01),
                          RoughPlastic("ggx", 0.2, diffuse_reflectance=Checkerboard())])
    assert len(groups) == 5
