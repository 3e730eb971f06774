// The runtime Sampler: compiled once from a set of channels into flat, read-only arrays and
// shared by any number of threads; each playback owns a Cursor that remembers every channel's
// current segment so forward playback needs no search. Values are float, time is double.
//
// Compiling turns every segment into pieces that are cubics directly in local time (a
// parametric Bézier segment is subdivided until the cubic is within kFitTolerance of the exact
// θ(t)); a sample is then: the time map (once per group of channels), the cursor check, Horner.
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
  // A copy of a channel's current piece: the time range it answers for and its polynomial.
  // Playback reads only these, one after another, instead of a piece somewhere in the
  // sampler's megabytes; the sampler's pieces are read when the time leaves [lo, hi).
  struct Active {
    double lo, hi;   // the piece holds lo ≤ t < hi (±infinity at a channel's ends)
    double origin;   // x = t − origin (the piece's start; for the piece before the keys, start())
    float c[4];      // θ = c0 + c1·x + c2·x² + c3·x³
  };
  // Which sampler this cursor was made for (a serial number, never reused); any other cursor
  // is rebuilt on first use, so no cursor can make a sample wrong.
  std::uint64_t owner_ = 0;
  // Per channel, in the sampler's internal (grouped) order: its current piece, 40 bytes each,
  // streamed in order by every sample call.
  std::vector<Active> active_;
  // Per channel: the index of that piece in the sampler's pieces (read on a miss only).
  std::vector<std::uint32_t> segment_;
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

  // Memory of the compiled data, and the number of compiled segments (pieces: one cubic in
  // local time each; a parametric Bézier segment may become several).
  std::size_t memory_bytes() const;
  std::size_t segment_count() const;
  // The bytes a frame reads and writes when no channel changes piece, summed over all
  // channels: the cursor's active piece, the output permutation, the float written.
  std::size_t hot_bytes_per_frame() const;
  // The largest error of a piece against the exact θ(t) found while compiling (dense grid,
  // float evaluation included), relative to 1 + the channel's key value range.
  double fit_error() const { return fit_error_; }
  // A piece whose relative error exceeds this is subdivided (a fifth of the 1e-5 bound,
  // leaving room for the float rounding of time and value).
  static constexpr double kFitTolerance = 2e-6;

 private:
  // One compiled piece: θ = c0 + c1·x + c2·x² + c3·x³ with x = float(t − t0); t0 stays double
  // so the local time is exact before narrowing. 24 bytes; the next piece's t0 is its end.
  struct Piece {
    double t0;
    float c[4];
  };
  // A run of internal channels sharing one time map, computed once per sample call.
  struct Group {
    enum class Kind : std::uint8_t {
      direct,   // open channels with hold/linear ends, constants: t itself (ends are pieces)
      wrapped,  // wrapped channels of one period: t mod period; pieces laid out on [0, period)
      // per channel, replaying Channel::map_time operation for operation: open channels
      // repeating on a side (cycle, cycle-offset, oscillate), and wrapped channels with jumps
      // (step), where a time one rounding off the reference's lands on the other side
      mapped,
    } kind = Kind::direct;
    double period = 0.0;
    std::uint32_t begin = 0, end = 0;  // internal channel range
  };
  // What a mapped channel needs to replay Channel::map_time.
  struct Cycle {
    double start = 0.0, end = 0.0;
    double offset = 0.0;  // θ_last − θ_first, added once per repetition (cycle-offset)
    double period = 0.0;  // > 0: a wrapped channel (pre and post unused)
    double inv_period = 0.0;
    Extrapolation pre = Extrapolation::hold, post = Extrapolation::hold;
  };

  void prepare(SamplerCursor& cursor) const;
  void sample_range(double t, std::uint32_t begin, std::uint32_t end, SamplerCursor& cursor,
                    std::span<float> out) const;
  float sample_one(double t, std::uint32_t i, SamplerCursor& cursor) const;
  // Finds channel i's piece holding t (the cursor's index first, then a search) and copies it
  // into the cursor's active entry.
  void refill(double t, std::uint32_t i, SamplerCursor& cursor) const;

  // Every channel's pieces, channel after channel in internal order, then one padding piece so
  // "the next piece's t0" never reads past the end. Per sample: the cursor's piece and the
  // next one's t0 (usually one cache line).
  std::vector<Piece> pieces_;
  // Per internal channel i: its pieces are [first_[i], first_[i + 1]). Read sequentially.
  std::vector<std::uint32_t> first_;
  // Per internal channel: the caller's channel index it writes. Internal order groups the
  // channels by time map so a group shares one map; this is the permutation back.
  std::vector<std::uint32_t> output_;
  // Per caller channel index: its internal index (subset sampling only).
  std::vector<std::uint32_t> internal_;
  // Per internal channel: its group (subset sampling only; full sampling walks the groups).
  std::vector<std::uint32_t> group_of_;
  // The runs of internal channels sharing a time map, in internal order.
  std::vector<Group> groups_;
  // Per channel of the mapped group (index i − group.begin): its repetition data.
  std::vector<Cycle> cycles_;
  double fit_error_ = 0.0;
  // The serial number cursors are checked against (0: the empty sampler).
  std::uint64_t id_ = 0;
};

}  // namespace animcurve
