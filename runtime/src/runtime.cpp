// Sampling a compiled Sampler (data.hpp) with a caller-owned cursor: the entry points sample (all
// channels, a subset), sample_frames, and what they share with sample_parallel (parallel.cpp): the
// time slots and the mapped channels' time maps, the cursor check, refill and prefetch, Horner,
// the normalisation of quaternion tracks.
//
// Per block of 64 channels, in the caller's order: each channel's time from its slot (t, or t mod
// its period, computed once per call; per channel its own time map where |t| is so large that
// t − start rounds by more than a negligible part of the period), the vectorised check of every
// cursor piece against that time and the next frame's predicted time (kernels.hpp), a scalar fix-up
// of the few that left their piece (refill: the cursor's piece and the next two, then the seek's
// bucket index, data.hpp; after a jump, many at once in three passes so their cache misses
// overlap) or will leave it next frame (prefetch, so the refill then hits the cache), then
// the vectorised Horner loop straight into the caller's output. Steady playback takes eight
// blocks at a time, their fix-up from lists of the channels concerned (docs/performance.md, "The
// hot loop"). A mapped channel takes t inside its keyed range;
// the cursor holds its piece clipped to that range, so a time outside it is a miss, and only then
// does the channel compute its time map (time_map.hpp, the one Channel::map_time uses); in a
// repetition of its keyed range the cursor then holds the piece on the window of t that maps into
// it, so that playback takes t as it is until it leaves the window.
#include "runtime.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "cursor.hpp"
#include "data.hpp"
#include "time_map.hpp"
#include "kernels.hpp"

namespace animcurve {
namespace detail {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

float saturate(double v) {
  return static_cast<float>(std::clamp(v, -static_cast<double>(kMaxf), static_cast<double>(kMaxf)));
}

// Calls fn(j) for every bit j set in mask, lowest first.
template <class Fn>
void for_each_bit(std::uint64_t mask, Fn fn) {
  while (mask != 0) {
    fn(static_cast<std::uint32_t>(__builtin_ctzll(mask)));
    mask &= mask - 1;
  }
}

// Whether t is its own local time in a mapped channel's time map (inside the keyed range, or on a
// side that holds or extends linearly): map_time(c.span, t).local == t, without the map.
bool maps_to_itself(const SamplerRange& r, double t) { return t >= r.lo && t < r.hi; }

// The empty sampler's data (default-constructed or moved-from Sampler).
const SamplerData& empty_data() {
  static const SamplerData empty;
  return empty;
}

}  // namespace

std::uint64_t next_sampler_id() {
  static std::atomic<std::uint64_t> serial{0};
  return ++serial;
}

void SamplerRuntime::check_channels(const char* function, std::size_t out, std::size_t channels) {
  if (out == channels) return;
  throw std::invalid_argument(std::string(function) + ": out has " + std::to_string(out) +
                              (out == 1 ? " float" : " floats") + ", the sampler has " +
                              std::to_string(channels) +
                              (channels == 1 ? " channel" : " channels"));
}

CursorState& SamplerRuntime::prepare(const SamplerData& d, SamplerCursor& public_cursor) {
  if (!public_cursor.state_) public_cursor.state_ = std::make_unique<CursorState>();
  CursorState& cursor = *public_cursor.state_;
  const std::size_t n = d.channel_count();
  if (cursor.owner == d.id && cursor.count == n && cursor.lo.size() == n) return cursor;
  cursor.owner = d.id;
  cursor.count = n;
  cursor.last_t = 0.0;
  cursor.step = 0.0;
  // An empty range: the first sample of each channel refills it.
  cursor.lo.assign(n, 0.0);
  cursor.hi.assign(n, 0.0);
  cursor.scale.assign(n, 1.0f);
  cursor.end.assign(n, std::numeric_limits<float>::quiet_NaN());
  cursor.c.assign(n * kCoefs, 0.0f);  // past each channel's coefficient count, zero for good
  cursor.piece.resize(n);
  for (std::size_t i = 0; i < n; ++i) cursor.piece[i] = d.first[i];
  const std::size_t blocks = d.cycles.empty() ? 0 : (n + kBlock - 1) / kBlock;
  cursor.windowed.assign(blocks, 0);
  cursor.offset_on.assign(blocks, 0);
  cursor.offset.assign(d.cycles.size(), 0.0);
  cursor.norm.assign(d.quat_first.empty() ? 0 : n, 0.0f);
  return cursor;
}

namespace {

// A quaternion's four floats scaled to unit length (in double); all zero stays zero.
void normalise_quaternion(float* q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double n2 = x * x + y * y + z * z + w * w;  // floats: the squares cannot overflow
  if (!(n2 > 0.0) || !std::isfinite(n2)) return;
  const double inv = 1.0 / std::sqrt(n2);
  for (int c = 0; c < 4; ++c) q[c] = static_cast<float>(static_cast<double>(q[c]) * inv);
}

}  // namespace

void SamplerRuntime::normalise_all(const SamplerData& d, float* out) {
  for (const std::uint32_t f : d.quats) normalise_quaternion(out + f);
}

void SamplerRuntime::normalise_subset(const SamplerData& d, std::span<const std::uint32_t> subset,
                                      std::span<float> out, CursorState& cursor) {
  const std::size_t n = std::min(subset.size(), out.size());
  const std::size_t count = d.channel_count();
  // First every requested quaternion component's normalised value (per channel, from the raw
  // samples; a channel requested twice has the same raw sample twice), then the writes.
  bool any = false;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t ch = subset[j];
    if (ch >= count || d.quat_first[ch] < 0) continue;
    const auto first = static_cast<std::uint32_t>(d.quat_first[ch]);
    const std::size_t c = ch - first;
    float q[4];
    bool complete = true;
    for (std::size_t m = 0; m < 4 && complete; ++m) {
      // Usually the components are requested together, x y z w: the neighbours first.
      std::size_t at = j + m - c;  // wraps around (then fails the bound) when j + m < c
      if (!(at < n && subset[at] == first + m)) {
        at = static_cast<std::size_t>(
            std::find(subset.begin(), subset.begin() + static_cast<std::ptrdiff_t>(n), first + m) -
            subset.begin());
      }
      complete = at < n;
      if (complete) q[m] = out[at];
    }
    if (!complete) {
      cursor.norm[ch] = kNaNf;
      continue;
    }
    normalise_quaternion(q);
    cursor.norm[ch] = q[c];
    any = true;
  }
  if (!any) return;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t ch = subset[j];
    if (ch >= count || d.quat_first[ch] < 0 || std::isnan(cursor.norm[ch])) continue;
    out[j] = cursor.norm[ch];
  }
}

Block SamplerRuntime::block(const CursorState& cursor) {
  return Block{cursor.lo.data(),
               cursor.hi.data(),
               cursor.scale.data(),
               cursor.end.data(),
               cursor.c.data(),
               cursor.count,
               0,
               0};
}

HeldPiece SamplerRuntime::held(const SamplerData& d, std::uint32_t p, std::uint32_t i) {
  const std::uint32_t last = d.first[i + 1] - 2;  // the entry after it is the channel's end
  double lo = d.start[p], hi = p == last ? kInf : d.start[p + 1];
  if (is_mapped(d, i)) [[unlikely]] {
    // Clipped to the times that map to themselves: a time outside them then misses the piece in
    // the block's check.
    const SamplerRange& r = range_of(d, i);
    lo = std::max(lo, r.lo);
    hi = std::min(hi, r.hi);
  }
  const float* c = piece_coefs(d, p, i);
  return HeldPiece{
      lo, hi, piece_scale(d.start[p], d.start[p + 1]), piece_end(d, p, i, c), c, coef_count(d, i)};
}

void SamplerRuntime::load(const SamplerData& d, std::uint32_t p, std::uint32_t i,
                          CursorState& cursor) {
  const HeldPiece h = held(d, p, i);
  cursor.piece[i] = p;
  cursor.lo[i] = h.lo;
  cursor.hi[i] = h.hi;
  cursor.scale[i] = h.scale;
  cursor.end[i] = h.end;
  // Only the channel's own m: its coefficients past m are zero in the cursor from prepare on (the
  // Horner loop reads all kCoefs).
  const std::size_t n = cursor.count;
  const float* c = h.c;
  float* to = cursor.c.data() + i;
  switch (h.m) {  // from the last one down, unrolled
    case 8: to[7 * n] = c[7]; [[fallthrough]];
    case 7: to[6 * n] = c[6]; [[fallthrough]];
    case 6: to[5 * n] = c[5]; [[fallthrough]];
    case 5: to[4 * n] = c[4]; [[fallthrough]];
    case 4: to[3 * n] = c[3]; [[fallthrough]];
    case 3: to[2 * n] = c[2]; [[fallthrough]];
    case 2: to[n] = c[1]; [[fallthrough]];
    default: to[0] = c[0];
  }
}

void SamplerRuntime::prefetch(const SamplerData& d, std::uint32_t p, std::uint32_t i) {
  __builtin_prefetch(&d.start[p + 1]);
  const float* c = piece_coefs(d, p, i);
  __builtin_prefetch(c);
  __builtin_prefetch(c + piece_stride(d, i));  // the end value (or the next piece's first)
}

void SamplerRuntime::refill(const SamplerData& d, double t, std::uint32_t i, CursorState& cursor) {
  load(d, find(d, t, i, cursor.piece[i]), i, cursor);
}

std::uint32_t SamplerRuntime::find(const SamplerData& d, double t, std::uint32_t i,
                                   std::uint32_t hint) {
  // The largest piece of the channel whose start ≤ t (the first one holds everything before the
  // second one's start), trying the hint and the next two first.
  const std::uint32_t first = d.first[i], last = d.first[i + 1] - 2;
  std::uint32_t p = hint;
  if (p - first > last - first) p = first;
  const double* start = d.start.data();
  if (t >= start[p] || p == first) {
    for (int step = 0; step < 3; ++step) {
      if (p == last || t < start[p + 1]) return p;
      ++p;
    }
  }
  return search(d, t, i);
}

std::uint32_t SamplerRuntime::search(const SamplerData& d, double t, std::uint32_t i) {
  // The seek's index: the entry of t's bucket, then a step or two forward (data.hpp).
  return seek_piece(d, t, i);
}

void SamplerRuntime::refill_jump(const SamplerData& d, const double* u, std::uint32_t begin,
                                 std::uint64_t miss, CursorState& cursor) {
  // Fewer than four (three lowest bits cleared leave none): one at a time, the cursor's piece
  // first.
  std::uint64_t m = miss & (miss - 1);
  m &= m - 1;
  if ((m & (m - 1)) == 0) {
    for_each_bit(miss, [&](std::uint32_t j) { refill(d, u[j], begin + j, cursor); });
    return;
  }
  // Many: in three passes, so that the cache misses of different channels overlap instead of
  // queueing behind each other — ask for every channel's piece from the seek's index, then step
  // to the one holding the time and ask for its coefficients, then copy those.
  std::uint32_t found[kBlock];
  for_each_bit(miss, [&](std::uint32_t j) {
    // The entry of the channel's bucket in the seek's index (the piece or one before it).
    const std::uint32_t i = begin + j;
    const SeekGroup& g = d.seek_groups[seek_group_of(d, i)];
    const std::uint32_t p =
        d.first[i] +
        d.seek_index[g.index + std::size_t{seek_bucket(g, u[j])} * g.count + d.seek_rank[i]];
    __builtin_prefetch(&d.start[p + 1]);
  });
  for_each_bit(miss, [&](std::uint32_t j) {
    const std::uint32_t i = begin + j;
    found[j] = search(d, u[j], i);
    const float* c = piece_coefs(d, found[j], i);
    __builtin_prefetch(c);
    __builtin_prefetch(c + piece_stride(d, i));
  });
  for_each_bit(miss, [&](std::uint32_t j) { load(d, found[j], begin + j, cursor); });
}

void SamplerRuntime::sample_range(const SamplerData& d, double t, double next, std::uint32_t begin,
                                  std::uint32_t end, CursorState& cursor, std::span<float> out) {
  const Kernels& k = *d.kernels;
  // The call's time per slot: t, then t mod each period (NaN beyond the slot's shared_below).
  alignas(64) double slot_time[SamplerData::kMaxSlots + 1];
  slot_time[0] = t;
  bool own = false;
  for (std::size_t s = 0; s < d.slots.size(); ++s) {
    slot_time[s + 1] = slot_phase(d.slots[s], t);
    own |= std::isnan(slot_time[s + 1]);
  }
  const auto table = static_cast<std::uint32_t>(d.slots.size() + 1);
  const std::uint8_t* slot = d.slot.data();
  const double step = next - t;
  const bool steady = step > 0.0;
  const bool repeats = !cursor.windowed.empty();
  Block b = block(cursor);
  alignas(64) double times[kGroup * kBlock];

  // Block bb's times (into u: t itself in a block without wrapped channels, else each channel's
  // from its slot) and the check of its cursor pieces against them.
  auto check = [&](std::uint32_t bb, double* u) {
    const SamplerBlockInfo& info = d.blocks[bb / kBlock];
    b.begin = bb;
    b.end = std::min(bb + kBlock, end);
    if (info.wrapped == 0) {
      std::fill_n(u, b.end - bb, t);
      return k.check(b, &t, step);
    }
    k.gather(slot + bb, b.end - bb, slot_time, table, u);
    if (own) [[unlikely]] {
      // So far out that t − start rounds by more than the time resolution: each channel's own
      // time map, as Channel computes it, then its place in the layout on [0, period).
      for_each_bit(info.wrapped, [&](std::uint32_t j) {
        const std::uint32_t i = bb + j;
        if (i >= b.end || !std::isnan(u[j])) return;
        u[j] = wrapped_local(d, i, t);
        if (u[j] < cursor.lo[i] || u[j] >= cursor.hi[i]) refill(d, u[j], i, cursor);
      });
    }
    return k.check_each(b, u, step);
  };
  // A mapped channel i that missed at t outside its keyed range replays its time map (its time
  // into u); returns whether it did. Inside the range (it entered another piece) it is refilled
  // with the others, so that a jump's misses overlap.
  auto remap = [&](std::uint32_t i, double& u) {
    if (maps_to_itself(range_of(d, i), t)) return false;
    u = map_one(d, t, i, cursor, steady);
    predict(d, u, step, i, cursor);
    return true;
  };
  // The mapped channels of block bb refilled (own) take pieces on their own times, out of any
  // window and its repetition's offset.
  auto unwindow = [&](std::uint32_t bb, std::uint64_t own) {
    if (!repeats) return;
    const std::uint64_t mapped = own & d.blocks[bb / kBlock].mapped;
    cursor.windowed[bb / kBlock] &= ~mapped;
    cursor.offset_on[bb / kBlock] &= ~mapped;
  };
  // Horner into the caller's output (at each channel's own time where the block has wrapped or
  // remapped channels), then the repetitions of cycle-offset channels add their offsets: those
  // held on a window, and those mapped this frame (a channel's offset outside a window holds for
  // the frame that mapped it).
  auto evaluate = [&](std::uint32_t bb, const double* u, std::uint64_t remapped) {
    b.begin = bb;
    b.end = std::min(bb + kBlock, end);
    float* const values = out.data() + bb;
    if ((remapped | d.blocks[bb / kBlock].wrapped) != 0) {
      k.evaluate_each(b, u, values);
    } else {
      k.evaluate(b, &t, values);
    }
    if (!repeats) return;
    const std::uint64_t on =
        cursor.offset_on[bb / kBlock] & (cursor.windowed[bb / kBlock] | remapped);
    for_each_bit(on, [&](std::uint32_t j) {
      const double offset = cursor.offset[d.aux[bb + j]];
      values[j] = saturate(static_cast<double>(values[j]) + offset);
    });
  };

  if (!steady) {
    // A jump (random access, scrubbing, the same time again): block by block, most channels of a
    // block refilled together.
    for (std::uint32_t bb = begin; bb < end; bb += kBlock) {
      Flags f = check(bb, times);
      std::uint64_t remapped = 0;
      for_each_bit(f.miss & d.blocks[bb / kBlock].mapped, [&](std::uint32_t j) {
        if (remap(bb + j, times[j])) remapped |= std::uint64_t{1} << j;
      });
      f.miss &= ~remapped;
      unwindow(bb, f.miss);
      if (f.miss != 0) refill_jump(d, times, bb, f.miss, cursor);
      evaluate(bb, times, remapped);
    }
    return;
  }
  // Steady playback: a few channels per block leave their piece, mostly for the next one, whose
  // start times and coefficients the frame before prefetched. Per group of kGroup blocks: every
  // block's times and check; then the channels that left their piece (refilled one at a time,
  // the cursor's piece first) and those that will leave it by the next frame (their next piece
  // prefetched), as lists over the whole group, so that the loops over them end once per group
  // rather than once per block, where the branch predictor mostly misses the end; then Horner,
  // block by block, while the group's cursor ranges are still in L1.
  std::uint64_t miss[kGroup], leave[kGroup], mapped[kGroup], remapped[kGroup];
  std::uint32_t list[kGroup * kBlock + kIndicesSlack];
  for (std::uint32_t gb = begin; gb < end; gb += kGroup * kBlock) {
    const std::uint32_t blocks = std::min((end - gb + kBlock - 1) / kBlock, kGroup);
    for (std::uint32_t g = 0; g < blocks; ++g) {
      const std::uint32_t bb = gb + g * kBlock;
      const Flags f = check(bb, times + g * kBlock);
      miss[g] = f.miss;
      // A channel that left its piece this frame is refilled (or remapped) and not predicted as
      // well: its new piece rarely ends within a step (one shorter than that misses once more,
      // without the prefetch).
      leave[g] = f.leave & ~f.miss;
      mapped[g] = f.miss & d.blocks[bb / kBlock].mapped;
      remapped[g] = 0;
    }
    std::uint32_t count = k.indices(mapped, blocks, gb, list);
    for (std::uint32_t e = 0; e < count; ++e) {
      const std::uint32_t i = list[e];
      if (remap(i, times[i - gb])) remapped[(i - gb) / kBlock] |= std::uint64_t{1} << (i % kBlock);
    }
    for (std::uint32_t g = 0; g < blocks; ++g) {
      miss[g] &= ~remapped[g];
      unwindow(gb + g * kBlock, miss[g]);
    }
    count = k.indices(miss, blocks, gb, list);
    for (std::uint32_t e = 0; e < count; ++e) refill(d, times[list[e] - gb], list[e], cursor);
    count = k.indices(leave, blocks, gb, list);
    for (std::uint32_t e = 0; e < count; ++e)
      predict(d, times[list[e] - gb], step, list[e], cursor);
    for (std::uint32_t g = 0; g < blocks; ++g) {
      evaluate(gb + g * kBlock, times + g * kBlock, remapped[g]);
    }
  }
}

void SamplerRuntime::predict(const SamplerData& d, double local, double step, std::uint32_t i,
                             CursorState& cursor) {
  // The next frame's local time runs forward, or backwards in a mirrored repetition; either way the
  // piece it enters is prefetched (a repetition boundary is a jump this cannot predict, and costs
  // one refill).
  if (!(step > 0.0)) return;
  const std::uint32_t p = cursor.piece[i];
  if (local + step >= cursor.hi[i]) {
    // A mirrored repetition's window (x counts from its end) runs backwards through the pieces.
    const bool backwards = cursor.scale[i] < 0.0f && is_mapped(d, i) && windowed(cursor, i);
    if (backwards) {
      if (p > d.first[i] + 1) prefetch(d, p - 1, i);
    } else if (p + 2 < d.first[i + 1]) {
      prefetch(d, p + 1, i);
    }
  } else if (local - step < cursor.lo[i] && p > d.first[i]) {
    prefetch(d, p - 1, i);
  }
}

// Remembers the time; returns the predicted time of the next frame (t itself unless playback runs
// forward at a steady step, so jumps and random access prefetch nothing).
double SamplerRuntime::advance(double t, CursorState& cursor) {
  const double step = t - cursor.last_t;
  const bool steady = step > 0.0 && std::abs(step - cursor.step) <= 1e-3 * step;
  cursor.step = step;
  cursor.last_t = t;
  return steady ? t + step : t;
}

// The time map of a mapped channel (time_map.hpp, as Channel::map_time): the piece it takes its
// value from (with left limits in a mirrored repetition), loaded into the cursor, and the value
// offset of a cycle-offset repetition; in a repetition, the piece on its window of t where that is
// fine enough (enter_window). Which of the two the cursor holds follows from t alone, never from
// the cursor's past, so that every sample at t is the same.
double SamplerRuntime::map_one(const SamplerData& d, double t, std::uint32_t i, CursorState& cursor,
                               bool playing) {
  const SamplerCycle& c = cycle_of(d, i);
  const MappedTime m = map_time(c.span, t);
  const std::uint32_t p = mapped_piece(d, i, m, cursor.piece[i]);
  const std::uint64_t bit = std::uint64_t{1} << (i % kBlock);
  // Loaded already: the cursor's piece, on its own times (an empty range in a fresh cursor).
  const double lo = cursor.lo[i], hi = cursor.hi[i];
  const bool loaded =
      cursor.piece[i] == p && !windowed(cursor, i) && lo < hi && lo <= m.local && m.local <= hi;
  if (!loaded) {
    load(d, p, i, cursor);
    cursor.windowed[i / kBlock] &= ~bit;
  }
  const double offset = m.offset && c.offset != 0.0 ? m.cycles * c.offset : 0.0;
  cursor.offset[d.aux[i]] = offset;
  if (offset != 0.0)
    cursor.offset_on[i / kBlock] |= bit;
  else
    cursor.offset_on[i / kBlock] &= ~bit;
  return enter_window(d, c.span, m, t, i, p, playing, cursor) ? t : m.local;
}

std::uint32_t SamplerRuntime::mapped_piece(const SamplerData& d, std::uint32_t i,
                                           const MappedTime& m, std::uint32_t hint) {
  std::uint32_t p = find(d, m.local, i, hint);
  // Mirrored time runs backwards: at a joint it takes the left limit (the piece ending there),
  // which differs from the right one only for step curves.
  if (m.mirrored && p > d.first[i] + 1 && m.local == d.start[p]) --p;
  return p;
}

bool SamplerRuntime::enter_window(const SamplerData& d, const TimeSpan& span, const MappedTime& m,
                                  double t, std::uint32_t i, std::uint32_t p, bool playing,
                                  CursorState& cursor) {
  HeldPiece h{cursor.lo[i], cursor.hi[i], cursor.scale[i], cursor.end[i], nullptr, 0};
  if (!window(d, span, m, t, i, p, playing, h)) return false;
  cursor.lo[i] = h.lo;
  cursor.hi[i] = h.hi;
  cursor.scale[i] = h.scale;
  cursor.windowed[i / kBlock] |= std::uint64_t{1} << (i % kBlock);
  return true;
}

bool SamplerRuntime::window(const SamplerData& d, const TimeSpan& span, const MappedTime& m,
                            double t, std::uint32_t i, std::uint32_t p, bool playing,
                            HeldPiece& h) {
  // A repetition of a piece between two keys (of an open channel; of any piece of a wrapped one):
  // t − start = k·T + r, the local time start + r (end − r mirrored) in [t0, t1) of the piece
  // ((t0, t1] mirrored).
  if (m.cycles == 0.0) return false;
  const bool wrapped = span.period > 0.0;
  const std::uint32_t first = d.first[i], last = d.first[i + 1] - 2;
  if (!wrapped && (p <= first || p >= last)) return false;
  const double t0 = d.start[p], t1 = d.start[p + 1];
  const double k = m.cycles, period = wrapped ? span.period : span.end - span.start;
  const double base = span.start + k * period;  // where repetition k starts
  // The window's ends: where the local time is t0 and t1, and at the repetition's ends where the
  // next repetition starts.
  const double next = span.start + (k + 1.0) * period;
  double a, b;
  if (m.mirrored) {
    a = t1 == span.end ? base : base + (span.end - t1);
    b = t0 == span.start ? next : base + (span.end - t0);
  } else {
    a = t0 == span.start ? base : base + (t0 - span.start);
    b = t1 == span.end ? next : base + (t1 - span.start);
  }
  // The times map_time takes into piece p of repetition k form an interval (the map is monotonic
  // in t): both ends of [a, b) inside it put every time between inside. Each operation of the map
  // rounds by half a unit in the last place of numbers up to these magnitudes (those of the
  // repetition, not of t, so that the window is the same from every t in it), so the interval's
  // ends are a few such units from the estimate's: they move in by multiples of that until both
  // are inside. Where that is more than a negligible part of the piece (2^−26, with x counting
  // from the end so moved), the channel keeps its time map.
  const double unit =
      (std::abs(base) + std::abs(next) + std::abs(span.start) + std::abs(span.end)) * 0x1p-52;
  if (!(unit * 0x1p4 <= (t1 - t0) * 0x1p-26)) return false;
  const auto inside = [&](double u) {
    const MappedTime w = map_time(span, u);
    return w.cycles == k && w.mirrored == m.mirrored && mapped_piece(d, i, w, p) == p;
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // In by 0, 1, 2, 4 and 8 units: 15 at most. Whether the channel takes the window depends on the
  // end x counts from alone, so that a sample at t is the same whether playing or not; the other
  // end is t itself (which is inside) when not playing or where it is further off.
  const auto move_a = [&] {
    for (double in = unit; !inside(a); in *= 2.0) {
      if (in > unit * 8.0) return false;
      a += in;
    }
    return true;
  };
  const auto move_b = [&] {
    for (double in = unit; !inside(std::nextafter(b, -kInf)); in *= 2.0) {
      if (in > unit * 8.0) return false;
      b -= in;
    }
    return true;
  };
  if (m.mirrored) {
    if (!move_b()) return false;
    if (!playing || !move_a() || a > t) a = t;
  } else {
    if (!move_a()) return false;
    if (!playing || !move_b() || !(b > t)) b = std::nextafter(t, kInf);
  }
  if (!(a <= t && t < b)) return false;  // the end x counts from is beyond t
  // x counts from the window's side where the local time is the piece's start: a, or b mirrored.
  h.lo = a;
  h.hi = b;
  if (m.mirrored) h.scale = -h.scale;
  return true;
}

void SamplerRuntime::sample_subset(const SamplerData& d, double t, SamplerCursor& public_cursor,
                                   std::span<const std::uint32_t> subset, std::span<float> out) {
  CursorState& cursor = prepare(d, public_cursor);
  const Kernels& k = *d.kernels;
  Block b = block(cursor);
  for (std::size_t j = 0; j < subset.size(); ++j) {
    // The same operations as the full sample: the channel's time slot or map, then the hot loop's
    // arithmetic on a block of one.
    const std::uint32_t i = subset[j];
    double u = t, offset = 0.0;
    if (is_mapped(d, i)) {
      u = map_one(d, t, i, cursor, false);
      offset = cursor.offset[d.aux[i]];
    } else {
      if (d.slot[i] != 0) {
        u = slot_phase(d.slots[d.slot[i] - 1u], t);
        if (std::isnan(u)) u = wrapped_local(d, i, t);
      }
      if (u < b.lo[i] || u >= b.hi[i]) refill(d, u, i, cursor);
    }
    b.begin = i;
    b.end = i + 1;
    float v;
    k.evaluate(b, &u, &v);
    if (offset != 0.0) v = saturate(static_cast<double>(v) + offset);
    out[j] = v;
  }
  if (!d.quat_first.empty()) normalise_subset(d, subset, out, cursor);
}

}  // namespace detail

using detail::SamplerRuntime;

const detail::SamplerData& Sampler::data() const { return data_ ? *data_ : detail::empty_data(); }

std::size_t Sampler::channel_count() const { return data().channel_count(); }

std::size_t Sampler::segment_count() const {
  const detail::SamplerData& d = data();
  return d.start.size() - d.channel_count();  // less each channel's end
}

std::size_t Sampler::memory_bytes() const {
  const detail::SamplerData& d = data();
  return sizeof(*this) + sizeof(d) + d.start.size() * sizeof(double) +
         d.coef.size() * sizeof(float) + d.coef_shape.size() * sizeof(std::uint8_t) +
         (d.first.size() + d.coef_first.size()) * sizeof(std::uint32_t) +
         d.slot.size() * sizeof(std::uint8_t) + d.slots.size() * sizeof(detail::SamplerSlot) +
         d.blocks.size() * sizeof(detail::SamplerBlockInfo) + d.aux.size() * sizeof(std::uint32_t) +
         d.cycles.size() * sizeof(detail::SamplerCycle) +
         d.ranges.size() * sizeof(detail::SamplerRange) +
         d.wrapped_spans.size() * sizeof(detail::TimeSpan) +
         d.quats.size() * sizeof(std::uint32_t) + d.quat_first.size() * sizeof(std::int64_t) +
         seek_index_bytes();
}

std::size_t Sampler::seek_index_bytes() const {
  const detail::SamplerData& d = data();
  return d.seek_groups.size() * sizeof(detail::SeekGroup) +
         d.seek_index.size() * sizeof(std::uint16_t) + d.seek_rank.size() * sizeof(std::uint32_t);
}

std::size_t Sampler::hot_bytes_per_frame() const {
  // lo, hi, scale, end value, kDegree + 1 coefficients; the time slot; the float written.
  return channel_count() * (2 * sizeof(double) + 2 * sizeof(float) +
                            detail::kCoefs * sizeof(float) + sizeof(std::uint8_t) + sizeof(float));
}

double Sampler::fit_error() const { return data().fit_error; }

const char* Sampler::kernel() const { return data().kernels->name; }

double Sampler::tolerance() const { return data().tolerance; }

const BakeInfo& Sampler::info() const { return data().info; }

SamplerCursor::SamplerCursor() = default;
SamplerCursor::~SamplerCursor() = default;
SamplerCursor::SamplerCursor(SamplerCursor&&) noexcept = default;
SamplerCursor& SamplerCursor::operator=(SamplerCursor&&) noexcept = default;
SamplerCursor::SamplerCursor(const SamplerCursor& other)
    : state_(other.state_ ? std::make_unique<detail::CursorState>(*other.state_) : nullptr) {}
SamplerCursor& SamplerCursor::operator=(const SamplerCursor& other) {
  if (this != &other) {
    state_ = other.state_ ? std::make_unique<detail::CursorState>(*other.state_) : nullptr;
  }
  return *this;
}

SamplerCursor Sampler::make_cursor() const {
  SamplerCursor c;
  SamplerRuntime::prepare(data(), c);
  return c;
}

void Sampler::sample(double t, SamplerCursor& cursor, std::span<float> out) const {
  const detail::SamplerData& d = data();
  SamplerRuntime::check_channels("Sampler::sample", out.size(), d.channel_count());
  detail::CursorState& state = SamplerRuntime::prepare(d, cursor);
  const double next = SamplerRuntime::advance(t, state);
  SamplerRuntime::sample_range(d, t, next, 0, static_cast<std::uint32_t>(d.channel_count()), state,
                               out);
  SamplerRuntime::normalise_all(d, out.data());
}

void Sampler::sample(double t, SamplerCursor& cursor, std::span<const std::uint32_t> subset,
                     std::span<float> out) const {
  const detail::SamplerData& d = data();
  if (out.size() != subset.size()) {
    throw std::invalid_argument("Sampler::sample: out has " + std::to_string(out.size()) +
                                (out.size() == 1 ? " float" : " floats") + ", the subset " +
                                std::to_string(subset.size()) +
                                (subset.size() == 1 ? " index" : " indices"));
  }
  for (std::size_t j = 0; j < subset.size(); ++j) {
    if (subset[j] >= d.channel_count()) {
      throw std::invalid_argument("Sampler::sample: subset[" + std::to_string(j) + "] is " +
                                  std::to_string(subset[j]) + ", the sampler has " +
                                  std::to_string(d.channel_count()) + " channels");
    }
  }
  SamplerRuntime::sample_subset(d, t, cursor, subset, out);
}

void Sampler::sample_frames(std::span<const double> times, SamplerCursor& cursor,
                            std::span<float> out) const {
  const detail::SamplerData& d = data();
  const std::size_t n = d.channel_count();
  if (out.size() != times.size() * n) {
    throw std::invalid_argument("Sampler::sample_frames: out has " + std::to_string(out.size()) +
                                (out.size() == 1 ? " float" : " floats") + ", " +
                                std::to_string(times.size()) + " times × " + std::to_string(n) +
                                " channels need " + std::to_string(times.size() * n));
  }
  detail::CursorState& state = SamplerRuntime::prepare(d, cursor);
  for (std::size_t f = 0; f < times.size(); ++f) {
    const double next = SamplerRuntime::advance(times[f], state);
    SamplerRuntime::sample_range(d, times[f], next, 0, static_cast<std::uint32_t>(n), state,
                                 out.subspan(f * n, n));
    SamplerRuntime::normalise_all(d, out.data() + f * n);
  }
}

}  // namespace animcurve
