"""The warps of `renderer.sampling` that are not chapter-5 exercises: sphere, cone, disk,
triangle and rectangle.

Each warp is checked three ways:
- its samples lie in its domain (unit vectors, inside the cap / disk / triangle / rectangle);
- the pdf it returns equals the analytic density, computed here from the geometry;
- χ² goodness of fit of its samples against that density (1e6 samples, cells with expected
  count < 5 pooled), at α = 0.01 Šidák-corrected over the χ² tests of this file.
Points on a surface in 3-D are tested in 2-D coordinates of the surface's plane, obtained
with an orthonormal basis, so areas (and densities per unit area) are unchanged.
"""

import numpy as np
import pytest

from renderer import sampling
from renderer.verify import chi2_planar, chi2_sphere, sidak

CONES = [0.3, -0.5, 0.995]
N_CHI2 = 1 + len(CONES) + 3          # sphere, cones, disk, triangle, rectangle
ALPHA = sidak(0.01, N_CHI2)
N = 1_000_000
PAD = 1e-5        # widening of planar domains against float32 rounding on their edges

TRIANGLE = (np.array([0.2, 0.1, 0.5]), np.array([1.4, 0.3, -0.2]), np.array([0.5, 1.2, 0.3]))
# a 1.5 × 0.7 rectangle, tilted: its edges are orthogonal but not axis-aligned
_A = np.array([2.0, 1.0, -2.0]) / 3.0
_B = np.array([1.0, 2.0, 2.0]) / 3.0
RECTANGLE = (np.array([0.3, -0.2, 1.0]), 1.5 * _A, 0.7 * _B)


def uniform(n, seed):
    return np.random.default_rng(seed).random((2, n))


def plane_basis(origin, a, b):
    """An orthonormal basis (e0, e1) of the plane through `origin` spanned by a and b."""
    e0 = a / np.linalg.norm(a)
    e1 = b - (b @ e0) * e0
    return e0, e1 / np.linalg.norm(e1)


def to_plane(p, origin, e0, e1):
    """3-D points p (3, n) in the plane -> 2-D coordinates (2, n) (an isometry)."""
    d = p.astype(np.float64) - origin[:, None]
    return np.stack([e0 @ d, e1 @ d])


def heron(v0, v1, v2):
    """A triangle's area from its side lengths (independent of the cross product)."""
    a, b, c = np.linalg.norm(v1 - v0), np.linalg.norm(v2 - v1), np.linalg.norm(v0 - v2)
    s = 0.5 * (a + b + c)
    return np.sqrt(s * (s - a) * (s - b) * (s - c))


# --- uniform sphere ---------------------------------------------------------------------------

def test_uniform_sphere_samples_and_pdf():
    w, pdf = sampling.uniform_sphere(uniform(100_000, 1))
    assert w.shape == (3, 100_000) and w.dtype == np.float32
    assert pdf.shape == (100_000,) and pdf.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(w, axis=0), 1, atol=1e-6)
    np.testing.assert_allclose(pdf, 1 / (4 * np.pi), rtol=1e-6)
    np.testing.assert_allclose(sampling.uniform_sphere_pdf(w), 1 / (4 * np.pi), rtol=1e-6)
    # both hemispheres are reached
    assert (w[2] > 0.99).any() and (w[2] < -0.99).any()


def test_uniform_sphere_chi2():
    r = chi2_sphere(sampling.uniform_sphere, sampling.uniform_sphere_pdf, n=N, seed=2, alpha=ALPHA)
    assert r.passed, r.message


# --- uniform cone -----------------------------------------------------------------------------

def cone_pdf(cos_max):
    """The cap's density: one over its solid angle 2π(1 − cos θ_max), 0 outside the cap."""
    def pdf(w):
        return np.where(w[2] >= np.float32(cos_max), 1 / (2 * np.pi * (1 - cos_max)), 0.0)
    return pdf


@pytest.mark.parametrize("cos_max", CONES)
def test_uniform_cone_samples_and_pdf(cos_max):
    w, pdf = sampling.uniform_cone(uniform(100_000, 3), cos_max)
    assert w.shape == (3, 100_000) and w.dtype == np.float32 and pdf.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(w, axis=0), 1, atol=1e-6)
    assert (w[2] >= np.float32(cos_max)).all()
    np.testing.assert_allclose(pdf, 1 / (2 * np.pi * (1 - cos_max)), rtol=1e-5)
    np.testing.assert_array_equal(sampling.uniform_cone_pdf(w, cos_max), pdf)
    # outside the cap the density is 0
    below = np.array([[0.0], [np.sqrt(1 - (cos_max - 0.01) ** 2)], [cos_max - 0.01]], np.float32)
    assert sampling.uniform_cone_pdf(below, cos_max)[0] == 0


@pytest.mark.parametrize("cos_max", CONES)
def test_uniform_cone_chi2(cos_max):
    # (one seed per cone: with a shared seed the three histograms would be the same one,
    # since z = 1 − u₀(1 − cos θ_max) maps u₀ onto the z cells identically for every cone)
    # cells in z over the cap only; a sample outside the cap would land in the empty "rest"
    # cell (the pdf integrates to 1 over the cap) and fail the test
    # (the warp compares with cos θ_max rounded to float32, so the cells start there too)
    rim = float(np.float32(cos_max))
    r = chi2_sphere(lambda u: sampling.uniform_cone(u, cos_max), cone_pdf(cos_max), n=N,
                    res=(24, 48), z_range=(rim, 1.0), seed=[4, CONES.index(cos_max)], alpha=ALPHA)
    assert r.passed, r.message
    assert r.outside == 0


def test_uniform_cone_per_sample_openings_and_bad_input():
    cos_max = np.linspace(-0.9, 0.999, 1000)
    w, pdf = sampling.uniform_cone(uniform(1000, 5), cos_max)
    assert (w[2] >= cos_max.astype(np.float32)).all()
    np.testing.assert_allclose(pdf, 1 / (2 * np.pi * (1 - cos_max)), rtol=1e-4)
    with pytest.raises(ValueError, match="cos_max"):
        sampling.uniform_cone(uniform(10, 5), 1.0)
    with pytest.raises(ValueError, match="cos_max"):
        sampling.uniform_cone(uniform(10, 5), -1.5)


def test_narrow_cone_keeps_its_shape():
    # a cone of a few arc-seconds: sin θ must still spread over the whole cap, not collapse
    cos_max = np.cos(1e-4)
    w, _ = sampling.uniform_cone(uniform(10_000, 6), cos_max)
    sin_theta = np.hypot(w[0], w[1])
    assert sin_theta.max() <= np.sin(1e-4) * (1 + 1e-3)
    # sin²θ is uniform on [0, sin²θ_max] for small caps: its mean is half the maximum
    assert np.mean(sin_theta ** 2) == pytest.approx(0.5 * np.sin(1e-4) ** 2, rel=0.05)


# --- uniform disk -----------------------------------------------------------------------------

def test_uniform_disk_samples_and_pdf():
    p, pdf = sampling.uniform_disk(uniform(100_000, 7))
    assert p.shape == (2, 100_000) and p.dtype == np.float32 and pdf.dtype == np.float32
    assert (np.hypot(p[0], p[1]) <= 1).all()
    np.testing.assert_allclose(pdf, 1 / np.pi, rtol=1e-6)
    np.testing.assert_array_equal(sampling.uniform_disk_pdf(p), pdf)
    assert sampling.uniform_disk_pdf(np.array([[0.8], [0.7]]))[0] == 0
    # the corners of the square map to the rim, the centre to the centre
    corners = np.array([[0.0, 1.0, 0.0, 1.0, 0.5], [0.0, 0.0, 1.0, 1.0, 0.5]])
    q, _ = sampling.uniform_disk(corners)
    np.testing.assert_allclose(np.hypot(q[0], q[1]), [1, 1, 1, 1, 0], atol=1e-6)
    assert (sampling.uniform_disk_pdf(q) > 0).all()


def test_uniform_disk_chi2():
    def pdf(p):
        return np.where(p[0] ** 2 + p[1] ** 2 <= 1, 1 / np.pi, 0.0)
    # the rim crosses cells: 16 pieces per cell and axis integrate it accurately enough
    r = chi2_planar(sampling.uniform_disk, pdf, domain=((-1, 1), (-1, 1)), n=N, res=(32, 32),
                    quad=(16, 2), seed=8, alpha=ALPHA)
    assert r.passed, r.message
    assert r.integral == pytest.approx(1.0, abs=1e-4)


# --- uniform triangle -------------------------------------------------------------------------

def test_uniform_triangle_samples_and_pdf():
    v0, v1, v2 = TRIANGLE
    p, pdf = sampling.uniform_triangle(uniform(100_000, 9), v0, v1, v2)
    assert p.shape == (3, 100_000) and p.dtype == np.float32 and pdf.dtype == np.float32
    np.testing.assert_allclose(pdf, 1 / heron(v0, v1, v2), rtol=1e-5)
    # every point is an affine combination of the vertices with weights in [0, 1]
    e1, e2 = v1 - v0, v2 - v0
    b, *_ = np.linalg.lstsq(np.stack([e1, e2], axis=1), p.astype(np.float64) - v0[:, None], rcond=None)
    residual = np.stack([e1, e2], axis=1) @ b - (p - v0[:, None])
    assert np.abs(residual).max() < 1e-5                      # in the plane
    assert (b >= -1e-5).all() and (b.sum(0) <= 1 + 1e-5).all()   # inside
    bary = sampling.uniform_triangle_barycentric(uniform(1000, 9))
    np.testing.assert_allclose(bary.sum(0), 1, atol=1e-6)
    assert (bary >= 0).all()


def test_uniform_triangle_one_triangle_per_sample():
    # alternate between two triangles of different areas, given as (3, n) vertex arrays
    n = 10_000
    small = [np.array([0.0, 0, 0]), np.array([1.0, 0, 0]), np.array([0.0, 1, 0])]
    large = [np.array([0.0, 0, 5]), np.array([4.0, 0, 5]), np.array([0.0, 3, 5])]
    pick = np.arange(n) % 2 == 0
    verts = [np.where(pick, s[:, None], l[:, None]) for s, l in zip(small, large)]
    p, pdf = sampling.uniform_triangle(uniform(n, 10), *verts)
    np.testing.assert_allclose(pdf[pick], 2.0, rtol=1e-6)
    np.testing.assert_allclose(pdf[~pick], 1 / 6.0, rtol=1e-6)
    assert np.all(p[2, pick] == 0)
    np.testing.assert_allclose(p[2, ~pick], 5, rtol=1e-6)
    with pytest.raises(ValueError):
        sampling.uniform_triangle(uniform(4, 10), np.zeros(2), np.zeros(3), np.zeros(3))


def test_uniform_triangle_chi2():
    v0, v1, v2 = TRIANGLE
    e0, e1 = plane_basis(v0, v1 - v0, v2 - v0)
    corners = to_plane(np.stack([v0, v1, v2], axis=1), v0, e0, e1)
    area = heron(v0, v1, v2)
    # edge functions of the 2-D triangle (positive inside, for counter-clockwise corners)
    d1, d2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    ccw = d1[0] * d2[1] - d1[1] * d2[0] > 0
    order = [0, 1, 2] if ccw else [0, 2, 1]
    c = corners[:, order]

    def pdf(q):
        q = q.astype(np.float64)
        inside = np.ones(q.shape[1], bool)
        for i in range(3):
            a, b = c[:, i], c[:, (i + 1) % 3]
            edge = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
            # a hair of tolerance: points on an edge, rounded to float32, count as inside
            inside &= edge >= -1e-6
        return np.where(inside, 1 / area, 0.0)

    def sample(u):
        p, pdf_area = sampling.uniform_triangle(u, v0, v1, v2)
        return to_plane(p, v0, e0, e1).astype(np.float32), pdf_area

    # the bounding box, widened by a hair so that float32 rounding cannot push a vertex out
    lo, hi = corners.min(axis=1) - PAD, corners.max(axis=1) + PAD
    r = chi2_planar(sample, pdf, domain=((lo[0], hi[0]), (lo[1], hi[1])), n=N, res=(32, 32),
                    quad=(16, 2), seed=11, alpha=ALPHA)
    assert r.passed, r.message
    assert r.integral == pytest.approx(1.0, abs=1e-3)


# --- uniform rectangle ------------------------------------------------------------------------

def test_uniform_rectangle_samples_and_pdf():
    corner, e0, e1 = RECTANGLE
    p, pdf = sampling.uniform_rectangle(uniform(100_000, 12), corner, e0, e1)
    assert p.shape == (3, 100_000) and p.dtype == np.float32 and pdf.dtype == np.float32
    np.testing.assert_allclose(pdf, 1 / (1.5 * 0.7), rtol=1e-5)
    s = (p - corner[:, None]).T @ _A / 1.5
    t = (p - corner[:, None]).T @ _B / 0.7
    assert (s >= -1e-6).all() and (s <= 1 + 1e-6).all() and (t >= -1e-6).all() and (t <= 1 + 1e-6).all()
    normal = np.cross(_A, _B)
    assert np.abs((p - corner[:, None]).T @ normal).max() < 1e-5
    # a parallelogram's area is |e0 × e1|: base times height, not the product of edge lengths
    _, pdf = sampling.uniform_rectangle(uniform(10, 12), [0, 0, 0], [2, 0, 0], [1, 3, 0])
    np.testing.assert_allclose(pdf, 1 / 6, rtol=1e-6)


def test_uniform_rectangle_chi2():
    corner, e0, e1 = RECTANGLE
    b0, b1 = plane_basis(corner, e0, e1)

    def sample(u):
        p, pdf_area = sampling.uniform_rectangle(u, corner, e0, e1)
        return to_plane(p, corner, b0, b1).astype(np.float32), pdf_area

    def pdf(q):
        return np.full(q.shape[1], 1 / (1.5 * 0.7))

    # in plane coordinates the rectangle is the domain [0, 1.5] × [0, 0.7], widened by a hair
    # so that float32 rounding cannot push a sample on an edge out of it (the constant pdf
    # then integrates to 1 + 4e-5, well inside the kit's tolerance)
    r = chi2_planar(sample, pdf, domain=((-PAD, 1.5 + PAD), (-PAD, 0.7 + PAD)), n=N,
                    res=(30, 14), seed=13, alpha=ALPHA)
    assert r.passed, r.message
