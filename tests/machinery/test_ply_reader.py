"""The numpy reader of binary PLY files (`renderer.shapes.ply_reader`) against trimesh's, which
reads every other PLY: the same vertices, faces, normals, uv and mesh attributes, and None
(trimesh's turn) for the layouts it does not take."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.shapes import geometry
from renderer.shapes.ply_reader import read_binary_ply


def _ply(path, props, faces, order="<", face_props=(), ascii_=False, count_type="u1",
         index_type="i4", corners=3):
    """A PLY with 5 vertices whose float properties `props` are filled with distinct values."""
    rng = np.random.default_rng(len(props))
    values = {p: rng.random(5).astype(np.float32) for p in props}
    header = ["ply", "format " + ("ascii" if ascii_ else
                                  {"<": "binary_little_endian", ">": "binary_big_endian"}[order])
              + " 1.0", "comment made by a test", "element vertex 5"]
    header += [f"property float {p}" for p in props]
    header += [f"element face {len(faces)}",
               f"property list {dict(u1='uchar', i4='int')[count_type]} "
               f"{dict(i4='int', u4='uint')[index_type]} vertex_indices"]
    header += [f"property float {p}" for p in face_props]
    header += ["end_header", ""]
    vd = np.zeros(5, [(p, order + "f4") for p in props])
    for p in props:
        vd[p] = values[p]
    fd = np.zeros(len(faces), [("n", order + count_type), ("v", order + index_type, (corners,))]
                  + [(p, order + "f4") for p in face_props])
    fd["n"], fd["v"] = corners, faces
    for p in face_props:
        fd[p] = np.arange(len(faces), dtype=np.float32) + 0.5
    if ascii_:
        body = "".join(" ".join(str(vd[p][i]) for p in props) + "\n" for i in range(5))
        body += "".join(f"{corners} " + " ".join(map(str, f)) + "\n" for f in faces)
        path.write_bytes(("\n".join(header)).encode() + body.encode())
    else:
        path.write_bytes("\n".join(header).encode() + vd.tobytes() + fd.tobytes())
    return values


TRIANGLES = [[0, 1, 2], [1, 3, 2], [2, 3, 4]]
CASES = {
    "positions": ["x", "y", "z"],
    "normals": ["x", "y", "z", "nx", "ny", "nz"],
    "uv": ["x", "y", "z", "u", "v"],
    "st": ["x", "y", "z", "s", "t"],
    "texture_uv and colours": ["x", "y", "z", "texture_u", "texture_v", "red", "green", "blue"],
    "attribute groups": ["x", "y", "z", "nx", "ny", "nz", "weight_x", "weight_y", "glow_r",
                         "glow_g", "glow_b"],
}


def _both(path):
    """What read_mesh_file returns with our reader and with trimesh's."""
    ours_attributes, theirs_attributes = {}, {}
    ours = geometry.read_mesh_file(path, "ply", path.name, False, attributes=ours_attributes)
    v, f, n, uv = geometry._read_ply_with_trimesh(path, "ply", path.name, theirs_attributes)
    return (ours, ours_attributes), (v, f, n, uv, theirs_attributes)


@pytest.mark.parametrize("order", ["<", ">"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_binary_files_read_as_trimesh_reads_them(tmp_path, case, order):
    path = tmp_path / "m.ply"
    _ply(path, CASES[case], TRIANGLES, order, face_props=("quality_x",) if "groups" in case else ())
    assert read_binary_ply(path.read_bytes()) is not None
    (ours, ours_attr), (v, f, n, uv, theirs_attr) = _both(path)
    np.testing.assert_array_equal(ours[0], np.concatenate(v))
    np.testing.assert_array_equal(ours[1], np.concatenate(f))
    if n[0] is None:
        assert ours[2] is None
    else:
        np.testing.assert_allclose(ours[2], n[0] / np.linalg.norm(n[0], axis=1)[:, None])
    if uv[0] is None:
        assert ours[3] is None
    else:
        np.testing.assert_array_equal(ours[3], uv[0])
    assert ours_attr.keys() == theirs_attr.keys()
    for key in ours_attr:
        np.testing.assert_array_equal(ours_attr[key], theirs_attr[key])


def test_layouts_it_does_not_take_are_left_to_trimesh(tmp_path):
    path = tmp_path / "m.ply"
    _ply(path, ["x", "y", "z"], TRIANGLES, ascii_=True)
    assert read_binary_ply(path.read_bytes()) is None
    _ply(path, ["x", "y", "z"], [[0, 1, 2, 3], [1, 2, 3, 4]], corners=4)
    assert read_binary_ply(path.read_bytes()) is None
    v, f, n, uv = geometry.read_mesh_file(path, "ply", path.name, False)
    assert len(f) == 4                                  # trimesh splits each quad
    # a truncated file, a header without faces, garbage
    _ply(path, ["x", "y", "z"], TRIANGLES)
    data = path.read_bytes()
    assert read_binary_ply(data[:-5]) is None
    assert read_binary_ply(b"ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
                           b"property float x\nproperty float y\nproperty float z\n"
                           b"end_header\n" + bytes(12)) is None
    assert read_binary_ply(b"not a ply") is None
    # a list counted by a float: not a PLY this reader takes (trimesh refuses it)
    assert read_binary_ply(data.replace(b"list uchar int", b"list double int")) is None
    assert read_binary_ply(b"ply\nformat binary_little_endian 1.0\nelement face 1\n"
                           b"property list uchar int\nend_header\n") is None


def test_int_counts_and_unsigned_indices(tmp_path):
    path = tmp_path / "m.ply"
    _ply(path, ["x", "y", "z"], TRIANGLES, count_type="i4", index_type="u4")
    got = read_binary_ply(path.read_bytes())
    assert got["faces"].dtype == np.int64 and got["faces"].tolist() == TRIANGLES


def test_vertex_normals_weight_each_face_by_its_corner_angle():
    """Vertex 0 is shared by a triangle in the plane z = 0 with a right angle there and one in
    the plane y = 0 with a 45° angle there: its normal is (π/2 · n₁ + π/4 · n₂), normalised."""
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 1.0]])
    f = np.array([[0, 1, 2], [0, 3, 1]])
    n = geometry.angle_weighted_normals(v, f)
    n1, n2 = np.array([0, 0, 1.0]), np.array([0, 1.0, 0])      # the faces' unit normals
    expected = np.pi / 2 * n1 + np.pi / 4 * n2
    np.testing.assert_allclose(n[0], expected / np.linalg.norm(expected), rtol=1e-12)
    # vertex 2 belongs to the first face only: its normal is that face's
    np.testing.assert_allclose(n[2], n1, rtol=1e-12)
