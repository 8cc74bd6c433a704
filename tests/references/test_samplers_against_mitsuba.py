"""Every sampler renders the same expected image: path_mis on the Cornell box against Mitsuba.

With K = 4 randomisations per pixel the variance layer is estimated from the spread of the four
means (the samples of a correlated sampler are not independent), and the statistical image test
(`renderer.verify.metrics.image_z_test`) judges our render against the 8192-spp reference at
α = 0.01, Šidák-corrected over the samplers. A sampler whose numbers were not uniform, or whose
dimensions were correlated with each other, would bias the image and fail here.
"""
from __future__ import annotations

import warnings

import pytest

import renderer
from renderer.compare import assert_images_agree
from renderer.reference import load_reference
from renderer.samplers import make_sampler
from renderer.verify import sidak

SAMPLERS = ["sobol", "stratified", pytest.param("multijitter", marks=pytest.mark.slow),
            pytest.param("orthogonal", marks=pytest.mark.slow),
            pytest.param("ldsampler", marks=pytest.mark.slow)]
ALPHA = sidak(0.01, len(SAMPLERS))


@pytest.mark.chapter(3)
@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("name", SAMPLERS)
def test_sampler_renders_mitsubas_cornell_box(name, request):
    ref = load_reference("cornell-box")
    scene = ref.scene()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")              # spp rounding
        sampler = make_sampler(name, 32, randomizations=4)
    result = renderer.render(scene, seed=21, integrator="path_mis", sampler=sampler)
    assert result.stats["honest_variance"]
    assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                        name=request.node.name, alpha=ALPHA, request=request)
