# animcurve_io: JSON scenes (load, validate, save) and the glTF 2.0 animation reader.
# tinygltf (Debian's libtinygltf-dev ships a CMake config) is private to io's sources.
find_package(TinyGLTF CONFIG REQUIRED)
animcurve_library(animcurve_io DEPS animcurve_channels
                  PRIVATE_DEPS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
