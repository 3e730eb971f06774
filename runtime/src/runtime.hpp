// The sampling code behind Sampler's entry points (a detail header, not installed): the friend of
// SamplerCursor that reads a sampler's compiled data (data.hpp) and keeps the cursor's copy of
// every channel's current piece. runtime.cpp defines it; parallel.cpp calls sample_range on each
// thread's share of the channels.
#pragma once

#include <cstdint>
#include <span>

#include <animcurve/runtime/sampler.hpp>

#include "cursor.hpp"
#include "data.hpp"

namespace animcurve::detail {

// A piece as the cursor holds it (lo ≤ t < hi, x from lo or, scale < 0, from hi; its end value; its
// coefficients where they are stored, m of them): what a refill copies and the seek evaluates.
struct HeldPiece {
  double lo, hi;
  float scale, end;
  const float* c;
  std::uint32_t m;
};

class SamplerRuntime {
 public:
  // Blocks per group in steady playback (sample_range): its passes over a group's blocks (times and
  // check; the fix-up of the channels that left their piece; Horner) find the group's cursor
  // ranges still in L1.
  static constexpr std::uint32_t kGroup = 8;
  static const SamplerData& data(const Sampler& s) { return s.data(); }
  // Throws std::invalid_argument unless out has a float per channel, naming both sizes
  // ("Sampler::sample: out has 3 floats, the sampler has 5 channels").
  static void check_channels(const char* function, std::size_t out, std::size_t channels);
  // Makes the cursor one of this sampler's (a fresh one the first time, or after another sampler's
  // use).
  static CursorState& prepare(const SamplerData& d, SamplerCursor& cursor);
  // Remembers t in the cursor and returns the predicted time of the next frame.
  static double advance(double t, CursorState& cursor);
  // Channels [begin, end) at time t (next: the predicted next time) into out; begin is a multiple
  // of kBlock (sample_parallel's shares are whole blocks, so that two threads never write one
  // cache line of out but at the edges of their shares).
  static void sample_range(const SamplerData& d, double t, double next, std::uint32_t begin,
                           std::uint32_t end, CursorState& cursor, std::span<float> out);
  // Normalises the quaternion tracks in a full sample (caller's channel order) …
  static void normalise_all(const SamplerData& d, float* out);
  // … and in a subset sample, those whose four components are all requested.
  static void normalise_subset(const SamplerData& d, std::span<const std::uint32_t> subset,
                               std::span<float> out, CursorState& cursor);
  // The stateless seek (Sampler::sample without a cursor): channels [begin, end) at time t into
  // out[i − begin], bit for bit what a fresh cursor gives; allocates nothing, writes nothing but
  // out (docs/performance.md, "Seek").
  static void seek(const SamplerData& d, double t, std::uint32_t begin, std::uint32_t end,
                   float* out);
  // The chosen channels at t (Sampler::sample with a subset; sizes already checked).
  static void sample_subset(const SamplerData& d, double t, SamplerCursor& cursor,
                            std::span<const std::uint32_t> subset, std::span<float> out);

 private:
  // A mapped channel at t (time_map.hpp): its piece loaded, its value offset in the cursor, and
  // the time to evaluate it at — t itself when t lies in the piece's window of the repetition
  // (enter_window), else the local time. playing: steady playback, which stays in the window for
  // a while (else the window ends at t, saving the search for its far end).
  static double map_one(const SamplerData& d, double t, std::uint32_t i, CursorState& cursor,
                        bool playing);
  // The piece a mapped channel takes its value from at m.local (the one ending there at a joint,
  // in a mirrored repetition); hint: a piece to try first.
  static std::uint32_t mapped_piece(const SamplerData& d, std::uint32_t i, const MappedTime& m,
                                    std::uint32_t hint);
  // For a mapped channel at t in a repetition (m = map_time at t) with piece p loaded: when the
  // times that map_time takes into p in this repetition, a window [a, b) of t around t, are
  // resolved finely enough, holds the piece on that window (or, not playing, on its part up to t
  // only, on the side away from x's origin) and returns true.
  static bool enter_window(const SamplerData& d, const TimeSpan& span, const MappedTime& m,
                           double t, std::uint32_t i, std::uint32_t p, bool playing,
                           CursorState& cursor);
  // The same on a piece held outside a cursor (h: piece p on its own times, which becomes the
  // window).
  static bool window(const SamplerData& d, const TimeSpan& span, const MappedTime& m, double t,
                     std::uint32_t i, std::uint32_t p, bool playing, HeldPiece& h);
  // Piece p of channel i as load puts it into the cursor (a mapped channel's clipped to the times
  // that map to themselves).
  static HeldPiece held(const SamplerData& d, std::uint32_t p, std::uint32_t i);
  // The hot loop's arithmetic (Kernels::evaluate) on one held piece at local time u.
  static float evaluate_one(const SamplerData& d, const HeldPiece& h, double u);
  // A mapped channel's seek at t outside the times that map to themselves: map_one's work on a
  // fresh cursor, without one.
  static float seek_mapped(const SamplerData& d, double t, std::uint32_t i);
  // Prefetches the piece channel i enters next frame, if it leaves its piece by then.
  static void predict(const SamplerData& d, double local, double step, std::uint32_t i,
                      CursorState& cursor);
  // Finds channel i's piece holding t (the cursor's piece and the next two first, then a search of
  // the channel's start times) and copies it into the cursor.
  static void refill(const SamplerData& d, double t, std::uint32_t i, CursorState& cursor);
  // The piece of channel i holding t (the search of refill, without the copy), trying the piece
  // hint and the next two first.
  static std::uint32_t find(const SamplerData& d, double t, std::uint32_t i, std::uint32_t hint);
  // The same from the seek's bucket index alone (a jump, where the cursor's piece is no guide):
  // the entry of t's bucket and the steps forward from it (seek_piece).
  static std::uint32_t search(const SamplerData& d, double t, std::uint32_t i);
  // After a jump, refills the channels begin + j whose bit j of miss is set, at their times u[j]:
  // a few one at a time, many in three passes whose cache misses overlap.
  static void refill_jump(const SamplerData& d, const double* u, std::uint32_t begin,
                          std::uint64_t miss, CursorState& cursor);
  // Copies piece p of channel i into the cursor (a mapped channel's clipped to the times that map
  // to themselves; the caller clears its window and offset bits).
  [[gnu::always_inline]] static inline void load(const SamplerData& d, std::uint32_t p,
                                                 std::uint32_t i, CursorState& cursor);
  // Whether mapped channel i holds its piece on a repetition's window (enter_window).
  static bool windowed(const CursorState& cursor, std::uint32_t i) {
    return ((cursor.windowed[i / kBlock] >> (i % kBlock)) & 1u) != 0;
  }
  // The hot loops' view of the cursor's pieces (begin = end = 0: set per block).
  static Block block(const CursorState& cursor);
  // Asks the memory system for channel i's piece p (its end time and coefficients).
  static void prefetch(const SamplerData& d, std::uint32_t p, std::uint32_t i);
};

}  // namespace animcurve::detail
