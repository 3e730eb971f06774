#!/usr/bin/env python3
"""Builds a small scene in Python — a bouncing arm with a curve channel, a key-form channel and
a vec3 track — edits a key, saves it as a scene file, exports it as glTF and draws it as SVG.

    /usr/bin/python3 samples/python/build_scene.py -o out/arm

writes out/arm.json, out/arm.glb and out/arm.svg. Needs the animcurve module on PYTHONPATH
(build/python, or an installed site-packages).
"""
import argparse
import pathlib
import sys

import animcurve


def build() -> animcurve.Scene:
    scene = animcurve.Scene(duration=2.0, fps=24, loop=True, name="arm",
                            extras={"units": {"rotate": "degrees", "translate": "m"}})
    # A curve channel: a wrapped Catmull-Rom through four points.
    scene.add_channel("arm.rotate_z", curve="catmull-rom",
                      points=[(0, 0), (0.5, 45), (1.0, 10), (1.5, 60)], wrap=True, tension=0.5)
    # A key-form channel, as animation tools store curves: per-key interpolation and tangents.
    scene.add_channel("hand.rotate_x", keys=[
        {"t": 0, "v": 0, "interp": "bezier", "out": {"slope": 90, "width": 0.3}},
        {"t": 0.8, "v": 30, "interp": "back", "ease": "out", "back": 1.2},
        {"t": 1.6, "v": -10, "tangent": "flat"},
        {"t": 2.0, "v": 0},
    ], wrap=True)
    # A vec3 track: one key list whose values are (x, y, z).
    scene.add_channel("arm.translate", type="vec3", keys=[
        {"t": 0, "v": [0, 1, 0], "interp": "linear"},
        {"t": 1, "v": [0, 1.2, 0.1]},
        {"t": 2, "v": [0, 1, 0]},
    ])
    # Edit a key in place: the loader and builder validate the change (SceneError if invalid).
    spec = scene.channel_spec("hand.rotate_x")
    spec["keys"][1]["v"] = 35
    scene.set_channel("hand.rotate_x", spec)
    return scene


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Build a scene in Python; write .json, .glb "
                                                 "and .svg files.")
    parser.add_argument("-o", "--output", default="arm", help="path without extension [arm]")
    args = parser.parse_args(argv)
    base = pathlib.Path(args.output)
    base.parent.mkdir(parents=True, exist_ok=True)
    try:
        scene = build()
    except animcurve.SceneError as e:
        print(f"build_scene.py: {e}", file=sys.stderr)
        return 1
    scene.save(base.with_suffix(".json"))
    written = animcurve.export(scene, base.with_suffix(".glb"))
    animcurve.plot(scene, base.with_suffix(".svg"))
    print(f"{scene!r}: wrote {base.with_suffix('.json')}, {base.with_suffix('.glb')} "
          f"({', '.join(written)}) and {base.with_suffix('.svg')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
