"""hdrfilm's crop window and pixel formats, and the perspective principal point, as Mitsuba 3
writes them: the same scene file rendered by both (mi.load_file), channel names and values
compared."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import renderer
from renderer.engine.save import save_render
from renderer.films.pixel_formats import SRGB_TO_XYZ
from renderer.scene.errors import SceneError
from renderer.scene.load_xml import load_string

FOLDER = Path(__file__).parent / "language"

try:
    import mitsuba  # noqa: F401
    HAVE_MITSUBA = True
except ImportError:
    HAVE_MITSUBA = False
needs_mitsuba = pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed")


def sky_scene(pixel_format: str, component="float32", env=True) -> str:
    sky = '<emitter type="constant"><rgb name="radiance" value="0.2, 0.5, 0.8"/></emitter>'
    return f"""<scene version="3.0.0">
      <integrator type="path"/>
      <sensor type="perspective"><float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/>
          <string name="pixel_format" value="{pixel_format}"/>
          <string name="component_format" value="{component}"/><rfilter type="box"/></film>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler></sensor>
      <shape type="sphere"><float name="radius" value="0.8"/></shape>
      {sky if env else ''}
    </scene>"""


def test_the_crop_window_is_the_image_and_keeps_the_films_field_of_view():
    scene = renderer.load_file(FOLDER / "crop_window.xml")
    cam = scene.camera
    assert (cam.width, cam.height, cam.full_width, cam.full_height) == (16, 12, 32, 24)
    assert (cam.crop_x, cam.crop_y) == (6, 4)
    assert cam.principal_point == (0.15, -0.1)
    # crop pixel (0, 0) sample (0, 0) sits at film position (6/32, 4/24) + the shift, which is
    # a fraction of the whole film (Mitsuba's rule, also with a crop window)
    film = cam.film_positions(np.array([0]), np.zeros((2, 1), np.float32))
    np.testing.assert_allclose(film[:, 0], [6 / 32 + 0.15, 4 / 24 - 0.1], rtol=1e-6)
    with pytest.raises(SceneError, match="does not fit in the 32x24 film"):
        load_string((FOLDER / "crop_window.xml").read_text().replace(
            'name="crop_width" value="16"', 'name="crop_width" value="27"'))


@needs_mitsuba
@pytest.mark.mitsuba
def test_crop_window_and_principal_point_render_like_mitsuba(request):
    from renderer.compare import assert_images_agree
    from renderer.reference import mitsuba as mt

    # exact shapes only (cubes and rectangles: the same triangles in both renderers); the
    # seeds were fixed before this version of the test was first run. Over 60 fresh seed
    # pairs at 512 spp the image-sum z against Mitsuba had mean +0.18/+0.11/+0.07 and sd
    # 0.95-0.97 per channel, none rejected: the statistic is not over-dispersed here
    mi = mt.import_mitsuba("scalar_rgb")
    path = FOLDER / "crop_window.xml"
    theirs = mt.render_chunks(mi, mi.load_file(str(path)), spp=512, chunks=16, seed=700,
                              progress=False)
    ours = renderer.render(renderer.load_file(path), spp=512, seed=701)
    assert ours.image.shape == theirs.mean.shape == (12, 16, 3)
    assert_images_agree(ours.image, ours.variance, theirs.mean, theirs.variance,
                        name="crop-window", alpha=0.01, request=request)


FORMATS = ["rgb", "rgba", "luminance", "luminance_alpha", "xyz", "xyza"]


@needs_mitsuba
@pytest.mark.mitsuba
@pytest.mark.parametrize("fmt", FORMATS)
def test_pixel_formats_are_written_as_mitsuba_writes_them(fmt, tmp_path):
    """A sphere against a constant sky: the corner pixels see only the sky, exact in both
    renderers, so the channel values there can be compared to float precision."""
    import OpenEXR

    from renderer.reference import mitsuba as mt

    mi = mt.import_mitsuba("scalar_rgb")
    text = sky_scene(fmt)
    theirs = mi.load_string(text)
    mi.render(theirs, seed=1)
    theirs.sensors()[0].film().bitmap().write(str(tmp_path / "theirs.exr"))
    scene = load_string(text)
    result = renderer.render(scene, spp=16, seed=1)
    save_render(result, tmp_path / "ours.exr", film=scene.camera.film)
    read = {}
    for who in ("ours", "theirs"):
        with OpenEXR.File(str(tmp_path / f"{who}.exr"), separate_channels=True) as f:
            read[who] = {n: np.asarray(c.pixels, np.float32) for n, c in f.channels().items()}
    extra = {"variance.R", "variance.G", "variance.B"} if fmt in ("rgb", "rgba") else set()
    assert set(read["ours"]) == set(read["theirs"]) | extra
    # the corner pixels see only the sky: exact in both
    sky = np.array([0.2, 0.5, 0.8], np.float32)
    expected = {"R": sky[0], "G": sky[1], "B": sky[2], "A": 1.0,
                **dict(zip("XYZ", SRGB_TO_XYZ @ sky))}
    for name in set(read["theirs"]):
        for who in ("ours", "theirs"):
            np.testing.assert_allclose(read[who][name][0, 0], expected[name], rtol=2e-4,
                                       err_msg=f"{who} {name}")
    # and both read back as the same colour image
    a, _ = renderer.read_exr(tmp_path / "ours.exr")
    b, _ = renderer.read_exr(tmp_path / "theirs.exr")
    np.testing.assert_allclose(a[0, 0], b[0, 0], rtol=2e-4)


@needs_mitsuba
@pytest.mark.mitsuba
def test_alpha_is_the_fraction_of_samples_that_hit_something(tmp_path):
    from renderer.reference import mitsuba as mt

    mi = mt.import_mitsuba("scalar_rgb")
    text = sky_scene("rgba", env=False)
    spp = 256
    theirs = np.array(mi.render(mi.load_string(text), spp=spp, seed=1))[..., 3]
    result = renderer.render(load_string(text), spp=spp, seed=2)
    ours = result.image[..., result.channels.index("A")]
    # per pixel a binomial fraction: the two agree to a few standard deviations
    sd = np.sqrt(np.maximum(ours * (1 - ours), 1 / spp) / spp * 2)
    assert (np.abs(ours - theirs) < 5 * sd).all()
    assert ours.min() == 0 and ours.max() == 1


def test_half_floats_when_asked_and_bad_formats_refused(tmp_path):
    import OpenEXR

    scene = load_string(sky_scene("rgb", "float16"))
    save_render(renderer.render(scene, spp=2, seed=1), tmp_path / "h.exr", film=scene.camera.film)
    with OpenEXR.File(str(tmp_path / "h.exr"), separate_channels=True) as f:
        assert f.channels()["R"].pixels.dtype == np.float16
        assert f.channels()["variance.R"].pixels.dtype == np.float32
    with pytest.raises(SceneError, match="pixel_format"):
        load_string(sky_scene("rgbw"))
    with pytest.raises(SceneError, match="component_format"):
        load_string(sky_scene("rgb", "uint32"))
