"""`BSDF.eval_pdf` (value and density of one pair of directions in one call, what next-event
estimation asks for) gives exactly what `eval` and `pdf` give apart: the same float32 bits, for
the BSDFs that compute their shared terms once (roughconductor, roughplastic, twosided) and for
the default of the others, from directions above and below the surface; and `eval_bsdfs` of
the shading dispatch, which calls it per group of materials, fills the same values."""

import numpy as np
import pytest

from renderer.bsdfs.blend import BlendBSDF
from renderer.bsdfs.diffuse import Diffuse
from renderer.bsdfs.plastic import Plastic
from renderer.bsdfs.principled import Principled
from renderer.bsdfs.roughconductor import RoughConductor
from renderer.bsdfs.roughdielectric import RoughDielectric
from renderer.bsdfs.roughplastic import RoughPlastic
from renderer.bsdfs.twosided import TwoSided

pytestmark = pytest.mark.chapter(9)

BSDFS = {
    "roughconductor-ggx": lambda: RoughConductor("ggx", alpha=0.15, material="Al"),
    "roughconductor-beckmann-aniso": lambda: RoughConductor("beckmann", alpha_u=0.1, alpha_v=0.4, material="Cu"),
    "roughconductor-dcos": lambda: RoughConductor("ggx", alpha=0.3, sample_visible=False),
    "roughplastic-ggx": lambda: RoughPlastic("ggx", 0.15, diffuse_reflectance=[0.6, 0.35, 0.05]),
    "roughplastic-beckmann-nonlinear": lambda: RoughPlastic("beckmann", 0.3, nonlinear=True),
    "roughplastic-dcos": lambda: RoughPlastic("ggx", 0.25, sample_visible=False),
    "twosided-rough": lambda: TwoSided(RoughConductor("ggx", alpha=0.2), RoughPlastic("ggx", 0.4)),
    "twosided-one": lambda: TwoSided(RoughPlastic("ggx", 0.2)),
    "diffuse": lambda: Diffuse([0.5, 0.3, 0.2]),
    "plastic": lambda: Plastic(diffuse_reflectance=[0.7, 0.5, 0.2]),
    "roughdielectric": lambda: RoughDielectric("ggx", 0.3),
    "blend": lambda: BlendBSDF(0.4, Diffuse([0.8, 0.8, 0.8]), RoughConductor("ggx", alpha=0.3)),
    "principled": lambda: Principled(base_color=[0.8, 0.3, 0.2], roughness=0.4, metallic=0.3),
}


def unit_directions(rng, n):
    """(3, n) float32 unit vectors uniform on the sphere."""
    v = rng.normal(size=(3, n))
    return (v / np.linalg.norm(v, axis=0)).astype(np.float32)


@pytest.mark.parametrize("name", list(BSDFS))
def test_eval_pdf_is_eval_and_pdf_bit_for_bit(name):
    bsdf = BSDFS[name]()
    rng = np.random.default_rng(5)
    wo, wi = unit_directions(rng, 2000), unit_directions(rng, 2000)
    # half the pairs in the upper hemisphere for both, where the lobes are not zero
    wo[2, :1000], wi[2, :1000] = np.abs(wo[2, :1000]), np.abs(wi[2, :1000])
    f, pdf = bsdf.eval_pdf(wo, wi)
    f_alone, pdf_alone = bsdf.eval(wo, wi), bsdf.pdf(wo, wi)
    assert f.dtype == np.float32 and pdf.dtype == np.float32
    assert f.shape == (3, 2000) and pdf.shape == (2000,)
    np.testing.assert_array_equal(f, f_alone)
    np.testing.assert_array_equal(pdf, pdf_alone)
    # the check above compares something: most upper pairs have a value and a density
    assert (pdf[:1000] > 0).mean() > 0.5 and (f[:, :1000].sum(0) > 0).mean() > 0.5


def test_dispatch_eval_bsdfs_serves_each_group_by_eval_pdf():
    """Two material groups in one batch of hits: `eval_bsdfs` scatters each group's value and
    density to its rays, the same as evaluating each BSDF on its own rays."""
    from types import SimpleNamespace

    from renderer.integrators.dispatch import eval_bsdfs, make_groups

    bsdfs = [RoughConductor("ggx", alpha=0.15, material="Al"), RoughPlastic("ggx", 0.25)]
    rng = np.random.default_rng(8)
    n = 500
    material = rng.integers(0, 2, n)
    si = SimpleNamespace(prim=np.zeros(n, np.int64), material=material)
    scene = SimpleNamespace(bsdf_groups=make_groups(bsdfs))
    wo, wi = unit_directions(rng, n), unit_directions(rng, n)
    wo[2], wi[2] = np.abs(wo[2]), np.abs(wi[2])
    f, pdf = eval_bsdfs(scene, si, wo, wi)
    for k, bsdf in enumerate(bsdfs):
        on = material == k
        np.testing.assert_array_equal(f[:, on], bsdf.eval(wo[:, on], wi[:, on]))
        np.testing.assert_array_equal(pdf[on], bsdf.pdf(wo[:, on], wi[:, on]))
