"""Chapter 9: every non-delta BSDF's `pdf` is the density its own `sample` draws from.

MIS compares the BSDF's density with the light sampler's for the same direction, and NEE asks
the BSDF for the density of a direction it did not sample: both trust `pdf(wo, wi)` to be the
density with which `sample(wo, u)` would have produced wi. A `pdf` that disagrees with its
sampler leaves BSDF sampling alone unbiased (its weight f·cos/p uses the sampler's own p), so
only a test of the two against each other sees it.

For every BSDF of the catalogue below, built from its Mitsuba dict by the scene loader, and
for several viewing directions wo (including from below the surface, where a one-sided BSDF
rejects and a two-sided one mirrors):
- χ² of the sampled directions on the whole sphere against ∫ pdf over each cell (the mass
  `pdf` leaves out must be the samples the sampler rejects, pdf 0);
- the pdf a sample reports is `pdf(wo, wi)` for the same directions (inside the χ² kit);
- its weight is eval·|cos θ_i|/pdf, to float32 rounding.
BSDFs with a delta lobe beside smooth ones (plastic's coating, a mask's pass-through) leave
that lobe's probability out of `pdf`: its samples are the χ² test's rejected cell. Every
registered BSDF type must be in the catalogue (or be delta-only). Delta BSDFs (conductor,
dielectric) have `pdf` 0 by definition and their lobe choice is tested
in test_bsdf_dielectric.py. Family: α = 0.01, Šidák over all χ² tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.verify import chi2_sphere

from scenes_for_tests import rgb, sensor

pytestmark = [pytest.mark.chapter(9), pytest.mark.item("ch09.bsdf-sampling")]

#: name → the BSDF's Mitsuba dict
CATALOGUE = {
    "diffuse": {"type": "diffuse", "reflectance": rgb([0.8, 0.5, 0.2])},
    "twosided-diffuse": {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": rgb(0.6)}},
    "roughconductor-ggx": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.3,
                           "material": "Au"},
    "roughconductor-beckmann-aniso": {"type": "roughconductor", "distribution": "beckmann",
                                      "alpha_u": 0.15, "alpha_v": 0.45},
    "roughconductor-ggx-all-normals": {"type": "roughconductor", "distribution": "ggx",
                                       "alpha": 0.5, "sample_visible": False},
    "twosided-roughconductor": {"type": "twosided",
                                "bsdf": {"type": "roughconductor", "distribution": "ggx",
                                         "alpha": 0.2}},
    # a diffuse base under a smooth coating: the coating's delta lobe is the mass pdf leaves out
    "plastic": {"type": "plastic", "diffuse_reflectance": rgb([0.5, 0.3, 0.2])},
    "roughplastic": {"type": "roughplastic", "distribution": "ggx", "alpha": 0.2},
    # reflection and transmission: the whole sphere, from outside and from inside
    "roughdielectric": {"type": "roughdielectric", "distribution": "ggx", "alpha": 0.3,
                        "int_ior": 1.5, "ext_ior": 1.0},
    "blendbsdf": {"type": "blendbsdf", "weight": 0.3,
                  "bsdf_0": {"type": "diffuse", "reflectance": rgb(0.7)},
                  "bsdf_1": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.15}},
    # the pass-through part of a mask is a delta lobe straight through the surface
    "mask": {"type": "mask", "opacity": 0.6, "bsdf": {"type": "diffuse", "reflectance": rgb(0.5)}},
    # Disney's lobes: diffuse, sheen, clearcoat and a metallic main lobe (more in tests/materials)
    "principled": {"type": "principled", "base_color": rgb([0.8, 0.3, 0.2]), "metallic": 0.3,
                   "roughness": 0.4, "sheen": 0.5, "clearcoat": 0.5, "clearcoat_gloss": 0.3},
    # a thin sheet: the same from both sides, light through it unbent
    "principledthin": {"type": "principledthin", "base_color": rgb([0.7, 0.4, 0.2]),
                       "roughness": 0.5, "spec_trans": 0.5, "diff_trans": 0.6, "sheen": 0.4},
}
#: viewing directions (θ_o in degrees, φ_o); θ_o > 90° looks at the surface from below
VIEWS = [(0.0, 0.0), (45.0, 0.6), (80.0, 2.0), (130.0, 1.0)]
#: covered by test_bsdf_roughconductor.py in depth already: here only in the slow run
SLOW = {"roughconductor-beckmann-aniso", "roughconductor-ggx-all-normals", "roughplastic", "blendbsdf"}
#: (cells in cos θ × φ, quadrature pieces × points per cell) where the default (16 × 32, 2 × 3)
#: is too coarse: the transmitted lobe of a rough dielectric is squeezed toward the normal
GRID = {"roughdielectric": ((32, 32), (4, 4))}
#: BSDFs that reflect light arriving from below (two-sided, or transmitting)
FROM_BELOW = ("twosided", "roughdielectric", "principledthin")
CASES = [(name, view) for name in CATALOGUE for view in VIEWS]
ALPHA = 0.01
M = len(CASES)
N = 100_000


def bsdf_from_dict(d):
    """The BSDF object the scene loader builds from a Mitsuba BSDF dict."""
    scene = renderer.load_dict({"type": "scene", "sensor": sensor([0, 0, 2], [0, 0, 0], [0, 1, 0], 40, 4),
                                "plane": {"type": "rectangle", "bsdf": d}}, source="<one BSDF>")
    return scene.meshes[0].bsdf


def direction(theta_deg, phi):
    t = np.radians(theta_deg)
    return np.array([[np.sin(t) * np.cos(phi)], [np.sin(t) * np.sin(phi)], [np.cos(t)]], np.float32)


@pytest.mark.parametrize("name, view", [
    pytest.param(n, v, id=f"{n}-t{v[0]:g}", marks=[pytest.mark.slow] if n in SLOW else [])
    for n, v in CASES])
def test_bsdf_pdf_is_the_density_of_its_sampler(name, view):
    bsdf = bsdf_from_dict(CATALOGUE[name])
    wo = direction(*view)
    seed = CASES.index((name, view))

    def sample(u):
        k = u.shape[1]
        # u[:2] places the direction, u[2] chooses the lobe of a BSDF with several
        s = bsdf.sample(np.repeat(wo, k, axis=1), u[:2].astype(np.float32), u[2].astype(np.float32))
        # where the sampler draws, its weight is f·|cos θ_i| / p
        drawn = s.pdf > 0
        wi, weight, p = s.wi[:, drawn], s.weight[:, drawn], s.pdf[drawn]
        f = bsdf.eval(np.repeat(wo, wi.shape[1], axis=1), wi)
        want = f * np.abs(wi[2]) / p
        bad = ~np.isclose(weight, want, rtol=2e-4, atol=1e-6)
        assert not bad.any(), (
            f"{name}: weight ≠ eval·|cos|/pdf for {bad.any(0).sum()} samples, e.g. "
            f"{weight[:, bad.any(0)][:, 0].tolist()} vs {want[:, bad.any(0)][:, 0].tolist()}")
        return s.wi, s.pdf

    def pdf(w):
        return bsdf.pdf(np.repeat(wo, w.shape[1], axis=1), w)

    if wo[2, 0] < 0 and not name.startswith(FROM_BELOW):
        # one-sided, seen from below: nothing is reflected (a mask still lets light through,
        # a delta), every sample is rejected, and the density of every direction is 0
        rng = np.random.default_rng([7, seed])
        s = bsdf.sample(np.repeat(wo, 1000, axis=1), rng.random((2, 1000), dtype=np.float32),
                        rng.random(1000, dtype=np.float32))
        assert np.all(s.pdf == 0) and np.all((s.weight == 0).all(0) | s.is_delta), \
            f"{name} reflects light from below"
        w = rng.normal(size=(3, 1000))
        assert np.all(pdf((w / np.linalg.norm(w, axis=0)).astype(np.float32)) == 0)
        return
    res, quad = GRID.get(name, ((16, 32), (2, 3)))
    r = chi2_sphere(sample, pdf, n=N, res=res, seed=[7, seed], alpha=ALPHA, m=M,
                    u_dim=3, quad=quad, pdf_rtol=1e-3)
    print(f"{name}, θ_o = {view[0]}°: {r.message}")
    assert r.passed, f"{name} seen from θ_o = {view[0]}°: {r.message}"


#: registered BSDF types with only delta lobes: `pdf` is 0 by definition; their lobe choice is
#: tested in test_bsdf_dielectric.py and chapter 4's mirror tests
DELTA_ONLY = {"conductor", "dielectric", "null", "thindielectric"}
#: adapters that need a hit's tangents and uv to sample at all: their χ² against their own pdf
#: runs on random hits in tests/materials/test_perturbed.py
NEED_A_HIT = {"bumpmap", "normalmap"}


def test_every_registered_bsdf_is_in_the_catalogue():
    """A new BSDF plugin must join CATALOGUE above (its Mitsuba dict), so that its pdf is tested
    against its sampler like every other; delta-only ones are listed in DELTA_ONLY."""
    from renderer.registry import registered

    plugins = registered("bsdf")
    covered = {plugins[d["type"]] for d in CATALOGUE.values() if d["type"] in plugins}
    covered |= {plugins[name] for name in DELTA_ONLY | NEED_A_HIT if name in plugins}
    missing = sorted(name for name, cls in plugins.items() if cls not in covered)
    assert not missing, (f"BSDF plugins whose pdf is not tested against their sampler: "
                         f"{', '.join(missing)}; add a Mitsuba dict for each to CATALOGUE in {__file__}")
