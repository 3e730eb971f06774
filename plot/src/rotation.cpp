// Quaternion tracks as the pictures draw them (animcurve/plot/rotation.hpp).
#include <animcurve/plot/rotation.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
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
  const double a = c.start(), span = c.repetition_length();
  if (c.segments().empty() || !std::isfinite(t) || !(span > 0)) return signs_.front();
  // The repetition holding t (0: the keyed range or period), as the channel's time map places
  // it: a time on a boundary starts the repetition after it, its left limit ends the one
  // before; an open channel's keyed range keeps its end.
  double k = std::floor((t - a) / span);
  if (left && a + k * span == t) k -= 1;
  if (!c.wraps() && !left && t == c.end()) k = 0;
  if (!std::isfinite(k)) return k < 0 ? signs_.front() : signs_.back();
  if (k == 0) return keyed_sign(t, left);
  const Extrapolation e = k < 0 ? c.pre() : c.post();
  const bool odd = std::fmod(std::abs(k), 2.0) == 1.0;
  if (!c.wraps() && !cycles(e) && e != Extrapolation::oscillate) {
    return k < 0 ? signs_.front() : signs_.back();  // hold or linear
  }
  const bool mirrored = !c.wraps() && e == Extrapolation::oscillate && odd;
  const double phase = t - (a + k * span);
  double s = mirrored ? keyed_sign(a + span - phase, !left) : keyed_sign(a + phase, left);
  if (repetition_flip_ < 0 && (c.wraps() || cycles(e)) && odd) s = -s;
  return s;
}

TrackEvaluation DrawnRotation::evaluate(double t, bool left) const {
  TrackEvaluation e = evaluate_track_sided(channels_, track_, t, left);
  const double s = sign(t, left);
  e.value *= s;
  e.slope *= s;
  return e;
}

EulerCurves::EulerCurves(const DrawnRotation& rotation, RotationOrder order,
                         std::span<const double> times, std::span<const double> left_times)
    : rotation_(rotation), order_(order) {
  // The samples in order, a left limit before the value at its time; each angle continued from
  // the one before by whole turns.
  std::size_t j = 0;
  for (const double t : times) {
    while (j < left_times.size() && left_times[j] < t) ++j;
    if (j < left_times.size() && left_times[j] == t) {
      times_.push_back(t);
      left_.push_back(true);
    }
    times_.push_back(t);
    left_.push_back(false);
  }
  values_.reserve(times_.size());
  for (std::size_t i = 0; i < times_.size(); ++i) {
    const glm::dvec3 v = raw(times_[i], left_[i]);
    values_.push_back(i == 0 ? v : nearest(v, values_.back()));
  }
}

glm::dvec3 EulerCurves::nearest(const glm::dvec3& v, const glm::dvec3& ref) const {
  // The angles (a, b, c) applied in order are the rotation (a + 180°, 180° − b, c + 180°) too:
  // of the two, moved by whole turns, the one nearer the reference.
  const std::array<int, 3> axes = rotation_axes(order_);
  glm::dvec3 other = v;
  other[axes[0]] += 180.0;
  other[axes[1]] = 180.0 - other[axes[1]];
  other[axes[2]] += 180.0;
  std::vector<glm::dvec3> choices = {v, other};
  // At gimbal lock (the middle angle ±90°) only the first and last angles' sum or difference
  // is fixed: the first angle then follows the reference, the last takes the rest.
  if (std::abs(std::cos(v[axes[1]] * std::numbers::pi / 180.0)) < 1e-6) {
    const glm::dquat q = euler_to_quat(v * (std::numbers::pi / 180.0), order_);
    const double delta = ref[axes[0]] - v[axes[0]];
    for (const double sign : {1.0, -1.0}) {
      glm::dvec3 c = v;
      c[axes[0]] += delta;
      c[axes[2]] += sign * delta;
      const glm::dquat r = euler_to_quat(c * (std::numbers::pi / 180.0), order_);
      if (std::abs(glm::dot(q, r)) > 1.0 - 1e-9) choices.push_back(c);
    }
  }
  glm::dvec3 best = v;
  double best_distance = std::numeric_limits<double>::infinity();
  for (glm::dvec3 c : choices) {
    double distance = 0;
    for (int a = 0; a < 3; ++a) {
      c[a] += 360.0 * std::round((ref[a] - c[a]) / 360.0);
      distance += std::abs(c[a] - ref[a]);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = c;
    }
  }
  return best;
}

glm::dvec3 EulerCurves::raw(double t, bool left) const {
  const glm::dvec4 q = rotation_.evaluate(t, left).value;
  // glm::dquat's constructor takes (w, x, y, z).
  return quat_to_euler(glm::dquat(q.w, q.x, q.y, q.z), order_) * (180.0 / std::numbers::pi);
}

glm::dvec3 EulerCurves::value(double t, bool left) const {
  glm::dvec3 v = raw(t, left);
  if (values_.empty()) return v;
  // The reference: the last sample before t (at t: its left limit for `left`, else its value).
  std::size_t lo = 0, hi = times_.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    const bool before = times_[mid] < t || (times_[mid] == t && (!left || left_[mid]));
    if (before) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return nearest(v, values_[lo == 0 ? 0 : lo - 1]);
}

glm::dvec3 EulerCurves::slope(double t, bool left) const {
  const double h = 1e-6 * std::max(1.0, std::abs(t));
  return left ? (value(t, true) - value(t - h)) / h : (value(t + h) - value(t)) / h;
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
