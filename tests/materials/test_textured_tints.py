"""specular_reflectance and specular_transmittance as textures, against Mitsuba.

conductor, roughconductor, dielectric and roughdielectric with a bitmap (8-bit PNG, sRGB
decoded) tint: roughconductor's and roughdielectric's eval and pdf at random pairs and uv equal
Mitsuba's to float32 rounding; the smooth ones' sample weight (the tint times Fresnel, or its
refracted share) at each lobe equals Mitsuba's sample weight at the same uv.
"""
import numpy as np
import pytest
from skimage import io

from renderer.bsdfs.base import BSDFFlags, HitAttributes
from renderer.bsdfs.conductor import Conductor
from renderer.bsdfs.dielectric import Dielectric
from renderer.bsdfs.roughconductor import RoughConductor
from renderer.bsdfs.roughdielectric import RoughDielectric
from renderer.textures import Bitmap

from .mitsuba_kit import assert_close, directions, eval_pdf, mitsuba_scalar

pytestmark = [pytest.mark.chapter(9), pytest.mark.mitsuba]


@pytest.fixture(scope="module")
def tints(tmp_path_factory):
    d = tmp_path_factory.mktemp("tints")
    rng = np.random.default_rng(3)
    a = (rng.random((6, 5, 3)) * 255).astype(np.uint8)
    b = (rng.random((4, 7, 3)) * 255).astype(np.uint8)
    io.imsave(d / "a.png", a, check_contrast=False)
    io.imsave(d / "b.png", b, check_contrast=False)
    return str(d / "a.png"), str(d / "b.png")


def bitmaps(tints):
    return [Bitmap(p) for p in tints], [{"type": "bitmap", "filename": p} for p in tints]


@pytest.mark.parametrize("kind", ["roughconductor", "roughdielectric"])
def test_rough_tints_match_mitsuba(kind, tints):
    mi = mitsuba_scalar()
    (ta, tb), (da, db) = bitmaps(tints)
    if kind == "roughconductor":
        ours = RoughConductor("ggx", alpha=0.3, material="Cu", specular_reflectance=ta)
        theirs = {"type": kind, "distribution": "ggx", "alpha": 0.3, "material": "Cu", "specular_reflectance": da}
    else:
        ours = RoughDielectric("ggx", 0.3, specular_reflectance=ta, specular_transmittance=tb)
        theirs = {"type": kind, "distribution": "ggx", "alpha": 0.3, "specular_reflectance": da,
                  "specular_transmittance": db}
    assert ours.flags & BSDFFlags.SPATIALLY_VARYING
    rng = np.random.default_rng(5)
    n = 200
    wo = directions(n, rng)
    wi = directions(n, rng)
    if kind == "roughdielectric":
        wi[2, ::2] *= -1
    uv = rng.uniform(-0.5, 1.5, (2, n)).astype(np.float32)
    hit = HitAttributes(uv)
    f, p = eval_pdf(mi, mi.load_dict(theirs), wo, wi, uv)
    assert np.count_nonzero(f[0] > 0) > 50
    assert_close(ours.eval(wo, wi, hit) * np.abs(wi[2]), f, 1e-4, f"{kind} f·|cos|")
    assert_close(ours.pdf(wo, wi, hit), p, 1e-4, f"{kind} pdf")


@pytest.mark.parametrize("kind", ["conductor", "dielectric"])
def test_smooth_tints_match_mitsuba(kind, tints):
    mi = mitsuba_scalar()
    (ta, tb), (da, db) = bitmaps(tints)
    if kind == "conductor":
        ours = Conductor(material="Au", specular_reflectance=ta)
        theirs = mi.load_dict({"type": kind, "material": "Au", "specular_reflectance": da})
    else:
        ours = Dielectric(specular_reflectance=ta, specular_transmittance=tb)
        theirs = mi.load_dict({"type": kind, "specular_reflectance": da, "specular_transmittance": db})
    rng = np.random.default_rng(6)
    n = 120
    wo = directions(n, rng)
    uv = rng.uniform(-0.5, 1.5, (2, n)).astype(np.float32)
    for lobe in (0.0, 0.999):
        u_lobe = np.full(n, lobe, np.float32)
        s = ours.sample(wo, rng.random((2, n)).astype(np.float32), u_lobe, HitAttributes(uv))
        ctx = mi.BSDFContext()
        for j in range(n):
            si = mi.SurfaceInteraction3f()
            si.sh_frame = mi.Frame3f(mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0), mi.Vector3f(0, 0, 1))
            si.wi = mi.Vector3f(*(float(x) for x in wo[:, j]))
            si.uv = mi.Point2f(float(uv[0, j]), float(uv[1, j]))
            bs, w = theirs.sample(ctx, si, float(lobe), mi.Point2f(0.5, 0.5))
            np.testing.assert_allclose(s.weight[:, j], np.array(w), rtol=1e-5, atol=1e-7,
                                       err_msg=f"{kind}, lobe number {lobe}")
