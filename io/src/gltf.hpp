// Internal to io/: glTF 2.0 animations read into scenes of tracks (docs/interop.md, "Reading
// glTF"). tinygltf reads the container, the JSON and the buffers; everything an animation uses
// (samplers, accessors, buffer views) is validated here, and every problem comes back as a
// SceneError whose pointer is the glTF file's JSON pointer. Nothing here throws.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <animcurve/io/scene.hpp>

namespace animcurve::detail {

// True when `bytes` are a binary glTF (the glb magic "glTF") or JSON whose top-level object
// has an "asset" member. A cheap scan of the top level, not a parse: the loader decides.
bool looks_like_gltf(std::string_view bytes);
// For a file named .glb whose content is not glTF (looks_like_gltf), or one named .gltf that is
// not even a JSON object: what the file is not ("not a glTF file: ..."), instead of the scene
// parser's complaint about its first byte. Otherwise (any other name too) nothing.
std::optional<std::string> not_gltf(std::string_view bytes, std::string_view path);

// One animation of a glTF file (`bytes`: .gltf JSON or .glb) as a scene: each channel of the
// animation a track NODE.PATH (translation and scale vec3, rotation quat, weights one float
// channel NODE.weights.K per morph target). `file` names it in errors; external buffers are
// read relative to `base_dir` ("" for the working directory), and a URI that is absolute or
// climbs out with ".." is refused.
SceneLoad load_gltf(std::string_view bytes, std::string_view file, const std::string& base_dir,
                    const GltfOptions& options, const LoadLimits& limits = {});

}  // namespace animcurve::detail
