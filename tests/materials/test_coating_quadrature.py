"""roughplastic's coating tables (renderer/bsdfs/roughplastic.py): the quadrature's shortcuts
give the numbers of the plain rule. The GGX visible normals of the tabulated views (all in the
xz-plane) are the general sampler's, bit for bit; half the tensor rule with doubled weights
sums what the whole rule sums."""

import numpy as np
import pytest

from renderer.bsdfs.fresnel import fresnel_dielectric
from renderer.bsdfs.microfacet import MicrofacetDistribution, _normalize, _uniforms
from renderer.bsdfs.roughplastic import (TABLE_SIZE, _ggx_visible_normals_in_xz_plane,
                                          _gauss_legendre_square, rough_reflectance,
                                          lookup_table, rough_transmittance)
from renderer.sampling import _concentric_polar

pytestmark = pytest.mark.chapter(9)

EPS32 = float(np.finfo(np.float32).eps) / 2  # the unit roundoff 2⁻²⁴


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


def full_rule(kind, alpha, eta, reflected):
    """The table by the whole tensor rule over the general visible-normal sampler: t(μ) (or r(μ)
    when reflected) (TABLE_SIZE,), the integrand of `rough_transmittance` (`rough_reflectance`)."""
    d = MicrofacetDistribution(kind, alpha)
    mu = np.maximum(1e-6, np.linspace(0.0, 1.0, TABLE_SIZE))
    nodes = 32 if eta > 1 else 128
    u, weights = _gauss_legendre_square(nodes)
    polar = ggx_polar_nodes(nodes) if kind == "ggx" else _uniforms(u)
    k = u.shape[1]
    w = np.repeat(np.stack([np.sqrt(1 - mu * mu), np.zeros_like(mu), mu]), k, axis=1)
    m = d._visible_normals(w, np.tile(polar, TABLE_SIZE))
    cos_wm = (w * m).sum(0)
    F, cos_t, eta_it = (a.astype(np.float64) for a in fresnel_dielectric(cos_wm, eta))
    if reflected:
        value = F * d._G1(2.0 * cos_wm * m - w, m)
    else:
        wt = _normalize(m * (cos_wm / eta_it + cos_t) - w / eta_it)
        value = (1.0 - F) * d._G1(wt, m)
    return value.reshape(TABLE_SIZE, k) @ weights


@pytest.mark.parametrize("kind, alpha, eta, reflected", [
    ("ggx", 0.15, 1.5, False), ("ggx", 0.15, 1 / 1.5, True), ("ggx", 0.6, 1.5, True),
    ("beckmann", 0.1, 1.5, False), ("beckmann", 0.3, 1.5, True)])
def test_half_rule_sums_the_whole_rule(kind, alpha, eta, reflected):
    # The tables sum half the nodes, doubled, by the integrands' symmetry in m_y. Mirrored
    # nodes agree up to the rounding of their values, which are float32 quantities (F, and
    # GGX's disk angle): a few units of 2⁻²⁴ each, so the weighted sums too (weights sum to 1).
    table = (rough_reflectance if reflected else rough_transmittance).__wrapped__(kind, alpha, eta)
    assert np.abs(table - full_rule(kind, alpha, eta, reflected)).max() < 8 * EPS32


def test_table_lookup_stays_in_float32():
    # the renderer's batches are float32: the lookup must not promote them to float64, and it
    # interpolates what the float64 lookup does to float32 rounding (a product and a sum of
    # numbers ≤ 1: a few units of 2⁻²⁴)
    table = rough_transmittance("ggx", 0.15, 1.5)
    rng = np.random.default_rng(12)
    nodes = np.linspace(0.0, 1.0, TABLE_SIZE)
    cos32 = np.concatenate([rng.random(20000), nodes, [-0.5, 1.5]]).astype(np.float32)
    t32 = lookup_table(table.astype(np.float32), cos32)
    t64 = lookup_table(table, cos32.astype(np.float64))
    assert t32.dtype == np.float32 and t64.dtype == np.float64
    assert np.abs(t32 - t64).max() <= 4 * EPS32
    # at the nodes (and beyond the ends, clamped) the table's own values
    at_nodes = lookup_table(table, nodes)
    assert np.abs(at_nodes - table).max() <= 1e-15
    assert lookup_table(table, np.array([-0.5, 1.5])).tolist() == [table[0], table[-1]]
