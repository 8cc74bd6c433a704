"""Which sampler a command-line render uses, and that it says so: `--sampler` wins, else the
scene's `<sampler>` (its type, seed and options), else our best (`samplers.BEST`) for a scene
that names none."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

import renderer
from renderer import cli
from renderer.samplers import BEST, MITSUBA_DEFAULT

CORNELL = Path(renderer.__file__).parent / "scenes" / "cornell-box.xml"
SAMPLER = re.compile(r"<sampler type=\"independent\">.*?</sampler>", re.S)


def _scene_file(tmp_path, sampler_xml: str) -> str:
    text = CORNELL.read_text()
    assert SAMPLER.search(text), "the built-in Cornell box no longer names its sampler"
    path = tmp_path / "scene.xml"
    path.write_text(SAMPLER.sub(sampler_xml, text))
    return str(path)


def _said(capsys, *args) -> str:
    assert cli.main(["render", *args, "-D", "res=8", "-D", "spp=4", "--quiet"]) == 0
    line = [s for s in capsys.readouterr().out.splitlines() if s.startswith("sampler: ")]
    assert len(line) == 1
    return line[0]


def test_a_scene_that_names_no_sampler_gets_ours_and_the_cli_says_so(tmp_path, capsys):
    assert BEST != MITSUBA_DEFAULT
    scene = _scene_file(tmp_path, "")
    said = _said(capsys, scene, "--out", str(tmp_path / "a"))
    assert said.startswith(f"sampler: {BEST}, 4 spp (") and "the scene names none" in said
    # one randomisation, whose variance comes from the blocks of the sequence, and says so
    assert said.endswith("variance of the pixel mean: from 4 blocks of 1 sample of the "
                         "sequence (conservative)")
    image, _ = renderer.read_exr(tmp_path / "a.exr")
    assert image.shape[:2] == (8, 8)


def test_an_spp_override_does_not_name_a_sampler(tmp_path, capsys):
    """`-D spp=N` on a file without `$spp` or a `<sampler>` makes the loader add an independent
    sampler with that count (as `load_file(path, spp=N)` does); the scene still names none."""
    text = re.sub(r'<default name="spp"[^>]*/>', "", SAMPLER.sub("", CORNELL.read_text()))
    assert "$spp" not in text and "<sampler" not in text
    path = tmp_path / "scene.xml"
    path.write_text(text)
    loaded = renderer.load_file(str(path), res=8, spp=9)
    assert loaded.camera.sampler.implied and loaded.spp == 9
    assert renderer.load_file(str(CORNELL), res=8).camera.sampler.implied is False
    said = _said(capsys, str(path), "--out", str(tmp_path / "d"))
    assert said.startswith(f"sampler: {BEST}, 4 spp") and "the scene names none" in said


def test_a_scene_that_names_a_sampler_gets_it(tmp_path, capsys):
    scene = _scene_file(tmp_path, '<sampler type="multijitter"><integer name="sample_count" '
                                  'value="$spp"/></sampler>')
    said = _said(capsys, scene, "--out", str(tmp_path / "b"))
    assert said.startswith("sampler: multijitter, 4 spp") and "the scene's <sampler>" in said


def test_the_command_line_sampler_wins(tmp_path, capsys):
    said = _said(capsys, "--sampler", "stratified", "--out", str(tmp_path / "c"))
    assert said.startswith("sampler: stratified, 4 spp") and "from --sampler" in said


def test_the_scenes_sampler_keeps_its_seed_and_options():
    scene = renderer.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "film": {"type": "hdrfilm", "width": 4, "height": 4},
                   "sampler": {"type": "multijitter", "sample_count": 9, "seed": 7,
                               "jitter": False}},
        "light": {"type": "constant"}})
    sampler, said = cli.choose_sampler(scene, None, 9, None)
    assert (sampler.name, sampler.seed, sampler.jitter, sampler.sample_count) == \
        ("multijitter", 7, False, 9)
    other, _ = cli.choose_sampler(scene, "stratified", 9, None)
    assert other.name == "stratified" and other.seed == 0
    none = renderer.load_dict({"type": "scene", "sensor": {"type": "perspective"},
                               "light": {"type": "constant"}})
    best, said = cli.choose_sampler(none, None, 8, None)
    assert best.name == BEST and "the scene names none" in said


