"""Binary PLY files: trimesh hands each element over as one structured array, which the mesh
attribute reader must take field by field (a binary PLY used to fail to load at all)."""
from __future__ import annotations

import numpy as np

from renderer.shapes.geometry import read_mesh_file


def _binary_ply(path, with_colour: bool):
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], "<f4")
    props = ["x", "y", "z"] + (["red", "green", "blue"] if with_colour else [])
    vdtype = [(p, "<f4") for p in props]
    v = np.zeros(4, vdtype)
    v["x"], v["y"], v["z"] = vertices.T
    if with_colour:
        v["red"], v["green"], v["blue"] = [0.1, 0.2, 0.3, 0.4], 0.5, [1, 2, 3, 4]
    f = np.zeros(2, [("n", "u1"), ("v", "<i4", (3,))])
    f["n"], f["v"] = 3, [[0, 1, 2], [1, 3, 2]]
    header = ["ply", "format binary_little_endian 1.0", "element vertex 4"]
    header += [f"property float {p}" for p in props]
    header += ["element face 2", "property list uchar int vertex_indices", "end_header", ""]
    path.write_bytes("\n".join(header).encode() + v.tobytes() + f.tobytes())


def test_a_binary_ply_loads_with_and_without_extra_properties(tmp_path):
    for with_colour in (False, True):
        path = tmp_path / f"m{with_colour}.ply"
        _binary_ply(path, with_colour)
        attributes = {}
        v, f, n, uv = read_mesh_file(path, "ply", path.name, False, attributes=attributes)
        assert v.shape == (4, 3) and f.tolist() == [[0, 1, 2], [1, 3, 2]]
        if with_colour:
            np.testing.assert_array_equal(attributes["vertex_color"][:, 0], np.float32([0.1, 0.2, 0.3, 0.4]))
            np.testing.assert_array_equal(attributes["vertex_color"][:, 2], [1, 2, 3, 4])
        else:
            assert attributes == {}
