// The stateless seek (Sampler::sample without a cursor) and its index (data.hpp, SeekGroup): per
// time-map group a grid of buckets over its local time, and per bucket a row of entries contiguous
// across the group's channels, each the first piece of its channel that ends after the bucket
// starts. A seek computes each group's time and bucket once, then per channel reads its entry,
// steps forward while the time is at or past the piece's end (rarely), and evaluates the piece
// where it is stored (Kernels::seek). Mapped channels outside the times that map to themselves
// replay their time map as a fresh cursor does; so do wrapped channels beyond their slot's
// shared_below.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "data.hpp"
#include "kernels.hpp"
#include "runtime.hpp"
#include "time_map.hpp"

namespace animcurve {
namespace detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Buckets per piece of a group's average channel: about one piece per bucket, so that a seek
// rarely steps forward (docs/performance.md, "Seek", for the measurements behind the choice).
constexpr double kSeekBucketsPerPiece = 1.0;

// Doubles in order as unsigned integers (−∞ lowest, +∞ highest; −0 just below +0).
std::uint64_t ordered(double x) {
  const auto b = std::bit_cast<std::uint64_t>(x);
  return (b >> 63) != 0 ? ~b : b | (std::uint64_t{1} << 63);
}
double from_ordered(std::uint64_t k) {
  return std::bit_cast<double>((k >> 63) != 0 ? k & ~(std::uint64_t{1} << 63) : ~k);
}

// Per group: its channels' pieces (less the ends) and count.
struct GroupTally {
  std::uint64_t pieces = 0;
  std::uint32_t count = 0;
};
std::vector<GroupTally> tally(const SamplerData& d) {
  std::vector<GroupTally> out(d.slots.size() + 2);
  for (std::uint32_t i = 0; i < d.channel_count(); ++i) {
    GroupTally& g = out[seek_group_of(d, i)];
    g.pieces += d.first[i + 1] - d.first[i] - 1;
    ++g.count;
  }
  return out;
}

float saturate(double v) {
  return static_cast<float>(std::clamp(v, -static_cast<double>(kMaxf), static_cast<double>(kMaxf)));
}

}  // namespace

std::vector<std::uint32_t> seek_intervals(const SamplerData& d) {
  std::vector<std::uint32_t> out;
  for (const GroupTally& g : tally(d)) {
    const double per_channel = g.count == 0 ? 0.0 : static_cast<double>(g.pieces) / g.count;
    out.push_back(static_cast<std::uint32_t>(std::clamp(
        std::round(kSeekBucketsPerPiece * per_channel), 1.0,
        static_cast<double>(seek_intervals_limit(d, static_cast<std::uint32_t>(out.size()))))));
  }
  return out;
}

std::uint64_t seek_intervals_limit(const SamplerData& d, std::uint32_t group) {
  // Four per piece of the group's average channel (rounded up), plus one: the index then holds at
  // most 4 · pieces + 7 · channels entries.
  const GroupTally g = tally(d)[group];
  const std::uint64_t per_channel = g.count == 0 ? 0 : (g.pieces + g.count - 1) / g.count;
  return 4 * per_channel + 1;
}

double seek_bucket_start(const SeekGroup& g, std::uint32_t b) {
  // The smallest double u with seek_bucket(g, u) ≥ b: a binary search over the doubles in order
  // (seek_bucket is monotonic; +∞ is in the last bucket).
  std::uint64_t lo = ordered(-kInf), hi = ordered(kInf);
  if (seek_bucket(g, -kInf) >= b) return -kInf;
  while (hi - lo > 1) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (seek_bucket(g, from_ordered(mid)) >= b)
      hi = mid;
    else
      lo = mid;
  }
  return from_ordered(hi);
}

void index_seek(SamplerData& d, const std::vector<std::uint32_t>& intervals) {
  const std::size_t groups = d.slots.size() + 2;
  const std::uint32_t n = static_cast<std::uint32_t>(d.channel_count());
  d.seek_groups.assign(groups, SeekGroup{});
  d.seek_rank.assign(n, 0);
  // Each group's channels and the span of their pieces' ends (the starts after each first piece).
  std::vector<double> lo(groups, kInf), hi(groups, -kInf);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t gi = seek_group_of(d, i);
    SeekGroup& g = d.seek_groups[gi];
    d.seek_rank[i] = g.count++;
    const std::uint32_t first = d.first[i], last = d.first[i + 1] - 2;
    if (last > first) {
      lo[gi] = std::min(lo[gi], d.start[first + 1]);
      hi[gi] = std::max(hi[gi], d.start[last]);
    }
  }
  std::size_t at = 0;
  for (std::size_t gi = 0; gi < groups; ++gi) {
    SeekGroup& g = d.seek_groups[gi];
    g.intervals = intervals[gi];
    g.index = at;
    if (lo[gi] < hi[gi]) {
      g.origin = lo[gi];
      g.inv_width = static_cast<double>(g.intervals) / (hi[gi] - lo[gi]);
    } else if (lo[gi] == hi[gi]) {
      g.origin = lo[gi];
    }
    if (!(std::isfinite(g.inv_width) && g.inv_width > 0.0)) g.inv_width = 1.0;
    at += std::size_t{g.buckets()} * g.count;
  }
  d.seek_index.assign(at, 0);
  // Per group, each bucket's start; per channel, one pass over its pieces and the buckets.
  std::vector<std::vector<double>> starts(groups);
  for (std::size_t gi = 0; gi < groups; ++gi) {
    const SeekGroup& g = d.seek_groups[gi];
    if (g.count == 0) continue;
    starts[gi].resize(g.buckets());
    for (std::uint32_t b = 0; b < g.buckets(); ++b) starts[gi][b] = seek_bucket_start(g, b);
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t gi = seek_group_of(d, i);
    const SeekGroup& g = d.seek_groups[gi];
    const std::uint32_t first = d.first[i], last = d.first[i + 1] - 2;
    std::uint32_t p = first;
    for (std::uint32_t b = 0; b < g.buckets(); ++b) {
      // The first piece that ends after the bucket starts (the last piece never ends).
      while (p < last && d.start[p + 1] <= starts[gi][b]) ++p;
      d.seek_index[g.index + std::size_t{b} * g.count + d.seek_rank[i]] =
          static_cast<std::uint16_t>(std::min<std::uint32_t>(p - first, 0xffff));
    }
  }
}

float SamplerRuntime::evaluate_one(const SamplerData& d, const HeldPiece& h, double u) {
  float c[kCoefs] = {};
  std::copy_n(h.c, h.m, c);
  const Block b{&h.lo, &h.hi, &h.scale, &h.end, c, 1, 0, 1};
  float v;
  d.kernels->evaluate(b, &u, &v);
  return v;
}

float SamplerRuntime::seek_mapped(const SamplerData& d, double t, std::uint32_t i) {
  // map_one on a fresh cursor: the piece the time map puts t in, its repetition's offset, and the
  // piece on its window of t where there is one (not playing: the window up to t).
  const SamplerCycle& c = cycle_of(d, i);
  const MappedTime m = map_time(c.span, t);
  const std::uint32_t p = mapped_piece(d, i, m, d.first[i]);
  HeldPiece h = held(d, p, i);
  const double u = window(d, c.span, m, t, i, p, false, h) ? t : m.local;
  float v = evaluate_one(d, h, u);
  const double offset = m.offset && c.offset != 0.0 ? m.cycles * c.offset : 0.0;
  if (offset != 0.0) v = saturate(static_cast<double>(v) + offset);
  return v;
}

void SamplerRuntime::seek(const SamplerData& d, double t, std::uint32_t begin, std::uint32_t end,
                          float* out) {
  // Per group its time (t, t mod each slot's period, t) and the row of its bucket.
  const std::size_t groups = d.seek_groups.size();
  if (groups == 0) return;  // the empty sampler
  double time[SamplerData::kMaxSlots + 2];
  const std::uint16_t* row[SamplerData::kMaxSlots + 2];
  bool own = false;
  time[0] = t;
  for (std::size_t s = 0; s < d.slots.size(); ++s) {
    time[s + 1] = slot_phase(d.slots[s], t);
    own |= std::isnan(time[s + 1]);
  }
  time[groups - 1] = t;
  for (std::size_t gi = 0; gi < groups; ++gi) {
    const SeekGroup& g = d.seek_groups[gi];
    row[gi] = d.seek_index.data() + g.index + std::size_t{seek_bucket(g, time[gi])} * g.count;
  }
  const SeekFrame frame{time, row, static_cast<std::uint32_t>(groups - 1)};
  d.kernels->seek(d, frame, begin, end, out);
  // The channels the kernel leaves to a time map: mapped ones outside the times that map to
  // themselves, wrapped ones beyond their slot's shared_below.
  for (std::uint32_t bb = begin / kBlock * kBlock; bb < end; bb += kBlock) {
    const SamplerBlockInfo& info = d.blocks[bb / kBlock];
    std::uint64_t mask = info.mapped | (own ? info.wrapped : 0);
    while (mask != 0) {
      const std::uint32_t i = bb + static_cast<std::uint32_t>(__builtin_ctzll(mask));
      mask &= mask - 1;
      if (i < begin || i >= end) continue;
      if (is_mapped(d, i)) {
        const SamplerRange& r = range_of(d, i);
        if (!(t >= r.lo && t < r.hi)) out[i - begin] = seek_mapped(d, t, i);
      } else if (std::isnan(time[d.slot[i]])) {
        const double u = wrapped_local(d, i, t);
        out[i - begin] = evaluate_one(d, held(d, seek_piece(d, u, i), i), u);
      }
    }
  }
}

}  // namespace detail

void Sampler::sample(double t, std::span<float> out) const {
  const detail::SamplerData& d = data();
  detail::SamplerRuntime::check_channels("Sampler::sample", out.size(), d.channel_count());
  detail::SamplerRuntime::seek(d, t, 0, static_cast<std::uint32_t>(d.channel_count()), out.data());
  detail::SamplerRuntime::normalise_all(d, out.data());
}

}  // namespace animcurve
