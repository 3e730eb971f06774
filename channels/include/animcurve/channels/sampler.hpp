// The runtime Sampler: compiled once from a set of channels into flat, read-only arrays and
// shared by any number of threads; each playback owns a Cursor that remembers every channel's
// current piece so forward playback needs no search. Values are float, time is double.
//
// Compiling turns every segment into pieces that are polynomials in normalised local time
// x = float(t − t0) · scale (0 ≤ x ≤ 1 over the piece): step, held-next, straight and hermite
// segments exactly (degree 0, 1, 3), parametric Bézier, easing and slerp segments as degree-7
// polynomials interpolated at Chebyshev nodes and verified on a dense grid against the exact
// θ(t), split only where one does not fit.
// A sample is then: the time map (once per period of wrapped channels), the cursor check,
// Horner — the last two in a loop compiled for AVX-512, AVX2/FMA and portable x86-64, chosen when
// a sampler is built (SamplerSettings::kernel).
//
// This header is the API; the compiled data and the code behind it live in channels/src/sampler/
// (compile.cpp, kernels.cpp, runtime.cpp, parallel.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/track.hpp>

namespace animcurve {

class Sampler;
namespace detail {
// The compiled channels (channels/src/sampler/data.hpp): immutable once built, shared by the
// copies of a Sampler.
struct SamplerData;
// The sampling code behind Sampler's entry points (channels/src/sampler/runtime.hpp).
class SamplerRuntime;
}  // namespace detail

// A channel the float runtime cannot represent (docs/performance.md, "What the Sampler
// refuses"): its index in the channels the Sampler was built from, its name, and why.
struct SamplerRefusal {
  std::size_t index = 0;
  std::string name;
  std::string reason;
};

// Thrown by the Sampler's constructor when some channels are outside the float runtime's
// domain; what() names every refused channel ("channel 2 'arm.x': …; channel 5 …"). The exact
// path (Channel) still evaluates them.
class SamplerRangeError : public std::domain_error {
 public:
  explicit SamplerRangeError(std::vector<SamplerRefusal> refused);
  std::span<const SamplerRefusal> refused() const { return refused_; }

 private:
  std::vector<SamplerRefusal> refused_;
};

// Caller-owned playback state: one per playback (per thread). Never stale: a cursor whose
// remembered piece does not contain the requested time falls back to a search. A default,
// moved-from or other sampler's cursor is rebuilt on its first use.
class SamplerCursor {
 public:
  SamplerCursor() = default;

 private:
  friend class detail::SamplerRuntime;
  // Which sampler this cursor was made for (a serial number, never reused); any other cursor
  // is rebuilt on first use, so no cursor can make a sample wrong.
  std::uint64_t owner_ = 0;
  std::size_t count_ = 0;
  // The last time sampled, per call: forward playback predicts the next frame's time from it
  // and prefetches the pieces that frame will enter.
  double last_t_ = 0.0;
  double step_ = 0.0;
  // Per channel (internal order), a copy of its current piece, struct-of-arrays because the
  // hot loop streams every array in order and is vectorised across channels:
  // the piece answers for lo ≤ t < hi (±infinity at a channel's ends) …
  std::vector<double> lo_, hi_;
  // … with x = float(t − origin) · scale, origin = lo when scale > 0 and hi when scale < 0
  // (the piece before the keys runs backwards from the first key, so x stays ≥ 0) …
  std::vector<float> scale_;
  // … and θ = c0 + c1·x + … + c7·x⁷ (kDegree = 7; unused ones zero): coefficient k of
  // channel i at c_[k · count_ + i]; at the piece's end (x within two float ulps of 1) its
  // value there, end_ (NaN: the piece has no end).
  std::vector<float> c_;
  std::vector<float> end_;
  // Per channel: the index of that piece in the sampler's pieces (read on a miss only).
  std::vector<std::uint32_t> piece_;
  // A channel repeating on a side holds, in a repetition, its piece on the window of times t that
  // map into it (lo_, hi_ in t, the origin on the side x counts from), so that playback through a
  // repetition does not replay the time map every frame: per block of 64 channels, a bit per
  // channel in such a window, and a bit per channel whose repetition adds an offset to its
  // samples; per repeating channel, that offset.
  std::vector<std::uint64_t> windowed_, offset_on_;
  std::vector<double> offset_;
  // Per channel (caller's order), scratch for normalising quaternion tracks in a subset.
  std::vector<float> norm_;
};

// The instruction set of a Sampler's hot loop: the best the CPU has (AVX-512, else AVX2 with FMA,
// else the x86-64 baseline), or one of them by name. A kernel the CPU lacks is refused.
enum class SamplerKernel : std::uint8_t { automatic, avx512, avx2, portable };

// How a Sampler is compiled.
struct SamplerSettings {
  // The relative accuracy bound the pieces are fitted to (Sampler::Bound): a sample is within
  // tolerance × (1 + the channel's key value range), plus float's own resolution, of the exact
  // value. From kMinTolerance to kMaxTolerance; a smaller one makes more pieces (memory, cache
  // misses), a larger one fewer.
  double tolerance = 1e-5;
  SamplerKernel kernel = SamplerKernel::automatic;
  static constexpr double kMinTolerance = 1e-7;
  static constexpr double kMaxTolerance = 1e-2;
};

// "automatic", "avx512", "avx2" or "portable".
const char* to_string(SamplerKernel kernel);

class Sampler {
 public:
  Sampler() = default;
  // Compiles the channels. The sampler keeps no reference to them. Throws SamplerRangeError
  // when any channel is outside the domain below (refusals()).
  //
  // `tracks` (indices into `channels`; docs/channels.md, "Tracks"): every entry point that
  // returns all channels (sample, sample_frames, sample_parallel) writes each quaternion
  // track's four components normalised to unit length (in double, then rounded to float: |q|
  // = 1 within a few float epsilon; a sample whose four components are all 0 stays 0, never
  // NaN). Vector tracks need nothing beyond their component channels. Slerp segments are
  // fitted within the accuracy bound like easing segments. Throws std::invalid_argument for a
  // track beyond the channels or a channel in two quaternion tracks, for a tolerance outside
  // [kMinTolerance, kMaxTolerance] (or NaN), and for a kernel the CPU does not have.
  explicit Sampler(std::span<const Channel> channels, std::span<const Track> tracks = {},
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
  // The channels the constructor would refuse (empty: it compiles them all).
  static std::vector<SamplerRefusal> refusals(std::span<const Channel> channels);

  std::size_t channel_count() const;
  SamplerCursor make_cursor() const;

  // All channels at time t into out (out[c] is channel c). Throws std::invalid_argument when
  // out.size() != channel_count(), before anything is written. At a key time, and at a time a
  // rounding away from one (a wrapped channel's seam start() + period(), a key time plus whole
  // periods), every entry point returns exactly float(Channel::value(t)), in every kernel.
  void sample(double t, SamplerCursor& cursor, std::span<float> out) const;
  // The chosen channels (indices) at time t: out[k] is channel subset[k]. A quaternion
  // track is normalised here only when all four of its components are in the subset (in any
  // order and position); a subset with some of them returns those unnormalised, as the
  // component channels give them. Throws std::invalid_argument when out.size() !=
  // subset.size() or an index is not below channel_count(), before anything is written.
  void sample(double t, SamplerCursor& cursor, std::span<const std::uint32_t> subset,
              std::span<float> out) const;
  // A batch of times: out is frames × channels, row-major (out[f * channel_count() + c]).
  // Throws std::invalid_argument when out.size() != times.size() × channel_count(), before
  // anything is written.
  void sample_frames(std::span<const double> times, SamplerCursor& cursor,
                     std::span<float> out) const;
  // All channels at time t, the channels split across threads (TBB); the same values as
  // sample. Throws std::invalid_argument when out.size() != channel_count(), before anything
  // is written. Defined in the library animcurve_parallel (CMake target animcurve::parallel;
  // from an installed package: find_package(animcurve CONFIG REQUIRED COMPONENTS parallel)),
  // the only part of animcurve that needs TBB: a program that never calls sample_parallel
  // links animcurve::animcurve alone and needs no TBB.
  void sample_parallel(double t, SamplerCursor& cursor, std::span<float> out) const;

  // Memory of the compiled data, and the number of compiled pieces (one polynomial in local
  // time each; a parametric Bézier segment may become several, a wrapped channel's segment
  // crossing the period is split in two, open channels have one more at each end).
  std::size_t memory_bytes() const;
  std::size_t segment_count() const;
  // The bytes a frame reads and writes when no channel changes piece, summed over all
  // channels: the cursor's copy of the piece, the output permutation, the float written.
  std::size_t hot_bytes_per_frame() const;
  // The largest error of a piece against the exact θ(t) found while compiling (dense grid,
  // float evaluation included), relative to 1 + the channel's key value range.
  double fit_error() const;
  // The instruction set of the hot loop this sampler runs (SamplerSettings::kernel): "avx512"
  // (AVX-512 F, VL, BW, DQ and FMA), "avx2" (AVX2 and FMA) or "portable" (x86-64 baseline).
  // The two FMA kernels give the same floats bit for bit; the portable one rounds each
  // multiply-add twice and may differ from them by an ulp or two, within the bound.
  const char* kernel() const;
  // The accuracy bound this sampler was fitted to (SamplerSettings::tolerance).
  double tolerance() const;
  // The documented accuracy bound (docs/performance.md, "Accuracy"): a sample of a channel
  // whose exact value is θ, from a sampler of tolerance τ, is within accuracy_bound(channel,
  // τ).at(θ) of it, that is τ × (1 + R) + 4 float roundings of |θ| + 2M, R the range and M
  // the largest magnitude of the channel's control values and keys. The second term is
  // float's own resolution: a value near 0 reached from keys far from 0 (linear
  // extrapolation, cycle-offset) is a sum of float terms as large as the keys. fit_error()
  // above the tolerance means some piece could not meet it (times so large that double no
  // longer resolves the key spacing). kAccuracyBound is the default tolerance.
  static constexpr double kAccuracyBound = 1e-5;
  struct Bound {
    double range = 0.0;                 // R
    double magnitude = 0.0;             // M
    double tolerance = kAccuracyBound;  // τ
    double at(double exact) const;
  };
  // R and M of one channel (and τ = tolerance): a pass over its segments, not meant for a
  // sampling loop. For a sampler built with other settings: accuracy_bound(ch, s.tolerance()).
  static Bound accuracy_bound(const Channel& channel, double tolerance = kAccuracyBound);
  // A piece whose relative error exceeds kFitShare × the tolerance is split (six tenths,
  // leaving room for the float rounding of time and value and for the error between the
  // points of the verification grid); kFitTolerance is that of the default tolerance.
  static constexpr double kFitShare = 0.6;
  static constexpr double kFitTolerance = kFitShare * kAccuracyBound;
  // The highest polynomial degree of a piece. Degree 7 against 5: 20 % fewer pieces and less
  // memory for two more multiply-adds per sample (docs/performance.md).
  static constexpr int kDegree = 7;

 private:
  friend class detail::SamplerRuntime;
  // The compiled data (the empty sampler's when null: default-constructed or moved from).
  const detail::SamplerData& data() const;
  std::shared_ptr<const detail::SamplerData> data_;
};

}  // namespace animcurve
