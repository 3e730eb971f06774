// Internal to io/: what the readers of other formats (glTF, the formats assimp reads) share when
// they turn one animation of a file into a scene: the choice of the animation by name or index,
// and an animated property's keys appended as the component channels of a track, so that every
// reader builds NODE.translation, NODE.rotation and NODE.scale the same way.
#pragma once

#include <cstddef>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <animcurve/channels/channel_spec.hpp>
#include <animcurve/channels/track.hpp>
#include <animcurve/io/scene.hpp>

#include "error_sink.hpp"

namespace animcurve::detail {

// The animation `wanted` names among `names` (the file's animations in order, "" for an
// unnamed one): its exact name first, else its index ("0", "1", …); the first when `wanted` is
// "". A file without animations, or no such animation, is an error at `pointer` (the file's
// list of animations) naming what the file has.
std::optional<std::size_t> pick_animation(std::span<const std::string> names,
                                          const std::string& wanted, std::string_view pointer,
                                          ErrorSink& sink);

// One animated property as read: key times in seconds, strictly increasing, and per key the
// value's components (× 3 when cubic: in-tangent, value, out-tangent, each a whole value).
struct PropertyKeys {
  std::vector<double> times;
  std::vector<double> values;
  Interp interp = Interp::linear;
  bool cubic = false;
};

// Appends the channels of the property `name`: for a vector or quaternion `type` the track's
// component channels NAME.x, NAME.y, … and its Track entry, for a scalar the one channel NAME.
// Every channel holds its keys' interpolation, extrapolates as `pre` and `post` say and does
// not wrap. A name `used` already has and the channel limit are errors at `pointer`; returns
// false after one.
bool add_property(Scene& scene, const std::string& name, ValueType type, const PropertyKeys& keys,
                  Extrapolation pre, Extrapolation post, std::set<std::string>& used,
                  const LoadLimits& limits, std::string_view pointer, ErrorSink& sink);

}  // namespace animcurve::detail
