"""The oracle and the edits of the loader fuzz tests.

A hostile scene must end in one of two ways: a `SceneError` whose message is one line (what the
command line prints), or a render whose every sample is finite. Anything else — another
exception (a traceback), a NaN/Inf sample, or no answer within `HANG_SECONDS` — is a failure.
`OUTCOMES` counts the cases by outcome for the end-of-run summary (see conftest.py).
"""
from __future__ import annotations

import copy
import math
import signal
import warnings
from collections import Counter
from contextlib import contextmanager

import numpy as np
from hypothesis import strategies as st

import renderer
from renderer.integrators import from_scene

#: a loaded scene larger than this is counted but not rendered (the fuzz budget is per case)
MAX_PIXELS = 32 * 32
#: seconds one case may take, loading and rendering, before it counts as a hang
HANG_SECONDS = 60

OUTCOMES: Counter = Counter()


class Hang(Exception):
    """A case that took longer than HANG_SECONDS."""


@contextmanager
def time_limit(seconds: int):
    def expire(signum, frame):
        raise Hang(f"no answer within {seconds} s")
    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def judge(family: str, load) -> str:
    """Run `load()` (-> Scene) and, if it loads, a 1-spp render; return the outcome's name.

    Raises AssertionError for a multi-line or empty SceneError or a non-finite render, and
    lets any other exception through: both fail the test with the offending case."""
    try:
        with time_limit(HANG_SECONDS):
            outcome = _judge(load)
    except Hang:
        OUTCOMES[(family, "hang")] += 1
        raise
    except AssertionError:
        OUTCOMES[(family, "non-finite")] += 1
        raise
    except Exception:
        OUTCOMES[(family, "traceback")] += 1
        raise
    OUTCOMES[(family, outcome)] += 1
    return outcome


def _one_line(exc: Exception):
    message = str(exc)
    assert message and "\n" not in message, f"not a one-line error: {message!r}"


def _judge(load) -> str:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            scene = load()
        except renderer.SceneError as exc:
            _one_line(exc)
            return "SceneError"
        try:
            integrator = from_scene(scene.integrator)
        except ValueError as exc:
            # an integrator type we cannot run: the command line's one-line error
            _one_line(exc)
            return "integrator refused"
        camera = scene.camera
        if camera.width * camera.height > MAX_PIXELS:
            return "loaded (too large to render here)"
        try:
            result = renderer.render(scene, spp=1, seed=0, integrator=integrator, threads=1)
        except renderer.SceneError as exc:
            # found only when the scene is built (Scene.build), still a clear error
            _one_line(exc)
            return "SceneError"
    assert np.isfinite(result.image).all(), "the render has NaN/Inf pixels"
    assert result.stats["non_finite_samples"] == 0, \
        f"{result.stats['non_finite_samples']} NaN/Inf samples were zeroed"
    return "rendered"


# -- values -------------------------------------------------------------------------------------
NONSENSE_TEXT = ["", " ", "abc", "nan", "NaN", "inf", "-inf", "-1", "0", "-0", "1e308", "-1e308",
                 "1e39", "3.5e38", "1e-320", "4.9e-324", "1e-45", "99999999999999999999", "1,2",
                 "1 2 3 4", "0, 0, 0", "nan, nan, nan", "1e400, 0, 0", "true", "maybe", "$", "$x",
                 "$spp", "&amp;", "\u00e9\u00e8", "0x10", "1_000", "..", "1e", "--1", "+", "cube",
                 "box", "path", "a" * 300]


def nonsense_text():
    return st.one_of(st.sampled_from(NONSENSE_TEXT),
                     st.floats(allow_nan=True, allow_infinity=True).map(repr),
                     st.integers(-10 ** 20, 10 ** 20).map(str),
                     st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
                             max_size=12))


NONSENSE_VALUES = [None, "", "nonsense", math.nan, math.inf, -math.inf, -1, 0, -0.0, 1e308,
                   5e-324, 1e-45, 10 ** 30, True, [], {}, [1, 2], [math.nan] * 3, [1e39] * 3,
                   {"type": "nonsense"}, {"type": "rgb", "value": [math.nan, 0, 0]},
                   {"type": "rgb", "value": [-1, -1, -1]}, {"type": "rgb"}, {"type": "cube"},
                   {"type": "diffuse"}, {"type": "area"}, {"type": "ref", "id": "nowhere"},
                   np.full(3, np.nan), np.zeros((2, 2)), np.full((4, 4), np.inf), np.zeros((4, 4))]


def nonsense_value():
    return st.one_of(st.sampled_from(NONSENSE_VALUES),
                     st.floats(allow_nan=True, allow_infinity=True),
                     st.integers(-10 ** 20, 10 ** 20), nonsense_text())


# -- edits of dicts -----------------------------------------------------------------------------
def dict_paths(d, prefix=()):
    """Every key path of a nested dict (values of any kind), depth first."""
    out = []
    for k, v in d.items():
        out.append(prefix + (k,))
        if isinstance(v, dict):
            out += dict_paths(v, prefix + (k,))
    return out


def edit_dict(d: dict, data) -> dict:
    """One random edit of a copy of d: delete a key, replace a value by nonsense, duplicate a
    nested object under a new key, or swap a plugin's type for another's."""
    d = copy.deepcopy(d)
    paths = dict_paths(d)
    path = data.draw(st.sampled_from(paths), label="path")
    parent = d
    for k in path[:-1]:
        parent = parent[k]
    key = path[-1]
    kind = data.draw(st.sampled_from(["delete", "replace", "duplicate", "retype"]), label="edit")
    if kind == "delete":
        del parent[key]
    elif kind == "replace":
        parent[key] = data.draw(nonsense_value(), label="value")
    elif kind == "duplicate":
        parent[f"{key}_copy"] = copy.deepcopy(parent[key])
    elif isinstance(parent[key], dict):
        parent[key]["type"] = data.draw(st.sampled_from(
            ["cube", "sphere", "rectangle", "diffuse", "dielectric", "conductor", "area",
             "constant", "point", "perspective", "hdrfilm", "box", "independent", "path",
             "rgb", "spectrum", "ref", "scene", "nonsense", "obj"]), label="type")
    else:
        parent[key] = data.draw(nonsense_value(), label="value")
    return d


# -- edits of XML -------------------------------------------------------------------------------
def small_scene_text(text: str) -> str:
    """A scene file with its resolution, sample count and depth defaults made tiny."""
    import re

    for name, value in (("res", "8"), ("spp", "1"), ("max_depth", "3")):
        text = re.sub(rf'(<default name="{name}" value=")[^"]*"', rf'\g<1>{value}"', text)
    return text


def edit_xml(root, data) -> str | None:
    """One random edit of the element tree `root` (in place): remove an attribute, replace an
    attribute's value by nonsense, duplicate, remove or move an element, or reorder a parent's
    children. Returns "truncate" when the edit is to cut the serialized file instead."""
    import random

    elements = list(root.iter())
    kind = data.draw(st.sampled_from(["remove attribute", "replace value", "duplicate", "remove",
                                      "reorder", "truncate", "retag"]), label="edit")
    el = data.draw(st.sampled_from(elements), label="element")
    parents = {c: p for p in elements for c in p}
    if kind in ("remove attribute", "replace value") and el.attrib:
        name = data.draw(st.sampled_from(sorted(el.attrib)), label="attribute")
        if kind == "remove attribute":
            del el.attrib[name]
        else:
            el.attrib[name] = data.draw(nonsense_text(), label="value")
    elif kind == "duplicate" and el in parents:
        parent = parents[el]
        parent.insert(list(parent).index(el) + 1, copy.deepcopy(el))
    elif kind == "remove" and el in parents:
        parents[el].remove(el)
    elif kind == "reorder" and len(el) > 1:
        children = list(el)
        random.Random(data.draw(st.integers(0, 2 ** 16), label="shuffle")).shuffle(children)
        el[:] = children
    elif kind == "retag":
        el.tag = data.draw(st.sampled_from(["shape", "bsdf", "float", "integer", "rgb", "point",
                                            "transform", "include", "ref", "default", "scene",
                                            "nonsense"]), label="tag")
    elif kind == "truncate":
        return "truncate"
    return None
