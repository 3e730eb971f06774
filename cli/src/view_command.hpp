// `animcurve view`: the interactive HTML graph editor of a scene (animcurve/plot/view.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <animcurve/io/scene.hpp>

namespace animcurve::cli {

struct ViewCommandOptions {
  std::string scene;
  GltfOptions gltf;                   // --animation, when the scene is a glTF file
  std::string output;                 // "-": standard output
  std::string format;                 // --format ("" : -o's extension decides)
  bool force = false;                 // -o may replace a file without write permission (output.hpp)
  std::vector<std::string> channels;  // empty: every channel
  std::optional<double> start, end;   // the time range shown at first
};

int run_view(const ViewCommandOptions& options);

}  // namespace animcurve::cli
