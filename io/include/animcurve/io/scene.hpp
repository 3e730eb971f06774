// Scenes: the JSON file format (versions 1 and 2) read into channel specs and written back.
// See docs/scene-format.md and docs/scene.schema.json. Loading reports every problem of the
// input as a SceneError with its kind and its place in the file (line and column, or a JSON
// pointer); the one thing it throws is std::bad_alloc, when memory runs out.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/channel_spec.hpp>
#include <animcurve/channels/track.hpp>

namespace animcurve {

// The members of a scene object and of a channel object, in the order save_scene writes
// them; any other member is an error.
inline constexpr std::string_view kSceneMembers[] = {"animcurve", "name", "duration", "fps",
                                                     "loop",      "time", "channels", "extras"};
inline constexpr std::string_view kChannelMembers[] = {
    "name", "type", "curve",   "points", "keys",      "wrap",
    "pre",  "post", "tension", "slopes", "smoothing", "regression"};
// The members of a key object (format version 2).
inline constexpr std::string_view kKeyMembers[] = {
    "t", "v", "v_in", "interp", "ease", "back", "amplitude", "period", "tangent", "in", "out"};
// The members of an explicit tangent object.
inline constexpr std::string_view kTangentMembers[] = {"slope", "width"};
// The format versions this loader reads: 1 (curve + points) and 2 (adds key-form channels and
// "time").
inline constexpr int kSceneVersions[] = {1, 2};

struct Scene {
  int version = 1;        // "animcurve": 1, or 2 when the scene uses keys or "time"
  std::string name;       // "name"
  double duration = 1.0;  // "duration": the animation length L
  double fps = 30.0;      // "fps"
  bool loop = false;      // "loop"
  // The loader resolves every option of a channel ("wrap" defaults to "loop", false when
  // "pre" or "post" is set) and applies apply_scene_timing, so a spec is complete without the
  // scene around it.
  std::vector<ChannelSpec> channels;
  // The tracks of several components ("type" vec2, vec3, vec4, quat): each names a run of
  // consecutive component specs in `channels`; scalar channels have no entry.
  std::vector<Track> tracks;
  // "extras" as compact JSON text ("" when absent), round-tripped untouched; the library
  // reads one thing from it, the units (channel_unit).
  std::string extras;
};

// What a channel takes from its scene: the duration is its period (the length a wrapped
// channel repeats with) and the frame rate its fps. The loader and build_channels both apply
// this one rule.
void apply_scene_timing(const Scene& scene, ChannelSpec& spec);

// The unit of a channel's values from the scene's "extras": {"units": {PREFIX: UNIT, ...}}.
// A key applies to every channel whose attribute — the part of its name after the last '.'
// (the whole name when there is none) — starts with the key; the longest key wins. "" when
// no key applies or the scene has no units: {"rotate": "degrees"} gives "degrees" for
// "hips.rotate_z". Values that are not strings are ignored.
std::string channel_unit(const Scene& scene, std::string_view channel_name);

// How errors name a file: "<stdin>" for "-", the path otherwise.
std::string file_label(std::string_view path);

// A located error of a file. `kind` says what failed (for an error of a channel, the kind
// its SpecError had); `line`/`column` are set for errors of the text itself (1-based, 0 =
// unknown; the column counts UTF-8 code points); `pointer` (a JSON pointer such as
// "/channels/3/points/7", "" for the whole file) for everything else.
struct SceneError {
  ErrorKind kind = ErrorKind::syntax;
  std::string file;
  std::size_t line = 0;
  std::size_t column = 0;
  std::string pointer;
  std::string message;
  // "FILE:LINE:COLUMN: message", "FILE: /pointer: message", or "FILE: message" when the
  // error is about the whole file (pointer "").
  std::string format() const;
};

// Resource limits of the loader: exceeding one is an error, never an out-of-memory or a stack
// overflow. The defaults keep the worst case of a file (its parsed tree is up to ~20 times
// the text) well inside a workstation's memory and reject any over-limit input in well under
// a second.
struct LoadLimits {
  std::size_t max_file_bytes = 16u << 20;
  std::size_t max_channels = 10000;
  std::size_t max_points = 100000;  // per channel
  std::size_t max_depth = 64;       // JSON nesting: the scene object itself is level 1
  std::size_t max_errors = 50;      // reported at once; one more entry says that it stopped
};

struct SceneLoad {
  std::optional<Scene> scene;
  std::vector<SceneError> errors;
  // A glTF file's animations (or those of a file read through assimp), by name ("" for an
  // unnamed one) in file order, of which the scene is the one GltfOptions::animation picked;
  // empty for a scene file.
  std::vector<std::string> animations;
  // What reading a file of another tool approximated or assumed (docs/interop.md), one
  // sentence each, which `check` prints: a Maya .anim file's approximated tangents, located
  // ("FILE:LINE:COLUMN: ..."); for a file read through assimp, how its format was read where
  // that is not exact or not given — the tick rate, the pre/post states held, FBX's resampled
  // curves. Empty for a scene or glTF file.
  std::vector<std::string> notes;
  // The warnings assimp gave while reading a file (its recovered errors among them), located
  // as errors are: at most LoadLimits::max_errors, then one (of kind limit) saying how many
  // more. Empty for every other file.
  std::vector<SceneError> warnings;
  bool ok() const { return scene.has_value(); }
};

// Parses and validates text; `file` names it in errors. Checks the JSON itself, every
// member's type, range and applicability, the channel names and the limits; the curve
// semantics (key order, wrap span, closing key, slope count) are checked by build_channels.
SceneLoad load_scene_text(std::string_view text, std::string_view file,
                          const LoadLimits& limits = {});
// Reads a file ("-" is standard input, named "<stdin>" in errors) and loads it.
SceneLoad load_scene_file(const std::string& path, const LoadLimits& limits = {});

// Whether load_scene_file reads `path` as Maya animation curves: its name ends in ".anim"
// (any case). docs/interop.md, "Maya .anim".
bool is_maya_anim_file(std::string_view path);

// What to read from a file of several animations: glTF 2.0 (docs/interop.md, "Reading glTF")
// or a format read through assimp ("Reading FBX, BVH, Collada and other formats").
struct GltfOptions {
  // The animation: its exact name, else its index ("0", "1", ...); "" for the first.
  std::string animation;
};
// As above; a file whose content is glTF (.gltf JSON with an "asset" member, or .glb, whatever
// its name) is read as one animation of it, with its external buffers resolved relative to
// the file's directory; a file named for a format read through assimp (.fbx, .bvh, .dae, .x,
// …: docs/interop.md lists them) is read by assimp, one animation of it. A scene file with a
// non-empty gltf.animation is an error (no animation to choose).
SceneLoad load_scene_file(const std::string& path, const LoadLimits& limits,
                          const GltfOptions& gltf);

// Builds every channel of a scene (the scene's duration is each channel's period); errors
// carry "/channels/N..." pointers. Either all channels or errors.
struct SceneChannels {
  std::vector<Channel> channels;
  std::vector<SceneError> errors;
  bool ok() const { return errors.empty(); }
};
// Builds each spec after apply_scene_timing, so a scene changed in code after loading (its
// duration, its fps) builds the channels of the changed scene.
SceneChannels build_channels(const Scene& scene, std::string_view file,
                             const LoadLimits& limits = {});

// A scene file loaded and built in one call: load_scene_file, then build_channels.
struct LoadedChannels {
  std::optional<Scene> scene;     // the scene when the file loaded, even if a channel failed
  std::vector<Channel> channels;  // every channel, in file order (which is the Sampler's
                                  // order when a Sampler is built from them), or none
  std::vector<Track> tracks;      // the scene's tracks, indices into `channels`
  std::vector<SceneError> errors;
  bool ok() const { return scene.has_value() && errors.empty(); }
  // The index of the channel with this name (names are unique in a scene), if any.
  std::optional<std::size_t> index_of(std::string_view name) const {
    return find_channel(channels, name);
  }
  // The channel names in order.
  std::vector<std::string> names() const;
};
LoadedChannels load_channels(const std::string& path, const LoadLimits& limits = {});

// The JSON text of a scene, every member written explicitly; loading it gives back the same
// specs and therefore the same channels.
std::string save_scene(const Scene& scene);

}  // namespace animcurve
