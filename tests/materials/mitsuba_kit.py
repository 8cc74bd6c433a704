"""Calling Mitsuba 3's BSDFs and textures on our directions and UVs, one value at a time.

Mitsuba names the directions the other way round: its `si.wi` is our wo (toward the viewer)
and the `wo` it takes is our wi; its `eval` includes |cos θ_i|, so it is compared with our
f·|cos θ_i|. Everything runs in the scalar_rgb variant with the identity shading frame.
"""
from __future__ import annotations

import numpy as np
import pytest


def mitsuba_scalar():
    """The mitsuba module switched to scalar_rgb (skips the test without Mitsuba)."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    return mi


def _interaction(mi, wo, uv=None):
    si = mi.SurfaceInteraction3f()
    si.sh_frame = mi.Frame3f(mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0), mi.Vector3f(0, 0, 1))
    si.n = mi.Normal3f(0, 0, 1)
    si.wi = mi.Vector3f(*(float(x) for x in wo))
    if uv is not None:
        si.uv = mi.Point2f(float(uv[0]), float(uv[1]))
    return si


def eval_pdf(mi, bsdf, wo, wi, uv=None):
    """Mitsuba's (eval (3, n) = f·|cos θ_i|, pdf (n,)) for our (wo, wi) (3, n), at uv (2, n)."""
    ctx = mi.BSDFContext()
    n = wo.shape[1]
    f, p = np.empty((3, n)), np.empty(n)
    for j in range(n):
        si = _interaction(mi, wo[:, j], None if uv is None else uv[:, j])
        v = mi.Vector3f(*(float(x) for x in wi[:, j]))
        f[:, j] = np.array(bsdf.eval(ctx, si, v))
        p[j] = float(bsdf.pdf(ctx, si, v))
    return f, p


def texture_eval(mi, texture, uv, scalar=False):
    """Mitsuba's texture values at uv (2, n): rgb (3, n), or (n,) with `scalar` (eval_1)."""
    si = mi.SurfaceInteraction3f()
    out = []
    for j in range(uv.shape[1]):
        si.uv = mi.Point2f(float(uv[0, j]), float(uv[1, j]))
        out.append(float(texture.eval_1(si)) if scalar else np.array(texture.eval(si)))
    return np.array(out).T


def directions(n, rng, lower=False, z_min=0.02):
    """n random unit vectors (3, n) float32 with |z| > z_min, in the upper hemisphere (or the
    lower one with `lower`)."""
    w = rng.normal(size=(3, 4 * n))
    w /= np.linalg.norm(w, axis=0)
    w[2] = np.abs(w[2])
    w = w[:, w[2] > z_min][:, :n]
    if lower:
        w[2] = -w[2]
    return w.astype(np.float32)


def assert_close(ours, theirs, rtol, what, floor=1e-6):
    """|ours − theirs| ≤ rtol |theirs| + floor·max|theirs| (float32 noise on values that are 0
    up to rounding)."""
    ours, theirs = np.asarray(ours, np.float64), np.asarray(theirs, np.float64)
    tol = rtol * np.abs(theirs) + floor * np.max(np.abs(theirs))
    bad = np.abs(ours - theirs) > tol
    if bad.any():
        j = np.unravel_index(np.argmax(np.abs(ours - theirs) / np.maximum(tol, 1e-300)), ours.shape)
        pytest.fail(f"{what}: {bad.sum()} of {bad.size} values differ beyond rtol {rtol:g}; "
                    f"worst ours {ours[j]:.7g} vs Mitsuba {theirs[j]:.7g}")
