"""samples/python/bake.py, plot_channels.py and build_scene.py, run as a user runs them."""
import csv
import os
import subprocess
import sys

import numpy as np

import animcurve
from conftest import SOURCE_DIR

SCRIPTS = SOURCE_DIR / "samples" / "python"
WALK = SOURCE_DIR / "samples" / "walk_cycle.json"


def run(script, *args, cwd=None):
    return subprocess.run([sys.executable, str(SCRIPTS / script), *map(str, args)],
                          capture_output=True, text=True, check=False, cwd=cwd,
                          env=dict(os.environ))


def test_help():
    for script in ("bake.py", "plot_channels.py", "build_scene.py"):
        done = run(script, "--help")
        assert done.returncode == 0 and "usage:" in done.stdout


def test_bake_writes_npy_and_csv(tmp_path):
    done = run("bake.py", WALK, "-o", tmp_path / "walk")
    assert done.returncode == 0, done.stderr
    scene = animcurve.load(WALK)
    table = np.load(tmp_path / "walk.npy")
    times = np.arange(31) / 30.0  # 30 fps over the 1 s cycle, both ends
    assert scene.duration == 1.0
    np.testing.assert_array_equal(table[:, 0], times)
    np.testing.assert_array_equal(table[:, 1:], scene.eval(times))
    with open(tmp_path / "walk.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["time", *scene.channels]
    np.testing.assert_array_equal(np.array(rows[1:], dtype=np.float64), table)


def test_bake_runtime_and_channels(tmp_path):
    done = run("bake.py", WALK, "--runtime", "--fps", 10, "--channels",
               "hips.translate_y,hips.rotate_z", "-o", tmp_path / "r")
    assert done.returncode == 0, done.stderr
    table = np.load(tmp_path / "r.npy")
    scene = animcurve.load(WALK)
    np.testing.assert_array_equal(
        table[:, 1:], scene.eval(table[:, 0], ["hips.translate_y", "hips.rotate_z"], True))


def test_bake_errors(tmp_path):
    assert run("bake.py", WALK, "--channels", "nope", "-o", tmp_path / "x").returncode == 2
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    done = run("bake.py", bad)
    assert done.returncode == 2 and "bad.json:" in done.stderr


def test_plot_writes_a_png(tmp_path):
    out = tmp_path / "walk.png"
    done = run("plot_channels.py", WALK, "--channels", "knee_l.rotate_x,hips.translate_y",
               "--derivative", "-o", out)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert run("plot_channels.py", WALK, "--channels", "nope", "-o", out).returncode == 2


def test_build_scene_saves_exports_and_draws(tmp_path):
    done = run("build_scene.py", "-o", tmp_path / "arm")
    assert done.returncode == 0, done.stderr
    scene = animcurve.load(tmp_path / "arm.json")
    assert list(scene.tracks) == ["arm.translate"]
    assert (scene.duration, scene.fps, scene.loop) == (2.0, 24, True)
    # The script's edited key and the points it set, read back from the saved file.
    assert scene["hand.rotate_x"](0.8) == 35.0
    assert scene["arm.rotate_z"](0.5) == 45.0
    np.testing.assert_array_equal(scene.eval([1.0], channels=["arm.translate"])[0],
                                  [0, 1.2, 0.1])
    assert (tmp_path / "arm.glb").read_bytes()[:4] == b"glTF"
    back = animcurve.import_file(tmp_path / "arm.glb")
    assert "arm.translation" in back.tracks
    svg = (tmp_path / "arm.svg").read_text(encoding="utf-8")
    assert svg.lstrip().startswith(("<?xml", "<svg")) and "hand.rotate_x" in svg
