"""The Python protocols: mapping, calls, reprs, pickling and copies, argument types, help()
signatures and labelled eval tables."""
import copy
import pickle
import pydoc
import sys

import numpy as np
import pytest

import animcurve
from conftest import SOURCE_DIR

WALK = SOURCE_DIR / "samples" / "walk_cycle.json"
TRACKS = SOURCE_DIR / "samples" / "tracks.json"


@pytest.fixture
def walk():
    return animcurve.load(WALK)


def test_mapping_protocol(walk):
    names = [c["name"] for c in walk.to_dict()["channels"]]  # the file's own order
    assert len(walk) == len(names) == len(walk.channels)
    assert list(walk) == names == list(walk.channels)
    assert "knee_r.rotate_x" in walk and "nope" not in walk and 3 not in walk
    c = walk["knee_r.rotate_x"]
    assert isinstance(c, animcurve.Channel) and c.name == "knee_r.rotate_x"
    assert walk["knee_r.rotate_x"] is c is walk.channels["knee_r.rotate_x"]
    with pytest.raises(TypeError, match="named by str"):
        walk[0]  # pylint: disable=pointless-statement


def test_key_errors_say_did_you_mean(walk):
    for lookup in (lambda: walk["knee.rotate_x"], lambda: walk.channels["knee.rotate_x"],
                   lambda: walk.eval(channels=["knee.rotate_x"])):
        with pytest.raises(KeyError, match="did you mean 'knee_r.rotate_x'"):
            lookup()


def test_channel_is_callable(walk):
    c = walk["hips.rotate_z"]
    t = np.linspace(-1, 2, 37)
    assert c(0.3) == c.value(0.3)
    np.testing.assert_array_equal(c(t), c.value(t))


def test_reprs_say_what_a_thing_is(walk):
    assert repr(walk).startswith("<animcurve.Scene 'walk cycle': 17 channels")
    assert repr(walk["hips.rotate_z"]).startswith("<animcurve.Channel 'hips.rotate_z'")
    sampler = animcurve.Sampler(walk)
    assert repr(sampler).startswith("<animcurve.Sampler: 17 channels")
    assert repr(sampler.cursor()) == "<animcurve.Cursor: playback state of a sampler of 17 " \
                                     "channels>"
    with pytest.raises(animcurve.SceneError) as e:
        animcurve.loads('{"animcurve": 1, "duration": -1, "fps": 0, "channels": []}', "x.json")
    assert repr(e.value).startswith("SceneError('x.json: /duration: ")
    assert repr(e.value).endswith("(+1 more))")
    assert repr(walk.channels).startswith("<animcurve.ChannelMap of 17 channels: ")


def test_pickle_copy_deepcopy(walk):
    t = walk.frames()
    for other in (pickle.loads(pickle.dumps(walk)), copy.copy(walk), copy.deepcopy(walk)):
        assert other is not walk
        assert other.to_json() == walk.to_json() and other.file == walk.file
        np.testing.assert_array_equal(other.eval(t), walk.eval(t))
    # A copy is edited alone.
    other = copy.deepcopy(walk)
    other.remove_channel("foot_l.contact")
    assert "foot_l.contact" in walk and "foot_l.contact" not in other


@pytest.mark.parametrize("bad", ["0.5", b"0.5", ["0.5"], [0.1, "0.5"], np.array(["0.5"]),
                                 None, [None], {"t": 1}])
def test_strings_and_non_numbers_refused_everywhere(walk, bad):
    c = walk["hips.rotate_z"]
    sampler = animcurve.Sampler(walk)
    calls = [(lambda: c.value(bad), "t"), (lambda: c(bad), "t"),
             (lambda: c.derivative(bad), "t"), (lambda: sampler.sample(bad, sampler.cursor()), "t")]
    if bad is not None:  # eval(None) is the scene's frames
        calls += [(lambda: walk.eval(bad), "times"),
                  (lambda: sampler.sample_frames(bad, sampler.cursor()), "times")]
    for call, name in calls:
        with pytest.raises(TypeError, match=f"^{name} must be"):
            call()


def test_numbers_and_arrays_accepted_alike(walk):
    c = walk["hips.rotate_z"]
    assert c(1) == c(1.0) == c(np.float32(1.0)) == c(np.int64(1))
    np.testing.assert_array_equal(walk.eval([0, 0.5]), walk.eval(np.array([0.0, 0.5])))
    np.testing.assert_array_equal(walk.eval((0, 0.5)), walk.eval([0.0, 0.5]))


def test_check_takes_a_scene_or_a_path(walk):
    assert animcurve.check(WALK) == animcurve.check(walk)
    assert animcurve.check(str(WALK)) == animcurve.check(walk)
    with pytest.raises(animcurve.SceneError, match="cannot open"):
        animcurve.check(SOURCE_DIR / "no-such-scene.json")
    with pytest.raises(TypeError, match="scene must be a Scene or a path"):
        animcurve.check(3.0)


def test_help_shows_real_types():
    text = pydoc.render_doc(animcurve, renderer=pydoc.plaintext)
    text += pydoc.render_doc(animcurve._animcurve, renderer=pydoc.plaintext)
    words = text.replace("handles", "").split()
    assert not [w for w in words if w.startswith("handle") or w.endswith(":handle")]
    assert "t: handle" not in text and "-> object" not in text
    assert "value(self: animcurve._animcurve.Channel, t: float | numpy.ndarray)" in text
    assert "load(path: str | os.PathLike)" in text


def expected_columns(scene, times, names):
    return {n: np.array([scene[n](t) for t in times]) for n in names}


def test_eval_table_is_a_dataframe_with_pandas(walk):
    pd = pytest.importorskip("pandas")
    times = [0.0, 0.25, 0.6]
    table = walk.eval(times, channels=["knee_r.rotate_x", "hips.rotate_z"], labels=True)
    assert isinstance(table, pd.DataFrame)
    assert list(table.columns) == ["knee_r.rotate_x", "hips.rotate_z"]
    assert table.index.name == "t" and list(table.index) == times
    for name, values in expected_columns(walk, times, table.columns).items():
        np.testing.assert_array_equal(table[name].to_numpy(), values)
    full = walk.eval_table()
    assert list(full.columns) == list(walk) and len(full) == len(walk.frames())


def test_eval_table_is_a_structured_array_without_pandas(walk, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` raises ImportError
    times = [0.0, 0.25, 0.6]
    table = walk.eval_table(times, channels=["knee_r.rotate_x", "hips.rotate_z"])
    assert isinstance(table, np.ndarray)
    assert table.dtype.names == ("t", "knee_r.rotate_x", "hips.rotate_z")
    np.testing.assert_array_equal(table["t"], times)
    for name, values in expected_columns(walk, times, table.dtype.names[1:]).items():
        np.testing.assert_array_equal(table[name], values)
    with pytest.raises(ValueError, match="distinct column names"):
        walk.eval_table(times, channels=["hips.rotate_z", "hips.rotate_z"])


def test_eval_table_names_a_tracks_components():
    s = animcurve.load(TRACKS)
    table = s.eval_table([0.5], channels=["hips.translate"])
    assert list(table.columns) == s.tracks["hips.translate"]["channels"]
    np.testing.assert_array_equal(table.to_numpy(), s.eval([0.5], channels=["hips.translate"]))
