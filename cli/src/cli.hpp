// Internals of the `animcurve` command shared by its subcommands: their options, loading a
// scene into built channels with located errors, choosing channels; output.hpp writes the
// results.
// Numbers are printed by format_number and strings quoted by json_string
// (animcurve/engine/number.hpp).
#pragma once

#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/engine/number.hpp>
#include <animcurve/io/scene.hpp>

#include "output.hpp"

namespace animcurve::cli {

// Exit statuses of every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitPop = 1;      // check: a looping scene pops (or, with --strict, kinks)
inline constexpr int kExitInvalid = 2;  // invalid scene or usage

struct EvalOptions {
  std::string scene;
  GltfOptions gltf;  // --animation, when the scene is a glTF file
  std::optional<double> fps, start, end;
  std::vector<double> times;  // explicit times; frames when empty
  bool times_given = false;
  std::vector<std::string> channels;
  std::string format = "csv";  // --format, or what -o's extension names (format_given: false)
  bool format_given = false;
  std::string output;           // empty or "-": standard output
  bool force = false;           // -o may replace a file without write permission (output.hpp)
  bool runtime = false;         // the float runtime Sampler's values instead of the exact doubles
  std::string kernel = "auto";  // --runtime's hot loop: auto, avx512, avx2, portable
};

struct BakeOptions {
  std::string scene;
  GltfOptions gltf;
  std::string output;  // -o: the blob
  bool force = false;
  std::optional<double> tolerance;  // SamplerSettings::tolerance [default: the Sampler's]
};

struct CheckOptions {
  std::string scene;
  GltfOptions gltf;
  std::optional<bool> loop;  // --loop / --no-loop [default: the scene's "loop"]
  bool strict = false;
  std::string format = "text";
};

struct PlotCommandOptions {
  std::string scene;
  GltfOptions gltf;
  std::string output;
  std::string format;  // --format ("" : -o's extension decides)
  bool force = false;
  std::vector<std::string> channels;
  std::optional<double> start, end;
  int width = 900;
  int height = 0;
  bool overlay = false;              // every chosen channel in one panel
  std::optional<std::string> title;  // instead of the scene's name
};

// The whole command: parses argv, runs one subcommand and returns the exit status. Installs the
// signal handlers of output.hpp for its duration; never throws.
int run_command(int argc, char** argv);

int run_eval(const EvalOptions& options);
int run_check(const CheckOptions& options);
int run_plot(const PlotCommandOptions& options);
int run_bake(const BakeOptions& options);

// A scene with its channels built, or nothing after its errors went to stderr. The scene's
// tracks (scene.tracks) index `channels`.
struct LoadedScene {
  Scene scene;
  std::vector<Channel> channels;
  std::vector<std::string> animations;  // a glTF file's, by name (SceneLoad::animations)
  std::vector<std::string> notes;       // what reading the file approximated (SceneLoad::notes)
  std::vector<SceneError> warnings;     // the warnings of a reader (SceneLoad::warnings)
};
// Loads and builds a scene ("-" is standard input, named "<stdin>"), printing every error on
// stderr; the errors also go to `errors` when given (check's JSON report).
// A glTF file is read as the animation `gltf` names (docs/interop.md); so is a file read
// through assimp, whose warnings are printed on stderr (a few in full, more as their count and
// a pointer to `check`, which lists them) unless `print_warnings` is false.
std::optional<LoadedScene> load_and_build(const std::string& path, const GltfOptions& gltf = {},
                                          std::vector<SceneError>* errors = nullptr,
                                          bool print_warnings = true);
// assimp's warnings about a file read through it (SceneLoad::warnings) on stderr: up to three
// in full, more as their count and a pointer to `animcurve check`, which lists them.
void print_read_warnings(const std::vector<SceneError>& warnings, const std::string& path);
// Whether the file (not standard input) begins with a baked Sampler's magic (animcurve bake):
// load_and_build refuses it, eval --runtime samples it.
bool is_baked_file(const std::string& path);
// The whole file, or nothing after the error went to stderr.
std::optional<std::vector<std::byte>> read_baked_file(const std::string& path);

// A repair as `check` lists it: "segment 2, regressive, keep-ratio: widths (0.9, 0.8) → (0.75,
// 0.25)".
std::string repair_text(const Repair& repair);

// Prints "animcurve: error: message" on stderr.
void print_error(std::string_view message);
// Prints "animcurve: warning: message" on stderr.
void print_warning(std::string_view message);

// A scene loaded and built with the channels --channels chose (all when none are named).
struct SelectedScene {
  LoadedScene scene;
  std::vector<std::size_t> picked;  // indices into scene.channels, in the order named
};
// load_and_build, then select_channels: nothing after the errors went to stderr.
std::optional<SelectedScene> load_selected(const std::string& path, const GltfOptions& gltf,
                                           const std::vector<std::string>& names);

// --start and --end of a subcommand that shows a time range: both finite when given and end
// after start when both are; false after saying why.
bool check_time_range(const std::optional<double>& start, const std::optional<double>& end);

// Indices of the named channels in order, or nothing after naming the unknown ones on stderr.
// A track's name selects all its components, in order; a component's name ("NAME.x") that
// one. An empty list selects every channel.
std::optional<std::vector<std::size_t>> select_channels(const std::vector<Channel>& channels,
                                                        const std::vector<Track>& tracks,
                                                        const std::vector<std::string>& names);

// The track whose components include channel `index`, if any.
const Track* track_of(const std::vector<Track>& tracks, std::size_t index);

// The picked channels as the outputs group them: a whole track (its components picked in
// order, consecutively) is one group with `track` set; every other picked channel is a group
// of one.
struct OutputGroup {
  std::size_t begin = 0, count = 1;  // positions in `picked`
  const Track* track = nullptr;
};
std::vector<OutputGroup> output_groups(const std::vector<std::size_t>& picked,
                                       const std::vector<Track>& tracks);

}  // namespace animcurve::cli
