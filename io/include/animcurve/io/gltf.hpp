// Writing a scene as a glTF 2.0 animation (docs/interop.md, "Writing glTF"). Reading glTF is
// load_scene_file's (io/scene.hpp, GltfOptions).
//
// Each node NODE of the scene is one glTF node whose translation, rotation and scale are
// animated from
//  - tracks NODE.translation (or NODE.translate) and NODE.scale of type vec3 and NODE.rotation
//    (or NODE.rotate) of type quat, or
//  - scalar channels NODE.translate_x|y|z, NODE.scale_x|y|z and the Euler angles
//    NODE.rotate_x|y|z (degrees, or radians when the scene's extras.units say so), composed
//    into a quaternion in the chosen rotation order.
// A property whose keys glTF can hold as they are (all held → STEP, all linear → LINEAR, all
// cubic in time → CUBICSPLINE) is written exactly; every other one is baked into CUBICSPLINE
// keys within a tolerance, with the deviation measured at float key times.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/euler.hpp>  // RotationOrder, euler_to_quat
#include <animcurve/io/scene.hpp>

namespace animcurve {

struct GltfExportOptions {
  // A baked property deviates from the exact curve by at most tolerance × (1 + its value
  // range), the range being the largest of its components' ranges over [0, duration].
  double tolerance = 1e-5;
  RotationOrder rotation_order = RotationOrder::xyz;
  bool binary = false;    // .glb instead of .gltf JSON with the buffer as a base64 data URI
  std::string generator;  // asset.generator, e.g. "animcurve 1.2.0"
};

// How one animated node property was written.
struct GltfPropertyReport {
  std::string node;
  std::string path;                  // "translation", "rotation" or "scale"
  std::vector<std::string> sources;  // the scene's channel or track names it comes from
  std::string interpolation;         // "STEP", "LINEAR" or "CUBICSPLINE"
  bool exact = false;                // the keys as they are (else baked)
  // Exact: the sources' keys. Baked: the points it started from, the sources' keys and
  // segment joints inside [0, duration] (repeated by wrap and cycles) with 0 and duration.
  std::size_t source_keys = 0;
  std::size_t keys = 0;             // keys written
  double range = 0.0;               // the largest component range over [0, duration]
  double deviation = 0.0;           // the largest measured |glTF − exact| (component-wise)
  double relative_deviation = 0.0;  // deviation / (1 + range)
  std::vector<double> jumps;        // times of jumps written as two keys one float step apart
};

struct GltfExport {
  std::string bytes;  // the file, empty after errors
  std::vector<GltfPropertyReport> properties;
  std::vector<std::string> unmapped;  // channels that map to no node property (skipped)
  std::vector<std::string> weights;   // morph-target weights channels (skipped)
  // Nothing is written when there are errors. Their `file` is empty (the scene's file is the
  // caller's to name) and `pointer` is "/duration" for a duration glTF cannot hold, else "".
  std::vector<SceneError> errors;
  std::size_t nodes = 0;
  bool ok() const { return errors.empty(); }
};

// Writes the animation of [0, scene.duration] as a glTF 2.0 file: one node per animated node,
// every node in scene 0, one animation named after the scene, float accessors (the key times
// with min and max), the buffer embedded. `channels` are the scene's built channels
// (build_channels), indexed like scene.channels and scene.tracks.
GltfExport export_gltf(const Scene& scene, std::span<const Channel> channels,
                       const GltfExportOptions& options);

}  // namespace animcurve
