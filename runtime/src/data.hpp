// The Sampler's compiled data (a detail header of animcurve_runtime, not installed): what the
// offline compiler (channels/src/sampler/compile.cpp) builds from the channels or blob.cpp loads
// from a baked blob, and runtime.cpp reads; immutable once built and shared by every copy of a
// Sampler (so copies are cheap and any number of threads may sample one at once).
//
// Layout. Channels stay in the caller's order, in blocks of kBlock (64); each channel takes its
// local time in one of three ways:
//   direct   open channels with hold/linear ends, constants: t itself (their ends are two extra
//            pieces, before the first key and after the last): time slot 0;
//   wrapped  wrapped channels: t mod period, computed once per call for each period (time slot
//            k ≥ 1: slots[k − 1]); their pieces are laid out on [0, period) rather than on
//            [start, start + period);
//   mapped   per channel, the time map of time_map.hpp (the one Channel::map_time uses): open
//            channels repeating on a side (cycle, cycle-offset, oscillate), and wrapped channels
//            with jumps (step), where a time one rounding off Channel's would land on the other
//            side of the jump. Inside their keyed range the local time is t (slot 0): the cursor
//            holds their pieces clipped to that range on each side that repeats, so that a time
//            outside it misses the cursor's piece in the block's check and only then replays the
//            map (and, in a repetition of its keyed range, holds the piece on the window of t
//            that maps into it: runtime.cpp, enter_window).
// Every channel's pieces are polynomials in x = float(t − origin) · scale (kernels.hpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <animcurve/runtime/sampler.hpp>

#include "time_map.hpp"
#include "kernels.hpp"

namespace animcurve::detail {

// A period that wrapped channels share: t mod period is computed once per call for all of them.
struct SamplerSlot {
  double period = 0.0, inv_period = 0.0;  // the period, and its reciprocal for exact_fmod
  // Below this |t| the slot's channels share t mod period; t − start then rounds by less than
  // period · 2^−27, which no channel can tell from Channel's own map. Beyond it each channel maps t
  // itself (wrapped_spans).
  double shared_below = 0.0;
};

// Per block of kBlock channels (channel 64 b + j is bit j): which are wrapped and which mapped.
struct SamplerBlockInfo {
  std::uint64_t wrapped = 0, mapped = 0;
};

// What a mapped channel needs for its time map.
struct SamplerCycle {
  TimeSpan span;
  double offset = 0.0;  // θ_last − θ_first, added once per repetition (cycle-offset)
};

// The times that map to themselves in a mapped channel's time map, lo ≤ t < hi: the keyed range on
// each side that repeats ([start, end) wrapped, [start, end] open), unbounded on a side that holds
// or extends. The cursor clips the channel's pieces to it.
struct SamplerRange {
  double lo = 0.0, hi = 0.0;
};

// The seek's index of one time-map group (docs/performance.md, "Seek"): the channels that take the
// same local time — the direct ones (t), the wrapped ones of one time slot (t mod its period), the
// mapped ones (t in their keyed range) — share one grid of buckets over that time, and per bucket
// one row with an entry per channel of the group, contiguous: the first piece of the channel that
// ends after the bucket starts (relative to the channel's first piece). A seek reads its row,
// then steps forward while the time is at or past the piece's end.
//
// Buckets: 0 before origin (every entry the channel's first piece); 1 … intervals, each
// 1 / inv_width long from origin on; intervals + 1 from there to +∞. A bucket starts at the
// smallest time seek_bucket puts into it, so that every time in it has the entry's piece or a later
// one.
struct SeekGroup {
  double origin = 0.0;
  double inv_width = 1.0;
  std::uint32_t intervals = 1;
  std::uint32_t count = 0;  // channels in the group
  std::size_t index = 0;    // bucket b's row: seek_index[index + b · count …]
  std::uint32_t buckets() const { return intervals + 2; }
};

// The bucket of local time u: a multiplication and a comparison, monotonic in u (NaN: bucket 0).
inline std::uint32_t seek_bucket(const SeekGroup& g, double u) {
  const double q = (u - g.origin) * g.inv_width;
  if (!(q >= 0.0)) return 0;
  return q < static_cast<double>(g.intervals) ? static_cast<std::uint32_t>(q) + 1u
                                              : g.intervals + 1u;
}

// What one seek reads per group: its local time and the row of its bucket (SamplerRuntime::seek).
struct SeekFrame {
  const double* time;
  const std::uint16_t* const* row;
  std::uint32_t mapped_group;
};

struct SamplerData {
  // Per piece, every channel's pieces one after another, each channel's followed
  // by its end (where its last piece's normalisation ends; +∞ after an open channel's keys): the
  // start time t0 (−∞ for the piece before an open channel's keys). Read alone by the search, so a
  // channel's start times are a few contiguous cache lines; a piece's x scale follows from its
  // start and the next (piece_scale), so it is not stored.
  std::vector<double> start;
  // Per channel i: its pieces (and end) are start[first[i] … first[i + 1] − 1].
  std::vector<std::uint32_t> first;
  // The coefficients: channel i's piece p has m = coef_count(d, i) of them (1 for a step channel,
  // 2 for a straight one, 4 for hermite, 8 for parametric ones: the most any of its pieces needs)
  // at piece_coefs(d, p, i). Each piece's end value — θ at the piece's end rounded once to float,
  // for the times that round to its end (kernels.hpp, pin_end; NaN for the pieces before and after
  // an open channel's keys) — is, for most channels, the next piece's first coefficient (the
  // first piece's for a wrapped channel's last), or a step channel's own value: the refill
  // derives it (piece_end). Only a channel where some piece ends elsewhere (a jump: a dual-valued
  // key after a sloped segment, a held segment among others, a wrapped channel's seam with a
  // jump) stores every piece's end value after its coefficients.
  // coef_shape[i]: m in the low bits, kEndsStored and kCyclic (a wrapped channel: its last piece
  // ends where its first starts).
  std::vector<float> coef;
  std::vector<std::uint32_t> coef_first;
  std::vector<std::uint8_t> coef_shape;
  static constexpr std::uint8_t kEndsStored = 0x80, kCyclic = 0x40;
  static constexpr std::uint8_t kCountMask = 0x0f;
  // Per channel: its time slot (0: t; k ≥ 1: t mod slots[k − 1].period), and per block of kBlock
  // channels its kinds (SamplerBlockInfo).
  std::vector<std::uint8_t> slot;
  std::vector<SamplerSlot> slots;
  static constexpr std::size_t kMaxSlots = 255;  // wrapped channels of further periods are mapped
  std::vector<SamplerBlockInfo> blocks;
  // Per mapped channel (the caller's order): its time map and the times that map to themselves
  // (apart: a jump reads the ranges of many channels, four to a cache line) …
  std::vector<SamplerCycle> cycles;
  std::vector<SamplerRange> ranges;
  // … and per wrapped channel, for the times beyond its slot's shared_below; per channel, its
  // index in the one of the two its kind has (0 for a direct one).
  std::vector<TimeSpan> wrapped_spans;
  std::vector<std::uint32_t> aux;
  // The seek's index (SeekGroup): per time-map group (0 the direct channels, k the wrapped ones of
  // slot k, slots.size() + 1 the mapped ones) its grid and rows, and per channel its place in its
  // group's rows. Derived from the pieces (index_seek) by the compiler and by load alike, from the
  // intervals per group alone, which the blob stores.
  std::vector<SeekGroup> seek_groups;
  std::vector<std::uint16_t> seek_index;
  std::vector<std::uint32_t> seek_rank;
  // The first channel (caller's order) of each quaternion track; per caller channel, the first
  // channel of the quaternion track it belongs to, or −1 (empty without quaternions).
  std::vector<std::uint32_t> quats;
  std::vector<std::int64_t> quat_first;
  double fit_error = 0.0;
  // SamplerSettings::tolerance: the relative bound the pieces were fitted to.
  double tolerance = Sampler::kDefaultTolerance;
  // The hot loops this sampler runs (kernels.cpp picks them for the CPU).
  const Kernels* kernels = &portable_kernels();
  // The serial number cursors are checked against (0: the empty sampler).
  std::uint64_t id = 0;
  // What a loaded blob said of the channels (Sampler::info; empty for a compiled sampler).
  BakeInfo info;

  std::size_t channel_count() const { return slot.size(); }
};

// How the offline compiler (channels/src/sampler/compile.cpp) and the blob reader (blob.cpp) make a
// Sampler of their data, and the blob writer reads it.
struct SamplerAccess {
  static Sampler make(std::shared_ptr<const SamplerData> d) { return Sampler(std::move(d)); }
  static const SamplerData& data(const Sampler& s) { return s.data(); }
};
// A serial number for a new sampler's data (SamplerData::id): never 0, never reused.
std::uint64_t next_sampler_id();

// Mapped channel i's time map, and wrapped channel i's.
inline const SamplerCycle& cycle_of(const SamplerData& d, std::uint32_t i) {
  return d.cycles[d.aux[i]];
}
inline const SamplerRange& range_of(const SamplerData& d, std::uint32_t i) {
  return d.ranges[d.aux[i]];
}
inline const TimeSpan& wrapped_span_of(const SamplerData& d, std::uint32_t i) {
  return d.wrapped_spans[d.aux[i]];
}
// A wrapped channel's place in its layout on [0, period) for t, through its own time map (the
// shared t mod period is the same for |t| < shared_below).
inline double wrapped_local(const SamplerData& d, std::uint32_t i, double t) {
  const SamplerSlot& s = d.slots[d.slot[i] - 1u];
  const MappedTime m = map_time(wrapped_span_of(d, i), t);
  return wrap_phase(m.local, s.period, s.inv_period);
}

// The local time of a wrapped channel's slot s at t, NaN where |t| is beyond the slot's
// shared_below (the channel then maps t itself: wrapped_local).
inline double slot_phase(const SamplerSlot& s, double t) {
  return std::abs(t) >= s.shared_below ? std::numeric_limits<double>::quiet_NaN()
                                       : wrap_phase(t, s.period, s.inv_period);
}

inline bool is_mapped(const SamplerData& d, std::uint32_t i) {
  return ((d.blocks[i / kBlock].mapped >> (i % kBlock)) & 1u) != 0;
}

// Channel i's time-map group in the seek's index.
inline std::uint32_t seek_group_of(const SamplerData& d, std::uint32_t i) {
  return is_mapped(d, i) ? static_cast<std::uint32_t>(d.slots.size() + 1) : d.slot[i];
}

// The seek's intervals per group as the compiler chooses them (kSeekBucketsPerPiece per piece of
// the group's average channel), and the most load accepts (seek_intervals_limit: the index stays
// within a few entries per piece whatever a blob says).
std::vector<std::uint32_t> seek_intervals(const SamplerData& d);
std::uint64_t seek_intervals_limit(const SamplerData& d, std::uint32_t group);
// Builds the seek's index (seek_groups, seek_index, seek_rank) with the given intervals per group
// (slots.size() + 2 of them, each from 1 to seek_intervals_limit).
void index_seek(SamplerData& d, const std::vector<std::uint32_t>& intervals);
// The start of bucket b ≥ 1 of g: the smallest time seek_bucket puts into bucket b or later.
double seek_bucket_start(const SeekGroup& g, std::uint32_t b);

// Channel i's number of coefficients per piece, whether its pieces store their end values, and
// the floats per piece.
inline std::uint32_t coef_count(const SamplerData& d, std::uint32_t i) {
  return d.coef_shape[i] & SamplerData::kCountMask;
}
inline bool ends_stored(const SamplerData& d, std::uint32_t i) {
  return (d.coef_shape[i] & SamplerData::kEndsStored) != 0;
}
inline std::uint32_t piece_stride(const SamplerData& d, std::uint32_t i) {
  return coef_count(d, i) + (ends_stored(d, i) ? 1u : 0u);
}
// Channel i's piece p: its coefficients (then its end value, when stored).
inline const float* piece_coefs(const SamplerData& d, std::uint32_t p, std::uint32_t i) {
  return &d.coef[d.coef_first[i] + (p - d.first[i]) * piece_stride(d, i)];
}
// Piece p's end value (see coef), given its coefficients c: stored after them, else a step
// channel's own value, the first coefficient of the piece that follows (at c + m), the first
// piece's for a wrapped channel's last; NaN before and after an open channel's keys.
inline float piece_end(const SamplerData& d, std::uint32_t p, std::uint32_t i, const float* c) {
  const std::uint32_t m = coef_count(d, i);
  if (ends_stored(d, i)) return c[m];
  if (m == 1) return c[0];
  if (d.start[p] == -std::numeric_limits<double>::infinity()) {
    return std::numeric_limits<float>::quiet_NaN();
  }
  if (p + 2 < d.first[i + 1]) return c[m];  // not the last piece (the entry after it is the end)
  if ((d.coef_shape[i] & SamplerData::kCyclic) != 0) return d.coef[d.coef_first[i]];
  return std::numeric_limits<float>::quiet_NaN();
}

// The x scale of a piece from its start and end, at compile and load time alike: ≈ 1/length; −1 for
// the piece before the keys (it runs backwards from its end), 1 for the one after them.
inline float piece_scale(double t0, double t1) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (t0 == -kInf) return -1.0f;
  if (t1 == kInf) return 1.0f;
  const float s = static_cast<float>(1.0 / (t1 - t0));
  return std::isfinite(s) ? s : std::numeric_limits<float>::max();
}

// The piece of channel i holding local time u — the largest whose start ≤ u, else its first, as
// a search of its start times finds it — from the seek's index: its bucket's entry, then forward
// while u is at or past the piece's end.
inline std::uint32_t seek_piece(const SamplerData& d, double u, std::uint32_t i) {
  const SeekGroup& g = d.seek_groups[seek_group_of(d, i)];
  const std::uint32_t first = d.first[i], last = d.first[i + 1] - 2;
  std::uint32_t p =
      first + d.seek_index[g.index + std::size_t{seek_bucket(g, u)} * g.count + d.seek_rank[i]];
  const double* start = d.start.data();
  while (p < last && u >= start[p + 1]) ++p;
  return p;
}

}  // namespace animcurve::detail
