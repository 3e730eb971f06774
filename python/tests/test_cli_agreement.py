"""Scene.eval and animcurve.check against the command's JSON on every sample: the same doubles
(eval), the same floats (eval --runtime), the same report (check --format json)."""
import json

import numpy as np
import pytest

import animcurve
from conftest import CLI_SCENES, SAMPLES, SOURCE_DIR, run_cli

SCENES = SAMPLES + CLI_SCENES
IDS = [f"{p.parent.name}/{p.name}" for p in SCENES]


def _columns(report):
    """The command's JSON entries as (name, values) columns: a track's entry ("type", an array
    per time) becomes one column per component, NAME.x, NAME.y, …"""
    for c in report["channels"]:
        if "type" in c:
            width = len(c["values"][0]) if c["values"] else 0
            for k in range(width):
                yield f'{c["name"]}.{"xyzw"[k]}', [row[k] for row in c["values"]]
        else:
            yield c["name"], c["values"]


def _names(report):
    return [name for name, _ in _columns(report)]


def _table(report):
    return np.array([values for _, values in _columns(report)], dtype=np.float64).T


@pytest.mark.parametrize("path", SCENES, ids=IDS)
def test_eval_frames_equal_the_commands_doubles(path):
    s = animcurve.load(path)
    report = run_cli("eval", path, "--format", "json")
    times = s.frames()
    np.testing.assert_array_equal(times, report["times"])
    assert _names(report) == list(s.channels)
    values = s.eval()
    assert values.dtype == np.float64 and values.shape == (len(times), len(s.channels))
    np.testing.assert_array_equal(values, _table(report))
    np.testing.assert_array_equal(s.eval(times), values)


@pytest.mark.parametrize("path", SCENES, ids=IDS)
def test_eval_given_times_and_channels(path):
    s = animcurve.load(path)
    # Every other channel, backwards (--channels cannot name one with a comma).
    names = [n for n in s.channels if "," not in n][::-2]
    times = [-0.7, 0.0, 0.123456789, s.duration / 3, s.duration, s.duration * 2.5]
    report = run_cli("eval", path, "--format", "json", "--times", ",".join(map(repr, times)),
                     "--channels", ",".join(names))
    np.testing.assert_array_equal(s.eval(times, channels=names), _table(report))
    # And each column is the channel's own value().
    for k, name in enumerate(names):
        np.testing.assert_array_equal(s.eval(times, channels=names)[:, k],
                                      s.channels[name].value(np.array(times)))


@pytest.mark.parametrize("path", SCENES, ids=IDS)
def test_eval_runtime_equals_the_commands_floats(path):
    s = animcurve.load(path)
    fps = 47.0  # frames between the scene's own
    report = run_cli("eval", path, "--format", "json", "--runtime", "--fps", fps, "--start",
                     -0.5, "--end", s.duration + 0.5)
    times = s.frames(fps=fps, start=-0.5, end=s.duration + 0.5)
    np.testing.assert_array_equal(times, report["times"])
    ours = s.eval(times, runtime=True)
    assert ours.dtype == np.float64
    theirs = _table(report)  # shortest float texts read as doubles
    in_float = np.abs(ours) <= np.finfo(np.float32).max
    # Every value the sampler gave is a float, the same float the command printed.
    np.testing.assert_array_equal(ours[in_float].astype(np.float32).astype(np.float64),
                                  ours[in_float])
    np.testing.assert_array_equal(ours[in_float].astype(np.float32),
                                  theirs[in_float].astype(np.float32))
    np.testing.assert_array_equal(ours[~in_float], theirs[~in_float])
    # And the Sampler class gives the same floats.
    sampler = animcurve.Sampler(s)
    np.testing.assert_array_equal(sampler.sample_frames(times, sampler.cursor()),
                                  ours.astype(np.float32))


def test_eval_argument_errors():
    s = animcurve.load(SAMPLES[0])
    with pytest.raises(KeyError, match="no channel"):
        s.eval([0.0], channels=["no.such.channel"])
    with pytest.raises(TypeError):
        s.eval([0.0], channels=[3])
    with pytest.raises(ValueError, match="finite"):
        s.eval([0.0, float("nan")])
    with pytest.raises(ValueError, match="finite"):
        s.eval([float("inf")], runtime=True)
    with pytest.raises(ValueError, match="one-dimensional"):
        s.eval(np.zeros((2, 2)))
    with pytest.raises(TypeError):
        s.eval(0.5)
    with pytest.raises(TypeError):
        s.eval(["a"])
    assert s.eval([], runtime=True).shape == (0, len(s.channels))
    one = next(iter(s.channels))
    assert s.eval([0.0], channels=one).shape == (1, 1)


# The glTF samples too: check reads a glTF animation as a scene.
GLTF = sorted((SOURCE_DIR / "samples").glob("*.glb")) + sorted(
    (SOURCE_DIR / "samples").glob("*.gltf"))


@pytest.mark.parametrize("path", SCENES + GLTF, ids=IDS + [p.name for p in GLTF])
@pytest.mark.parametrize("flags", [(), ("--loop",), ("--strict",), ("--loop", "--strict")],
                         ids=["plain", "loop", "strict", "loop-strict"])
def test_check_equals_the_commands_report(path, flags):
    s = animcurve.load(path)
    expected = run_cli("check", path, "--format", "json", *flags, expect=(0, 1))
    got = animcurve.check(s, loop=True if "--loop" in flags else None,
                          strict="--strict" in flags)
    assert got == expected
    # Same types too: JSON's integers are counts and segment indices only.
    assert type(got["ok"]) is bool and type(got["duration"]) is float


def test_check_loop_false_overrides_the_scene():
    looping = next(p for p in SCENES if animcurve.load(p).loop)
    report = animcurve.check(animcurve.load(looping), loop=False)
    assert report["loop"] is False
    assert all("seam" not in c for c in report["channels"])


def test_check_argument_types():
    with pytest.raises(TypeError, match="scene must be a Scene or a path"):
        animcurve.check(42)
    with pytest.raises(TypeError, match="scene must be a Scene or a path"):
        animcurve.check(b"samples/walk_cycle.json")


def test_check_warns_about_coarse_time_resolution_as_the_command_does(tmp_path):
    # ulp(1e6) is about 1.2e-10 s against a segment of 1e-6 s: worse than 1e-9 of it.
    path = tmp_path / "far.json"
    path.write_text('{"animcurve": 1, "duration": 1, "channels": ['
                    '{"name": "near", "curve": "linear", "points": [[0, 0], [1, 1]]},'
                    '{"name": "far", "curve": "linear", '
                    '"points": [[1e6, 0], [1000000.000001, 1]]}]}')
    report = animcurve.check(animcurve.load(path))
    assert report == run_cli("check", str(path), "--format", "json")
    assert [w["channel"] for w in report["warnings"]] == ["far"]
    assert report["warnings"][0]["pointer"] == "/channels/1"
    assert report["ok"] is True


def test_curve_labels_are_the_files_and_the_commands():
    # Every curve type and key-form channels: Channel.curve and check()'s "curve" say what the
    # file gives ("keys" for a key-form channel), as `check --format json` and `view` do.
    path = SOURCE_DIR / "tests" / "data" / "cli" / "curve_labels.json"
    declared = {c["name"]: ("keys" if "keys" in c else c["curve"])
                for c in json.loads(path.read_text())["channels"]}
    assert set(declared.values()) >= {"linear", "step", "bezier", "b-spline", "catmull-rom",
                                      "c2-interpolating", "hermite", "keys"}
    s = animcurve.load(path)
    assert {name: c.curve for name, c in s.channels.items()} == declared
    assert {c["name"]: c["curve"] for c in animcurve.check(s)["channels"]} == declared
    command = run_cli("check", path, "--format", "json")
    assert {c["name"]: c["curve"] for c in command["channels"]} == declared
