"""Type stubs of the animcurve Python package (the C++ extension animcurve._animcurve)."""
from collections.abc import Iterable, Iterator, Mapping, Sequence
from os import PathLike
from contextlib import AbstractContextManager
from typing import Any, Literal, TypedDict, overload

import numpy as np
import numpy.typing as npt

__version__: str

_Times = float | Sequence[float] | npt.ArrayLike

class LocatedError:
    """One located problem of a scene or channel."""

    @property
    def kind(self) -> str:
        """What failed: 'syntax', 'type', 'missing', 'unknown_name', 'duplicate', 'range',
        'order', 'conflict', 'mismatch', 'regression', 'unsupported', 'limit' or 'io'."""
    @property
    def file(self) -> str: ...
    @property
    def line(self) -> int:
        """1-based line of an error of the JSON text (a syntax error), 0 otherwise."""
    @property
    def column(self) -> int:
        """1-based column (UTF-8 code points) of an error of the JSON text, 0 otherwise."""
    @property
    def where(self) -> str:
        """JSON pointer such as '/channels/3/points/7' ('' for the whole file or a line)."""
    @property
    def pointer(self) -> str:
        """The same as where."""
    @property
    def message(self) -> str: ...
    def format(self) -> str:
        """'FILE:LINE:COLUMN: message', 'FILE: /pointer: message' or 'FILE: message'."""
    def as_dict(self) -> dict[str, str | int]:
        """kind, file, line, column, where, pointer and message."""

class SceneError(ValueError):
    """An invalid scene or channel; str() is the formatted messages, one per line. The
    attributes other than errors are those of errors[0]."""

    errors: list[LocatedError]
    kind: str
    file: str
    line: int
    column: int
    where: str
    message: str

class Channel:
    """One animated value θ(t), evaluated exactly in double precision."""

    @property
    def name(self) -> str: ...
    @property
    def curve(self) -> str:
        """The curve type ('linear', 'step', 'bezier', …) or 'keys' for a key-form channel."""
    @property
    def key_form(self) -> bool: ...
    @property
    def wraps(self) -> bool: ...
    @property
    def period(self) -> float: ...
    @property
    def pre(self) -> str: ...
    @property
    def post(self) -> str: ...
    @property
    def start(self) -> float: ...
    @property
    def end(self) -> float: ...
    @property
    def keys(self) -> npt.NDArray[np.float64]:
        """The keys (t, θ), shape (n, 2)."""
    @property
    def points(self) -> npt.NDArray[np.float64]:
        """The control points as used, shape (n, 2)."""
    @overload
    def __call__(self, t: float) -> float: ...
    @overload
    def __call__(self, t: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    @overload
    def value(self, t: float) -> float: ...
    @overload
    def value(self, t: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    @overload
    def derivative(self, t: float, order: Literal[1, 2] = 1) -> float: ...
    @overload
    def derivative(
        self, t: npt.ArrayLike, order: Literal[1, 2] = 1
    ) -> npt.NDArray[np.float64]: ...
    @staticmethod
    def from_points(curve: str, points: npt.ArrayLike | Sequence[Sequence[float]],
                    **options: Any) -> Channel:
        """Options: name, wrap, pre, post, tension, slopes, regression, period, fps."""
    @staticmethod
    def from_keys(keys: Iterable[Mapping[str, Any]], **options: Any) -> Channel:
        """Options: name, wrap, pre, post, smoothing, regression, period, fps, time."""

class ChannelMap(Mapping[str, Channel]):
    """A scene's channels by name, read-only, in file order; KeyError says "did you mean"."""
    def __getitem__(self, name: str) -> Channel: ...
    def __iter__(self) -> Iterator[str]: ...
    def __len__(self) -> int: ...

class Scene:
    """A scene: its timing and its channels, built. Loaded by load() or loads(), or made empty
    by Scene(...) and filled by add_channel(). A mapping of channel name → Channel. Every edit
    is validated by the loader and the builder: SceneError, the scene unchanged, when
    invalid."""

    def __init__(self, duration: float = 1.0, fps: float = 30.0, loop: bool = False,
                 name: str = "", extras: Any = None) -> None: ...
    name: str
    duration: float
    fps: float
    loop: bool
    extras: Any
    @property
    def version(self) -> int: ...
    @property
    def file(self) -> str: ...
    @property
    def channels(self) -> ChannelMap:
        """Channel name → Channel, read-only, in file order; a vector or quaternion track
        appears as its component channels NAME.x, NAME.y, …"""
    @property
    def tracks(self) -> Mapping[str, dict[str, Any]]:
        """Track name → {"type": "vec2" | "vec3" | "vec4" | "quat", "channels": its component
        channel names}, read-only, in file order."""
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[str]: ...
    def __contains__(self, name: object) -> bool: ...
    def __getitem__(self, name: str) -> Channel: ...
    def __copy__(self) -> Scene: ...
    def __deepcopy__(self, memo: dict[int, Any]) -> Scene: ...
    def frames(self, fps: float | None = None, start: float = 0.0,
               end: float | None = None) -> npt.NDArray[np.float64]:
        """The frame times start + k/fps from start to end, both included (end when it lies on
        a frame within a rounding tolerance of a thousandth of a frame), as `animcurve eval`
        lists them; fps defaults to the scene's, end to its duration."""
    @overload
    def eval(self, times: npt.ArrayLike | None = None,
             channels: str | Iterable[str] | None = None,
             runtime: bool = False, labels: Literal[False] = False) -> npt.NDArray[np.float64]:
        """(len(times), channels) float64: exact doubles, or with runtime=True the float
        Sampler's values widened exactly to float64. channels names channels or tracks (a
        track gives its components); a quaternion track's components come out normalised."""
    @overload
    def eval(self, times: npt.ArrayLike | None = None,
             channels: str | Iterable[str] | None = None,
             runtime: bool = False, *, labels: Literal[True]) -> Any: ...
    def eval_table(self, times: npt.ArrayLike | None = None,
                   channels: str | Iterable[str] | None = None, runtime: bool = False) -> Any:
        """Labelled columns: a pandas DataFrame (index "t") when pandas is installed, else a
        structured NumPy array with fields "t" and the channel names."""
    def to_json(self) -> str: ...
    def to_dict(self) -> dict[str, Any]:
        """The scene's file form (every option explicit), a new dict."""
    def save(self, path: str | PathLike[str]) -> None: ...
    def channel_spec(self, name: str) -> dict[str, Any]:
        """The channel or track as the file writes it: a new dict to change and give to
        set_channel()."""
    def set_channel(self, name: str, spec: Mapping[str, Any]) -> None: ...
    def add_channel(self, name: str, spec: Mapping[str, Any] | None = None, *,
                    index: int | None = None, **fields: Any) -> Channel:
        """fields: curve, points, keys, type ('vec2', 'vec3', 'vec4', 'quat'), wrap, pre,
        post, tension, slopes, smoothing, regression, time."""
    def remove_channel(self, name: str) -> None: ...
    def rename_channel(self, name: str, new_name: str) -> None: ...
    def edit(self) -> AbstractContextManager[dict[str, Any]]:
        """with scene.edit() as data: change to_dict() in place; written back on leaving."""

class Cursor:
    """A playback's state for a Sampler (one per playback and per thread)."""

class Sampler:
    """The float runtime, compiled from a Scene or a list of Channels."""

    def __init__(self, source: Scene | Iterable[Channel], *, tolerance: float = 1e-05,
                 kernel: Literal["auto", "avx512", "avx2", "portable"] = "auto") -> None: ...
    @staticmethod
    def load(source: str | PathLike[str] | bytes | bytearray | memoryview, *,
             kernel: Literal["auto", "avx512", "avx2", "portable"] = "auto") -> Sampler:
        """A Sampler from a baked blob (animcurve bake, Sampler.save), from a path or bytes;
        ValueError with the reason for a damaged one. Samples equal the saved Sampler's."""
    def save(self) -> bytes:
        """The compiled data as a baked blob that Sampler.load reads."""
    @property
    def duration(self) -> float: ...
    @property
    def fps(self) -> float: ...
    @property
    def channel_count(self) -> int: ...
    @property
    def channel_names(self) -> list[str]: ...
    @property
    def kernel(self) -> str: ...
    @property
    def tolerance(self) -> float: ...
    @property
    def segment_count(self) -> int: ...
    @property
    def memory_bytes(self) -> int: ...
    @property
    def fit_error(self) -> float: ...
    def cursor(self) -> Cursor: ...
    def sample(self, t: float, cursor: Cursor,
               out: npt.NDArray[np.float32] | None = None) -> npt.NDArray[np.float32]:
        """Writes every channel at t into out (C-contiguous float32, channel_count elements)
        without copying, the GIL released; returns out."""
    def sample_frames(self, times: npt.ArrayLike, cursor: Cursor,
                      out: npt.NDArray[np.float32] | None = None) -> npt.NDArray[np.float32]:
        """(len(times), channel_count) float32, row f the channels at times[f]."""

class Seam(TypedDict):
    continuity: str
    value_jump: float
    slope_jump: float
    curvature_jump: float

class Repair(TypedDict):
    segment: int
    kind: str
    mode: str
    old: list[float]
    new: list[float]

# "from" is a keyword, hence the functional form.
Jump = TypedDict("Jump", {"t": float, "from": float, "to": float, "after": bool})

class ChannelReport(TypedDict, total=False):
    name: str
    curve: str
    keys: int
    start: float
    end: float
    wraps: bool
    pre: str
    post: str
    repairs: list[Repair]
    jumps: list[Jump]
    dropped_closing_key: list[float] | None
    seam: Seam

class CheckWarning(TypedDict):
    channel: str
    pointer: str
    message: str

class CheckReport(TypedDict):
    ok: bool
    name: str
    duration: float
    fps: float
    loop: bool
    channels: list[ChannelReport]
    warnings: list[CheckWarning]

def load(path: str | PathLike[str]) -> Scene: ...
def loads(text: str | bytes, file: str = "<string>") -> Scene: ...
def check(scene: Scene | str | PathLike[str], loop: bool | None = None,
          strict: bool = False) -> CheckReport: ...
def import_file(path: str | PathLike[str], animation: str = "") -> Scene:
    """One animation of a glTF 2.0 file (.gltf or .glb), or of a file read through assimp (.fbx,
    .bvh, .dae, .x, …), as a scene of tracks NODE.PATH."""
def export(scene: Scene, path: str | PathLike[str], tolerance: float = 1e-05,
           rotation_order: str = "xyz") -> list[str]:
    """glTF 2.0, .glb or .gltf by the extension; returns the node properties written."""
def plot(scene: Scene, path: str | PathLike[str], channels: str | Sequence[str] | None = None,
         start: float | None = None, end: float | None = None, width: int = 900,
         height: int = 0, title: str = "", overlay: bool = False) -> None:
    """An SVG file, as `animcurve plot` draws it."""
def view(scene: Scene, path: str | PathLike[str], channels: str | Sequence[str] | None = None,
         start: float | None = None, end: float | None = None, title: str = "") -> None:
    """The interactive HTML view, as `animcurve view` writes it."""
