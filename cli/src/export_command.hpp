// `animcurve export` (a scene as a glTF 2.0 animation, animcurve/io/gltf.hpp) and
// `animcurve import` (one animation of a glTF file as a scene).
#pragma once

#include <string>

#include <animcurve/io/scene.hpp>

namespace animcurve::cli {

struct ExportCommandOptions {
  std::string scene;
  GltfOptions gltf;         // --animation, when the scene is a glTF file
  std::string output;       // .glb: binary glTF; .gltf, no extension or -: glTF JSON
  std::string format;       // --format gltf|glb ("" : -o's extension decides)
  double tolerance = 1e-5;  // relative to 1 + each property's value range
  std::string rotation_order = "xyz";
  bool strict = false;  // refuse channels that map to no node property
  bool force = false;   // -o may replace a file without write permission (output.hpp)
};
int run_export(const ExportCommandOptions& options);

struct ImportCommandOptions {
  std::string file;
  std::string output;     // "" or "-": standard output
  std::string format;     // --format json ("" : -o's extension decides)
  std::string animation;  // name or index; "" for the first
  bool force = false;
};
int run_import(const ImportCommandOptions& options);

}  // namespace animcurve::cli
