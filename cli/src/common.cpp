// Scene loading and channel selection for every subcommand.
#include "cli.hpp"

#include <cmath>
#include <iostream>
#include <new>
#include <set>

namespace animcurve::cli {

void print_error(std::string_view message) {
  std::cerr << "animcurve: error: " << message << '\n';
}

// The loader and the builder report running out of memory as an error of the scene
// ("cannot load the scene: std::bad_alloc"); the command reports it as what it is.
void rethrow_out_of_memory(const std::vector<SceneError>& errors) {
  const std::string_view what = std::bad_alloc().what();
  for (const SceneError& e : errors) {
    const std::string_view m = e.message;
    if (e.line == 0 && m.size() >= what.size() && m.substr(m.size() - what.size()) == what) {
      throw std::bad_alloc();
    }
  }
}

std::optional<LoadedScene> load_and_build(const std::string& path,
                                          std::vector<SceneError>* errors_out) {
  const std::string file = file_label(path);
  set_stage("loading ", file);
  std::vector<SceneError> errors;
  SceneLoad load = load_scene_file(path);
  rethrow_out_of_memory(load.errors);
  if (load.ok()) {
    set_stage("building channels");
    SceneChannels built = build_channels(*load.scene, file);
    rethrow_out_of_memory(built.errors);
    if (built.ok()) {
      set_stage("evaluating");
      return LoadedScene{std::move(*load.scene), std::move(built.channels)};
    }
    errors = std::move(built.errors);
  } else {
    errors = std::move(load.errors);
  }
  for (const SceneError& e : errors) std::cerr << e.format() << '\n';
  if (errors.empty()) {
    print_error(path + ": cannot load the scene");
    errors.push_back(SceneError{file, 0, 0, "", "cannot load the scene"});
  }
  if (errors_out != nullptr) *errors_out = std::move(errors);
  return std::nullopt;
}

std::optional<SelectedScene> load_selected(const std::string& path,
                                           const std::vector<std::string>& names) {
  std::optional<LoadedScene> loaded = load_and_build(path);
  if (!loaded) return std::nullopt;
  std::optional<std::vector<std::size_t>> picked = select_channels(loaded->channels, names);
  if (!picked) return std::nullopt;
  return SelectedScene{std::move(*loaded), std::move(*picked)};
}

bool check_time_range(const std::optional<double>& start, const std::optional<double>& end) {
  if ((start && !std::isfinite(*start)) || (end && !std::isfinite(*end))) {
    print_error("--start and --end must be finite numbers");
    return false;
  }
  if (start && end && !(*end > *start)) {
    print_error("--end " + format_number(*end) + " must be after --start " +
                format_number(*start));
    return false;
  }
  return true;
}

std::optional<std::vector<std::size_t>> select_channels(const std::vector<Channel>& channels,
                                                        const std::vector<std::string>& names) {
  std::vector<std::size_t> picked;
  if (names.empty()) {
    for (std::size_t i = 0; i < channels.size(); ++i) picked.push_back(i);
    return picked;
  }
  bool ok = true;
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (!seen.insert(name).second) {
      print_error("--channels names '" + name + "' twice");
      ok = false;
      continue;
    }
    const std::optional<std::size_t> i = find_channel(channels, name);
    if (!i) {
      print_error("--channels: " + unknown_channel_message(channels, name));
      ok = false;
      continue;
    }
    picked.push_back(*i);
  }
  if (!ok) return std::nullopt;
  return picked;
}

}  // namespace animcurve::cli
