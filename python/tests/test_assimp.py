"""Files read through assimp (BVH, FBX, .x, …) as scenes of load and import_file: the tracks of
the command, the same doubles as its eval, and SceneError naming a file without animation."""
import pathlib

import numpy as np
import pytest

import animcurve
from conftest import run_cli

MODELS = pathlib.Path("/usr/share/assimp/models")
BVH = MODELS / "BVH" / "01_01.bvh"


def test_load_reads_a_bvh_file_as_the_command_does():
    s = animcurve.load(BVH)
    assert s.name == "Motion"
    assert len(s.channels) == 310
    assert list(s.channels)[:8] == [f"Hips.translation.{c}" for c in "xyz"] + \
        [f"Hips.rotation.{c}" for c in "xyzw"] + ["Hips.scale.x"]
    times = [0.0, 0.5, 1.37, 20.0]
    report = run_cli("eval", BVH, "--format", "json", "--times", ",".join(map(repr, times)),
                     "--channels", "Hips.rotation,LeftFoot.rotation")
    got = s.eval(times, channels=[f"{j}.rotation.{c}" for j in ("Hips", "LeftFoot")
                                  for c in "xyzw"])
    want = np.hstack([np.array(c["values"]) for c in report["channels"]])
    np.testing.assert_array_equal(got, want)


def test_import_file_chooses_an_animation_of_a_directx_file():
    walk = animcurve.import_file(MODELS / "X" / "Testwuson.X", "Wuson_Walk")
    assert walk.name == "Wuson_Walk"
    assert animcurve.import_file(MODELS / "X" / "Testwuson.X", "1").name == "Wuson_Walk"


def test_a_file_without_animation_raises_scene_error():
    with pytest.raises(animcurve.SceneError, match=r"spider\.fbx: the file has no animation"):
        animcurve.load(MODELS / "FBX" / "spider.fbx")
