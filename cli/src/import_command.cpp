// `animcurve import`: one animation of a glTF 2.0 file or of a file read through assimp
// (load_scene_file with GltfOptions, docs/interop.md), or a Maya .anim file's curves, written
// as a scene file of format version 2.
#include <iostream>

#include "cli.hpp"
#include "export_command.hpp"

namespace animcurve::cli {

int run_import(const ImportCommandOptions& o) {
  static constexpr std::string_view kJson[] = {".json"};
  static constexpr OutputFormat kFormats[] = {{"json", "an animcurve scene", kJson}};
  if (!choose_output_format("import", o.output, kFormats, o.format)) return kExitInvalid;
  Output out;  // checked and opened before any work
  if (!out.open(o.output, o.force)) return kExitInvalid;
  const std::string file = file_label(o.file);
  set_stage("loading ", file);
  GltfOptions gltf;
  gltf.animation = o.animation;
  SceneLoad load = load_scene_file(o.file, LoadLimits{}, gltf);
  if (!load.ok()) {
    for (const SceneError& e : load.errors) std::cerr << e.format() << '\n';
    if (load.errors.empty()) print_error(file + ": cannot load the file");
    return kExitInvalid;
  }
  print_read_warnings(load.warnings, o.file);
  if (load.animations.empty() && !is_maya_anim_file(o.file)) {
    // A scene file: there is nothing to import (every command reads it as it is).
    print_error(file +
                ": is an animcurve scene, not a glTF file: import reads .gltf, .glb and .anim "
                "files and the formats read through assimp (eval, check, plot and export read a "
                "scene file as it is)");
    return kExitInvalid;
  }
  set_stage("building channels");
  SceneChannels built = build_channels(*load.scene, file);
  if (!built.ok()) {
    for (const SceneError& e : built.errors) std::cerr << e.format() << '\n';
    return kExitInvalid;
  }
  set_stage("writing the scene");
  out.write(save_scene(*load.scene));
  return out.commit() ? kExitOk : kExitInvalid;
}

}  // namespace animcurve::cli
