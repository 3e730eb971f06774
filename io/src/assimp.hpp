// Internal to io/: the animations of the formats assimp reads — FBX, BVH, Collada, DirectX .x,
// LightWave scenes, 3DS, ASE, Half-Life MDL, SMD, MD5, … — as scenes of tracks, built as the
// glTF reader builds them (docs/interop.md, "Reading FBX, BVH, Collada and other formats").
// assimp opens the file and what it references; every failure and warning it reports comes
// back located (the file, and a pointer into assimp's aiScene where there is one). Nothing here
// throws but std::bad_alloc; no assimp type appears outside io/'s sources but this declaration.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include <animcurve/io/scene.hpp>

struct aiScene;

namespace animcurve::detail {

// The file name extensions (lower case, with the dot) load_scene_file reads through assimp:
// those of the assimp importers that produce animations. .gltf and .glb are not among them
// (gltf.hpp reads glTF), nor .xml (Collada, Irrlicht and Ogre share it).
std::span<const std::string_view> assimp_extensions();
// True when `path` ends in one of assimp_extensions(), whatever the case.
bool reads_with_assimp(std::string_view path);

// Reads the file at `path` with assimp (no post-processing) and one of its animations as
// scene_from_assimp does; `file` names it in messages. A file assimp cannot read is an error
// with assimp's reasons.
SceneLoad load_assimp(const std::string& path, std::string_view file, const GltfOptions& options,
                      const LoadLimits& limits);

// The animation options.animation picks of an imported scene: per node channel the tracks
// NODE.translation (vec3, linear), NODE.rotation (quat, slerp) and NODE.scale (vec3, linear),
// per morph channel a float channel NODE.weights.K per target, per mesh channel a held float
// channel NODE.mesh; times are ticks over the ticks per second (25 when the file gives 0).
// `format` is the file's extension without the dot, lower case ("fbx"), for the notes.
SceneLoad scene_from_assimp(const aiScene& scene, std::string_view file, std::string_view format,
                            const GltfOptions& options, const LoadLimits& limits);

}  // namespace animcurve::detail
