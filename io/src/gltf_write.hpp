// Internal to io/: the pieces of the glTF writer (gltf_write.cpp) that are plain byte and
// float-time arithmetic.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace animcurve::detail {

// The nearest float to t; the smallest float ≥ t; the float just below / above f.
float round_to_float(double t);
float ceil_to_float(double t);
float float_below(float f);
float float_above(float f);

// RFC 4648 base64 of `bytes`, padded with '='.
std::string base64(std::string_view bytes);

// A binary glTF: the 12-byte header, the JSON chunk (padded with spaces to 4 bytes) and, when
// `bin` is not empty, the BIN chunk (padded with zeros).
std::string glb_container(std::string_view json, std::string_view bin);

// Appends a 32-bit little-endian value.
void append_u32(std::string& out, std::uint32_t v);
void append_f32(std::string& out, float v);

}  // namespace animcurve::detail
