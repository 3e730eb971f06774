// The runtime Sampler: compiled channels in flat, read-only arrays, shared by any number of
// threads; each playback owns a SamplerCursor that remembers every channel's current piece so
// forward playback needs no search. Values are float, time is double. This is all a game links
// (the library animcurve_runtime, CMake target animcurve::runtime, the installed package's
// component "runtime"): it depends on the C++ standard library alone.
//
// A Sampler comes from the offline side, which compiles channels into pieces
// (<animcurve/channels/sampler.hpp>: SamplerBuilder::build), or from a baked blob that side wrote
// (Sampler::load; the format is docs/baked-format.md). The runtime only reads.
//
// Every piece is a polynomial in normalised local time x = float(t − t0) · scale (0 ≤ x ≤ 1 over
// the piece). A sample is then: the time map (once per period of wrapped channels), the cursor
// check, Horner — the last two in a loop compiled for AVX-512, AVX2/FMA and portable x86-64,
// chosen for the CPU when a sampler is built or loaded (SamplerKernel).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace animcurve {

class Sampler;
namespace detail {
// The compiled channels (runtime/src/data.hpp): immutable once built, shared by the copies of a
// Sampler.
struct SamplerData;
// A cursor's copy of every channel's current piece (runtime/src/cursor.hpp).
struct CursorState;
// The sampling code behind Sampler's entry points (runtime/src/runtime.hpp).
class SamplerRuntime;
// How the offline compiler and the blob reader hand a Sampler its data.
struct SamplerAccess;
}  // namespace detail

// Caller-owned playback state: one per playback (per thread). Never stale: a cursor whose
// remembered piece does not contain the requested time falls back to a search. A default,
// moved-from or other sampler's cursor is rebuilt on its first use. Copies are independent.
class SamplerCursor {
 public:
  SamplerCursor();
  ~SamplerCursor();
  SamplerCursor(const SamplerCursor& other);
  SamplerCursor& operator=(const SamplerCursor& other);
  SamplerCursor(SamplerCursor&& other) noexcept;
  SamplerCursor& operator=(SamplerCursor&& other) noexcept;

 private:
  friend class detail::SamplerRuntime;
  std::unique_ptr<detail::CursorState> state_;  // null until first used
};

// The instruction set of a Sampler's hot loop: the best the CPU has (AVX-512, else AVX2 with FMA,
// else the x86-64 baseline), or one of them by name. A kernel the CPU lacks is refused.
enum class SamplerKernel : std::uint8_t { automatic, avx512, avx2, portable };

// "automatic", "avx512", "avx2" or "portable".
const char* to_string(SamplerKernel kernel);

// A blob Sampler::load refuses; what() says why ("truncated: …", "checksum mismatch", "version 3,
// this library reads 1", "piece index out of range in channel 7").
class SamplerBlobError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a baked blob says of its channels beside the compiled data: their names (one per channel,
// or none) and the scene's duration and frame rate (0 when unknown).
struct BakeInfo {
  std::vector<std::string> channel_names;
  double duration = 0.0;
  double fps = 0.0;
};

class Sampler {
 public:
  // The empty sampler (no channels). Compiled ones come from SamplerBuilder::build
  // (<animcurve/channels/sampler.hpp>) or load.
  Sampler() = default;

  // The default relative accuracy bound the pieces are fitted to (SamplerSettings::tolerance).
  static constexpr double kDefaultTolerance = 1e-5;

  // A sampler from a blob that save wrote (docs/baked-format.md), for the kernel asked for
  // (automatic: the best this CPU runs). Every size, index, offset and value the sampling code
  // follows is checked first, so that no blob makes a sample read out of bounds, loop or return
  // NaN; a blob that fails a check throws SamplerBlobError, a kernel the CPU lacks
  // std::invalid_argument. The sampler gives the same floats as the one that was saved, bit for
  // bit, in the same kernel. The bytes are copied: the blob may be freed after the call.
  static Sampler load(std::span<const std::byte> blob,
                      SamplerKernel kernel = SamplerKernel::automatic);
  // The compiled data as a blob load reads, with info's names (none, or one per channel: else
  // std::invalid_argument), duration and fps.
  std::vector<std::byte> save(const BakeInfo& info = {}) const;
  // Whether bytes begin as a blob save wrote (its magic): a loader's way to tell a baked file from
  // a scene before load checks the rest.
  static bool is_blob(std::span<const std::byte> bytes);
  // What the blob this sampler was loaded from says (empty names, 0 duration and fps for a
  // compiled one).
  const BakeInfo& info() const;

  std::size_t channel_count() const;
  SamplerCursor make_cursor() const;

  // All channels at time t into out (out[c] is channel c). Throws std::invalid_argument when
  // out.size() != channel_count(), before anything is written. At a key time, and at a time a
  // rounding away from one (a wrapped channel's seam start() + period(), a key time plus whole
  // periods), every entry point returns exactly float(Channel::value(t)), in every kernel. Every
  // entry point that returns all channels (sample, sample_frames, sample_parallel) writes each
  // quaternion track's four components normalised to unit length (in double, then rounded to
  // float; four zeros stay 0, never NaN).
  void sample(double t, SamplerCursor& cursor, std::span<float> out) const;
  // All channels at time t without a cursor (a seek: random access, scrubbing, many instances of
  // one clip at different times): the same floats, bit for bit, as a fresh cursor gives at t, in
  // the same kernel. Stateless, so any number of threads may call it on one sampler at once; it
  // allocates nothing. Each channel's piece comes from an index of buckets over its time map's
  // local time (docs/performance.md, "Seek"). Throws std::invalid_argument when out.size() !=
  // channel_count(), before anything is written.
  void sample(double t, std::span<float> out) const;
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

  // Memory of the compiled data, and the number of compiled pieces (one polynomial in local
  // time each; a parametric Bézier segment may become several, a wrapped channel's segment
  // crossing the period is split in two, open channels have one more at each end).
  std::size_t memory_bytes() const;
  // The part of memory_bytes that is the seek's index (its buckets' entries, each channel's place
  // in them, the grids).
  std::size_t seek_index_bytes() const;
  std::size_t segment_count() const;
  // The bytes a frame reads and writes when no channel changes piece, summed over all
  // channels: the cursor's copy of the piece, the output permutation, the float written.
  std::size_t hot_bytes_per_frame() const;
  // The largest error of a piece against the exact θ(t) found while compiling (dense grid,
  // float evaluation included), relative to 1 + the channel's key value range.
  double fit_error() const;
  // The instruction set of the hot loop this sampler runs (SamplerKernel): "avx512"
  // (AVX-512 F, VL, BW, DQ and FMA), "avx2" (AVX2 and FMA) or "portable" (x86-64 baseline).
  // The two FMA kernels give the same floats bit for bit; the portable one rounds each
  // multiply-add twice and may differ from them by an ulp or two, within the bound.
  const char* kernel() const;
  // The accuracy bound this sampler was fitted to (SamplerSettings::tolerance).
  double tolerance() const;

 private:
  friend class detail::SamplerRuntime;
  friend struct detail::SamplerAccess;
  explicit Sampler(std::shared_ptr<const detail::SamplerData> data) : data_(std::move(data)) {}
  // The compiled data (the empty sampler's when null: default-constructed or moved from).
  const detail::SamplerData& data() const;
  std::shared_ptr<const detail::SamplerData> data_;
};

}  // namespace animcurve
