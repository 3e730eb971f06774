// The Sampler's documented accuracy bound (docs/performance.md, "Accuracy"), in one place for
// the library, its tests and its fuzz targets.
#include <algorithm>
#include <cmath>
#include <limits>

#include <animcurve/channels/sampler.hpp>

namespace animcurve {

double SamplerBuilder::Bound::at(double exact) const {
  constexpr double kFloatEpsilon = std::numeric_limits<float>::epsilon();
  return tolerance * (1.0 + range) + 4.0 * kFloatEpsilon * (std::abs(exact) + 2.0 * magnitude);
}

SamplerBuilder::Bound SamplerBuilder::accuracy_bound(const Channel& channel, double tolerance) {
  const auto keys = channel.keys();
  const auto segments = channel.segments();
  if (keys.empty() && segments.empty()) {
    return {0.0, std::abs(channel.value(channel.start())), tolerance};
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, magnitude = 0.0;
  auto add = [&](double y) {
    lo = std::min(lo, y);
    hi = std::max(hi, y);
    magnitude = std::max(magnitude, std::abs(y));
  };
  for (const Segment& s : segments)
    for (const glm::dvec2& p : s.bezier.v) add(p.y);
  // The keys too: a step channel's last key is in no segment, yet a cycle-offset end rises by it.
  for (const glm::dvec2& k : keys) add(k.y);
  return {hi - lo, magnitude, tolerance};
}

}  // namespace animcurve
