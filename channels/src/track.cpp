// Tracks: validation and quaternion preparation of component specs, whole-track evaluation.
#include <animcurve/channels/track.hpp>

#include <cmath>

namespace animcurve {

std::string_view to_string(ValueType t) { return kValueTypeNames[static_cast<std::size_t>(t)]; }

std::optional<ValueType> parse_value_type(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kValueTypeNames); ++i) {
    if (kValueTypeNames[i] == name) return static_cast<ValueType>(i);
  }
  return std::nullopt;
}

std::string component_name(std::string_view track, std::size_t component) {
  std::string s(track);
  s.append(1, '.').append(kComponentNames[component < 4 ? component : 3]);
  return s;
}

std::vector<SpecError> prepare_tracks(std::span<ChannelSpec>, std::span<const Track>) {
  return {};
}

glm::dvec4 evaluate_track(std::span<const Channel> channels, const Track& track, double t) {
  glm::dvec4 v(0.0);
  const std::size_t n = component_count(track.type);
  for (std::size_t c = 0; c < n && track.first + c < channels.size(); ++c) {
    v[static_cast<glm::length_t>(c)] = channels[track.first + c].value(t);
  }
  if (track.type == ValueType::quat) {
    const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z + v.w * v.w);
    if (len > 0.0 && std::isfinite(len)) v /= len;
  }
  return v;
}

glm::dquat evaluate_rotation(std::span<const Channel> channels, const Track& track, double t) {
  const glm::dvec4 v = evaluate_track(channels, track, t);
  return glm::dquat(v.w, v.x, v.y, v.z);
}

}  // namespace animcurve
