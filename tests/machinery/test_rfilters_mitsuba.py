"""Every registered reconstruction filter against Mitsuba 3's own: the same radius and the same
profile f(x) (needs `mitsuba`).

The film's tests draw offsets from our filter's own `eval`, so a wrong profile or radius (a tent
half as wide, a gaussian cut off at 3σ) is consistent with itself and passes them; only the
comparison with Mitsuba's plugin sees it. Mitsuba's `eval` interpolates a table of the profile,
so values agree to about 5·10⁻⁴ (the tolerance here is 2·10⁻³ of the peak); radii agree to
float32.
"""
from __future__ import annotations

import importlib.util

import numpy as np
import pytest

import renderer
from renderer.registry import registered

pytestmark = pytest.mark.mitsuba

#: each registered rfilter with its default and one changed parameter
CASES = {
    "box": [{}],
    "tent": [{}, {"radius": 2.0}],
    "gaussian": [{}, {"stddev": 0.8}],
}


def ours(d):
    scene = renderer.load_dict({"type": "scene", "sensor": {
        "type": "perspective", "film": {"type": "hdrfilm", "width": 4, "height": 4, "rfilter": d}}})
    return scene.camera.film.rfilter


def test_every_registered_rfilter_is_compared():
    assert set(registered("rfilter")) <= set(CASES), (
        f"add the new reconstruction filter to CASES: {sorted(set(registered('rfilter')) - set(CASES))}")


@pytest.mark.skipif(importlib.util.find_spec("mitsuba") is None, reason="needs mitsuba")
@pytest.mark.parametrize("d", [dict(type=name, **p) for name, ps in CASES.items() for p in ps],
                         ids=lambda d: "-".join(f"{v}" for v in d.values()))
def test_rfilter_matches_mitsuba(d):
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    theirs = mi.load_dict(d)
    f = ours(d)
    assert f.radius == pytest.approx(theirs.radius(), rel=1e-6), f"{d}: radius"
    if not hasattr(f, "eval"):
        return      # the box: the camera draws each sample uniformly in its pixel (test_camera.py)
    # inside the radius and a little beyond
    x = np.linspace(-1.1 * f.radius, 1.1 * f.radius, 89)
    want = np.array([theirs.eval(float(abs(v))) for v in x])
    got = np.asarray(f.eval(x), np.float64)
    np.testing.assert_allclose(got, want, atol=2e-3 * want.max(), err_msg=f"{d}: profile")
