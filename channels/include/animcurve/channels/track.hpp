// Tracks: a value of several components (a vector or a rotation quaternion) animated as a run
// of consecutive scalar component channels NAME.x, NAME.y, … with identical key times, interp
// and options (docs/channels.md, "Tracks"). Everything that works on channels works on the
// components; what needs the whole track (slerp, normalisation) reads the Track table.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec4.hpp>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/channel_spec.hpp>

namespace animcurve {

// What a track animates: a scalar (one channel), a vector of 2..4 components, or a rotation
// quaternion stored as [x, y, z, w] (glTF's order).
enum class ValueType : std::uint8_t { scalar, vec2, vec3, vec4, quat };
inline constexpr std::string_view kValueTypeNames[] = {"float", "vec2", "vec3", "vec4", "quat"};
std::string_view to_string(ValueType t);  // "float", "vec2", ...
std::optional<ValueType> parse_value_type(std::string_view name);
// The number of component channels: 1, 2, 3, 4, 4.
constexpr std::size_t component_count(ValueType t) {
  switch (t) {
    case ValueType::scalar: return 1;
    case ValueType::vec2: return 2;
    case ValueType::vec3: return 3;
    case ValueType::vec4: return 4;
    case ValueType::quat: return 4;
  }
  return 1;
}
inline constexpr std::string_view kComponentNames[] = {"x", "y", "z", "w"};
// The name of a component channel: "NAME.x", "NAME.y", "NAME.z", "NAME.w".
std::string component_name(std::string_view track, std::size_t component);

// A track: channels [first, first + component_count(type)) of a channel list.
struct Track {
  std::string name;
  ValueType type = ValueType::scalar;
  std::size_t first = 0;
};

// Validates the tracks against their component specs and prepares quaternion tracks so that
// each component spec builds into the right Channel: for every quat segment whose interp is
// linear, the component keys get Interp::slerp and Key::arc (the angle Ω between the
// normalised end quaternions after the shorter-arc flip), the keys' values normalised, and a
// flipped end quaternion stored as the next key's v_in (a dual value in component space; the
// rotation itself is continuous). Errors are located relative to the track's first component
// spec index, e.g. where "/channels/3/keys/2/v": "a quaternion key of zero length".
std::vector<SpecError> prepare_tracks(std::span<ChannelSpec> specs, std::span<const Track> tracks);

// Whole-track values at one time: components in order (unused ones 0); a quaternion
// normalised (x, y, z, w).
glm::dvec4 evaluate_track(std::span<const Channel> channels, const Track& track, double t);
// The same with its time derivative, at t (the value there) or as the left limit at t (the
// segment ending there): a quaternion's value is evaluate_track's normalised q̂ = q/|q|, its
// slope d(q/|q|)/dt = (q′ − q̂ (q̂ · q′))/|q| (zero where q is).
struct TrackEvaluation {
  glm::dvec4 value{0.0};
  glm::dvec4 slope{0.0};
};
TrackEvaluation evaluate_track_sided(std::span<const Channel> channels, const Track& track,
                                     double t, bool left);
// A quaternion track's rotation at t, normalised (glm::dquat's members x, y, z, w are the
// track's components x, y, z, w).
glm::dquat evaluate_rotation(std::span<const Channel> channels, const Track& track, double t);

}  // namespace animcurve
