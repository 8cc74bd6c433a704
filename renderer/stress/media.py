"""The stress suite's `media` family (chapter 8): participating media at the edges of the model.

Every scene is grey and has a closed form for the red channel's pixel average:

- an absorbing slab (thickness 1, albedo 0, null boundary) between a directional light
  (irradiance E, straight down) and a diffuse floor (ρ), the camera between the slab and the
  floor, for σ_t from 10⁻⁶ to 10⁴: the light reaches the floor through the shadow rays'
  closed-form transmittance, L = exp(−σ_t)·ρE/π, with no noise at all (a path bouncing up
  into the slab is absorbed there, weight 0). The thickness the shadow ray measures is 1 only
  to within its offsets at the two faces (float32 error bounds at z ≈ 3, about 10⁻⁶ each), so
  the closed form holds to a relative exp(σ_t·SLAB_LENGTH_ERROR) − 1, the row's model error
  (10⁻⁴ at σ_t = 10). At 10⁴ the exponent is −10⁴ and everything must come out exactly 0,
  never NaN from 0/0 or ∞·0;
- a backlight (L) seen through the same slab, for σ_t = 10⁻⁶, 1 and 10⁴: the camera path's free
  flight passes with probability exp(−σ_t) (weight 1), L·exp(−σ_t). At 10⁻⁶ the render almost
  surely samples no collision at all and reads L with a sample variance of 0; its expectation
  is L·exp(−σ_t), so that row is allowed the difference L·(1 − exp(−σ_t)) (10⁻⁶ L) as a model
  error: it checks that nothing breaks or goes non-finite, not the 10⁻⁶;
- the camera inside a cube of medium (the sensor's medium), looking at the middle of a face
  one unit away through a 0.1° field of view, under a constant sky: with albedo 0 the sky is
  seen through the medium, L_sky·exp(−σ_t) (the cosine of the field's edge changes it by 10⁻⁶);
  with albedo 1 the medium loses nothing and every pixel is L_sky (a volumetric furnace), for
  Henyey–Greenstein g = 0, ±0.999 (a lobe 10⁶ times its mean: sampling, its pdf in MIS and the
  NEE through the phase value all see it). Without NEE and roulette the furnace has no noise at
  all: every sample is exactly L_sky. With them, the roulette's rare kills and survivals
  (β/q) are most of the variance; at 256 spp they are sampled often enough for the film's
  variance to be an honest estimate (at 32 spp it swung by 3× between seeds).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import load_dict
from ..scene import transform as tf
from .scenes import diffuse, rgb, sensor

#: the sky of the camera-in-a-medium cases (the one-bounce cases' sky in cases.py)
SKY = 1.5
#: the floor's albedo and the directional light's irradiance of the slab cases
SLAB_RHO, SLAB_E = 0.6, 2.0
#: how far the slab's thickness as a shadow ray measures it may be from 1 (its offsets)
SLAB_LENGTH_ERROR = 1e-5
#: the backlight's radiance
BACKLIGHT = 2.0
#: the integrators a media case is rendered with
VOLUMETRIC = (("volpath", {}), ("volpathmis", {}))


def medium(sigma_t: float, albedo: float, g: float = 0.0, sample_emitters: bool = True) -> dict:
    phase = {"type": "isotropic"} if g == 0 else {"type": "hg", "g": float(g)}
    return {"type": "homogeneous", "sigma_t": float(sigma_t), "albedo": float(albedo),
            "phase": phase, "sample_emitters": bool(sample_emitters)}


def _slab(sigma_t: float):
    def build(scratch: Path):
        return load_dict({
            "type": "scene",
            "integrator": {"type": "volpath", "max_depth": 3},
            "sensor": sensor([0.0, 0.0, 2.0], [0.0, 0.0, 0.0], [0, 1, 0], 0.1, 4, 16),
            "slab": {"type": "cube", "to_world": tf.translate([0, 0, 3]) @ tf.scale([50.0, 50.0, 0.5]),
                     "bsdf": {"type": "null"}, "interior": medium(sigma_t, 0.0)},
            "floor": {"type": "rectangle", "to_world": tf.scale([50.0, 50.0, 1.0]),
                      "bsdf": diffuse(SLAB_RHO)},
            "sun": {"type": "directional", "direction": [0.0, 0.0, -1.0],
                    "irradiance": rgb(SLAB_E)}}, source=f"<absorbing slab, σ_t = {sigma_t:g}>")
    return build


def slab_radiance(sigma_t: float) -> float:
    """exp(−σ_t d) through the slab (d = 1) on the way down, times the floor's ρE/π."""
    return float(np.exp(-sigma_t) * SLAB_RHO * SLAB_E / np.pi)


def _backlit_slab(sigma_t: float):
    def build(scratch: Path):
        return load_dict({
            "type": "scene",
            "integrator": {"type": "volpath"},
            "sensor": sensor([0.0, 0.0, 4.0], [0.0, 0.0, 0.0], [0, 1, 0], 0.1, 4, 64),
            "slab": {"type": "cube", "to_world": tf.translate([0, 0, 2]) @ tf.scale([50.0, 50.0, 0.5]),
                     "bsdf": {"type": "null"}, "interior": medium(sigma_t, 0.0)},
            "backlight": {"type": "rectangle", "to_world": tf.scale([50.0, 50.0, 1.0]),
                          "bsdf": diffuse(0.0), "emitter": {"type": "area", "radiance": rgb(BACKLIGHT)}}},
            source=f"<backlight through a slab, σ_t = {sigma_t:g}>")
    return build


def _camera_in_medium(sigma_t: float, albedo: float, g: float = 0.0, sample_emitters: bool = True):
    def build(scratch: Path):
        cam = sensor([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0, 1, 0], 0.1, 4, 64)
        cam["medium"] = {"type": "ref", "id": "fog"}
        return load_dict({
            "type": "scene",
            "integrator": {"type": "volpath"} if sample_emitters else
                          {"type": "volpath", "max_depth": 100_000, "rr_depth": 100_000},
            "fog": medium(sigma_t, albedo, g, sample_emitters),
            "sensor": cam,
            "box": {"type": "cube", "bsdf": {"type": "null"}, "interior": {"type": "ref", "id": "fog"}},
            "sky": {"type": "constant", "radiance": rgb(SKY)}},
            source=f"<camera in a medium, σ_t = {sigma_t:g}, albedo {albedo:g}, g = {g:g}>")
    return build


def media_cases() -> list:
    """The family's `Case`s (cases.py appends them to `CASES`; imported here, not at the top,
    because cases.py imports this module)."""
    from .cases import Case

    cases = []
    for sigma in (1e-6, 1e-3, 1.0, 10.0, 1e4):
        cases.append(Case(f"media-slab-sigma-{sigma:g}", "media",
                          f"absorbing slab of σ_t = {sigma:g} above a lit floor: exp(−σ_t)·ρE/π",
                          _slab(sigma), slab_radiance(sigma), integrators=VOLUMETRIC,
                          spp=4, fast=sigma in (1e-6, 10.0, 1e4),
                          model_error=slab_radiance(sigma) * float(np.expm1(sigma * SLAB_LENGTH_ERROR))))
    for sigma in (1e-6, 1.0, 1e4):
        through = float(np.exp(-sigma))
        cases.append(Case(f"media-backlight-sigma-{sigma:g}", "media",
                          f"a backlight through a slab of σ_t = {sigma:g}: L·exp(−σ_t)",
                          _backlit_slab(sigma), BACKLIGHT * through, integrators=VOLUMETRIC,
                          spp=64, fast=sigma == 1.0,
                          model_error=BACKLIGHT * (1 - through) if sigma < 1e-3 else 0.0))
    cases.append(Case("media-albedo-0", "media", "camera in an absorbing medium: L_sky·exp(−σ_t)",
                      _camera_in_medium(2.0, 0.0), SKY * float(np.exp(-2.0)), integrators=VOLUMETRIC))
    for g in (0.0, 0.999, -0.999):
        cases.append(Case(f"media-albedo-1-g-{g:g}", "media",
                          f"camera in a scattering medium (albedo 1, HG g = {g:g}), NEE + MIS + roulette",
                          _camera_in_medium(2.0, 1.0, g), SKY, integrators=VOLUMETRIC,
                          spp=256, fast=g == -0.999))
        cases.append(Case(f"media-albedo-1-g-{g:g}-exact", "media",
                          f"the same without NEE and roulette: every sample is L_sky (g = {g:g})",
                          _camera_in_medium(2.0, 1.0, g, sample_emitters=False), SKY,
                          integrators=(("volpath", {"max_depth": 100_000, "rr_depth": 100_000}),),
                          fast=g == 0.999))
    return cases
