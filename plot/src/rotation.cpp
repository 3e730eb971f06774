// Quaternion tracks as the pictures draw them (animcurve/plot/rotation.hpp).
#include <animcurve/plot/rotation.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace animcurve {

namespace {

bool cycles(Extrapolation e) {
  return e == Extrapolation::cycle || e == Extrapolation::cycle_offset;
}

// −1 when the two rotations lie on opposite hemispheres.
double side(const glm::dvec4& a, const glm::dvec4& b) { return glm::dot(a, b) < 0 ? -1.0 : 1.0; }

}  // namespace

DrawnRotation::DrawnRotation(std::span<const Channel> channels, const Track& track)
    : channels_(channels), track_(track) {
  valid_ = track.type == ValueType::quat && track.first < channels.size() &&
           channels.size() - track.first >= 4;
  if (!valid_) return;
  const Channel& c = component(0);
  for (const Knot& k : c.knots()) times_.push_back(k.t);
  if (times_.empty()) times_.push_back(c.start());
  signs_.assign(times_.size(), 1.0);
  for (std::size_t k = 1; k < times_.size(); ++k) {
    const glm::dvec4 left = evaluate_track_sided(channels_, track_, times_[k], true).value;
    const glm::dvec4 right = evaluate_track_sided(channels_, track_, times_[k], false).value;
    signs_[k] = signs_[k - 1] * side(left, right);
  }
  // A cycled repetition starts as the keyed range does; when the range ends on the other
  // hemisphere, every other repetition is drawn as −q.
  if (!c.segments().empty() && (c.wraps() || cycles(c.pre()) || cycles(c.post()))) {
    const double a = c.start(), end = a + c.repetition_length();
    const glm::dvec4 left =
        keyed_sign(end, true) * evaluate_track_sided(channels_, track_, end, true).value;
    const glm::dvec4 right = signs_[0] * evaluate_track_sided(channels_, track_, a, false).value;
    repetition_flip_ = side(left, right);
  }
}

double DrawnRotation::keyed_sign(double local, bool left) const {
  // The stretch holding `local`: the last knot before it (at or before it from the right).
  const auto it = left ? std::lower_bound(times_.begin(), times_.end(), local)
                       : std::upper_bound(times_.begin(), times_.end(), local);
  const std::size_t k =
      it == times_.begin() ? 0 : static_cast<std::size_t>(it - times_.begin()) - 1;
  return signs_[k];
}

double DrawnRotation::sign(double t, bool left) const {
  if (!valid_) return 1.0;
  const Channel& c = component(0);
  if (c.segments().empty() || !std::isfinite(t)) return signs_.front();
  const Channel::TimeMap m = c.map_time(t);
  if (m.region == TimeRegion::before) return signs_.front();
  if (m.region == TimeRegion::after) return signs_.back();
  double s = keyed_sign(m.local_t, m.mirrored ? !left : left);
  const double a = c.start(), span = c.repetition_length();
  const bool outside = t < a || t > c.end();
  const bool cycled = c.wraps() || (t < a ? cycles(c.pre()) : cycles(c.post()));
  if (repetition_flip_ < 0 && outside && cycled && span > 0) {
    double k = std::floor((t - a) / span);
    if (left && a + k * span == t) k -= 1;
    if (std::isfinite(k) && std::fmod(std::abs(k), 2.0) == 1.0) s = -s;
  }
  return s;
}

TrackEvaluation DrawnRotation::evaluate(double t, bool left) const {
  TrackEvaluation e = evaluate_track_sided(channels_, track_, t, left);
  const double s = sign(t, left);
  e.value *= s;
  e.slope *= s;
  return e;
}

ShownRotations::ShownRotations(std::span<const Channel> shown, std::span<const Channel> scene,
                               std::span<const Track> tracks) {
  std::unordered_map<std::string, std::pair<std::ptrdiff_t, std::size_t>> by_name;
  for (const Track& t : tracks) {
    DrawnRotation r(scene, t);
    if (!r.valid()) continue;
    const auto index = static_cast<std::ptrdiff_t>(rotations_.size());
    bool named = true;
    for (std::size_t c = 0; c < 4; ++c)
      named = named && r.component(c).name() == component_name(t.name, c);
    if (!named) continue;
    for (std::size_t c = 0; c < 4; ++c)
      by_name.emplace(component_name(t.name, c), std::pair{index, c});
    rotations_.push_back(std::move(r));
  }
  which_.assign(shown.size(), {-1, 0});
  for (std::size_t i = 0; i < shown.size(); ++i) {
    if (const auto it = by_name.find(shown[i].name()); it != by_name.end()) which_[i] = it->second;
  }
}

const DrawnRotation* ShownRotations::rotation(std::size_t i) const {
  if (i >= which_.size() || which_[i].first < 0) return nullptr;
  return &rotations_[static_cast<std::size_t>(which_[i].first)];
}

}  // namespace animcurve
