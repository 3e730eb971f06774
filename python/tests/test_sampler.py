"""The runtime Sampler: sampling into caller-owned float32 arrays, cursors, errors."""
import threading

import numpy as np
import pytest

import animcurve
from conftest import SOURCE_DIR

WALK = SOURCE_DIR / "samples" / "walk_cycle.json"


@pytest.fixture(name="scene")
def fixture_scene():
    return animcurve.load(WALK)


def test_sample_into_out_without_copy(scene):
    sampler = animcurve.Sampler(scene)
    assert sampler.channel_count == len(scene.channels)
    assert sampler.channel_names == list(scene.channels)
    assert sampler.kernel in ("avx512", "avx2", "portable")
    assert sampler.memory_bytes > 0 and 0 <= sampler.fit_error < 1e-5
    cursor = sampler.cursor()
    out = np.full(sampler.channel_count, np.nan, dtype=np.float32)
    address = out.ctypes.data
    got = sampler.sample(0.4, cursor, out)
    assert got is out and out.ctypes.data == address
    # Within the sampler's documented accuracy of the exact values (1e-5 relative to 1 + the
    # range of each channel's keys).
    exact = scene.eval([0.4])[0]
    scale = 1 + np.array([np.ptp(c.keys[:, 1]) for c in scene.channels.values()])
    assert np.all(np.abs(out - exact) <= 1e-5 * scale)
    # And the same floats as the exact runtime evaluation of the scene.
    np.testing.assert_array_equal(out, scene.eval([0.4], runtime=True)[0].astype(np.float32))


def test_seek_without_a_cursor_equals_a_new_cursor(scene):
    # Sampler.sample(t, out): no cursor, the same floats as a fresh cursor at every time, at the
    # keys and one float64 step beside them, in any order; from several threads at once.
    sampler = animcurve.Sampler(scene)
    keys = np.concatenate([c.keys[:, 0] for c in scene.channels.values()])
    times = np.concatenate([keys, np.nextafter(keys, -np.inf), np.nextafter(keys, np.inf),
                            np.random.default_rng(3).uniform(-3.0, 5.0, 200)])
    expected = np.stack([sampler.sample(t, sampler.cursor()) for t in times])
    out = np.full(sampler.channel_count, np.nan, dtype=np.float32)
    for f, t in enumerate(times):
        assert sampler.sample(t, out) is out
        np.testing.assert_array_equal(out.view(np.uint32), expected[f].view(np.uint32))
    assert sampler.sample(float(times[0]), out=None).dtype == np.float32
    np.testing.assert_array_equal(sampler.sample(times[5]), expected[5])
    got = np.zeros_like(expected)

    def work(rows):
        for f in rows:
            sampler.sample(times[f], got[f])

    threads = [threading.Thread(target=work, args=(range(k, len(times), 3),)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    np.testing.assert_array_equal(got, expected)
    with pytest.raises(ValueError, match="out has 3 elements; it must have channel_count"):
        sampler.sample(0.5, np.zeros(3, dtype=np.float32))
    with pytest.raises(ValueError, match="t must be finite"):
        sampler.sample(float("nan"), out)


def test_sample_allocates_when_out_is_none(scene):
    sampler = animcurve.Sampler(scene)
    a = sampler.sample(0.25, sampler.cursor())
    assert a.dtype == np.float32 and a.shape == (sampler.channel_count,)


def test_sample_into_a_row_of_a_table(scene):
    sampler = animcurve.Sampler(scene)
    cursor = sampler.cursor()
    times = np.arange(31) / 30
    table = np.zeros((len(times), sampler.channel_count), dtype=np.float32)
    for f, t in enumerate(times):
        sampler.sample(t, cursor, table[f])
    np.testing.assert_array_equal(table, sampler.sample_frames(times, sampler.cursor()))
    into = np.empty_like(table)
    assert sampler.sample_frames(times, sampler.cursor(), into) is into
    np.testing.assert_array_equal(into, table)


def test_sampler_from_channels():
    a = animcurve.Channel.from_points("linear", [[0, 0], [1, 2]], name="a")
    b = animcurve.Channel.from_points("step", [[0, 5], [0.5, 7]], name="b")
    sampler = animcurve.Sampler([a, b])
    assert sampler.channel_names == ["a", "b"]
    out = sampler.sample(0.75, sampler.cursor())
    np.testing.assert_array_equal(out, np.array([1.5, 7.0], dtype=np.float32))
    empty = animcurve.Sampler([])
    assert empty.channel_count == 0
    assert empty.sample(0.0, empty.cursor()).shape == (0,)


def test_tolerance_and_kernel(scene):
    default = animcurve.Sampler(scene)
    assert default.tolerance == 1e-5
    coarse = animcurve.Sampler(scene, tolerance=1e-3)
    fine = animcurve.Sampler(scene, tolerance=1e-7)
    assert coarse.tolerance == 1e-3 and fine.tolerance == 1e-7
    assert coarse.segment_count <= default.segment_count <= fine.segment_count
    assert coarse.segment_count < fine.segment_count
    # Each within its own bound: tolerance × (1 + R), plus four float roundings of |θ| + 2M (R
    # the range and M the largest magnitude of the keys).
    times = np.arange(61) / 60
    exact = scene.eval(times)
    keys = [c.keys[:, 1] for c in scene.channels.values()]
    scale = 1 + np.array([np.ptp(k) for k in keys])
    magnitude = np.array([np.max(np.abs(k)) for k in keys])
    rounding = 4 * np.finfo(np.float32).eps * (np.abs(exact) + 2 * magnitude)
    for s in (coarse, fine):
        got = s.sample_frames(times, s.cursor()).astype(np.float64)
        assert np.all(np.abs(got - exact) <= s.tolerance * scale + rounding)
    # The portable kernel runs on any x86-64 CPU; the FMA ones give the same floats bit for bit.
    portable = animcurve.Sampler(scene, kernel="portable")
    assert portable.kernel == "portable"
    values = {}
    for name in ("avx512", "avx2"):
        try:
            s = animcurve.Sampler(scene, kernel=name)
        except ValueError as e:
            assert name in str(e) and "automatic" in str(e)
            continue
        assert s.kernel == name
        values[name] = s.sample_frames(times, s.cursor())
    if len(values) == 2:
        np.testing.assert_array_equal(values["avx512"], values["avx2"])
    assert animcurve.Sampler(scene, kernel="auto").kernel == default.kernel


@pytest.mark.parametrize("settings", [{"tolerance": 0.0}, {"tolerance": 0.5},
                                      {"tolerance": float("nan")}, {"kernel": "sse9"}])
def test_bad_settings_are_value_errors(scene, settings):
    with pytest.raises(ValueError):
        animcurve.Sampler(scene, **settings)


@pytest.mark.parametrize("source", [3, "walk", [1, 2], None])
def test_sampler_source_types(source):
    with pytest.raises(TypeError):
        animcurve.Sampler(source)


def test_out_wrong_dtype_is_type_error(scene):
    sampler = animcurve.Sampler(scene)
    cursor = sampler.cursor()
    n = sampler.channel_count
    for bad in (np.zeros(n, np.float64), np.zeros(n, np.int32), np.zeros(n, np.float16),
                np.zeros(n, dtype=">f4"), bytearray(4 * n)):
        with pytest.raises(TypeError, match="float32"):
            sampler.sample(0.1, cursor, bad)
    for bad in ([0.0] * n, "x" * n, 5):
        with pytest.raises(TypeError):
            sampler.sample(0.1, cursor, bad)


def test_out_wrong_size_layout_or_read_only_is_value_error(scene):
    sampler = animcurve.Sampler(scene)
    cursor = sampler.cursor()
    n = sampler.channel_count
    with pytest.raises(ValueError, match="elements"):
        sampler.sample(0.1, cursor, np.zeros(n + 1, np.float32))
    with pytest.raises(ValueError, match="elements"):
        sampler.sample(0.1, cursor, np.zeros(0, np.float32))
    with pytest.raises(ValueError, match="C-contiguous"):
        sampler.sample(0.1, cursor, np.zeros(2 * n, np.float32)[::2])
    with pytest.raises(ValueError, match="C-contiguous"):
        sampler.sample_frames([0.0, 0.1], cursor, np.zeros((n, 2), np.float32).T)
    ro = np.zeros(n, np.float32)
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        sampler.sample(0.1, cursor, ro)
    with pytest.raises(ValueError, match="elements"):
        sampler.sample_frames([0.0, 0.1], cursor, np.zeros(n, np.float32))


def test_bad_times_and_cursors(scene):
    sampler = animcurve.Sampler(scene)
    cursor = sampler.cursor()
    for bad in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(ValueError, match="finite"):
            sampler.sample(bad, cursor)
        with pytest.raises(ValueError, match="finite"):
            sampler.sample_frames([0.0, bad], cursor)
    with pytest.raises(TypeError):
        sampler.sample("0.1", cursor)
    # Without a cursor the second argument is out: None asks for a new array (the seek).
    np.testing.assert_array_equal(sampler.sample(0.1, None), sampler.sample(0.1, sampler.cursor()))
    with pytest.raises(TypeError, match="out must be a float32 array"):
        sampler.sample(0.1, object())


def test_cursor_of_another_sampler_is_rebuilt(scene):
    # sampler.hpp: a cursor made for another sampler is rebuilt on first use, so it can never
    # make a sample wrong.
    walk = animcurve.Sampler(scene)
    other = animcurve.Sampler([animcurve.Channel.from_points("linear", [[0, 0], [1, 1]])])
    foreign = other.cursor()
    other.sample(0.5, foreign)
    times = np.linspace(-1, 2, 61)
    with_own = walk.sample_frames(times, walk.cursor())
    for f, t in enumerate(times):
        np.testing.assert_array_equal(walk.sample(t, foreign), with_own[f])
    # And back: the small sampler with the cursor the big one used.
    assert other.sample(0.25, foreign)[0] == np.float32(0.25)


def test_threads_with_their_own_cursors(scene):
    sampler = animcurve.Sampler(scene)
    times = np.linspace(0, 1, 301)
    reference = sampler.sample_frames(times, sampler.cursor())
    results = [None] * 4

    def play(k):
        cursor = sampler.cursor()
        out = np.empty((len(times), sampler.channel_count), np.float32)
        for f, t in enumerate(times):
            sampler.sample(t, cursor, out[f])
        results[k] = out

    threads = [threading.Thread(target=play, args=(k,)) for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for r in results:
        np.testing.assert_array_equal(r, reference)


def test_shared_cursor_across_threads_never_crashes(scene):
    # Two threads on one cursor: each call either samples or raises RuntimeError.
    sampler = animcurve.Sampler(scene)
    cursor = sampler.cursor()
    times = np.linspace(0, 1, 2000)
    errors = []

    def play():
        out = np.empty(sampler.channel_count, np.float32)
        for t in times:
            try:
                sampler.sample(t, cursor, out)
            except RuntimeError as e:
                errors.append(str(e))

    threads = [threading.Thread(target=play) for _ in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert all("in use by another thread" in e for e in errors)
    np.testing.assert_array_equal(sampler.sample(0.5, cursor),
                                  sampler.sample(0.5, sampler.cursor()))
