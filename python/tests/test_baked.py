"""Baked Samplers in Python: Sampler.load of what Sampler.save and `animcurve bake` write gives the
compiled Sampler's floats bit for bit, with the names, duration and fps of the scene; a damaged
blob raises ValueError with its reason."""
import numpy as np
import pytest

import animcurve
from conftest import SAMPLES, cli_path

import subprocess


def probe_times(scene):
    keys = np.concatenate([c.keys[:, 0] for c in scene.channels.values()])
    return np.concatenate([keys, np.linspace(-7.0, 12.0, 997), [-1e12, 1e9 + 0.25, 1e300]])


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.name)
def test_load_of_save_equals_the_compiled_sampler(path):
    scene = animcurve.load(path)
    compiled = animcurve.Sampler(scene)
    loaded = animcurve.Sampler.load(compiled.save())
    assert loaded.channel_names == compiled.channel_names == list(scene.channels)
    assert loaded.duration == scene.duration and loaded.fps == scene.fps
    times = probe_times(scene)
    a = compiled.sample_frames(times, compiled.cursor())
    b = loaded.sample_frames(times, loaded.cursor())
    np.testing.assert_array_equal(a.view(np.uint32), b.view(np.uint32))
    assert np.all(np.isfinite(b))


def test_load_of_a_baked_file(tmp_path):
    walk = [p for p in SAMPLES if p.name == "walk_cycle.json"][0]
    acb = tmp_path / "walk.acb"
    subprocess.run([cli_path(), "bake", str(walk), "-o", str(acb)], check=True)
    scene = animcurve.load(walk)
    compiled = animcurve.Sampler(scene)
    for source in (acb, str(acb), acb.read_bytes()):
        loaded = animcurve.Sampler.load(source)
        assert loaded.channel_names == list(scene.channels)
        for t in (0.0, 0.4, 1.3, -2.0):
            np.testing.assert_array_equal(loaded.sample(t, loaded.cursor()),
                                          compiled.sample(t, compiled.cursor()))


def test_damaged_blob_raises_value_error_with_reason():
    blob = bytearray(animcurve.Sampler(animcurve.load(SAMPLES[0])).save())
    blob[len(blob) // 2] ^= 0x40
    with pytest.raises(ValueError, match="checksum mismatch"):
        animcurve.Sampler.load(bytes(blob))
    with pytest.raises(ValueError, match="truncated"):
        animcurve.Sampler.load(bytes(blob[:40]))
    with pytest.raises(ValueError, match="wrong magic"):
        animcurve.Sampler.load(b"not a blob at all, but long enough for a header")
