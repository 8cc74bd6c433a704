"""Scaling curves: `renderer bench --scaling pixels|triangles|lights`.

How the cost grows with the work asked for, one table per curve:

- pixels × spp: the Cornell box at several film sizes and sample counts; time and samples/s;
- triangles: a displaced grid of 10² … 10⁶ triangles in a binary PLY under one light; the time
  to read the file, to build the BVH, to render a small image, and the process's peak memory;
- lights: a floor under 1 … 1000 small square area lights (each its own emitter); time and
  samples/s of a small render.

Each point runs in a fresh Python process (`python -m renderer.bench_scaling POINT`), so its
load time includes no cache of an earlier point and its peak resident memory is its own. The
scenes are written to a temporary folder.
"""
from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

CURVES = ("pixels", "triangles", "lights")
DEFAULT_TRIANGLES = (100, 1_000, 10_000, 100_000, 1_000_000)
DEFAULT_LIGHTS = (1, 10, 100, 1000)
DEFAULT_PIXELS = ((64, 1), (64, 16), (128, 4), (128, 16), (256, 4), (256, 16))


def write_grid_ply(path, triangles: int) -> int:
    """A unit square grid of about `triangles` triangles (2·k² for k×k cells), displaced by a
    smooth bump, as a binary little-endian PLY. Returns the number of triangles written."""
    k = max(1, int(round(np.sqrt(triangles / 2))))
    s = np.linspace(-1.0, 1.0, k + 1, dtype=np.float32)
    x, z = np.meshgrid(s, s)
    y = 0.1 * np.sin(3 * x) * np.cos(3 * z)
    vertices = np.stack([x.ravel(), y.ravel(), z.ravel()], 1).astype("<f4")
    i = np.arange(k)[None, :] + (k + 1) * np.arange(k)[:, None]
    a, b, c, d = i, i + 1, i + k + 1, i + k + 2
    faces = np.concatenate([np.stack([a, c, b], -1).reshape(-1, 3),
                            np.stack([b, c, d], -1).reshape(-1, 3)])
    record = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    record["n"], record["v"] = 3, faces
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(vertices)}\nproperty float x\nproperty float y\n"
              f"property float z\nelement face {len(faces)}\n"
              "property list uchar int vertex_indices\nend_header\n")
    with open(path, "wb") as fh:
        fh.write(header.encode("ascii"))
        fh.write(vertices.tobytes())
        fh.write(record.tobytes())
    return len(faces)


_CAMERA = """
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 2.2, 3.2" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm"><integer name="width" value="{res}"/><integer name="height" value="{res}"/>
            <rfilter type="box"/></film>
    </sensor>
    <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
    <bsdf type="diffuse" id="black"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
"""

_SQUARE_LIGHT = """
    <shape type="rectangle">
        <transform name="to_world"><scale value="{half}"/><rotate x="1" angle="90"/>
            <translate value="{x:.4f}, 1.5, {z:.4f}"/></transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="{radiance:.5g}, {radiance:.5g}, {radiance:.5g}"/></emitter>
    </shape>"""


def mesh_scene(folder, triangles: int, res: int) -> tuple[Path, int]:
    """A scene file: the grid mesh of `write_grid_ply` under one square light."""
    folder = Path(folder)
    n = write_grid_ply(folder / "grid.ply", triangles)
    body = _CAMERA.format(res=res) + """
    <shape type="ply"><string name="filename" value="grid.ply"/><ref id="grey"/></shape>""" + \
        _SQUARE_LIGHT.format(half=0.3, x=0.0, z=0.0, radiance=10.0)
    path = folder / "mesh.xml"
    path.write_text(f'<scene version="3.0.0">{body}\n</scene>\n')
    return path, n


def lights_scene(folder, lights: int, res: int) -> Path:
    """A scene file: a floor under `lights` small square lights on a grid 1.5 above it, with
    the same total power whatever their number."""
    cols = int(np.ceil(np.sqrt(lights)))
    half = 0.5 / cols * 0.4
    radiance = 20.0 / (lights * (2 * half) ** 2) * 0.02
    squares = []
    for k in range(lights):
        x = -1 + (2 * (k % cols) + 1) / cols
        z = -1 + (2 * (k // cols) + 1) / cols
        squares.append(_SQUARE_LIGHT.format(half=half, x=x, z=z, radiance=radiance))
    body = _CAMERA.format(res=res) + """
    <shape type="rectangle"><transform name="to_world"><scale value="1.5"/><rotate x="1" angle="-90"/>
        </transform><ref id="grey"/></shape>""" + "".join(squares)
    path = Path(folder) / f"lights-{lights}.xml"
    path.write_text(f'<scene version="3.0.0">{body}\n</scene>\n')
    return path


def measure(scene_file: str | None, res: int, spp: int, integrator: str, threads: int,
            builtin: str | None = None) -> dict:
    """Load (read + BVH build) and render one scene in this process: seconds and peak memory."""
    import renderer

    t0 = time.perf_counter()
    if builtin:
        scene = renderer.load_builtin(builtin, res=res)
    else:
        scene = renderer.load_file(scene_file)
    t1 = time.perf_counter()
    scene.build()
    t2 = time.perf_counter()
    result = renderer.render(scene, spp=spp, seed=0, integrator=integrator, threads=threads)
    t3 = time.perf_counter()
    cam = scene.camera
    return {"read_s": t1 - t0, "build_s": t2 - t1, "render_s": t3 - t2,
            "triangles": int(scene.accel.n_triangles), "lights": len(scene.emitters),
            "samples_per_s": cam.width * cam.height * spp / (t3 - t2),
            "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def _in_fresh_process(point: dict) -> dict:
    out = subprocess.run([sys.executable, "-m", "renderer.bench_scaling", json.dumps(point)],
                         capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"scaling point {point} failed:\n{out.stderr.strip()[-2000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def _table(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(header, widths))]
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in rows]
    return "\n".join(lines)


def scaling(curve: str, integrator: str = "path", threads: int = 2, sizes=None,
            log=print) -> str:
    """Run one scaling curve (see the module's docstring) and return its table."""
    if curve not in CURVES:
        raise ValueError(f"unknown scaling curve '{curve}'; choose from {', '.join(CURVES)}")
    log = log or (lambda line: None)
    rows = []
    with tempfile.TemporaryDirectory(prefix="renderer-scaling-") as tmp:
        if curve == "pixels":
            for res, spp in sizes or DEFAULT_PIXELS:
                r = _in_fresh_process({"builtin": "cornell-box", "res": res, "spp": spp,
                                       "integrator": integrator, "threads": threads})
                rows.append([f"{res}x{res}", str(spp), f"{res * res * spp / 1e6:.3g}",
                             f"{r['render_s']:.3g}", f"{r['samples_per_s'] / 1e6:.3g}"])
                log(f"  {res}x{res} {spp} spp: {r['render_s']:.3g} s")
            return _table(["film", "spp", "M samples", "render s", "M samples/s"], rows)
        if curve == "triangles":
            for n in sizes or DEFAULT_TRIANGLES:
                folder = Path(tmp) / f"t{n}"
                folder.mkdir()
                path, written = mesh_scene(folder, n, 64)
                size = (folder / "grid.ply").stat().st_size
                r = _in_fresh_process({"file": str(path), "res": 64, "spp": 4,
                                       "integrator": integrator, "threads": threads})
                rows.append([str(r["triangles"]), f"{size / 2**20:.3g}", f"{r['read_s']:.3g}",
                             f"{r['build_s']:.3g}", f"{r['render_s']:.3g}",
                             f"{r['peak_mib']:.0f}"])
                log(f"  {written} triangles: read {r['read_s']:.3g} s, build {r['build_s']:.3g} s")
            return _table(["triangles", "PLY MiB", "read s", "BVH s", "render s (64², 4 spp)",
                           "peak MiB"], rows)
        for n in sizes or DEFAULT_LIGHTS:
            path = lights_scene(tmp, n, 64)
            r = _in_fresh_process({"file": str(path), "res": 64, "spp": 16,
                                   "integrator": integrator, "threads": threads})
            rows.append([str(r["lights"]), f"{r['read_s']:.3g}", f"{r['render_s']:.3g}",
                         f"{r['samples_per_s'] / 1e6:.3g}"])
            log(f"  {n} lights: render {r['render_s']:.3g} s")
        return _table(["lights", "load s", "render s (64², 16 spp)", "M samples/s"], rows)


def _main(argv) -> int:
    point = json.loads(argv[0])
    r = measure(point.get("file"), point["res"], point["spp"], point["integrator"],
                point["threads"], builtin=point.get("builtin"))
    print(json.dumps(r))
    return 0


if __name__ == "__main__":
    os.environ.setdefault("PYTHONWARNINGS", "ignore")
    sys.exit(_main(sys.argv[1:]))
