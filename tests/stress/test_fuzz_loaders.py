"""Property-based fuzzing of both scene loaders with Hypothesis.

Random edits of valid scenes — attributes removed, values replaced by nonsense (NaN, Inf,
negative, subnormal, huge, unparsable), elements duplicated, removed, renamed or reordered,
files truncated, include loops, hostile numbers in mesh files — must end in a one-line
SceneError or a finite render, never a traceback or a hang (`fuzzing.judge`).
A few hundred cases in the default run; `-m slow` runs a few thousand more.
"""
from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import renderer
from renderer.stress.cases import furnace_dict
from renderer.stress.scenes import diffuse, rgb, sensor
from stress.fuzzing import edit_dict, edit_xml, judge, small_scene_text

pytestmark = pytest.mark.stress

SCENES = Path(renderer.__file__).parent / "scenes"
BASE_XML = {p.stem: small_scene_text(p.read_text()) for p in sorted(SCENES.glob("*.xml"))}

#: examples per test: (default run, slow run)
DEFAULT, SLOW = 60, 1000


def fuzz_settings(n):
    return settings(max_examples=n, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def default_and_slow(test):
    """Two tests from one body: a small derandomized run by default, a large one under -m slow."""
    fast = fuzz_settings(DEFAULT)(given(data=st.data())(test))
    slow = pytest.mark.slow(fuzz_settings(SLOW)(given(data=st.data())(test)))
    return fast, slow


# -- XML ----------------------------------------------------------------------------------------
def _xml_case(data):
    name = data.draw(st.sampled_from(sorted(BASE_XML)), label="scene")
    root = ET.fromstring(BASE_XML[name])
    cut = None
    for _ in range(data.draw(st.integers(1, 3), label="edits")):
        if edit_xml(root, data) == "truncate":
            cut = data.draw(st.floats(0, 1), label="cut")
    text = ET.tostring(root, encoding="unicode")
    if cut is not None:
        text = text[:int(cut * len(text))]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{name}.xml"
        path.write_text(text)
        judge("xml", lambda: renderer.load_file(path))


test_xml_edits, test_xml_edits_many = default_and_slow(_xml_case)


def _include_case(data):
    """Files that include each other: loops of length 1 to 3, or a chain ending in a part."""
    n = data.draw(st.integers(1, 3), label="files")
    loop = data.draw(st.booleans(), label="loop")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        part = '<bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.5"/></bsdf>'
        for i in range(n):
            target = f"part{(i + 1) % n}.xml" if loop or i + 1 < n else None
            body = f'<include filename="{target}"/>' if target else part
            (tmp / f"part{i}.xml").write_text(f'<scene version="3.0.0">{body}</scene>')
        text = BASE_XML["furnace-sphere"].replace("<emitter", '<include filename="part0.xml"/><emitter', 1)
        (tmp / "main.xml").write_text(text)
        outcome = judge("include", lambda: renderer.load_file(tmp / "main.xml"))
        if loop:
            assert outcome == "SceneError"


test_include_loops, test_include_loops_many = default_and_slow(_include_case)


# -- dicts --------------------------------------------------------------------------------------
def _sky_sphere():
    return {"type": "scene", "sensor": sensor([0, 0, 4], [0, 0, 0], [0, 1, 0], 40, 8, 1),
            "ball": {"type": "sphere", "radius": 1.0, "bsdf": {"type": "dielectric"}},
            "floor": {"type": "rectangle", "bsdf": {"type": "roughconductor", "alpha": 0.2},
                      "to_world": renderer.translate([0, -1, 0]) @ renderer.rotate([1, 0, 0], -90)},
            "sky": {"type": "constant", "radiance": rgb(1.0)},
            "lamp": {"type": "point", "position": [0, 3, 0], "intensity": rgb(5.0)},
            "integrator": {"type": "path", "max_depth": 4}}


def _materials():
    """The newer plugins: plastics, a blend, a mask, a rough dielectric, a spot. (A texture that
    varies over the surface needs UVs, which hits do not carry yet: it is left out.)"""
    checker = rgb(0.6)
    return {"type": "scene", "sensor": sensor([0, 0, 4], [0, 0, 0], [0, 1, 0], 40, 8, 1),
            "ball": {"type": "sphere", "radius": 0.7, "segments": 16,
                     "bsdf": {"type": "roughplastic", "alpha": 0.3, "diffuse_reflectance": checker}},
            "box": {"type": "cube", "to_world": renderer.translate([1.2, 0, 0]) @ renderer.scale(0.4),
                    "bsdf": {"type": "blendbsdf", "weight": 0.3,
                             "a": {"type": "plastic"}, "b": {"type": "roughdielectric", "alpha": 0.2}}},
            "card": {"type": "rectangle", "to_world": renderer.translate([0, 0, -1]),
                     "bsdf": {"type": "mask", "opacity": checker,
                              "bsdf": {"type": "diffuse", "reflectance": checker}}},
            "spot": {"type": "spot", "to_world": renderer.look_at([0, 3, 3], [0, 0, 0], [0, 1, 0]),
                     "intensity": rgb(10.0)},
            "sky": {"type": "constant", "radiance": rgb(0.5)}}


def _furnace():
    """The stress furnace with a depth limit: an edit that makes an albedo exceed 1 (Mitsuba
    accepts that) makes a closed scene's true radiance infinite, and without a limit a long
    enough path overflows to Inf — correctly. With 64 vertices the answer stays finite."""
    d = furnace_dict(res=4, spp=1)
    d["integrator"] = {"type": "path", "max_depth": 64}
    return d


BASE_DICTS = {"furnace": _furnace(), "sky-sphere": _sky_sphere(), "materials": _materials()}


def _dict_case(data):
    name = data.draw(st.sampled_from(sorted(BASE_DICTS)), label="scene")
    d = BASE_DICTS[name]
    for _ in range(data.draw(st.integers(1, 3), label="edits")):
        d = edit_dict(d, data)
    judge("dict", lambda: renderer.load_dict(d))


# (a reflectance above 1, found here as 2.0 and 4.0, made the closed furnace overflow to Inf: the
# loader now refuses it, see properties.REFLECTANCE_KEYS; test_fuzz_regressions.py keeps the case)
test_dict_edits, test_dict_edits_many = default_and_slow(_dict_case)


# -- mesh files ---------------------------------------------------------------------------------
HOSTILE_NUMBERS = ["nan", "inf", "-inf", "1e39", "-1e39", "1e38", "3e38", "1e-45", "1e-320",
                   "-0", "0", "1e30", "-1e30", "1e-30", "x", ""]


def _mesh_case(data):
    """A small OBJ (a tetrahedron) with hostile numbers, indices or lines, in a lit scene."""
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    f = [[1, 3, 2], [1, 2, 4], [1, 4, 3], [2, 3, 4]]
    numbers = [[repr(float(x)) for x in row] for row in v]
    for _ in range(data.draw(st.integers(1, 4), label="edits")):
        i, j = data.draw(st.integers(0, 3), label="vertex"), data.draw(st.integers(0, 2), label="axis")
        numbers[i][j] = data.draw(st.one_of(st.sampled_from(HOSTILE_NUMBERS),
                                            st.floats(allow_nan=True, allow_infinity=True).map(repr)),
                                  label="number")
    faces = [[str(x) for x in row] for row in f]
    if data.draw(st.booleans(), label="bad index"):
        faces[data.draw(st.integers(0, 3))][data.draw(st.integers(0, 2))] = data.draw(
            st.sampled_from(["0", "5", "-9", "99999999999", "1.5", "a", "1/2/3", "-1"]))
    lines = [f"v {' '.join(r)}" for r in numbers] + [f"f {' '.join(r)}" for r in faces]
    if data.draw(st.booleans(), label="normals"):
        lines += [f"vn {data.draw(st.sampled_from(HOSTILE_NUMBERS))} 0 1"] * 4
    text = "\n".join(lines)
    if data.draw(st.booleans(), label="truncate"):
        text = text[:data.draw(st.integers(0, len(text)), label="cut")]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "mesh.obj"
        path.write_text(text)
        d = {"type": "scene", "sensor": sensor([0.3, 0.3, 3], [0.3, 0.3, 0], [0, 1, 0], 40, 8, 1),
             "mesh": {"type": "obj", "filename": str(path), "bsdf": diffuse(0.5),
                      "emitter": {"type": "area", "radiance": rgb(1.0)}},
             "sky": {"type": "constant", "radiance": rgb(1.0)}}
        judge("mesh", lambda: renderer.load_dict(d))


test_mesh_files, test_mesh_files_many = default_and_slow(_mesh_case)


# -- PLY files ----------------------------------------------------------------------------------
PLY_TYPES = {"float": "<f4", "double": "<f8", "int": "<i4", "uint": "<u4", "uchar": "u1",
             "short": "<i2"}


def _ply_case(data):
    """A tetrahedron as a PLY file (ASCII or binary little-endian) with hostile header lines,
    property types, list counts, numbers, indices, or a truncated body, in a lit scene."""
    v = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    f = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    binary = data.draw(st.booleans(), label="binary")
    coord, index, count = "float", "int", "uchar"
    n_vertex, n_face = 4, 4
    extra_header = []
    for _ in range(data.draw(st.integers(1, 3), label="edits")):
        edit = data.draw(st.sampled_from(["number", "index", "list count", "vertex count",
                                          "face count", "type", "header line", "none"]),
                         label="edit")
        if edit == "number":
            i, j = data.draw(st.integers(0, 3), label="vertex"), data.draw(st.integers(0, 2), label="axis")
            v[i][j] = data.draw(st.one_of(st.sampled_from([float("nan"), float("inf"), -float("inf"),
                                                           3e38, 1e-45, -0.0, 1e30]),
                                          st.floats(allow_nan=True, allow_infinity=True)),
                                label="number")
        elif edit == "index":
            row = f[data.draw(st.integers(0, 3), label="face")]
            if row:
                row[data.draw(st.integers(0, len(row) - 1), label="corner")] = data.draw(
                    st.sampled_from([-1, 4, 99, 2 ** 31 - 1]), label="bad index")
        elif edit == "list count":
            f[data.draw(st.integers(0, 3))] = data.draw(
                st.sampled_from([[], [0], [0, 1], [0, 1, 2, 3], [0, 1, 2, 3, 0, 1, 2]]), label="face")
        elif edit == "vertex count":
            n_vertex = data.draw(st.sampled_from([0, 3, 5, 10 ** 9, -1]), label="vertex count")
        elif edit == "face count":
            n_face = data.draw(st.sampled_from([0, 3, 5, 10 ** 9, -1]), label="face count")
        elif edit == "type":
            which = data.draw(st.sampled_from(["coord", "index", "count"]), label="which")
            new = data.draw(st.sampled_from(sorted(PLY_TYPES) + ["float128", "list", ""]), label="type")
            coord, index, count = (new if which == "coord" else coord,
                                   new if which == "index" else index,
                                   new if which == "count" else count)
        elif edit == "header line":
            extra_header.append(data.draw(st.sampled_from([
                "comment fuzz", "element normal 4", "property float nx", "obj_info x",
                "format ascii 2.0", "element", "property", "end_header"]), label="line"))
    header = ["ply", f"format {'binary_little_endian' if binary else 'ascii'} 1.0",
              f"element vertex {n_vertex}", f"property {coord} x", f"property {coord} y",
              f"property {coord} z", *extra_header, f"element face {n_face}",
              f"property list {count} {index} vertex_indices", "end_header"]
    head = ("\n".join(header) + "\n").encode()
    if binary:
        body = bytearray()
        try:
            with np.errstate(over="ignore", invalid="ignore"):   # NaN/huge numbers as the file's type
                for row in v:
                    body += np.asarray(row, PLY_TYPES.get(coord, "<f4")).tobytes()
            for row in f:
                body += np.asarray([len(row)], PLY_TYPES.get(count, "u1")).tobytes()
                body += np.asarray(row, PLY_TYPES.get(index, "<i4")).tobytes()
        except (OverflowError, ValueError):
            body += b"\x00" * 7
        body = bytes(body)
    else:
        body = ("\n".join(" ".join(repr(x) for x in row) for row in v) + "\n"
                + "\n".join(" ".join(str(x) for x in [len(row), *row]) for row in f) + "\n").encode()
    text = head + body
    if data.draw(st.booleans(), label="truncate"):
        text = text[:data.draw(st.integers(0, len(text)), label="cut")]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "mesh.ply"
        path.write_bytes(text)
        d = {"type": "scene", "sensor": sensor([0.3, 0.3, 3], [0.3, 0.3, 0], [0, 1, 0], 40, 8, 1),
             "mesh": {"type": "ply", "filename": str(path), "bsdf": diffuse(0.5),
                      "emitter": {"type": "area", "radiance": rgb(1.0)}},
             "sky": {"type": "constant", "radiance": rgb(1.0)}}
        judge("ply", lambda: renderer.load_dict(d))


test_ply_files, test_ply_files_many = default_and_slow(_ply_case)
