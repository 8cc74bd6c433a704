"""The XML elements of positions and placements: `<point>`/`<vector>` values and `<transform>`
with its steps `translate`, `rotate`, `scale`, `matrix` and `lookat`, composed in document order
(each applied after the previous ones), as Mitsuba 3 reads them.

`TransformElements` is a part of the XML converter (`load_xml._Converter`): it uses the
converter's `attr`, `number`, `numbers`, `check_attrs` and `fail` (a `SceneError` naming the
file, the line and the element).
"""
from __future__ import annotations

import numpy as np

from . import transform as tf
from .errors import SceneError

__all__ = ["TRANSFORM_TAGS", "TransformElements"]

TRANSFORM_TAGS = ("translate", "rotate", "scale", "matrix", "lookat")


class TransformElements:
    """Reading `<point>`/`<vector>` values and `<transform>` elements (a converter mixin)."""

    def vector(self, el, default) -> np.ndarray:
        """A 3-vector from `value="x, y, z"` or from the x, y, z attributes (missing: `default`)."""
        if "value" in el.attrib:
            if any(k in el.attrib for k in "xyz"):
                raise self.fail(el, "give either value or x, y, z, not both")
            counts = (3,) if default is None else (1, 3)
            values = self.numbers(el, self.attr(el, "value"), f"<{el.tag}> value", counts)
            return np.array(values * 3 if len(values) == 1 else values, np.float64)
        out = []
        for axis in "xyz":
            text = self.attr(el, axis)
            if text is None:
                if default is None:
                    raise self.fail(el, f"missing the attribute '{axis}' (or give "
                                        "value=\"x, y, z\")")
                out.append(default)
            else:
                out.append(self.number(el, text, axis))
        return np.array(out, np.float64)

    def transform(self, el) -> np.ndarray:
        """Compose the steps of a `<transform>` in document order: M ← step · M."""
        m = np.eye(4)
        for step in el.children:
            if step.tag not in TRANSFORM_TAGS:
                raise self.fail(step, f"unknown tag <{step.tag}> inside <transform> (supported: "
                                      f"{', '.join(TRANSFORM_TAGS)})")
            try:
                m = self.step(step) @ m
            except SceneError:
                raise
            except ValueError as e:
                raise self.fail(step, str(e)) from None
            if not np.isfinite(m).all():
                raise self.fail(step, "the transform is no longer finite after this step")
        return m

    def step(self, el) -> np.ndarray:
        tag = el.tag
        if el.children:
            raise self.fail(el, f"<{tag}> cannot have child elements")
        if tag == "translate":
            self.check_attrs(el, ("value", "x", "y", "z"))
            return tf.translate(self.vector(el, 0.0))
        if tag == "scale":
            self.check_attrs(el, ("value", "x", "y", "z"))
            return tf.scale(self.vector(el, 1.0))
        if tag == "rotate":
            self.check_attrs(el, ("value", "x", "y", "z", "angle"))
            angle = self.number(el, self.attr(el, "angle", required=True), "angle")
            axis = self.vector(el, 0.0)
            length = float(np.linalg.norm(axis))
            if length > 0 and abs(length - 1) > 1e-3:
                raise self.fail(el, f"the rotation axis {tuple(axis.tolist())} is not a unit "
                                    f"vector (length {length:.4g}): Mitsuba 3 uses the axis as "
                                    "given, so it would also scale and shear; normalise it")
            return tf.rotate(axis, angle)
        if tag == "matrix":
            self.check_attrs(el, ("value",))
            values = self.numbers(el, self.attr(el, "value", required=True), "<matrix> value",
                                  (16, 9))
            return tf.as_matrix(np.array(values).reshape((4, 4) if len(values) == 16 else (3, 3)))
        self.check_attrs(el, ("origin", "target", "up"))
        origin, target = (self.numbers(el, self.attr(el, k, required=True), k, (3,))
                          for k in ("origin", "target"))
        up = self.attr(el, "up")
        return tf.look_at(origin, target, None if up is None else self.numbers(el, up, "up", (3,)))
