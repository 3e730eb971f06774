"""Scenes built and edited in Python: every edit goes through the C++ loader and builder."""
import json
import math

import numpy as np
import pytest

import animcurve
from conftest import SOURCE_DIR, run_cli

# The key-form example of docs/scene-format.md, written by hand.
DOOR = {
    "animcurve": 2, "name": "door", "duration": 3, "fps": 24,
    "channels": [
        {"name": "door.angle",
         "keys": [
             {"t": 0, "v": 0, "interp": "held"},
             {"t": 0.5, "v": 0, "out": {"slope": 240, "width": 0.2}},
             {"t": 1.25, "v": 90, "interp": "elastic", "ease": "out", "amplitude": 5,
              "period": 0.3, "in": "flat"},
             {"t": 2.5, "v": 85}],
         "pre": "hold", "post": "hold"},
        {"name": "light.intensity",
         "keys": [
             {"t": 0, "v": 0, "interp": "linear"},
             {"t": 1, "v": 1, "v_in": 0.2, "interp": "held-next"},
             {"t": 2, "v": 0.5, "tangent": "auto"},
             {"t": 3, "v": 0}],
         "wrap": True, "smoothing": "continuous-acceleration"},
    ],
}


def door_in_python():
    s = animcurve.Scene(duration=3, fps=24, name="door")
    s.add_channel("door.angle", keys=DOOR["channels"][0]["keys"], pre="hold", post="hold")
    s.add_channel("light.intensity", keys=DOOR["channels"][1]["keys"], wrap=True,
                  smoothing="continuous-acceleration")
    return s


def test_empty_scene_has_the_given_header():
    s = animcurve.Scene(duration=2.5, fps=24, loop=True, name="walk",
                        extras={"units": {"rotate": "deg"}})
    assert (s.duration, s.fps, s.loop, s.name) == (2.5, 24, True, "walk")
    assert s.extras == {"units": {"rotate": "deg"}}
    assert len(s) == 0 and list(s) == []
    assert animcurve.loads(s.to_json()).to_json() == s.to_json()


def test_scene_header_refused_by_the_loader():
    with pytest.raises(animcurve.SceneError) as e:
        animcurve.Scene(duration=-1)
    assert e.value.where == "/duration"
    with pytest.raises(animcurve.SceneError) as e:
        animcurve.Scene(fps=math.inf)
    assert e.value.where == "/fps"


def test_keys_built_in_python_equal_the_documented_file():
    s = door_in_python()
    assert s.to_json() == animcurve.loads(json.dumps(DOOR)).to_json()
    t = np.linspace(-1, 4, 101)
    np.testing.assert_array_equal(s.eval(t), animcurve.loads(json.dumps(DOOR)).eval(t))
    # The keys hold their values: the held key, the elastic key's value at its time.
    assert s["door.angle"](0.25) == 0.0
    assert s["door.angle"](1.25) == 90.0
    assert s["light.intensity"](1.0) == 1.0


def test_curve_channels_with_every_option(tmp_path):
    s = animcurve.Scene(duration=2)
    s.add_channel("a.line", curve="linear", points=[(0, 0), (2, 4)], pre="linear",
                  post="linear")
    s.add_channel("a.cr", curve="catmull-rom", points=np.array([[0, 0], [1, 1], [2, 0]]),
                  tension=0.3)
    s.add_channel("a.h", curve="hermite", points=[(0, 0), (1, 1), (2, 0)], slopes=[0, 0, 0])
    s.add_channel("a.w", curve="c2-interpolating", points=[(0, 0), (1, 1)], wrap=True,
                  regression="keep-ratio")
    assert s["a.line"](1.0) == 2.0 and s["a.line"](3.0) == 6.0  # the line through (0,0), (2,4)
    assert s["a.cr"](1.0) == 1.0  # interpolates its points
    assert s["a.h"].derivative(1.0) == 0.0  # the explicit slope
    assert s["a.w"](0.5) == pytest.approx(s["a.w"](2.5))  # wraps with the duration
    path = tmp_path / "s.json"
    s.save(path)
    back = animcurve.load(path)
    assert back.to_json() == s.to_json()
    assert run_cli("eval", path, "--format", "json") is not None  # the command reads it


def test_tracks():
    s = animcurve.Scene(duration=1)
    first = s.add_channel("hips.translate", type="vec3",
                          keys=[{"t": 0, "v": [0, 1, 0], "interp": "linear"},
                                {"t": 1, "v": [2, 1, 4]}])
    s.add_channel("hips.uv", type="vec2", keys=[{"t": 0, "v": [0, 0]}, {"t": 1, "v": [1, 1]}])
    s.add_channel("hips.c", type="vec4", keys=[{"t": 0, "v": [0, 0, 0, 1]}])
    half = math.sqrt(0.5)
    s.add_channel("hips.rotate", type="quat",
                  keys=[{"t": 0, "v": [0, 0, 0, 1], "interp": "linear"},
                        {"t": 1, "v": [0, half, 0, half]}])
    assert first.name == "hips.translate.x"
    assert s.tracks["hips.translate"]["type"] == "vec3"
    assert s.tracks["hips.rotate"]["channels"] == [f"hips.rotate.{c}" for c in "xyzw"]
    row = s.eval([0.5], channels=["hips.translate"])[0]
    np.testing.assert_array_equal(row, [1, 1, 2])  # linear halfway
    q = s.eval([0.5], channels=["hips.rotate"])[0]
    assert np.dot(q, q) == pytest.approx(1.0)  # a quaternion track evaluates normalised


def test_edit_keys_through_channel_spec():
    s = door_in_python()
    spec = s.channel_spec("door.angle")
    assert spec["keys"][3]["v"] == 85
    spec["keys"][3]["v"] = 80
    spec["keys"].append({"t": 3, "v": 70})
    s.set_channel("door.angle", spec)
    assert s["door.angle"](2.5) == 80.0
    assert s["door.angle"](3.0) == 70.0
    assert s["door.angle"](10.0) == 70.0  # post hold kept


def test_invalid_edit_raises_located_errors_and_keeps_the_scene():
    s = door_in_python()
    before = s.to_json()
    channel = s["door.angle"]
    spec = s.channel_spec("door.angle")
    spec["keys"][2]["t"] = 0.25  # before the previous key
    with pytest.raises(animcurve.SceneError) as e:
        s.set_channel("door.angle", spec)
    assert e.value.where == "/channels/0/keys/2/t"
    assert s.to_json() == before and s["door.angle"] is channel
    spec = s.channel_spec("door.angle")
    spec["keys"][0]["ease"] = "in"  # not an easing key
    with pytest.raises(animcurve.SceneError) as e:
        s.set_channel("door.angle", spec)
    assert e.value.where.startswith("/channels/0/keys/0")
    with pytest.raises(animcurve.SceneError):
        s.add_channel("x", curve="spline", points=[(0, 0)])
    with pytest.raises(animcurve.SceneError):
        s.fps = 0
    with pytest.raises(animcurve.SceneError):
        with s.edit() as data:
            data["channels"][1]["keys"][0]["t"] = math.nan
    assert s.to_json() == before
    with pytest.raises(animcurve.SceneError) as e:
        with s.edit() as data:
            data["channels"][1]["keys"][0]["t"] = math.nan
    assert e.value.where == "/channels/1/keys/0/t"


def test_add_rename_remove_and_header_edits():
    s = door_in_python()
    with pytest.raises(ValueError, match="already has a channel 'door.angle'"):
        s.add_channel("door.angle", curve="linear", points=[(0, 0), (1, 1)])
    s.add_channel("a.first", curve="step", points=[(0, 1), (1, 2)], index=0)
    assert list(s) == ["a.first", "door.angle", "light.intensity"]
    s.rename_channel("a.first", "a.renamed")
    assert list(s) == ["a.renamed", "door.angle", "light.intensity"]
    assert s["a.renamed"](0.5) == 1.0
    s.remove_channel("a.renamed")
    assert list(s) == ["door.angle", "light.intensity"]
    with pytest.raises(KeyError, match="did you mean 'door.angle'"):
        s.remove_channel("door.angel")
    s.duration = 4
    s.loop = True
    s.name = "door 2"
    assert (s.duration, s.loop, s.name) == (4, True, "door 2")
    # The wrapped channel's period is the scene's duration.
    assert s["light.intensity"].period == 4
    with s.edit() as data:
        data["channels"][0]["keys"][0]["v"] = -5
    assert s["door.angle"](0.0) == -5.0


def test_track_components_are_edited_through_their_track():
    s = animcurve.load(SOURCE_DIR / "samples" / "tracks.json")
    with pytest.raises(KeyError, match="component of the track 'hips.translate'"):
        s.channel_spec("hips.translate.x")
    spec = s.channel_spec("hips.translate")
    spec["keys"][0]["v"] = [1, 2, 3]
    s.set_channel("hips.translate", spec)
    np.testing.assert_array_equal(s.eval([0.0], channels=["hips.translate"])[0], [1, 2, 3])


def test_export_import_plot_view_match_the_command(tmp_path):
    sample = SOURCE_DIR / "samples" / "tracks.json"
    s = animcurve.load(sample)
    written = animcurve.export(s, tmp_path / "py.glb")
    assert written == ["hips.translation", "hips.rotation"]
    run_cli_files(tmp_path, "export", sample, "-o", tmp_path / "cli.glb")
    assert (tmp_path / "py.glb").read_bytes() == (tmp_path / "cli.glb").read_bytes()
    assert (tmp_path / "py.glb").read_bytes()[:4] == b"glTF"
    back = animcurve.import_file(tmp_path / "py.glb")
    assert set(back.tracks) == {"hips.translation", "hips.rotation"}
    keys = s.channel_spec("hips.translate")["keys"]
    for key in keys:  # the glTF keeps the key values (float precision)
        np.testing.assert_allclose(back.eval([key["t"]], channels=["hips.translation"])[0],
                                   key["v"], atol=1e-6)
    animcurve.plot(s, tmp_path / "py.svg")
    run_cli_files(tmp_path, "plot", sample, "-o", tmp_path / "cli.svg")
    assert (tmp_path / "py.svg").read_bytes() == (tmp_path / "cli.svg").read_bytes()
    animcurve.view(s, tmp_path / "py.html")
    run_cli_files(tmp_path, "view", sample, "-o", tmp_path / "cli.html")
    assert (tmp_path / "py.html").read_bytes() == (tmp_path / "cli.html").read_bytes()
    animcurve.plot(s, tmp_path / "one.svg", channels=["hips.translate.x"], start=0, end=1,
                   overlay=True)
    assert "hips.translate.x" in (tmp_path / "one.svg").read_text()


def test_export_and_import_maya_anim_match_the_command(tmp_path):
    sample = SOURCE_DIR / "samples" / "walk_cycle.json"
    s = animcurve.load(sample)
    written = animcurve.export(s, tmp_path / "py.anim")
    assert "hips.rotate_z" in written and len(written) == 17
    run_cli_files(tmp_path, "export", sample, "-o", tmp_path / "cli.anim")
    assert (tmp_path / "py.anim").read_bytes() == (tmp_path / "cli.anim").read_bytes()
    back = animcurve.import_file(tmp_path / "py.anim")
    times = [k / 30 for k in range(31)]
    np.testing.assert_allclose(back.eval(times, channels=["hips.rotate_z"]),
                               s.eval(times, channels=["hips.rotate_z"]), rtol=0, atol=1e-10)


def test_file_writer_errors(tmp_path):
    s = animcurve.load(SOURCE_DIR / "samples" / "tracks.json")
    with pytest.raises(ValueError, match=".gltf, .glb or .anim"):
        animcurve.export(s, tmp_path / "x.txt")
    with pytest.raises(ValueError, match="rotation_order"):
        animcurve.export(s, tmp_path / "x.glb", rotation_order="abc")
    with pytest.raises(KeyError, match="no channel 'hips.translat'"):
        animcurve.plot(s, tmp_path / "x.svg", channels=["hips.translat"])
    with pytest.raises(ValueError, match="after start"):
        animcurve.plot(s, tmp_path / "x.svg", start=1, end=0)
    with pytest.raises(ValueError, match="too small"):
        animcurve.plot(s, tmp_path / "x.svg", height=10)
    with pytest.raises(OSError):
        animcurve.view(s, tmp_path / "no" / "x.html")
    with pytest.raises(ValueError, match="not a glTF file"):
        animcurve.import_file(SOURCE_DIR / "samples" / "tracks.json")
    (tmp_path / "bad.gltf").write_text('{"asset": {"version": "2.0"}, "animations": 3}')
    with pytest.raises(animcurve.SceneError):
        animcurve.import_file(tmp_path / "bad.gltf")


def run_cli_files(tmp_path, *args):
    import subprocess
    from conftest import cli_path
    done = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True,
                          check=False, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
