// The offline side of the runtime Sampler (<animcurve/runtime/sampler.hpp>): SamplerBuilder
// compiles channels into the Sampler's pieces, refuses what the float runtime cannot represent,
// and states the accuracy bound a sample keeps. The runtime only reads what it builds (or what
// Sampler::save baked of it).
//
// Compiling turns every segment into pieces that are polynomials in normalised local time
// x = float(t − t0) · scale (0 ≤ x ≤ 1 over the piece): step, held-next, straight and hermite
// segments exactly (degree 0, 1, 3), parametric Bézier, easing and slerp segments as degree-7
// polynomials interpolated at Chebyshev nodes and verified on a dense grid against the exact
// θ(t), split only where one does not fit (channels/src/sampler/compile.cpp).
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/track.hpp>
#include <animcurve/runtime/sampler.hpp>

namespace animcurve {

// A channel the float runtime cannot represent (docs/performance.md, "What the Sampler
// refuses"): its index in the channels the Sampler was built from, its name, and why.
struct SamplerRefusal {
  std::size_t index = 0;
  std::string name;
  std::string reason;
};

// Thrown by SamplerBuilder::build when some channels are outside the float runtime's domain;
// what() names every refused channel ("channel 2 'arm.x': …; channel 5 …"). The exact path
// (Channel) still evaluates them.
class SamplerRangeError : public std::domain_error {
 public:
  explicit SamplerRangeError(std::vector<SamplerRefusal> refused);
  std::span<const SamplerRefusal> refused() const { return refused_; }

 private:
  std::vector<SamplerRefusal> refused_;
};

// How a Sampler is compiled.
struct SamplerSettings {
  // The relative accuracy bound the pieces are fitted to (SamplerBuilder::Bound): a sample is
  // within tolerance × (1 + the channel's key value range), plus float's own resolution, of the
  // exact value. From kMinTolerance to kMaxTolerance; a smaller one makes more pieces (memory,
  // cache misses), a larger one fewer.
  double tolerance = Sampler::kDefaultTolerance;
  SamplerKernel kernel = SamplerKernel::automatic;
  static constexpr double kMinTolerance = 1e-7;
  static constexpr double kMaxTolerance = 1e-2;
};

struct SamplerBuilder {
  // Compiles the channels. The sampler keeps no reference to them. Throws SamplerRangeError
  // when any channel is outside the domain below (refusals()).
  //
  // `tracks` (indices into `channels`; docs/channels.md, "Tracks"): the sampler normalises each
  // quaternion track (Sampler::sample). Vector tracks need nothing beyond their component
  // channels. Slerp segments are fitted within the accuracy bound like easing segments. Throws
  // std::invalid_argument for a track beyond the channels or a channel in two quaternion tracks,
  // for a tolerance outside [kMinTolerance, kMaxTolerance] (or NaN), and for a kernel the CPU
  // does not have.
  static Sampler build(std::span<const Channel> channels, std::span<const Track> tracks = {},
                       const SamplerSettings& settings = {});

  // The float runtime's domain, per channel: every segment between kMinSpacing and
  // kMaxSpacing seconds long (a wrapped channel's period at most kMaxSpacing), every control
  // value |θ| ≤ kMaxValue, and a linear extrapolation's slope |dθ/dt| ≤ kMaxSlope. Inside it
  // the pieces are floats of normal range, the local time float(t − t0) · scale resolves
  // every piece, and a sample is within the accuracy bound of Channel::value (or, where its
  // exact value lies beyond float's range, ±FLT_MAX: sample never returns inf or NaN).
  static constexpr double kMaxValue = 1e32;
  static constexpr double kMaxSlope = 1e30;
  static constexpr double kMinSpacing = 1e-30;
  static constexpr double kMaxSpacing = 1e30;
  // Why the float runtime cannot represent this channel, or "" when it can.
  static std::string range_problem(const Channel& channel);
  // The channels build would refuse (empty: it compiles them all).
  static std::vector<SamplerRefusal> refusals(std::span<const Channel> channels);

  // The documented accuracy bound (docs/performance.md, "Accuracy"): a sample of a channel
  // whose exact value is θ, from a sampler of tolerance τ, is within accuracy_bound(channel,
  // τ).at(θ) of it, that is τ × (1 + R) + 4 float roundings of |θ| + 2M, R the range and M
  // the largest magnitude of the channel's control values and keys. The second term is
  // float's own resolution: a value near 0 reached from keys far from 0 (linear
  // extrapolation, cycle-offset) is a sum of float terms as large as the keys.
  // Sampler::fit_error() above the tolerance means some piece could not meet it (times so large
  // that double no longer resolves the key spacing).
  struct Bound {
    double range = 0.0;                             // R
    double magnitude = 0.0;                         // M
    double tolerance = Sampler::kDefaultTolerance;  // τ
    double at(double exact) const;
  };
  // R and M of one channel (and τ = tolerance): a pass over its segments, not meant for a
  // sampling loop. For a sampler built with other settings: accuracy_bound(ch, s.tolerance()).
  static Bound accuracy_bound(const Channel& channel,
                              double tolerance = Sampler::kDefaultTolerance);
  // A piece whose relative error exceeds kFitShare × the tolerance is split (six tenths,
  // leaving room for the float rounding of time and value and for the error between the
  // points of the verification grid); kFitTolerance is that of the default tolerance.
  static constexpr double kFitShare = 0.6;
  static constexpr double kFitTolerance = kFitShare * Sampler::kDefaultTolerance;
};

}  // namespace animcurve
