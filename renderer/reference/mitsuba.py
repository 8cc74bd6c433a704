"""Mitsuba 3 as the reference renderer: choosing a variant, exporting our scene, chunked renders.

Mitsuba is an optional dependency (`pip install mitsuba`); nothing here imports it at module
load. Its `llvm_ad_rgb` variant JIT-compiles with LLVM and is ~10× faster than `scalar_rgb`, but
needs libLLVM ≥ 16, and loading an unsuitable libLLVM kills the process. So the library is
first tried in a child process (`probe_llvm`), and `choose_variant("auto")` falls back to
`scalar_rgb` when no candidate passes.

The export renders *our* loaded `Scene` — the triangles our loader produced (as PLY files), our
camera, our materials and lights, our integrator settings — so the reference tests our whole
pipeline from the scene file on, not just the integrator.
"""
from __future__ import annotations

import glob
import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..bsdfs.base import BSDFFlags
from ..emitters.base import EmitterFlags

#: the oldest LLVM that Dr.Jit's LLVM backend supports
LLVM_MIN_MAJOR = 16
VARIANTS = ("scalar_rgb", "llvm_ad_rgb")
LIB_DIRS = ("/usr/lib/x86_64-linux-gnu", "/usr/lib/aarch64-linux-gnu", "/usr/lib64", "/usr/lib",
            "/usr/local/lib", "/lib/x86_64-linux-gnu", "/opt/homebrew/opt/llvm/lib",
            "/usr/local/opt/llvm/lib")

# a tiny path-traced render: simple arithmetic kernels can work where a renderer's kernels
# make an unsuitable LLVM abort inside its code generator
_PROBE = """
import numpy as np
import mitsuba as mi
mi.set_variant("llvm_ad_rgb")
d = mi.cornell_box()
d["sensor"]["film"]["width"] = d["sensor"]["film"]["height"] = 8
image = np.array(mi.render(mi.load_dict(d), spp=2))
assert image.shape == (8, 8, 3) and np.isfinite(image).all() and image.mean() > 0, image.mean()
print("ok")
"""


class MitsubaUnavailable(RuntimeError):
    """Mitsuba (or the requested variant) cannot be used here; the message says why."""


def have_mitsuba() -> bool:
    import importlib.util

    return importlib.util.find_spec("mitsuba") is not None


def _llvm_major(path: str) -> int | None:
    name = os.path.basename(path)
    m = re.match(r"libLLVM(?:-(\d+)(?:\.\d+)*\.(?:so|dylib)|\.so\.(\d+)|\.(\d+)(?:\.\d+)*\.dylib)",
                 name)
    if not m:
        return None
    return int(next(g for g in m.groups() if g))


def libllvm_candidates() -> list[str]:
    """libLLVM files worth trying, newest first: $DRJIT_LIBLLVM_PATH alone if it is set."""
    env = os.environ.get("DRJIT_LIBLLVM_PATH")
    if env:
        return [env]
    found = {}
    for d in LIB_DIRS + tuple(sorted(glob.glob("/usr/lib/llvm-*/lib"))):
        for pattern in ("libLLVM.so.*", "libLLVM-*.so*", "libLLVM*.dylib"):
            for path in glob.glob(os.path.join(d, pattern)):
                major = _llvm_major(path)
                if major is not None and major >= LLVM_MIN_MAJOR and os.path.isfile(path):
                    real = os.path.realpath(path)
                    found.setdefault(real, (major, path))
    return [path for major, path in sorted(found.values(), key=lambda mp: -mp[0])]


def probe_llvm(libllvm: str, timeout: float = 180.0) -> tuple[bool, str]:
    """Try `llvm_ad_rgb` with this libLLVM in a child process: (works, reason if not)."""
    env = dict(os.environ, DRJIT_LIBLLVM_PATH=libllvm)
    try:
        out = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                             text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return False, f"{libllvm}: the probe did not finish within {timeout:.0f} s"
    if out.returncode == 0 and "ok" in out.stdout:
        return True, ""
    last = (out.stderr or out.stdout).strip().splitlines()[-1:]
    return False, f"{libllvm}: exit status {out.returncode}" + (f": {last[0]}" if last else "")


_CHOICE: dict = {}


def choose_variant(request: str = "auto") -> tuple[str, str | None, str]:
    """(variant, libLLVM path or None, a note) for `request` auto | scalar_rgb | llvm_ad_rgb.

    "auto" prefers llvm_ad_rgb when a libLLVM ≥ 16 passes the probe. Asking for llvm_ad_rgb
    when none works is an error. The answer is cached for the process, and the chosen library
    is put in DRJIT_LIBLLVM_PATH before Mitsuba is imported.
    """
    if request not in ("auto",) + VARIANTS:
        raise ValueError(f"unknown Mitsuba variant '{request}'; choose auto, {', '.join(VARIANTS)}")
    if not have_mitsuba():
        raise MitsubaUnavailable("Mitsuba 3 is not installed (pip install 'mitsuba>=3.5', or "
                                 "install this package with the [reference] extra)")
    if request == "scalar_rgb":
        return "scalar_rgb", None, "scalar_rgb requested"
    if "llvm" not in _CHOICE:
        reasons = []
        for lib in libllvm_candidates():
            ok, why = probe_llvm(lib)
            if ok:
                _CHOICE["llvm"] = (lib, f"llvm_ad_rgb with {lib}")
                break
            reasons.append(why)
        else:
            _CHOICE["llvm"] = (None, "no working libLLVM >= 16 found" +
                               (f" ({'; '.join(reasons)})" if reasons else
                                " (install libllvm19, or set DRJIT_LIBLLVM_PATH)"))
    lib, note = _CHOICE["llvm"]
    if lib is None:
        if request == "llvm_ad_rgb":
            raise MitsubaUnavailable(f"llvm_ad_rgb is not usable here: {note}")
        return "scalar_rgb", None, f"{note}; using scalar_rgb"
    os.environ["DRJIT_LIBLLVM_PATH"] = lib
    return "llvm_ad_rgb", lib, note


def import_mitsuba(variant: str, threads: int | None = None):
    """Import Mitsuba, select `variant`, and (optionally) set the number of worker threads."""
    if variant == "llvm_ad_rgb" and "DRJIT_LIBLLVM_PATH" not in os.environ:
        choose_variant("llvm_ad_rgb")
    import mitsuba as mi

    mi.set_variant(variant)
    if threads:
        import drjit as dr

        dr.set_thread_count(int(threads))
    mi.set_log_level(mi.LogLevel.Warn)
    return mi


def mitsuba_version() -> str:
    from importlib.metadata import version

    return version("mitsuba")


# ---------------------------------------------------------------------------------------------
# our Scene -> a Mitsuba scene dict
# ---------------------------------------------------------------------------------------------

def _attribute_columns(attributes: dict, prefix: str) -> list[tuple[str, np.ndarray]]:
    """PLY float properties for the mesh attributes named `prefix`NAME that Mitsuba reads back
    under the same name: `color` as r, g, b; `STEM_color` as STEM_r, STEM_g, STEM_b; a
    one-channel NAME as NAME (other attributes are not written)."""
    columns = []
    for key, values in sorted((attributes or {}).items()):
        if not key.startswith(prefix):
            continue
        name, values = key[len(prefix):], np.asarray(values, np.float32).reshape(len(values), -1)
        if values.shape[1] == 3 and name == "color":
            names = ("r", "g", "b")
        elif values.shape[1] == 3 and name.endswith("_color"):
            names = tuple(name[:-len("color")] + c for c in "rgb")
        elif values.shape[1] == 1:
            names = (name,)
        else:
            continue
        columns += [(n, values[:, k]) for k, n in enumerate(names)]
    return columns


def write_ply(path, vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray | None = None,
              uv: np.ndarray | None = None, attributes: dict | None = None):
    """A binary little-endian PLY with float32 positions (and normals, and texture coordinates
    u, v, which Mitsuba reads unflipped, and the mesh attributes `vertex_NAME` / `face_NAME`
    as float properties) and int32 triangles."""
    vertices = np.asarray(vertices, np.float32)
    faces = np.asarray(faces, np.int32)
    props = ["x", "y", "z"] + (["nx", "ny", "nz"] if normals is not None else [])
    props += ["u", "v"] if uv is not None else []
    vertex_columns = _attribute_columns(attributes, "vertex_")
    face_columns = _attribute_columns(attributes, "face_")
    vert = np.empty(len(vertices), [(p, "<f4") for p in props] +
                    [(n, "<f4") for n, _ in vertex_columns])
    for i, p in enumerate("xyz"):
        vert[p] = vertices[:, i]
    if normals is not None:
        for i, p in enumerate(("nx", "ny", "nz")):
            vert[p] = np.asarray(normals, np.float32)[:, i]
    if uv is not None:
        for i, p in enumerate("uv"):
            vert[p] = np.asarray(uv, np.float32)[:, i]
    for n, column in vertex_columns:
        vert[n] = column
    face = np.empty(len(faces), [("n", "u1"), ("idx", "<i4", (3,))] +
                    [(n, "<f4") for n, _ in face_columns])
    face["n"] = 3
    face["idx"] = faces
    for n, column in face_columns:
        face[n] = column
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {len(vertices)}"]
    header += [f"property float {p}" for p in props]
    header += [f"property float {n}" for n, _ in vertex_columns]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices"]
    header += [f"property float {n}" for n, _ in face_columns] + ["end_header"]
    with open(path, "wb") as fh:
        fh.write(("\n".join(header) + "\n").encode("ascii"))
        fh.write(vert.tobytes())
        fh.write(face.tobytes())


def integrator_to_mitsuba(spec, overrides: dict | None = None) -> dict:
    """The scene's <integrator> as a Mitsuba dict: type, max_depth, rr_depth, hide_emitters
    (an integrator we built exports itself, nested ones included)."""
    if hasattr(spec, "to_mitsuba") and not overrides:
        return spec.to_mitsuba()
    params = {k: v for k, v in dict(spec.params).items()
              if k in ("max_depth", "rr_depth", "hide_emitters")}
    params.update({k: v for k, v in (overrides or {}).items() if v is not None})
    out = {"type": spec.type}
    for key, value in params.items():
        out[key] = bool(value) if key == "hide_emitters" else int(value)
    return out


def scene_to_mitsuba(scene, workdir, spp: int = 16, integrator: dict | None = None) -> dict:
    """Our loaded `Scene` as a Mitsuba scene dict; each mesh is written as a PLY into `workdir`.

    Every plugin exports itself (`to_mitsuba()`, see `renderer.registry`): the sensor with its
    film (float32, box filter) and an independent sampler with `spp`; bsdfs, area emitters and
    the other lights. Meshes are our world-space triangles, flat ones with face_normals (Mitsuba
    would otherwise smooth them). integrator: a Mitsuba integrator dict (default: the scene's own).
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    sensor = scene.camera.to_mitsuba()
    sensor["sampler"] = {"type": "independent", "sample_count": int(spp)}
    d = {"type": "scene",
         "integrator": integrator or integrator_to_mitsuba(scene.integrator),
         "sensor": sensor}
    # participating media: defined once at the top level, referred to by the shapes and sensor
    cam = scene.camera
    media = {}
    for medium in [getattr(cam, "medium", None)] + [m for mesh in scene.meshes
                                                    for m in (mesh.interior, mesh.exterior)]:
        if medium is not None and id(medium) not in media:
            media[id(medium)] = f"medium_{len(media):03d}"
            d[media[id(medium)]] = medium.to_mitsuba()
    if getattr(cam, "medium", None) is not None:
        d["sensor"]["medium"] = {"type": "ref", "id": media[id(cam.medium)]}
    for i, mesh in enumerate(scene.meshes):
        path = workdir / f"mesh_{i:03d}.ply"
        # uv for textured bsdfs and for area emitters whose radiance is a texture (Mitsuba
        # looks it up, and draws the emitter's points, through the mesh's uv)
        textured = bool(mesh.bsdf.flags & BSDFFlags.SPATIALLY_VARYING) or bool(
            mesh.emitter is not None and mesh.emitter.flags & EmitterFlags.SPATIALLY_VARYING)
        write_ply(path, mesh.vertices, mesh.faces, mesh.normals,
                  mesh.vertex_uv() if textured else None, getattr(mesh, "attributes", None))
        shape = {"type": "ply", "filename": str(path), "face_normals": mesh.normals is None,
                 "bsdf": mesh.bsdf.to_mitsuba()}
        if mesh.emitter is not None:
            shape["emitter"] = mesh.emitter.to_mitsuba()
        for side in ("interior", "exterior"):
            medium = getattr(mesh, side)
            if medium is not None:
                shape[side] = {"type": "ref", "id": media[id(medium)]}
        d[f"shape_{i:03d}"] = shape
    if scene.environment is not None:
        d["environment"] = scene.environment.to_mitsuba()
    for i, light in enumerate(scene.lights):
        d[f"light_{i:03d}"] = light.to_mitsuba()
    return d


# ---------------------------------------------------------------------------------------------
# rendering in chunks
# ---------------------------------------------------------------------------------------------

@dataclass
class ChunkedRender:
    """K chunks of s spp each, with distinct seeds, in two independent halves.

    mean, variance: (H, W, 3) the mean of all K chunk images and the variance of that mean,
    (sample variance of the chunk means) / K; half_mean[i], half_variance[i] the same for each
    half; seeds: the seed of every chunk; time_s: wall time of the renders. sum_variance: (3,)
    the variance of the image sum of `mean` per channel, from the spread of the chunks' image
    sums: with a filter that splats a sample into several pixels (tent, gaussian) neighbouring
    pixels are correlated and this is not the sum of `variance` over the pixels.
    """

    mean: np.ndarray
    variance: np.ndarray
    half_mean: list
    half_variance: list
    seeds: list
    spp_per_chunk: int
    time_s: float
    variant: str
    sum_variance: np.ndarray | None = None

    @property
    def chunks(self) -> int:
        return len(self.seeds)

    @property
    def spp(self) -> int:
        return self.chunks * self.spp_per_chunk


def _mean_and_variance(stack: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    k = stack.shape[0]
    mean = stack.mean(0)
    var = stack.var(0, ddof=1) / k
    return mean.astype(np.float32), var.astype(np.float32)


def render_chunks(mi, mi_scene, spp: int, chunks: int = 32, seed: int = 0,
                  progress: bool = True, desc: str = "mitsuba", store=None) -> ChunkedRender:
    """Render `spp` samples per pixel as `chunks` renders of spp / chunks, seeds seed, seed+1, ...

    `chunks` must be even and at least 16 (the variance of the mean comes from the spread of
    the chunk means, with chunks − 1 degrees of freedom); spp is rounded up to a multiple.
    store: a `partial.ChunkStore`; chunks it holds are not rendered again, each new one is saved
    to it as soon as it is done (time_s counts only the renders of this call).
    """
    if chunks < 16 or chunks % 2:
        raise ValueError(f"chunks must be an even number ≥ 16, got {chunks}")
    per = max(1, -(-int(spp) // chunks))
    seeds = [int(seed) + k for k in range(chunks)]
    images = []
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=chunks, unit="chunk", desc=desc, leave=False)
    t0 = time.perf_counter()
    for s in seeds:
        img = store.load(s) if store is not None else None
        if img is None:
            img = np.array(mi.render(mi_scene, spp=per, seed=s), dtype=np.float32)[..., :3]
            if store is not None:
                store.save(s, img)
        images.append(img)
        if bar is not None:
            bar.update(1)
    elapsed = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    return assemble_chunks(images, seeds, per, elapsed, mi.variant())


def assemble_chunks(images: list, seeds: list, per: int, elapsed: float,
                    variant: str) -> ChunkedRender:
    """The `ChunkedRender` of the chunk images, given in seed order."""
    chunks = len(seeds)
    stack = np.stack(images).astype(np.float64)
    if not np.isfinite(stack).all():
        raise RuntimeError(f"Mitsuba produced {int((~np.isfinite(stack)).sum())} NaN/Inf values")
    mean, var = _mean_and_variance(stack)
    half = chunks // 2
    halves = [_mean_and_variance(stack[:half]), _mean_and_variance(stack[half:])]
    sum_variance = stack.sum(axis=(1, 2)).var(0, ddof=1) / chunks
    return ChunkedRender(mean, var, [h[0] for h in halves], [h[1] for h in halves], seeds, per,
                         elapsed, variant, sum_variance)
