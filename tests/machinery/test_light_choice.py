"""Choosing one of many lights: the guessed bin of a uniform choice, and the guided bin of a
choice in proportion to power, are the binary search's bin, bit for bit, at the bin edges too
(`light_sampler.guessed_bin`, `light_sampler.guided_bin`, `LightSampler.choose`)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import renderer
from renderer.integrators.light_sampler import (GUIDE_STEPS, LightSampler, guessed_bin, guide_table,
                                                guided_bin)

#: 120 small area lights of two triangles each
MANY_LIGHTS = Path(__file__).resolve().parents[2] / "reference" / "scenes" / "many-lights.xml"


def _searched(cdf, u):
    return np.minimum(np.searchsorted(cdf, u, side="right"), cdf.size - 1)


def _edges(cdf):
    return np.concatenate([[-np.inf], cdf[:-1]]), np.concatenate([cdf[:-1], [np.inf]])


def _near_edges(cdf, rng):
    """Uniform numbers in [0, 1), with each inner edge's float32 value and its neighbours."""
    c = cdf[:-1].astype(np.float32)
    u = np.concatenate([rng.random(20000, dtype=np.float32), c, np.nextafter(c, 0),
                        np.nextafter(c, 1), np.float32([0, 1 - 2 ** -24])])
    return u[(u >= 0) & (u < 1)]


@pytest.mark.parametrize("n", [1, 2, 3, 10, 120, 1000])
def test_a_uniform_choice_finds_the_searched_bin(n):
    cdf = np.cumsum(np.full(n, 1 / n))
    cdf /= cdf[-1]
    u = _near_edges(cdf, np.random.default_rng(n))
    chosen = guessed_bin(u, *_edges(cdf))
    assert chosen.dtype == np.intp
    np.testing.assert_array_equal(chosen, _searched(cdf, u))


def test_a_guess_one_bin_off_either_way_is_corrected():
    # edges moved by less than a bin from i/4 (exact in float32): the guess ⌊4u⌋ is one too
    # high in 0.25 … 0.3125 and 0.75 … 0.8125, one too low in 0.4375 … 0.5; 0.4375 lies
    # exactly on an edge
    cdf = np.array([0.3125, 0.4375, 0.8125, 1.0])
    u = np.concatenate([_near_edges(cdf, np.random.default_rng(5)),
                        np.float32([0.4375, 0.3125, 0.8125, 0.26, 0.45, 0.77])])
    guess = np.minimum((u * np.float32(4)).astype(np.intp), 3)
    truth = _searched(cdf, u)
    assert (guess < truth).any() and (guess > truth).any()
    np.testing.assert_array_equal(guessed_bin(u, *_edges(cdf)), truth)


@pytest.mark.parametrize("selection", ["uniform", "power"])
def test_the_light_sampler_chooses_as_the_search_of_its_cdf(selection):
    scene = renderer.load_file(str(MANY_LIGHTS), resx=4, resy=4).build()
    lights = LightSampler(scene, selection)
    assert lights.guessed == (selection == "uniform")
    assert (lights.guide is not None) == (selection == "power")
    u = _near_edges(lights.cdf, np.random.default_rng(11))
    np.testing.assert_array_equal(lights.choose(u), _searched(lights.cdf, u))


def _power_cdf(power):
    cdf = np.cumsum(power / power.sum())
    cdf /= cdf[-1]
    return cdf


@pytest.mark.parametrize("n", [1, 2, 3, 7, 120, 1000])
def test_a_guided_choice_finds_the_searched_bin(n):
    # powers over two decades, one in twenty zero (empty bins: repeated edges)
    rng = np.random.default_rng(100 + n)
    power = 10.0 ** rng.uniform(-1, 1, n)
    power[rng.random(n) < 0.05] = 0
    power[0] = max(power[0], 1.0)
    cdf = _power_cdf(power)
    lower, upper = _edges(cdf)
    guide = guide_table(upper)
    assert guide is not None and guide[1] <= GUIDE_STEPS
    u = _near_edges(cdf, rng)
    chosen = guided_bin(u, upper, *guide)
    assert chosen.dtype == np.intp
    np.testing.assert_array_equal(chosen, _searched(cdf, u))


def test_a_guided_choice_takes_every_step_of_a_full_cell():
    # five bins: the guide's 16 cells are 1/16 wide, and the first holds three inner edges
    # (0.01, 0.02, 0.03): a number near 0.06 needs all three steps from the cell's first bin
    cdf = np.array([0.01, 0.02, 0.03, 0.5, 1.0])
    upper = _edges(cdf)[1]
    first, steps = guide_table(upper)
    assert first.size == 16 and steps == 3
    u = np.concatenate([_near_edges(cdf, np.random.default_rng(3)), np.float32([0.06, 0.031])])
    np.testing.assert_array_equal(guided_bin(u, upper, first, steps), _searched(cdf, u))


def test_a_cell_too_full_for_the_guide_falls_back_to_the_search():
    # 1000 bins of nearly no power inside one cell of even the finest guide
    power = np.concatenate([np.full(1000, 1e-12), [1.0]])
    upper = _edges(_power_cdf(power))[1]
    assert guide_table(upper) is None
