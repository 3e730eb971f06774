# animcurve_io: JSON scenes (load, validate, save), the glTF 2.0 animation reader and the reader
# of the formats assimp imports (FBX, BVH, Collada, .x, …). tinygltf (Debian's libtinygltf-dev)
# and assimp (libassimp-dev) both ship a CMake config and are private to io's sources.
find_package(TinyGLTF CONFIG REQUIRED)
find_package(assimp 5.2 CONFIG REQUIRED)
animcurve_library(animcurve_io DEPS animcurve_channels
                  PRIVATE_DEPS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF assimp::assimp)
