"""The numpy OBJ reader (`renderer.obj_bulk`) against the line-by-line one: the same arrays,
bit for bit, on every form of face corner, polygons, interleaved objects, CRLF line ends,
comments and extra values; None (the line reader's turn) for what it does not take; and the
line reader's one-line errors still reach the user through `read_obj`."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.obj_bulk import read_regular_obj
from renderer.obj_reader import read_obj, read_obj_lines
from renderer.scene.errors import SceneError

GRID = np.random.default_rng(7).uniform(-2, 2, (12, 3))


def corner(j: int, form: str) -> str:
    return {"v": f"{j}", "v/vt": f"{j}/{j}", "v//vn": f"{j}//{(j % 4) + 1}",
            "v/vt/vn": f"{j}/{j}/{(j % 4) + 1}"}[form]


def obj_text(form: str, polygons=((1, 2, 3), (2, 4, 3), (5, 6, 7, 8), (9, 10, 11, 12, 1)),
             extra: str = "") -> str:
    lines = ["# a test mesh", "mtllib m.mtl", "o first"]
    lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in GRID[:6].tolist()]
    lines += [f"vt {0.1 * j:.3f} {1 - 0.07 * j:.4f}" for j in range(12)]
    lines += [f"vn {0.1 * j - 0.5:.2f} 1 {0.3:.1f}" for j in range(4)]
    lines += ["usemtl a", "s 1"]
    lines += ["f " + " ".join(corner(j, form) for j in p) for p in polygons[:2]]
    lines += ["o second"] + [f"v {x!r} {y!r} {z!r}" for x, y, z in GRID[6:].tolist()]
    lines += ["f " + " ".join(corner(j, form) for j in p) for p in polygons[2:]]
    return "\n".join(lines) + "\n" + extra


def both(tmp_path, text: str, flip: bool = True, newline: str = "\n"):
    path = tmp_path / "m.obj"
    path.write_bytes(text.replace("\n", newline).encode())
    return read_regular_obj(path.read_bytes(), flip), read_obj_lines(path, flip)


def assert_same(bulk, lines):
    assert bulk is not None
    for got, want in zip(bulk, lines):
        assert (got is None) == (want is None)
        if got is not None:
            assert got.dtype == want.dtype and got.shape == want.shape
            assert got.tobytes() == want.tobytes()


@pytest.mark.parametrize("form", ["v", "v/vt", "v//vn", "v/vt/vn"])
@pytest.mark.parametrize("flip", [True, False])
def test_every_corner_form_gives_the_line_readers_arrays(tmp_path, form, flip):
    bulk, lines = both(tmp_path, obj_text(form), flip)
    assert_same(bulk, lines)
    # triangles, a quad and a pentagon as fans: 2 + 2 + 3 triangles
    assert len(bulk[1]) == 7


def test_crlf_extra_values_one_value_texcoords_and_a_last_line_without_newline(tmp_path):
    text = obj_text("v/vt/vn").replace("\nvt ", "\nvt 0.5 ").rstrip("\n")
    text = "\n".join(line + (" 0.25 0.5 0.75" if line.startswith("v ") else "")
                     for line in text.split("\n"))
    assert_same(*both(tmp_path, text, newline="\r\n"))
    single = "\n".join(line.rsplit(" ", 1)[0] if line.startswith("vt ") else line
                       for line in obj_text("v/vt").split("\n"))
    bulk, lines = both(tmp_path, single)
    assert_same(bulk, lines)
    assert np.all(bulk[3][:, 1] == 1.0)          # vt u alone: v = 0, flipped to 1


def test_shared_corners_become_one_vertex_in_order_of_first_use(tmp_path):
    bulk, lines = both(tmp_path, obj_text("v", ((3, 1, 2), (2, 1, 4), (5, 6, 7), (8, 9, 10))))
    assert_same(bulk, lines)
    assert bulk[1][:2].tolist() == [[0, 1, 2], [2, 1, 3]]


@pytest.mark.parametrize("change", [
    ("f 1 2 3", "f -3 -2 -1"),                   # relative indices
    ("f 2 4 3", "f 2/2 4 3"),                    # mixed corner forms
    ("f 2 4 3", "f 2 4"),                        # a face of two corners
    ("f 2 4 3", "f 2 4 0"),                      # index 0
    ("f 2 4 3", "f 2 4 7"),                      # a vertex defined only after the face
    ("f 2 4 3", " f 2 4 3"),                     # a line starting with whitespace
    ("o second", "o s\u00e9cond"),               # non-ASCII outside a comment
    ("s 1", "v 1 2 nan"),                        # not a plain decimal
    ("s 1", "v 1 2 3 4"),                        # a vertex line with 4 values among 3s
    ("s 1", "v 1-2 3 4"),                        # a token that reads as two numbers
])
def test_what_the_numpy_reader_leaves_to_the_line_reader(tmp_path, change):
    text = obj_text("v").replace(*change, 1)
    assert text != obj_text("v")
    path = tmp_path / "m.obj"
    path.write_text(text, encoding="utf-8")
    assert read_regular_obj(path.read_bytes()) is None


def test_a_comment_may_hold_non_ascii_text_but_no_line_break(tmp_path):
    assert_same(*both(tmp_path, obj_text("v").replace("# a test mesh", "# caf\u00e9 \x1f v 1")))
    # str.splitlines breaks lines at a form feed or U+2028: the line reader reads a new line
    for brk in ("\x0c", "\u2028", "\r"):
        path = tmp_path / "m.obj"
        path.write_text(obj_text("v").replace("# a test mesh", f"# a{brk}v 1 2 3"),
                        encoding="utf-8", newline="")
        assert read_regular_obj(path.read_bytes()) is None


def test_the_line_readers_errors_still_reach_the_user(tmp_path):
    path = tmp_path / "bad.obj"
    path.write_text(obj_text("v").replace("f 2 4 3", "f 2 4 7"))
    with pytest.raises(SceneError, match=r"bad.obj:29: cannot read 'f 2 4 7'"):
        read_obj(path)
    path.write_text(obj_text("v").replace("f 2 4 3", "f 2 4 x"))
    with pytest.raises(SceneError, match=r"cannot read 'f 2 4 x'"):
        read_obj(path)
