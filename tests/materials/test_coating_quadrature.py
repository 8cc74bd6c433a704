"""roughplastic's coating tables (renderer/bsdfs/roughplastic.py): the quadrature's shortcuts
give the numbers of the plain rule. The GGX visible normals of the tabulated views (all in the
xz-plane) are the general sampler's, bit for bit."""

import numpy as np
import pytest

from renderer.bsdfs.microfacet import MicrofacetDistribution, _uniforms
from renderer.bsdfs.roughplastic import (TABLE_SIZE, _ggx_visible_normals_in_xz_plane,
                                          _gauss_legendre_square)
from renderer.sampling import _concentric_polar

pytestmark = pytest.mark.chapter(9)


def ggx_polar_nodes(nodes):
    """The quadrature's GGX nodes as polar parameters (r², φ/2π) (2, nodes²)."""
    u, _ = _gauss_legendre_square(nodes)
    r, phi = (a.astype(np.float64) for a in _concentric_polar(u))
    phi = np.where(r < 0, phi + np.pi, phi)
    return _uniforms(np.stack([r * r, np.mod(phi / (2 * np.pi), 1.0)]))


@pytest.mark.parametrize("alpha", [0.01, 0.15, 0.6])
def test_ggx_in_plane_normals_are_the_general_samplers(alpha):
    d = MicrofacetDistribution("ggx", alpha)
    mu = np.maximum(1e-6, np.linspace(0.0, 1.0, TABLE_SIZE))
    polar = ggx_polar_nodes(16)
    k = polar.shape[1]
    w = np.repeat(np.stack([np.sqrt(1 - mu * mu), np.zeros_like(mu), mu]), k, axis=1)
    general = d._visible_normals(w, np.tile(polar, TABLE_SIZE))
    in_plane = _ggx_visible_normals_in_xz_plane(d, mu, polar).reshape(3, -1)
    assert np.array_equal(in_plane, general)
