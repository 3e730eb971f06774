// Scene loading and channel selection for every subcommand.
#include "cli.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <new>
#include <set>

#include <animcurve/runtime/sampler.hpp>

namespace animcurve::cli {

void print_error(std::string_view message) { std::cerr << "animcurve: error: " << message << '\n'; }

void print_warning(std::string_view message) {
  std::cerr << "animcurve: warning: " << message << '\n';
}

bool is_baked_file(const std::string& path) {
  if (path == "-") return false;
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, sizeof head);
  return Sampler::is_blob(
      std::as_bytes(std::span<const char>(head, static_cast<std::size_t>(in.gcount()))));
}

std::optional<std::vector<std::byte>> read_baked_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    print_error(path + ": cannot read the file");
    return std::nullopt;
  }
  const auto view = std::as_bytes(std::span<const char>(bytes));
  return std::vector<std::byte>(view.begin(), view.end());
}

namespace {

// A few warnings are printed as they are; more would bury the command's own output.
constexpr std::size_t kWarningsInFull = 3;

}  // namespace

void print_read_warnings(const std::vector<SceneError>& warnings, const std::string& path) {
  if (warnings.empty()) return;
  if (warnings.size() <= kWarningsInFull) {
    for (const SceneError& w : warnings) print_warning(w.format());
    return;
  }
  // The loader keeps LoadLimits::max_errors of them, and an entry of kind limit for the rest.
  const bool capped = warnings.back().kind == ErrorKind::limit;
  print_warning(file_label(path) + ": assimp gave " + (capped ? "more than " : "") +
                std::to_string(warnings.size() - (capped ? 1 : 0)) +
                " warnings while reading it; 'animcurve check " + path + "' lists them");
}

std::optional<LoadedScene> load_and_build(const std::string& path, const GltfOptions& gltf,
                                          std::vector<SceneError>* errors_out,
                                          bool print_warnings) {
  const std::string file = file_label(path);
  set_stage("loading ", file);
  std::vector<SceneError> errors;
  // Out of memory while loading or building is std::bad_alloc, which run_command reports with
  // the stage set here.
  if (is_baked_file(path)) {
    const std::string message = file +
                                ": a baked Sampler (animcurve bake) holds only runtime data, "
                                "no scene: 'animcurve eval --runtime " +
                                path + "' samples it";
    print_error(message);
    if (errors_out != nullptr) errors_out->push_back(SceneError{ErrorKind::unsupported, file, 0, 0, "", message});
    return std::nullopt;
  }
  SceneLoad load = load_scene_file(path, LoadLimits{}, gltf);
  if (load.ok()) {
    if (print_warnings) print_read_warnings(load.warnings, path);
    set_stage("building channels");
    SceneChannels built = build_channels(*load.scene, file);
    if (built.ok()) {
      set_stage("evaluating");
      return LoadedScene{std::move(*load.scene), std::move(built.channels),
                         std::move(load.animations), std::move(load.notes),
                         std::move(load.warnings)};
    }
    errors = std::move(built.errors);
  } else {
    errors = std::move(load.errors);
  }
  for (const SceneError& e : errors) std::cerr << e.format() << '\n';
  if (errors.empty()) {
    print_error(path + ": cannot load the scene");
    errors.push_back(SceneError{ErrorKind::io, file, 0, 0, "", "cannot load the scene"});
  }
  if (errors_out != nullptr) *errors_out = std::move(errors);
  return std::nullopt;
}

std::optional<SelectedScene> load_selected(const std::string& path, const GltfOptions& gltf,
                                           const std::vector<std::string>& names) {
  std::optional<LoadedScene> loaded = load_and_build(path, gltf);
  if (!loaded) return std::nullopt;
  std::optional<std::vector<std::size_t>> picked =
      select_channels(loaded->channels, loaded->scene.tracks, names);
  if (!picked) return std::nullopt;
  return SelectedScene{std::move(*loaded), std::move(*picked)};
}

bool check_time_range(const std::optional<double>& start, const std::optional<double>& end) {
  if ((start && !std::isfinite(*start)) || (end && !std::isfinite(*end))) {
    print_error("--start and --end must be finite numbers");
    return false;
  }
  if (start && end && !(*end > *start)) {
    print_error("--end " + format_number(*end) + " must be after --start " + format_number(*start));
    return false;
  }
  return true;
}

namespace {

// "the scene has no channel or track 'NAME'; did you mean 'X'? (it has: a (vec3), b, ...)":
// the names a user may choose, a track once with its type in place of its components.
std::string unknown_name_message(const std::vector<Channel>& channels,
                                 const std::vector<Track>& tracks, std::string_view name) {
  if (tracks.empty()) return unknown_channel_message(channels, name);
  constexpr std::size_t kListed = 20;
  std::vector<std::string_view> names;  // every name --channels takes, for the closest one
  std::vector<std::string> listed;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    names.push_back(channels[i].name());
    const Track* t = track_of(tracks, i);
    if (t == nullptr) {
      listed.push_back(channels[i].name());
    } else if (t->first == i) {
      names.push_back(t->name);
      listed.push_back(t->name + " (" + std::string(to_string(t->type)) + ")");
    }
  }
  std::string message = "the scene has no channel or track '" + std::string(name) + "'";
  if (const std::string_view best = closest_name(name, names); !best.empty()) {
    message += "; did you mean '" + std::string(best) + "'?";
  }
  message += " (it has: ";
  for (std::size_t k = 0; k < listed.size() && k < kListed; ++k) {
    message += (k ? ", " : "") + listed[k];
  }
  if (listed.size() > kListed) message += ", ...";
  return message + ")";
}

}  // namespace

const Track* track_of(const std::vector<Track>& tracks, std::size_t index) {
  for (const Track& t : tracks) {
    if (t.type != ValueType::scalar && index >= t.first &&
        index - t.first < component_count(t.type)) {
      return &t;
    }
  }
  return nullptr;
}

std::vector<OutputGroup> output_groups(const std::vector<std::size_t>& picked,
                                       const std::vector<Track>& tracks) {
  std::vector<OutputGroup> groups;
  for (std::size_t k = 0; k < picked.size();) {
    OutputGroup g{k, 1, nullptr};
    const Track* t = track_of(tracks, picked[k]);
    if (t != nullptr && t->first == picked[k]) {
      const std::size_t n = component_count(t->type);
      bool whole = k + n <= picked.size();
      for (std::size_t c = 0; whole && c < n; ++c) whole = picked[k + c] == t->first + c;
      if (whole) g = {k, n, t};
    }
    groups.push_back(g);
    k += g.count;
  }
  return groups;
}

std::optional<std::vector<std::size_t>> select_channels(const std::vector<Channel>& channels,
                                                        const std::vector<Track>& tracks,
                                                        const std::vector<std::string>& names) {
  std::vector<std::size_t> picked;
  if (names.empty()) {
    for (std::size_t i = 0; i < channels.size(); ++i) picked.push_back(i);
    return picked;
  }
  bool ok = true;
  std::set<std::string> seen;
  std::set<std::size_t> taken;
  for (const std::string& name : names) {
    if (!seen.insert(name).second) {
      print_error("--channels names '" + name + "' twice");
      ok = false;
      continue;
    }
    const auto track = std::find_if(tracks.begin(), tracks.end(), [&](const Track& t) {
      return t.type != ValueType::scalar && t.name == name;
    });
    std::vector<std::size_t> chosen;
    if (track != tracks.end()) {
      for (std::size_t c = 0; c < component_count(track->type); ++c) {
        chosen.push_back(track->first + c);
      }
    } else if (const std::optional<std::size_t> i = find_channel(channels, name)) {
      chosen.push_back(*i);
    } else {
      print_error("--channels: " + unknown_name_message(channels, tracks, name));
      ok = false;
      continue;
    }
    for (const std::size_t i : chosen) {
      if (!taken.insert(i).second) {
        print_error("--channels names '" + channels[i].name() +
                    "' twice (once as a component of its track)");
        ok = false;
        break;
      }
      picked.push_back(i);
    }
  }
  if (!ok) return std::nullopt;
  return picked;
}

}  // namespace animcurve::cli
