// The animation choice and the track building that the glTF and assimp readers share.
#include "animation_tracks.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace animcurve::detail {

std::optional<std::size_t> pick_animation(std::span<const std::string> names,
                                          const std::string& wanted, std::string_view pointer,
                                          ErrorSink& sink) {
  const std::size_t count = names.size();
  if (count == 0) {
    sink.at(ErrorKind::missing, "", "the file has no animation");
    return std::nullopt;
  }
  if (wanted.empty()) return 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (names[i] == wanted) return i;
  }
  if (wanted.size() < 10 &&
      std::all_of(wanted.begin(), wanted.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const std::size_t index = std::stoul(wanted);
    if (index < count) return index;
  }
  std::string listed;
  for (std::size_t i = 0; i < count; ++i) {
    if (!listed.empty()) listed += ", ";
    listed += (names[i].empty() ? std::string("unnamed") : "'" + names[i] + "'") + " (" +
              std::to_string(i) + ")";
  }
  sink.at(ErrorKind::unknown_name, pointer,
          "the file has no animation '" + wanted + "'; it has " + listed);
  return std::nullopt;
}

bool add_property(Scene& scene, const std::string& name, ValueType type, const PropertyKeys& keys,
                  Extrapolation pre, Extrapolation post, std::set<std::string>& used,
                  const LoadLimits& limits, std::string_view pointer, ErrorSink& sink) {
  const std::size_t n = component_count(type);
  if (scene.channels.size() + n > limits.max_channels) {
    sink.at(ErrorKind::limit, pointer,
            "more than " + std::to_string(limits.max_channels) +
                " channels (LoadLimits::max_channels)");
    return false;
  }
  const std::size_t first = scene.channels.size();
  for (std::size_t j = 0; j < n; ++j) {
    ChannelSpec spec;
    spec.name = type == ValueType::scalar ? name : component_name(name, j);
    if (!used.insert(spec.name).second) {
      sink.at(ErrorKind::duplicate, pointer,
              "the channel name '" + spec.name + "' is taken by another node's");
      scene.channels.resize(first);
      return false;
    }
    spec.pre = pre;
    spec.post = post;
    spec.wrap = false;
    const auto value = [&](std::size_t element) { return keys.values[element * n + j]; };
    spec.keys.reserve(keys.times.size());
    for (std::size_t k = 0; k < keys.times.size(); ++k) {
      Key key;
      key.t = keys.times[k];
      key.interp = keys.interp;
      if (keys.cubic) {
        key.v = value(3 * k + 1);
        key.in.rule = TangentRule::given;
        key.in.slope = value(3 * k);
        key.out.rule = TangentRule::given;
        key.out.slope = value(3 * k + 2);
      } else {
        key.v = value(k);
      }
      spec.keys.push_back(key);
    }
    scene.channels.push_back(std::move(spec));
  }
  if (type != ValueType::scalar) scene.tracks.push_back({name, type, first});
  return true;
}

}  // namespace animcurve::detail
