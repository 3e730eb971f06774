// Tracks (docs/channels.md, "Tracks"): validation of a track's component specs, the
// quaternion preparation (normalised keys, slerp segments along the shorter arc), and
// whole-track evaluation.
#include <animcurve/channels/track.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>

#include <glm/geometric.hpp>

namespace animcurve {
namespace {

std::string pointer(std::size_t channel, std::string_view rest) {
  std::string p = "/channels/";
  p.append(std::to_string(channel)).append(rest);
  return p;
}
std::string key_pointer(std::size_t channel, std::size_t key, std::string_view member) {
  std::string rest = "/keys/";
  rest.append(std::to_string(key)).append(1, '/').append(member);
  return pointer(channel, rest);
}

// |q| without overflow or underflow of the squares; 0 for a zero quaternion, NaN when a
// component is not finite.
double length(const std::array<double, 4>& q) {
  double scale = 0.0;
  for (const double c : q) scale = std::max(scale, std::abs(c));
  if (!std::isfinite(scale)) return std::numeric_limits<double>::quiet_NaN();
  if (scale == 0.0) return 0.0;
  double sum = 0.0;
  for (const double c : q) sum += (c / scale) * (c / scale);
  return scale * std::sqrt(sum);
}

bool same_tangent(const Tangent& a, const Tangent& b) {
  return a.rule == b.rule && a.width == b.width;
}

// What every component of a track shares, key by key and as a whole; the first difference
// found, or "" when there is none.
std::string key_difference(const Key& a, const Key& b) {
  if (a.t != b.t) return "t";
  if (a.interp != b.interp) return "interp";
  if (a.v_in.has_value() != b.v_in.has_value()) return "v_in";
  if (!same_tangent(a.in, b.in)) return "in";
  if (!same_tangent(a.out, b.out)) return "out";
  if (a.ease != b.ease) return "ease";
  if (a.back != b.back) return "back";
  if (a.amplitude != b.amplitude) return "amplitude";
  if (a.period != b.period) return "period";
  return {};
}

std::string spec_difference(const ChannelSpec& a, const ChannelSpec& b) {
  if (a.wrap != b.wrap) return "wrap";
  if (a.wrap && a.period != b.period) return "wrap";
  if (a.pre != b.pre) return "pre";
  if (a.post != b.post) return "post";
  if (a.smoothing != b.smoothing) return "smoothing";
  if (a.fps != b.fps) return "fps";
  if (a.regression != b.regression) return "regression";
  return {};
}

class TrackPreparer {
 public:
  TrackPreparer(std::span<ChannelSpec> specs, std::vector<SpecError>& errors)
      : specs_(specs), errors_(errors) {}

  void run(const Track& track) {
    const std::size_t n = component_count(track.type);
    if (track.type == ValueType::scalar) return;
    if (track.first >= specs_.size() || n > specs_.size() - track.first) {
      error(ErrorKind::missing, pointer(track.first, ""),
            "the " + std::string(to_string(track.type)) + " track '" + track.name + "' needs " +
                std::to_string(n) + " component channels from channel " +
                std::to_string(track.first) + ", but there are " + std::to_string(specs_.size()) +
                " channels");
      return;
    }
    const std::size_t before = errors_.size();
    check_components(track, n);
    if (errors_.size() != before) return;
    if (track.type == ValueType::quat) prepare_quaternion(track);
  }

 private:
  void error(ErrorKind kind, std::string where, std::string message) {
    errors_.push_back({kind, std::move(where), std::move(message)});
  }

  void check_components(const Track& track, std::size_t n) {
    const ChannelSpec& first = specs_[track.first];
    for (std::size_t c = 0; c < n; ++c) {
      const ChannelSpec& s = specs_[track.first + c];
      if (!s.key_form() || !s.points.empty()) {
        error(ErrorKind::conflict, pointer(track.first + c, ""),
              "component '" + s.name + "' of the track '" + track.name +
                  "' must be a key-form channel (keys, not points)");
        return;
      }
    }
    for (std::size_t c = 1; c < n; ++c) {
      const ChannelSpec& s = specs_[track.first + c];
      const std::size_t at = track.first + c;
      const std::string what = "component '" + s.name + "' of the track '" + track.name + "'";
      if (std::string d = spec_difference(first, s); !d.empty()) {
        error(ErrorKind::mismatch, pointer(at, "/" + d),
              what + " differs from component '" + first.name + "' in \"" + d +
                  "\"; every component of a track has "
                  "the same options");
        return;
      }
      if (s.keys.size() != first.keys.size()) {
        error(ErrorKind::mismatch, pointer(at, "/keys"),
              what + " has " + std::to_string(s.keys.size()) + " keys but component '" +
                  first.name + "' has " + std::to_string(first.keys.size()) +
                  "; every component of a track has the same keys");
        return;
      }
      for (std::size_t k = 0; k < s.keys.size(); ++k) {
        if (std::string d = key_difference(first.keys[k], s.keys[k]); !d.empty()) {
          error(ErrorKind::mismatch, key_pointer(at, k, d),
                what + " differs from component '" + first.name + "' in key " + std::to_string(k) +
                    "'s \"" + d +
                    "\"; the components of a track share "
                    "their key times, interpolations, tangent rules and options");
          return;
        }
      }
    }
  }

  std::array<double, 4> quaternion(const Track& track, std::size_t k, bool in) const {
    std::array<double, 4> q{};
    for (std::size_t c = 0; c < 4; ++c) {
      const Key& key = specs_[track.first + c].keys[k];
      q[c] = in ? key.v_in.value_or(key.v) : key.v;
    }
    return q;
  }
  void store(const Track& track, std::size_t k, const std::array<double, 4>& q, bool in) {
    for (std::size_t c = 0; c < 4; ++c) {
      Key& key = specs_[track.first + c].keys[k];
      if (in)
        key.v_in = q[c];
      else
        key.v = q[c];
    }
  }

  void prepare_quaternion(const Track& track) {
    const ChannelSpec& first = specs_[track.first];
    if (!first.wrap) {
      const std::pair<const char*, Extrapolation> ends[] = {{"pre", first.pre},
                                                            {"post", first.post}};
      for (const auto& [side, mode] : ends) {
        if (mode == Extrapolation::linear || mode == Extrapolation::cycle_offset) {
          error(ErrorKind::conflict, pointer(track.first, std::string("/") + side),
                "the quaternion track '" + track.name + "' has " + side + " = \"" +
                    std::string(to_string(mode)) +
                    "\": a quaternion track cannot extrapolate linearly; use hold, cycle or "
                    "oscillate");
        }
      }
    }
    const std::size_t n = first.keys.size();
    // A zero-length key value (or v_in) is refused. Non-finite components are left for
    // Channel::build to report. The values stay as stored: held and cubic segments
    // interpolate them and evaluate_track normalises the result (glTF's rule).
    bool finite = true;
    for (std::size_t k = 0; k < n; ++k) {
      for (const bool in : {false, true}) {
        if (in && !first.keys[k].v_in) continue;
        const double len = length(quaternion(track, k, in));
        if (std::isnan(len)) {
          finite = false;
        } else if (len == 0.0) {
          error(ErrorKind::range, key_pointer(track.first, k, in ? "v_in" : "v"),
                "a quaternion key of zero length (track '" + track.name +
                    "'): a rotation needs a quaternion [x, y, z, w] other than [0, 0, 0, 0]");
          finite = false;
        }
      }
    }
    if (!finite || n < 2) return;
    // Linear segments become slerps between the normalised keys along the shorter arc: the
    // end quaternion flipped when its dot product with the start is negative, stored as the
    // end key's v_in (the same rotation). A slerp's start key takes its normalised value; when
    // the segment before it is not a slerp, that segment keeps ending at the stored value (as
    // the key's v_in). A wrapped track's closing segment runs from the last key to the first.
    // A wrapped track's last key at t0 + L that repeats the first is its closing key, which
    // Channel::build drops (its v_in becomes the first key's): no segment leaves it.
    const Key& a = first.keys.front();
    const Key& z = first.keys.back();
    const double scale = std::max({1.0, std::abs(a.t), std::abs(first.period)});
    const bool closing = first.wrap && std::abs(z.t - (a.t + first.period)) <= 1e-12 * scale;
    const std::size_t segments = first.wrap && !closing ? n : n - 1;
    std::vector<bool> slerps(n, false);  // before any key becomes Interp::slerp below
    for (std::size_t k = 0; k < segments; ++k) slerps[k] = first.keys[k].interp == Interp::linear;
    auto is_slerp = [&](std::size_t k) { return slerps[k]; };
    auto normalised = [](std::array<double, 4> q) {
      const double len = length(q);
      for (double& c : q) c /= len;
      return q;
    };
    for (std::size_t k = 0; k < segments; ++k) {
      if (!is_slerp(k)) continue;
      const std::size_t next = (k + 1) % n;
      // The segment ending at key k: the one before it, or for k = 0 a wrapped track's closing
      // segment (when it has no closing key).
      const bool has_previous = k > 0 || (first.wrap && !closing);
      const std::size_t previous = k > 0 ? k - 1 : n - 1;
      if (has_previous && !is_slerp(previous) && !first.keys[k].v_in) {
        store(track, k, quaternion(track, k, false), true);
      }
      const std::array<double, 4> q0 = normalised(quaternion(track, k, false));
      store(track, k, q0, false);
      std::array<double, 4> q1 = normalised(quaternion(track, next, true));
      double dot = 0.0;
      for (std::size_t c = 0; c < 4; ++c) dot += q0[c] * q1[c];
      if (dot < 0.0) {
        for (double& c : q1) c = -c;
      }
      store(track, next, q1, true);
      // Ω = 2 atan2(|q1 − q0|, |q1 + q0|): accurate for nearly equal and nearly opposite
      // pairs alike, where acos(q0 · q1) loses half the digits.
      std::array<double, 4> diff{}, sum{};
      for (std::size_t c = 0; c < 4; ++c) {
        diff[c] = q1[c] - q0[c];
        sum[c] = q1[c] + q0[c];
      }
      const double arc = 2.0 * std::atan2(length(diff), length(sum));
      for (std::size_t c = 0; c < 4; ++c) {
        Key& key = specs_[track.first + c].keys[k];
        key.interp = Interp::slerp;
        key.arc = std::clamp(arc, 0.0, 0.5 * 3.141592653589793);
      }
    }
  }

  std::span<ChannelSpec> specs_;
  std::vector<SpecError>& errors_;
};

}  // namespace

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

std::vector<SpecError> prepare_tracks(std::span<ChannelSpec> specs, std::span<const Track> tracks) {
  std::vector<SpecError> errors;
  TrackPreparer preparer(specs, errors);
  for (const Track& track : tracks) preparer.run(track);
  return errors;
}

TrackEvaluation evaluate_track_sided(std::span<const Channel> channels, const Track& track,
                                     double t, bool left) {
  TrackEvaluation out;
  const std::size_t n = component_count(track.type);
  if (track.first >= channels.size() || n > channels.size() - track.first) return out;
  for (std::size_t c = 0; c < n; ++c) {
    const Channel& channel = channels[track.first + c];
    const Evaluation e = left ? channel.evaluate_left(t) : channel.evaluate(t);
    out.value[static_cast<glm::length_t>(c)] = e.value;
    out.slope[static_cast<glm::length_t>(c)] = e.slope;
  }
  if (track.type == ValueType::quat) {
    const glm::dvec4 v = out.value;
    const double len = length({v.x, v.y, v.z, v.w});
    // A zero quaternion (components interpolated through the origin) stays zero: never NaN.
    if (len > 0.0 && std::isfinite(len)) {
      out.value = v / len;
      out.slope = (out.slope - out.value * glm::dot(out.value, out.slope)) / len;
    } else {
      out.slope = glm::dvec4(0.0);
    }
  }
  return out;
}

glm::dvec4 evaluate_track(std::span<const Channel> channels, const Track& track, double t) {
  return evaluate_track_sided(channels, track, t, false).value;
}

glm::dquat evaluate_rotation(std::span<const Channel> channels, const Track& track, double t) {
  const glm::dvec4 v = evaluate_track(channels, track, t);
  // glm's constructor takes (w, x, y, z); the track's components are x, y, z, w.
  return glm::dquat(v.w, v.x, v.y, v.z);
}

}  // namespace animcurve
