"""Every sampler renders the same expected image: path_mis on the Cornell box against Mitsuba.

With K = 4 randomisations per pixel the variance layer is estimated from the spread of the four
means (the samples of a correlated sampler are not independent); sobol renders its default, one
randomisation, whose variance comes from the spread of its four blocks' means. The statistical
image test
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
#: sobol's block variance in compare: renders of fixed seeds, image z-test at α_test
CALIBRATION_SEEDS = range(7000, 7040)
CALIBRATION_ALPHA = 0.1
CALIBRATED = ["cornell-box", "glossy-box", "many-lights"]
ALPHA = sidak(0.01, len(SAMPLERS) + 2 * len(CALIBRATED))


@pytest.mark.chapter(3)
@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("name", SAMPLERS)
def test_sampler_renders_mitsubas_cornell_box(name, request):
    ref = load_reference("cornell-box")
    scene = ref.scene()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")              # spp rounding
        sampler = make_sampler(name, 32, randomizations=1 if name == "sobol" else 4)
    result = renderer.render(scene, seed=21, integrator="path_mis", sampler=sampler)
    assert result.stats["honest_variance"]
    assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                        name=request.node.name, alpha=ALPHA, request=request)


@pytest.mark.slow
@pytest.mark.chapter(3)
@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("reference", CALIBRATED)
def test_compare_stays_calibrated_with_sobols_blocks_on_mitsubas_references(reference):
    """40 renders at fixed seeds (32 spp, sobol's default: one randomisation, four blocks of 8)
    compared with the reference at α_test = 0.1: rejected at most as Binomial(40, 0.1) allows
    (one-sided binomial test; the 95 % interval in the message). With variance layers a quarter
    of ours (an anti-conservative estimate) the same renders are rejected more often: the
    count can fail. The Cornell box (128²), and the glossy and many-light bench scenes (64²)."""
    from scipy import stats

    from renderer.compare import compare_images

    ref = load_reference(reference)
    scene = ref.scene()
    rejected = under = 0
    for seed in CALIBRATION_SEEDS:
        r = renderer.render(scene, spp=32, seed=seed, integrator="path_mis",
                            sampler=make_sampler("sobol", 32))
        assert r.stats["variance"].startswith("from 4 blocks")
        for scale in (1, 0.25):
            agree = compare_images(r.image, r.variance * scale, ref.image, ref.variance,
                                   alpha=CALIBRATION_ALPHA)[0]
            rejected += scale == 1 and not agree
            under += scale != 1 and not agree
    T = len(CALIBRATION_SEEDS)
    test = stats.binomtest(rejected, T, CALIBRATION_ALPHA, alternative="greater")
    ci = test.proportion_ci(0.95, method="exact")
    assert test.pvalue >= ALPHA, f"{rejected} of {T} correct renders rejected at α = " \
        f"{CALIBRATION_ALPHA} (95 % interval {ci.low:.3f}–{ci.high:.3f}, p = {test.pvalue:.3g})"
    p_under = stats.binomtest(under, T, CALIBRATION_ALPHA, alternative="greater").pvalue
    assert p_under < ALPHA, f"a quarter of the variance: only {under} of {T} renders rejected"
