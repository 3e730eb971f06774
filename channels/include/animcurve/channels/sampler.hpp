// The runtime Sampler: compiled once from a set of channels into flat, read-only arrays and
// shared by any number of threads; each playback owns a Cursor that remembers every channel's
// current segment so forward playback needs no search. Values are float, time is double.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <animcurve/channels/channel.hpp>

namespace animcurve {

class Sampler;

// Caller-owned playback state: one per playback (per thread). Never stale: a cursor whose
// remembered segment does not contain the requested time falls back to a search.
class SamplerCursor {
 public:
  SamplerCursor() = default;

 private:
  friend class Sampler;
  std::vector<std::uint32_t> segment_;  // per channel: the segment used last
};

class Sampler {
 public:
  Sampler() = default;
  // Compiles the channels. The sampler keeps no reference to them.
  explicit Sampler(std::span<const Channel> channels);

  std::size_t channel_count() const;
  SamplerCursor make_cursor() const;

  // All channels at time t: out.size() must equal channel_count().
  void sample(double t, SamplerCursor& cursor, std::span<float> out) const;
  // The chosen channels (indices) at time t: out[k] is channel subset[k].
  void sample(double t, SamplerCursor& cursor, std::span<const std::uint32_t> subset,
              std::span<float> out) const;
  // A batch of times: out is frames × channels, row-major (out[f * channel_count() + c]).
  void sample_frames(std::span<const double> times, SamplerCursor& cursor,
                     std::span<float> out) const;
  // All channels at time t, the channels split across threads (TBB).
  void sample_parallel(double t, SamplerCursor& cursor, std::span<float> out) const;

  // Memory of the compiled data, and the number of compiled segments.
  std::size_t memory_bytes() const;
  std::size_t segment_count() const;

 private:
  // Implementation detail: the struct-of-arrays compiled data lives here (see sampler.cpp).
  struct Data;
  std::vector<std::byte> storage_;  // placeholder; the implementation may change private members
};

}  // namespace animcurve
