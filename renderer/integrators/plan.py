"""Skip what a scene does not need: the steps of a bounce, chosen from the scene's features.

A path tracer written for every scene does work that most scenes never use: it looks up the sky
for escaping rays in a scene without one, searches a light CDF when there is one light, compacts
the path arrays when no path ended, asks for emission where no emitter can be hit. `BouncePlan`
reads `Scene.features` once and says which of those steps run; an absent feature's step does
not run at all. Every skip leaves the random numbers drawn unchanged (the sample stream's
dimensions are the same), so a specialised render is the *same image bit for bit* as the general
one (`BouncePlan.general()`, every step on), which `tests/ch09_variance_reduction/
test_specialisation.py` checks scene by scene.

| step | runs when | skipped, it saves |
|---|---|---|
| miss shading | the scene has an environment | finding the escaped rays, L_e of the sky, its MIS pdf |
| emitter hits | the scene has area emitters | the per-hit emitter lookup and the MIS pdf of hits |
| light choice | more than one emitter to choose from | the CDF search of u₀ per light sample |
| compaction | some paths ended (missed, or the roulette) | gathering every per-path array |
| compaction after the roulette | more than `CARRY_FRACTION` of the paths ended | gathering every per-path array a second time in the bounce |
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .dispatch import put_rays

#: after the roulette the path arrays are compacted only when more than this fraction of the
#: paths ended; otherwise the ended paths' rays are traced with the others and dropped at the
#: next hit compaction (tracing a tenth more rays costs about what gathering every per-path
#: array once more does)
CARRY_FRACTION = 0.1
#: the direction the rays of ended paths are given (theirs may be NaN, which Embree must not see)
_PARKED = np.array([[0], [0], [1]], np.float32)


@dataclass(frozen=True)
class BouncePlan:
    """Which optional steps of a bounce run (True: run it)."""

    miss_shading: bool = True
    emitter_hits: bool = True
    light_choice: bool = True
    #: gather the path arrays after every step that may end paths, even when none ended
    always_compact: bool = True

    @classmethod
    def general(cls) -> "BouncePlan":
        """Every step on, whatever the scene: the reference the specialised plans must match."""
        return cls()

    @classmethod
    def for_scene(cls, scene) -> "BouncePlan":
        """The leanest plan that renders `scene` (built) exactly as the general one."""
        f = scene.features
        return cls(miss_shading=f.has_environment,
                   emitter_hits=f.n_area_lights > 0,
                   light_choice=f.n_lights > 1,
                   always_compact=False)

    def skipped(self) -> list[str]:
        """The names of the steps this plan leaves out."""
        return [f.name for f in fields(self) if not getattr(self, f.name)]

    def compact(self, keep: np.ndarray, n: int, *arrays):
        """`compact` under this plan."""
        return compact(keep, n, *arrays, always=self.always_compact)

    def carry(self, live: np.ndarray, *arrays, direction: int):
        """The per-path arrays (last axis n) for the next bounce, after the roulette, and the
        mask of their live lanes: (live (n,) bool, or None when every lane is live; arrays).

        live: (n,) bool, the paths that go on. When more than `CARRY_FRACTION` of them ended
        (or under `always_compact`), the arrays are compacted to the live paths and the mask is
        None. Otherwise they stay as they are: the ended paths' rays are traced with the others
        and dropped at the next hit compaction, which gathers the arrays anyway, so that most
        bounces gather them once instead of twice. The image is the same bit for bit: the
        ended lanes draw no numbers (every draw of a bounce follows its hit compaction).
        arrays[direction] (3, n), the rays' directions, is given a unit direction in the
        ended lanes, in place.
        """
        n = live.size
        ended = n - np.count_nonzero(live)
        if ended == 0 and not self.always_compact:
            return None, arrays
        if self.always_compact or ended > CARRY_FRACTION * n:
            return None, compact(np.flatnonzero(live), n, *arrays, always=True)
        put_rays(arrays[direction], np.flatnonzero(~live), _PARKED)
        return live, arrays


def compact(keep: np.ndarray, n: int, *arrays, always: bool = False):
    """The per-path arrays (last axis n) restricted to the paths `keep` (k,), in order.

    When no path ended (k = n) and not `always`, the arrays are returned as they are: on a
    closed scene before the roulette starts, most bounces drop nothing and the copy of every
    per-path array is saved. `keep` comes from `np.flatnonzero`, so every index is in range and
    the gather can skip numpy's bounds check (mode "clip", about twice as fast).
    """
    if not always and keep.size == n:
        return arrays
    return tuple(a.take(keep, axis=-1, mode="clip") for a in arrays)
