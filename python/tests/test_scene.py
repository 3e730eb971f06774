"""Scenes: load, loads, their properties, the channel mapping, errors, save and to_json."""
import collections.abc
import json
import pathlib
import subprocess
from fractions import Fraction

import numpy as np
import pytest

import animcurve
from conftest import SAMPLES, SOURCE_DIR, cli_path

PENDULUM = SOURCE_DIR / "samples" / "pendulum.json"
BAD = SOURCE_DIR / "tests" / "data" / "bad"

SMALL = """{"animcurve": 1, "name": "small", "duration": 2, "fps": 24, "loop": false,
 "extras": {"author": "me", "n": [1, 2]},
 "channels": [
  {"name": "b.ramp", "curve": "linear", "points": [[0, 0], [2, 4]]},
  {"name": "a.step", "curve": "step", "points": [[0, 1], [1, 3]]}]}"""


def test_loads_properties():
    s = animcurve.loads(SMALL)
    assert isinstance(s, animcurve.Scene)
    assert (s.name, s.duration, s.fps, s.loop, s.version) == ("small", 2.0, 24.0, False, 1)
    assert s.file == "<string>"
    assert s.extras == {"author": "me", "n": [1, 2]}
    assert "small" in repr(s)


def test_loads_bytes_and_file_name():
    s = animcurve.loads(SMALL.encode(), file="mine.json")
    assert s.file == "mine.json"
    assert animcurve.loads('{"animcurve": 1, "duration": 1, "channels": []}').extras is None


def test_loads_rejects_other_types():
    with pytest.raises(TypeError):
        animcurve.loads(12)


def test_channels_mapping_in_file_order_and_read_only():
    s = animcurve.loads(SMALL)
    assert isinstance(s.channels, collections.abc.Mapping)
    assert list(s.channels) == ["b.ramp", "a.step"]  # file order, not sorted
    assert s.channels["b.ramp"] is s.channels["b.ramp"]
    with pytest.raises(TypeError):
        s.channels["x"] = s.channels["b.ramp"]  # type: ignore[index]
    with pytest.raises(KeyError):
        s.channels["nope"]  # pylint: disable=pointless-statement


def test_channel_outlives_scene():
    c = animcurve.loads(SMALL).channels["b.ramp"]
    assert c.value(1.0) == 2.0  # the line through (0, 0) and (2, 4)


def test_load_path_and_pathlike():
    s = animcurve.load(PENDULUM)
    assert s.file == str(PENDULUM)
    s2 = animcurve.load(str(PENDULUM))
    assert list(s2.channels) == list(s.channels)
    with pytest.raises(TypeError):
        animcurve.load(3.5)


def test_load_missing_file_is_scene_error(tmp_path):
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.load(tmp_path / "absent.json")
    assert len(info.value.errors) == 1
    assert info.value.errors[0].file == str(tmp_path / "absent.json")
    assert info.value.errors[0].kind == "io"
    assert info.value.kind == "io"


def test_scene_error_is_value_error_with_located_errors():
    with pytest.raises(ValueError) as info:
        animcurve.loads('{"animcurve": 1,\n "duration": 1,\n "channels": [}', file="x.json")
    e = info.value
    assert isinstance(e, animcurve.SceneError)
    (err,) = e.errors
    assert isinstance(err, animcurve.LocatedError)
    assert (err.kind, err.file, err.line, err.where) == ("syntax", "x.json", 3, "")
    assert err.column > 0
    assert str(e) == err.format() == f"x.json:3:{err.column}: {err.message}"
    d = err.as_dict()
    assert d == {"kind": "syntax", "file": "x.json", "line": 3, "column": err.column,
                 "where": "", "pointer": "", "message": err.message}


def test_scene_error_carries_its_first_errors_shape():
    text = json.dumps({"animcurve": 1, "duration": 1, "channels": [
        {"name": "a", "curve": "linear", "points": [[0, 0], [1, 1], [0.5, 2]]}]})
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.loads(text, file="o.json")
    e = info.value
    (err,) = e.errors
    # Building refuses the key order; the kind is the channel's, the place the file's.
    assert (err.kind, err.where, err.line, err.column) == ("order", "/channels/0/points/2", 0, 0)
    assert err.pointer == err.where
    assert (e.kind, e.file, e.line, e.column, e.where, e.message) == (
        err.kind, err.file, err.line, err.column, err.where, err.message)
    assert "strictly increasing t" in e.message


def test_scene_error_pointer_and_several_messages():
    text = json.dumps({"animcurve": 1, "duration": -1, "channels": [
        {"name": "a", "curve": "linaer", "points": [[0, 0], [1, 1]]}]})
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.loads(text, file="f.json")
    pointers = [e.pointer for e in info.value.errors]
    assert pointers == ["/duration", "/channels/0/curve"]
    assert 'did you mean "linear"' in info.value.errors[1].message
    assert str(info.value).splitlines() == [e.format() for e in info.value.errors]
    assert str(info.value).splitlines()[0].startswith("f.json: /duration: ")


def _bad_cases():
    expected = json.loads((BAD / "expected.json").read_text())
    return sorted(expected.items())


@pytest.mark.parametrize("name,case", _bad_cases(), ids=[n for n, _ in _bad_cases()])
def test_every_bad_input_raises_located_scene_error(name, case, tmp_path):
    path = BAD / name
    if "generate" in case:
        g = case["generate"]
        path = tmp_path / name
        path.write_text(g["prefix"] + g["repeat"] * g["count"] + g["suffix"])
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.load(path)
    errors = info.value.errors
    assert errors

    def place(e):
        return f"{e.line}:{e.column}" if e.line else e.where

    assert any(case["message"] in e.message and place(e) == case["where"]
               and e.kind == case["kind"] for e in errors), \
        [(e.kind, e.format()) for e in errors]
    # The same lines the command prints on standard error.
    done = subprocess.run([cli_path(), "check", str(path)], capture_output=True, text=True,
                          check=False)
    assert done.returncode == case["exit"]
    assert str(info.value) == done.stderr.rstrip("\n")


def test_frames_of_a_long_range_gain_no_frame_past_the_end():
    # At 30 fps, end 166666.66653 lies 0.0041 frames before frame 5,000,000, more than the
    # thousandth of a frame the rounding tolerance allows: frames k = 0 … 4,999,999, as
    # `animcurve eval` lists them (tests/cli/eval_test.cpp).
    end = 166666.66653
    assert Fraction(5_000_000, 30) - Fraction(end) > Fraction(1, 1000 * 30)
    f = animcurve.load(PENDULUM).frames(fps=30, end=end)
    assert len(f) == 5_000_000
    assert f[-1] == 4_999_999 / 30 and f[-1] <= end


def test_frames_refused_beyond_the_limit_count_as_the_command_does():
    # Three times that range: 15,000,000 frames, in Python's error and the command's.
    s = animcurve.load(PENDULUM)
    with pytest.raises(ValueError, match=r"^frames\(\): (\S+) frames; at most") as info:
        s.frames(fps=30, end=499999.99959)
    assert float(str(info.value).split()[1]) == 15_000_000
    done = subprocess.run([cli_path(), "eval", str(PENDULUM), "--fps", "30", "--end",
                           "499999.99959"], capture_output=True, text=True, check=False)
    assert done.returncode == 2
    assert "is 15000000 frames; at most 10000000 " in done.stderr


def test_frames_like_the_command():
    s = animcurve.load(PENDULUM)
    f = s.frames()
    assert f.dtype == np.float64
    assert f[0] == 0.0
    assert len(f) == round(s.duration * s.fps) + 1
    np.testing.assert_array_equal(s.frames(fps=10, start=0.5, end=1.0),
                                  [0.5 + k / 10 for k in range(6)])
    with pytest.raises(ValueError):
        s.frames(fps=0)
    with pytest.raises(ValueError):
        s.frames(start=2, end=1)
    with pytest.raises(ValueError):
        s.frames(fps=float("nan"))


@pytest.mark.parametrize("path", SAMPLES, ids=[p.name for p in SAMPLES])
def test_to_json_round_trips(path, tmp_path):
    s = animcurve.load(path)
    text = s.to_json()
    again = animcurve.loads(text)
    assert again.to_json() == text
    assert list(again.channels) == list(s.channels)
    t = np.linspace(-1.0, s.duration + 1.0, 97)
    np.testing.assert_array_equal(again.eval(t), s.eval(t))
    out = tmp_path / "saved.json"
    s.save(out)
    assert out.read_text(encoding="utf-8") == text
    s.save(str(out))
    assert animcurve.load(out).to_json() == text


def test_save_to_unwritable_path_raises_oserror(tmp_path):
    s = animcurve.loads(SMALL)
    with pytest.raises(OSError):
        s.save(tmp_path / "no" / "such" / "dir.json")


def test_version():
    assert isinstance(animcurve.__version__, str) and animcurve.__version__.count(".") == 2
    assert pathlib.Path(animcurve.__file__).name == "__init__.py"


TRACKS = SOURCE_DIR / "samples" / "tracks.json"


def test_tracks_are_their_component_channels():
    s = animcurve.load(TRACKS)
    assert dict(s.tracks) == {
        "hips.translate": {"type": "vec3",
                           "channels": ["hips.translate.x", "hips.translate.y", "hips.translate.z"]},
        "hips.rotate": {"type": "quat", "channels": [f"hips.rotate.{c}" for c in "xyzw"]},
    }
    assert list(s.channels)[:7] == s.tracks["hips.translate"]["channels"] + s.tracks["hips.rotate"]["channels"]
    # A track's name picks its components, in order.
    t = [0.0, 0.25, 0.75, 1.25]
    np.testing.assert_array_equal(s.eval(t, channels="hips.translate"),
                                  s.eval(t, channels=s.tracks["hips.translate"]["channels"]))
    # vec3 linear: the lerp of the keys, written out (0 → 0.5 s: [0, 0.9, 0] → [0.5, 1.0, 0.2]).
    np.testing.assert_allclose(s.eval([0.25], channels="hips.translate")[0], [0.25, 0.95, 0.1],
                               rtol=0, atol=1e-15)


def test_quaternion_tracks_evaluate_normalised_and_by_slerp():
    s = animcurve.load(TRACKS)
    t = np.linspace(-0.5, 2.5, 61)
    for runtime in (False, True):
        q = s.eval(t, channels="hips.rotate", runtime=runtime)
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, rtol=0,
                                   atol=1e-6 if runtime else 1e-12)
    # Halfway between the identity and 30° about y, slerp gives 15° about y.
    half = np.radians(15) / 2
    np.testing.assert_allclose(s.eval([0.25], channels="hips.rotate")[0],
                               [0, np.sin(half), 0, np.cos(half)], rtol=0, atol=1e-12)
