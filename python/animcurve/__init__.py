"""animcurve: keyframe-animation curves — scenes, exact evaluation, the float runtime Sampler.

The implementation is the C++ library, compiled into ``animcurve._animcurve``; see
``__init__.pyi`` for the typed API. This file adds the Python side of scene editing: every edit
is a change of the scene's file form (the dict ``Scene.to_dict()`` gives) written back through
``Scene._assign``, so the C++ loader and channel builder validate it, an invalid edit
raises SceneError with the located errors, and the scene is left as it was.
"""
import contextlib as _contextlib
import copy as _copy
import json as _json
from collections.abc import Mapping as _Mapping

from ._animcurve import (  # noqa: F401
    Channel,
    Cursor,
    LocatedError,
    Sampler,
    Scene,
    SceneError,
    __version__,
    check as _check,
    export,
    import_file,
    load,
    loads,
    plot,
    view,
)

__all__ = [
    "Channel",
    "Cursor",
    "LocatedError",
    "Sampler",
    "Scene",
    "SceneError",
    "check",
    "export",
    "import_file",
    "load",
    "loads",
    "plot",
    "view",
]


def check(scene, loop=None, strict=False):
    """The report of `animcurve check` for a Scene, or for a scene file's path (str or
    os.PathLike), which is loaded first (SceneError when it does not load)."""
    if not isinstance(scene, Scene):
        if isinstance(scene, (bytes, bytearray)) or not hasattr(scene, "__fspath__") and not isinstance(scene, str):
            raise TypeError(f"scene must be a Scene or a path (str or os.PathLike), got a "
                            f"{type(scene).__name__}")
        scene = load(scene)
    return _check(scene, loop=loop, strict=strict)


# --- Channels as a mapping -----------------------------------------------------------------

class ChannelMap(_Mapping):
    """A scene's channels by name, read-only, in file order: ``Scene.channels``. A missing name
    raises KeyError saying which names come close."""

    __slots__ = ("_scene",)

    def __init__(self, scene):
        self._scene = scene

    def __getitem__(self, name):
        return self._scene[name]

    def __iter__(self):
        return iter(self._scene)

    def __len__(self):
        return len(self._scene)

    def __contains__(self, name):
        return name in self._scene

    def __repr__(self):
        return f"<animcurve.ChannelMap of {len(self)} channels: {', '.join(self)}>"


# --- Scene editing -------------------------------------------------------------------------

_native = {name: Scene.__dict__[name] for name in ("name", "duration", "fps", "loop", "extras",
                                                     "eval")}


def _to_dict(self):
    """The scene in its file form (what save() writes, every option explicit) as a new dict:
    'channels' lists scalar channels and tracks (with 'type') as the file does."""
    return _json.loads(self.to_json())


def _entry_index(self, data, name):
    if not isinstance(name, str):
        raise TypeError(f"name must be a channel or track name (str), got a {type(name).__name__}")
    for i, entry in enumerate(data["channels"]):
        if entry.get("name") == name:
            return i
    for track, info in self.tracks.items():
        if name in info["channels"]:
            raise KeyError(f"'{name}' is a component of the track '{track}': edit the track "
                           f"'{track}' (its key values are {info['type']} lists)")
    self[name]  # not a channel either: KeyError with the library's "did you mean"
    raise KeyError(name)  # a channel of the scene is always an entry or a track's component


def _channel_spec(self, name):
    """The channel or track `name` as the scene file writes it: a new dict (name, curve and
    points, or keys — each a dict t, v, interp, in, out, … — and every option) to change and
    give back to set_channel(). Key values of a track are lists of its components."""
    data = _to_dict(self)
    return data["channels"][_entry_index(self, data, name)]


def _set_channel(self, name, spec):
    """Replaces the channel or track `name` by `spec` (a dict in the scene file's form, as
    channel_spec() gives; its 'name', when present, renames it). Validated by the loader and
    the builder: SceneError with the located errors ('/channels/N/keys/K/...'), the scene
    unchanged."""
    if not isinstance(spec, _Mapping):
        raise TypeError(f"spec must be a dict in the scene file's channel form, got a "
                        f"{type(spec).__name__}")
    data = _to_dict(self)
    i = _entry_index(self, data, name)
    entry = dict(_copy.deepcopy(spec))
    entry.setdefault("name", name)
    data["channels"][i] = entry
    self._assign(data)


def _add_channel(self, name, spec=None, *, index=None, **fields):
    """Adds a channel or track `name` from a dict in the scene file's form and/or the file's
    members as keywords: curve= and points= ([(t, θ), …]), or keys= (dicts t, v, and
    optionally v_in, interp, ease, in, out, tangent, back, amplitude, period); type= ('vec2',
    'vec3', 'vec4', 'quat') for a track; wrap, pre, post, tension, slopes, smoothing,
    regression. At the end, or before position `index` of the file's channel list. Validated
    like set_channel(); returns the new Channel (the first component of a track)."""
    if not isinstance(name, str):
        raise TypeError(f"name must be a str, got a {type(name).__name__}")
    if spec is not None and not isinstance(spec, _Mapping):
        raise TypeError(f"spec must be a dict in the scene file's channel form, got a "
                        f"{type(spec).__name__}")
    entry = {"name": name}
    entry.update(_copy.deepcopy(dict(spec or {})))
    entry.update(_plain(fields))
    entry["name"] = name
    data = _to_dict(self)
    if any(e.get("name") == name for e in data["channels"]) or name in self:
        raise ValueError(f"the scene already has a channel '{name}': use set_channel() to "
                         f"replace it")
    channels = data["channels"]
    channels.insert(len(channels) if index is None else index, entry)
    if any(key in entry for key in ("keys",)) and data.get("animcurve", 1) < 2:
        data["animcurve"] = 2  # keys are a format version 2 member
    self._assign(data)
    if name in self.tracks:
        return self[self.tracks[name]["channels"][0]]
    return self[name]


def _plain(value):
    """NumPy arrays and scalars as lists and numbers, for the JSON form."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        return _plain(value.tolist())
    return value


def _remove_channel(self, name):
    """Removes the channel or track `name` (KeyError with "did you mean" when there is none)."""
    data = _to_dict(self)
    del data["channels"][_entry_index(self, data, name)]
    self._assign(data)


def _rename_channel(self, name, new_name):
    """Renames the channel or track `name`; validated like set_channel()."""
    if not isinstance(new_name, str):
        raise TypeError(f"new_name must be a str, got a {type(new_name).__name__}")
    data = _to_dict(self)
    i = _entry_index(self, data, name)
    if new_name != name and (new_name in self or new_name in self.tracks):
        raise ValueError(f"the scene already has a channel '{new_name}'")
    data["channels"][i]["name"] = new_name
    self._assign(data)


@_contextlib.contextmanager
def _edit(self):
    """``with scene.edit() as data:`` — change the file-form dict (to_dict()) in place; on
    leaving the block it is written back, validated as one edit (SceneError and the scene
    unchanged when invalid). Nothing is written when the block raises."""
    data = _to_dict(self)
    yield data
    self._assign(data)


def _setter(member):
    native = _native[member]

    def set_member(self, value):
        data = _to_dict(self)
        data[member] = _plain(value)
        if member == "extras" and value is None:
            del data[member]
        self._assign(data)

    return property(native.fget, set_member, doc=(native.__doc__ or "") +
                    " Settable: the scene is rebuilt and validated (SceneError when refused).")


def _columns(self, channels):
    if channels is None:
        return list(self)
    names = [channels] if isinstance(channels, str) else list(channels)
    out = []
    tracks = self.tracks
    for n in names:
        out.extend(tracks[n]["channels"] if n not in self and n in tracks else [n])
    return out


def _eval_table(self, times=None, channels=None, runtime=False):
    """eval() with labelled columns: a pandas DataFrame (index 't', one column per channel)
    when pandas is installed, else a structured NumPy array with fields 't' and the channel
    names."""
    import numpy as np

    values = _native["eval"](self, times, channels, runtime)
    t = self.frames() if times is None else np.asarray(times, dtype=np.float64)
    names = _columns(self, channels)
    try:
        import pandas as pd
    except ImportError:
        pd = None
    if pd is not None:
        return pd.DataFrame(values, index=pd.Index(t, name="t"), columns=names)
    if len(set(names)) != len(names) or "t" in names:
        raise ValueError("eval_table: a structured array needs distinct column names other "
                         "than 't'; pick each channel once")
    table = np.empty(len(t), dtype=[("t", np.float64)] + [(n, np.float64) for n in names])
    table["t"] = t
    for k, n in enumerate(names):
        table[n] = values[:, k]
    return table


def _eval(self, times=None, channels=None, runtime=False, labels=False):
    if labels:
        return _eval_table(self, times, channels, runtime)
    return _native["eval"](self, times, channels, runtime)


_eval.__doc__ = (_native["eval"].__doc__ or "").split("\n\n")[-1].strip() + (
    " labels=True gives eval_table(): labelled columns.")

Scene.to_dict = _to_dict
Scene.channel_spec = _channel_spec
Scene.set_channel = _set_channel
Scene.add_channel = _add_channel
Scene.remove_channel = _remove_channel
Scene.rename_channel = _rename_channel
Scene.edit = _edit
Scene.eval_table = _eval_table
Scene.eval = _eval
Scene.channels = property(ChannelMap, doc=ChannelMap.__doc__)
for _member in ("name", "duration", "fps", "loop", "extras"):
    setattr(Scene, _member, _setter(_member))
del _member


def _scene_error_repr(self):
    errors = getattr(self, "errors", [])
    first = errors[0].format() if errors else str(self)
    more = f" (+{len(errors) - 1} more)" if len(errors) > 1 else ""
    return f"SceneError({first!r}{more})"


SceneError.__repr__ = _scene_error_repr
