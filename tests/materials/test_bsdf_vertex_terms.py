"""The object a microfacet BSDF serves one vertex with (`BSDF.for_vertex`) keeps the terms of
wo alone (roughplastic's t(cos θ_o), lobe probabilities and Smith term, roughconductor's Smith
term) between NEE's `eval_pdf` and `sample` of the same wo array: every result is the same, to
the bit, as the scene's object computes afresh, and another wo array is never served the kept
terms."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.bsdfs.roughconductor import RoughConductor
from renderer.bsdfs.roughplastic import RoughPlastic

BSDFS = {
    "roughplastic-ggx": lambda: RoughPlastic("ggx", 0.15, diffuse_reflectance=[0.6, 0.35, 0.05]),
    "roughplastic-beckmann-float64": lambda: RoughPlastic("beckmann", 0.02),
    "roughconductor-ggx": lambda: RoughConductor("ggx", alpha=0.15, material="Al"),
    "roughconductor-beckmann": lambda: RoughConductor("beckmann", alpha=0.3, material="Au"),
}


def _directions(rng, n):
    w = rng.standard_normal((3, n))
    w[2] = np.abs(w[2]) * np.where(rng.random(n) < 0.1, -1, 1)
    return (w / np.linalg.norm(w, axis=0)).astype(np.float32)


def _same(a, b):
    np.testing.assert_array_equal(a.wi, b.wi)
    np.testing.assert_array_equal(a.weight, b.weight)
    np.testing.assert_array_equal(a.pdf, b.pdf)


@pytest.mark.parametrize("name", sorted(BSDFS))
def test_a_vertex_object_computes_what_the_scene_object_computes(name):
    bsdf = BSDFS[name]()
    rng = np.random.default_rng(5)
    n = 2000
    wo, wo_other, wi = _directions(rng, n), _directions(rng, n), _directions(rng, n)
    u = rng.random((3, n)).astype(np.float32)
    vertex = bsdf.for_vertex()
    assert vertex is not bsdf
    # NEE's evaluation, then the sample of the same wo: the kept terms serve the sample
    f, pdf = vertex.eval_pdf(wo, wi)
    s = vertex.sample(wo, u[1:], u[0])
    f0, pdf0 = bsdf.eval_pdf(wo, wi)
    np.testing.assert_array_equal(f, f0)
    np.testing.assert_array_equal(pdf, pdf0)
    _same(s, bsdf.sample(wo, u[1:], u[0]))
    # another wo array (even with the same shape) is computed afresh
    _same(vertex.sample(wo_other, u[1:], u[0]), bsdf.sample(wo_other, u[1:], u[0]))
    np.testing.assert_array_equal(vertex.pdf(wo, wi), bsdf.pdf(wo, wi))
    np.testing.assert_array_equal(vertex.eval(wo_other, wi), bsdf.eval(wo_other, wi))
    # the scene's object, shared by every thread, keeps nothing
    assert bsdf._wo_kept is None


def test_bsdfs_without_shared_terms_serve_a_vertex_themselves():
    from renderer.bsdfs.diffuse import Diffuse

    diffuse = Diffuse(0.5)
    assert diffuse.for_vertex() is diffuse
