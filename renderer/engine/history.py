"""What a stored image holds, so that a render can stop and later resume.

The history is a JSON object in the EXR header (attribute `renderer.history`): the seed, the
sample ranges [a, b) that are done (sample s is pixel s mod P; chunks are seeded by the seed and
their first sample), the target, and one entry per run (samples, seconds, backend, how it ended).
From the mean, the variance of the mean and the per-pixel counts the film sums are rebuilt, and a
resumed render adds only ranges that were never drawn: fresh random numbers, and a result with
the same distribution as one uninterrupted render.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..film import Film
from .chunks import samples_per_pixel
from .render import Partial

HEADER_KEY = "renderer.history"
#: the EXR layers randomisation0, randomisation1, … hold the pixel means of a sampler's G variance
#: groups (its randomisations, or sobol's blocks of one randomisation)
RANDOMISATION_LAYER = "randomisation"


def header_for(history: dict) -> dict:
    """EXR header attributes recording `history` (and its sample count in plain view)."""
    return {HEADER_KEY: json.dumps(history, separators=(",", ":")),
            "renderer.samples": str(history["samples"]),
            "renderer.spp": f"{history['spp']:.6g}"}


def load_partial(path) -> Partial:
    """The film sums and history of an image we wrote (ImageError if it has no history)."""
    from ..imageio import ImageError, read_exr, read_exr_header

    header = read_exr_header(path)
    if HEADER_KEY not in header:
        raise ImageError(f"{path}: has no render history (only images written by `renderer "
                         "render` can be resumed)")
    try:
        history = json.loads(header[HEADER_KEY])
        w, h = history["resolution"]
        done = history["done"]
        int(history["seed"])
    except (ValueError, KeyError, TypeError) as exc:
        raise ImageError(f"{path}: its render history is unreadable ({exc})") from None
    image, variance, layers = read_exr(path, with_layers=True)
    if variance is None:
        raise ImageError(f"{path}: has no variance layer, so its samples cannot be continued "
                         "(AOV images cannot be resumed)")
    if image.shape[:2] != (h, w):
        raise ImageError(f"{path}: image is {image.shape[1]}x{image.shape[0]} but its history "
                         f"says {w}x{h}")
    splatted = bool(history.get("splatted"))
    # a particle tracer's light paths are samples of every pixel
    count = np.full(w * h, sum(b - a for a, b in done)) if splatted else \
        samples_per_pixel(done, w * h)
    film = Film.from_mean(w, h, image, variance, count)
    # images from before variance groups were recorded: the groups are the randomisations
    K = int(history.get("variance_groups", history.get("randomizations", 1)))
    L = int(history.get("group_block", 1))
    if K > 1:
        names = [f"{RANDOMISATION_LAYER}{r}" for r in range(K)]
        if not all(n in layers for n in names):
            raise ImageError(f"{path}: its history says {K} variance groups but the layers "
                             f"{', '.join(names)} are not all there")
        counts = randomisation_counts(done, w * h, K, L)
        if splatted:
            counts = np.broadcast_to(counts.sum(1, keepdims=True), counts.shape).copy()
        film.restore_randomisations(np.stack([layers[n] for n in names]), counts)
    return Partial(film, history)


def randomisation_counts(done, n_pixels: int, K: int, block: int = 1) -> np.ndarray:
    """(K, P) samples of each variance group per pixel in the sample ranges `done` (sample s is
    sample k = s div P of pixel s mod P, which belongs to group (k div block) mod K)."""
    count = np.zeros(K * n_pixels, np.int64)
    for a, b in done:
        s = np.arange(a, b)
        count += np.bincount(((s // n_pixels // block) % K) * n_pixels + s % n_pixels,
                             minlength=K * n_pixels)
    return count.reshape(K, n_pixels)


def check_resumable(history: dict, scene, integrator, sampler=None) -> None:
    """ValueError naming the difference when `history` is not a render of this scene,
    integrator and sampler at this resolution."""
    cam = scene.camera
    wanted = {"resolution": [cam.width, cam.height], "integrator": repr(integrator),
              "scene": Path(str(scene.source)).name}
    if sampler is not None:
        wanted["sampler"] = sampler.identity()
        # images from before samplers were recorded were rendered with the independent one
        history = {"sampler": "independent(seed=0, randomizations=1)", **history}
    for key, value in wanted.items():
        found = history.get(key)
        if key == "scene" and found is not None:
            found = Path(found).name
        if found != value:
            raise ValueError(f"cannot resume: the image was rendered with {key} "
                             f"{found}, this render has {value}")


def match_variance_groups(film: Film, history: dict, sampler) -> None:
    """Bring a resumed film's variance groups to those of `sampler` (in place).

    sobol's blocks grow with the sample count: resumed to more samples per pixel, each old
    block (k div L0) lies inside one new block (k div L1) when L1 is a multiple of L0, and its
    sums are added there. ValueError when the old groups do not fit inside the new ones."""
    G0 = int(history.get("variance_groups", history.get("randomizations", 1)))
    L0 = int(history.get("group_block", 1))
    G1, L1 = sampler.variance_groups, sampler.group_block
    if (G0, L0) == (G1, L1):
        return
    if G0 < 2 or L1 % L0 or G0 * L0 > G1 * L1:
        raise ValueError(f"cannot resume: the image's variance groups ({G0} of {L0} samples) do "
                         f"not fit inside this render's ({G1} of {L1} samples); resume with the "
                         "sample count it was rendered for")
    target = (np.arange(G0) * L0 // L1) % G1
    n = film.width * film.height
    rep_sum = np.zeros((G1, film.channels, n))
    rep_count = np.zeros((G1, n))
    np.add.at(rep_sum, target, film.rep_sum)
    np.add.at(rep_count, target, film.rep_count)
    film.replicates = G1
    if G1 > 1:
        film.rep_sum, film.rep_count = rep_sum, rep_count
    else:
        del film.rep_sum, film.rep_count
