// Sampler::save and Sampler::load: the compiled data as a baked blob (docs/baked-format.md), and
// back. Every multi-byte field is little-endian whatever the host; doubles and floats are their
// IEEE-754 bits. Load reads the header, checks the checksum over the payload, reads every array
// (a count is checked against the bytes left before anything is allocated), then checks each
// index, offset and value the sampling code follows, so that what it builds is a Sampler the
// compiler could have built: no blob makes a sample read out of bounds, loop or return NaN.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <animcurve/runtime/sampler.hpp>

#include "data.hpp"
#include "kernels.hpp"
#include "time_map.hpp"

namespace animcurve {
namespace detail {
namespace {

// The first bytes of every blob: not text (0x89), "ACB", then line ends and ^Z that a text-mode
// transfer would alter (as PNG's signature does).
constexpr std::array<unsigned char, 8> kMagic = {0x89, 'A', 'C', 'B', '\r', '\n', 0x1a, '\n'};
// The layout of the payload below. Any change to it (a field added, removed, widened or
// reordered, a meaning changed) must bump this number: load refuses every other version.
constexpr std::uint32_t kFormatVersion = 2;
// magic, version, header size, payload size (u64), CRC-32 of the payload, flags (0).
constexpr std::uint32_t kHeaderSize = 32;
constexpr double kInf = std::numeric_limits<double>::infinity();
// The shortest keyed range the float runtime resolves (SamplerBuilder::kMinSpacing): a window of
// a repetition (runtime.cpp, enter_window) moves by units of it.
constexpr double kMinSpan = 1e-30;

// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), as zlib's crc32, eight bytes a step
// ("slicing by 8": table k gives the CRC of a byte followed by k zero bytes), so that checking a
// large blob costs a small part of loading it.
std::uint32_t crc32(const std::byte* data, std::size_t size) {
  static const auto tables = [] {
    std::array<std::array<std::uint32_t, 256>, 8> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][i] = c;
    }
    for (std::uint32_t i = 0; i < 256; ++i) {
      for (std::size_t k = 1; k < 8; ++k) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
    }
    return t;
  }();
  const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(data[i]); };
  std::uint32_t c = 0xFFFFFFFFu;
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    const std::uint32_t lo =
        c ^ (byte(i) | byte(i + 1) << 8 | byte(i + 2) << 16 | byte(i + 3) << 24);
    const std::uint32_t hi = byte(i + 4) | byte(i + 5) << 8 | byte(i + 6) << 16 | byte(i + 7) << 24;
    c = tables[7][lo & 0xFFu] ^ tables[6][(lo >> 8) & 0xFFu] ^ tables[5][(lo >> 16) & 0xFFu] ^
        tables[4][lo >> 24] ^ tables[3][hi & 0xFFu] ^ tables[2][(hi >> 8) & 0xFFu] ^
        tables[1][(hi >> 16) & 0xFFu] ^ tables[0][hi >> 24];
  }
  for (; i < size; ++i) c = tables[0][(c ^ byte(i)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

class Writer {
 public:
  explicit Writer(std::vector<std::byte>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(static_cast<std::byte>(v)); }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) u8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) u8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void count(std::size_t n) { u32(static_cast<std::uint32_t>(n)); }
  void span(const TimeSpan& s) {
    f64(s.start);
    f64(s.end);
    f64(s.period);
    u8(static_cast<std::uint8_t>(s.pre));
    u8(static_cast<std::uint8_t>(s.post));
  }

 private:
  std::vector<std::byte>& out_;
};

[[noreturn]] void refuse(const std::string& why) { throw SamplerBlobError("baked blob: " + why); }

class Reader {
 public:
  Reader(const std::byte* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t left() const { return size_ - pos_; }
  // Throws "truncated" unless `bytes` more are there (what: the field, for the message).
  void need(std::size_t bytes, const char* what) const {
    if (bytes > left()) {
      refuse("truncated: " + std::string(what) + " needs " + std::to_string(bytes) +
             " bytes at payload offset " + std::to_string(pos_) + ", " + std::to_string(left()) +
             " are left");
    }
  }
  // A count of elements of `size` bytes each, checked against the bytes left before the caller
  // allocates for them.
  std::size_t count(std::size_t size, const char* what) {
    const std::uint32_t n = u32(what);
    if (size != 0 && n > left() / size) {
      refuse("truncated: " + std::string(what) + " says " + std::to_string(n) + " entries of " +
             std::to_string(size) + " bytes, " + std::to_string(left()) + " bytes are left");
    }
    return n;
  }
  std::uint8_t u8(const char* what) {
    need(1, what);
    return static_cast<std::uint8_t>(data_[pos_++]);
  }
  std::uint32_t u32(const char* what) {
    need(4, what);
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k)
      v |= std::uint32_t{static_cast<std::uint8_t>(data_[pos_++])} << (8 * k);
    return v;
  }
  std::uint64_t u64(const char* what) {
    need(8, what);
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
      v |= std::uint64_t{static_cast<std::uint8_t>(data_[pos_++])} << (8 * k);
    return v;
  }
  float f32(const char* what) { return std::bit_cast<float>(u32(what)); }
  double f64(const char* what) { return std::bit_cast<double>(u64(what)); }
  std::string bytes(std::size_t n, const char* what) {
    need(n, what);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  // n values of a plain number type, little-endian in the blob: one copy on a little-endian host.
  template <class T>
  bool copy_native(std::vector<T>& v, std::size_t n, const char* what) {
    if constexpr (std::endian::native != std::endian::little) return false;
    need(n * sizeof(T), what);
    v.resize(n);
    if (n != 0) std::memcpy(v.data(), data_ + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return true;
  }
  TimeSpan span(const char* what) {
    TimeSpan s;
    s.start = f64(what);
    s.end = f64(what);
    s.period = f64(what);
    s.pre = static_cast<Extrapolation>(u8(what));
    s.post = static_cast<Extrapolation>(u8(what));
    return s;
  }

 private:
  const std::byte* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

std::string in_channel(std::size_t i) { return " in channel " + std::to_string(i); }

bool valid_mode(Extrapolation e) {
  return static_cast<std::uint8_t>(e) <= static_cast<std::uint8_t>(Extrapolation::oscillate);
}

// A time map as the compiler writes it: a finite keyed range at least kMinSpan long, a finite
// period (0: open; else ≥ kMinSpan, its reciprocal finite) and known modes; its reciprocal is
// derived here, as the compiler does.
void check_span(TimeSpan& s, const std::string& what) {
  if (!(std::isfinite(s.start) && std::isfinite(s.end) && s.end - s.start >= kMinSpan &&
        std::isfinite(s.end - s.start))) {
    refuse("bad keyed range [" + std::to_string(s.start) + ", " + std::to_string(s.end) + "] " +
           what);
  }
  if (!(s.period == 0.0 || (s.period >= kMinSpan && std::isfinite(s.period)))) {
    refuse("bad period " + std::to_string(s.period) + " " + what);
  }
  if (!valid_mode(s.pre) || !valid_mode(s.post)) refuse("unknown extrapolation mode " + what);
  s.inv_period = s.period > 0.0 ? 1.0 / s.period : 0.0;
}

// The times a mapped channel takes as its own (compile.cpp derives them the same way).
SamplerRange self_range(const TimeSpan& s) {
  const bool wraps = s.period > 0.0;
  const double lo = wraps || repeats(s.pre) ? s.start : -kInf;
  const double hi = wraps ? s.end : repeats(s.post) ? std::nextafter(s.end, kInf) : kInf;
  return {lo, hi};
}

void check(SamplerData& d) {
  const std::size_t n = d.channel_count();
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  if (d.blocks.size() != blocks) refuse("block count does not match the channel count");
  if (d.slots.size() > SamplerData::kMaxSlots) refuse("more time slots than the runtime holds");
  for (std::size_t s = 0; s < d.slots.size(); ++s) {
    SamplerSlot& slot = d.slots[s];
    if (!(slot.period >= kMinSpan && std::isfinite(slot.period))) {
      refuse("bad period in time slot " + std::to_string(s + 1));
    }
    slot.inv_period = 1.0 / slot.period;
    slot.shared_below = std::ldexp(slot.period, 26);
  }
  for (std::size_t c = 0; c < d.cycles.size(); ++c) {
    check_span(d.cycles[c].span, "in time map " + std::to_string(c));
    if (!std::isfinite(d.cycles[c].offset)) {
      refuse("cycle offset not finite in time map " + std::to_string(c));
    }
    d.ranges.push_back(self_range(d.cycles[c].span));
  }
  for (std::size_t w = 0; w < d.wrapped_spans.size(); ++w) {
    check_span(d.wrapped_spans[w], "in wrapped time map " + std::to_string(w));
    if (d.wrapped_spans[w].period == 0.0) {
      refuse("wrapped time map " + std::to_string(w) + " has no period");
    }
  }
  // Each block's kinds: no bit past the last channel, never wrapped and mapped at once.
  for (std::size_t b = 0; b < blocks; ++b) {
    const SamplerBlockInfo& info = d.blocks[b];
    const std::size_t in_block = std::min<std::size_t>(kBlock, n - b * kBlock);
    const std::uint64_t valid =
        in_block == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << in_block) - 1;
    if (((info.wrapped | info.mapped) & ~valid) != 0 || (info.wrapped & info.mapped) != 0) {
      refuse("bad channel kinds in block " + std::to_string(b));
    }
  }
  if (d.first.size() != n + 1 || d.coef_first.size() != n + 1 || d.coef_shape.size() != n ||
      d.aux.size() != n) {
    refuse("per-channel arrays do not match the channel count");
  }
  if (d.first[0] != 0 || d.first[n] != d.start.size()) refuse("piece index out of range");
  if (d.coef_first[0] != 0 || d.coef_first[n] != d.coef.size()) {
    refuse("coefficient offset out of range");
  }
  std::vector<std::uint8_t> used_span(d.wrapped_spans.size(), 0), used_cycle(d.cycles.size(), 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    const bool wrapped = ((d.blocks[i / kBlock].wrapped >> (i % kBlock)) & 1u) != 0;
    const bool mapped = is_mapped(d, i);
    // Pieces: at least one, then the channel's end; the start times strictly increasing, −∞ only
    // first, +∞ only last, never NaN.
    const std::uint32_t first = d.first[i], next = d.first[i + 1];
    if (!(next > first && next - first >= 2 && next <= d.start.size())) {
      refuse("piece index out of range" + in_channel(i));
    }
    for (std::uint32_t p = first; p < next; ++p) {
      const double s = d.start[p];
      const bool ok =
          std::isfinite(s) || (s == -kInf && p == first) || (s == kInf && p + 1 == next);
      if (!ok || (p > first && !(s > d.start[p - 1]))) {
        refuse("start times not increasing" + in_channel(i) + " (piece " +
               std::to_string(p - first) + ")");
      }
    }
    // Coefficients: m per piece (1 to 8), plus the end value when stored; exactly the channel's
    // share of coef.
    const std::uint8_t shape = d.coef_shape[i];
    const std::uint32_t m = shape & SamplerData::kCountMask;
    if ((shape & ~(SamplerData::kCountMask | SamplerData::kEndsStored | SamplerData::kCyclic)) !=
            0 ||
        m < 1 || m > static_cast<std::uint32_t>(kCoefs)) {
      refuse("bad coefficient shape" + in_channel(i));
    }
    const std::uint64_t pieces = next - first - 1;
    const std::uint64_t floats = pieces * piece_stride(d, i);
    const std::uint32_t c0 = d.coef_first[i], c1 = d.coef_first[i + 1];
    if (!(c1 >= c0 && c1 - c0 == floats)) refuse("coefficient offset out of range" + in_channel(i));
    for (std::uint64_t p = 0; p < pieces; ++p) {
      const float* c = &d.coef[c0 + p * piece_stride(d, i)];
      for (std::uint32_t k = 0; k < m; ++k) {
        if (!std::isfinite(c[k])) refuse("coefficient not finite" + in_channel(i));
      }
      // A stored end value: a float to pin to, or NaN for none; never infinite.
      if (ends_stored(d, i) && std::isinf(c[m])) refuse("end value infinite" + in_channel(i));
    }
    // Its time: slot 0 (t) unless wrapped, then a slot of its own period; its aux index into the
    // time maps of its kind; the earliest time it is evaluated at never before its first piece.
    double earliest = -kInf;
    if (wrapped) {
      if (d.slot[i] == 0 || d.slot[i] > d.slots.size()) refuse("slot out of range" + in_channel(i));
      if (d.aux[i] >= d.wrapped_spans.size()) refuse("time map out of range" + in_channel(i));
      if (d.wrapped_spans[d.aux[i]].period != d.slots[d.slot[i] - 1u].period) {
        refuse("wrapped time map and slot disagree on the period" + in_channel(i));
      }
      if (used_span[d.aux[i]]++ != 0) refuse("time map shared" + in_channel(i));
      earliest = 0.0;
    } else {
      if (d.slot[i] != 0) refuse("slot out of range" + in_channel(i));
      if (mapped) {
        if (d.aux[i] >= d.cycles.size()) refuse("time map out of range" + in_channel(i));
        if (used_cycle[d.aux[i]]++ != 0) refuse("time map shared" + in_channel(i));
        earliest = d.ranges[d.aux[i]].lo;
      } else if (d.aux[i] != 0) {
        refuse("time map out of range" + in_channel(i));
      }
    }
    // Before its first piece a channel takes that piece at a negative x: the compiler leaves at
    // most a rounding's gap there (a wrapped layout's first piece at a few ulps past 0), and the
    // gap in units of x must keep x finite, so that Horner never meets 0 · ∞.
    const double gap = d.start[first] - earliest;
    const float scale = piece_scale(d.start[first], d.start[first + 1]);
    if (!(d.start[first] <= earliest || gap * std::abs(scale) <= 0x1p100)) {
      refuse("first piece starts too late" + in_channel(i));
    }
  }
  // Every time map belongs to one channel.
  if (std::count(used_span.begin(), used_span.end(), 0) != 0 ||
      std::count(used_cycle.begin(), used_cycle.end(), 0) != 0) {
    refuse("a time map belongs to no channel");
  }
  // Quaternion tracks: four channels each, none in two; per channel its track's first channel
  // (derived, as the compiler derives it).
  for (const std::uint32_t q : d.quats) {
    if (!(q < n && n - q >= 4))
      refuse("quaternion track out of range at channel " + std::to_string(q));
    if (d.quat_first.empty()) d.quat_first.assign(n, -1);
    for (std::uint32_t c = q; c < q + 4; ++c) {
      if (d.quat_first[c] >= 0)
        refuse("channel " + std::to_string(c) + " in two quaternion tracks");
      d.quat_first[c] = q;
    }
  }
  if (!(std::isfinite(d.fit_error) && d.fit_error >= 0.0 && std::isfinite(d.tolerance) &&
        d.tolerance > 0.0)) {
    refuse("tolerance or fit error not a finite positive number");
  }
  if (!(std::isfinite(d.info.duration) && d.info.duration >= 0.0 && std::isfinite(d.info.fps) &&
        d.info.fps >= 0.0)) {
    refuse("duration or fps not a finite non-negative number");
  }
}

template <class T, class Read>
void read_array(Reader& r, std::vector<T>& v, std::size_t n, std::size_t size, const char* what,
                Read read) {
  if constexpr (std::is_arithmetic_v<T>) {
    static_assert(sizeof(T) == 1 || sizeof(T) == 4 || sizeof(T) == 8);
    if (sizeof(T) == size && r.copy_native(v, n, what)) return;
  }
  r.need(n * size, what);  // n · size ≤ the bytes left (the counts were checked) — no overflow
  v.resize(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = read(what);
}

}  // namespace
}  // namespace detail

bool Sampler::is_blob(std::span<const std::byte> bytes) {
  return bytes.size() >= detail::kMagic.size() &&
         std::memcmp(bytes.data(), detail::kMagic.data(), detail::kMagic.size()) == 0;
}

std::vector<std::byte> Sampler::save(const BakeInfo& info) const {
  using namespace detail;
  const SamplerData& d = data();
  const std::size_t n = d.channel_count();
  if (!info.channel_names.empty() && info.channel_names.size() != n) {
    throw std::invalid_argument("Sampler::save: " + std::to_string(info.channel_names.size()) +
                                " channel names for " + std::to_string(n) + " channels");
  }
  std::vector<std::byte> out(kHeaderSize);
  Writer w(out);
  w.f64(info.duration);
  w.f64(info.fps);
  w.f64(d.tolerance);
  w.f64(d.fit_error);
  w.count(n);
  w.u8(info.channel_names.empty() ? 0 : 1);
  for (const std::string& name : info.channel_names) {
    w.count(name.size());
    for (const char ch : name) w.u8(static_cast<std::uint8_t>(ch));
  }
  // Per channel: its piece range, coefficient offset and shape, time slot, aux index.
  // n + 1 entries each (the empty sampler's data holds none: its one entry is 0).
  for (const auto* index : {&d.first, &d.coef_first}) {
    if (index->empty()) w.u32(0);
    for (const std::uint32_t v : *index) w.u32(v);
  }
  for (const std::uint8_t v : d.coef_shape) w.u8(v);
  for (const std::uint8_t v : d.slot) w.u8(v);
  for (const std::uint32_t v : d.aux) w.u32(v);
  for (const SamplerBlockInfo& b : d.blocks) {
    w.u64(b.wrapped);
    w.u64(b.mapped);
  }
  w.count(d.start.size());
  for (const double v : d.start) w.f64(v);
  w.count(d.coef.size());
  for (const float v : d.coef) w.f32(v);
  w.count(d.slots.size());
  for (const SamplerSlot& s : d.slots) w.f64(s.period);
  w.count(d.cycles.size());
  for (const SamplerCycle& c : d.cycles) {
    w.span(c.span);
    w.f64(c.offset);
  }
  w.count(d.wrapped_spans.size());
  for (const TimeSpan& s : d.wrapped_spans) w.span(s);
  w.count(d.quats.size());
  for (const std::uint32_t q : d.quats) w.u32(q);
  // The seek's intervals per time-map group; its index is derived from them at load.
  // (The empty sampler's data has no index: one interval per group.)
  w.count(d.slots.size() + 2);
  for (std::size_t g = 0; g < d.slots.size() + 2; ++g) {
    w.u32(g < d.seek_groups.size() ? d.seek_groups[g].intervals : 1);
  }

  const std::size_t payload = out.size() - kHeaderSize;
  std::vector<std::byte> header;
  Writer h(header);
  for (const unsigned char c : kMagic) h.u8(c);
  h.u32(kFormatVersion);
  h.u32(kHeaderSize);
  h.u64(payload);
  h.u32(crc32(out.data() + kHeaderSize, payload));
  h.u32(0);
  std::copy(header.begin(), header.end(), out.begin());
  return out;
}

Sampler Sampler::load(std::span<const std::byte> blob, SamplerKernel kernel) {
  using namespace detail;
  if (blob.size() < kHeaderSize) {
    refuse("truncated: the header needs " + std::to_string(kHeaderSize) + " bytes, the blob has " +
           std::to_string(blob.size()));
  }
  if (!is_blob(blob)) refuse("wrong magic: not a baked animcurve Sampler");
  Reader h(blob.data() + kMagic.size(), kHeaderSize - kMagic.size());
  const std::uint32_t version = h.u32("version");
  if (version != kFormatVersion) {
    refuse("version " + std::to_string(version) + ", this library reads " +
           std::to_string(kFormatVersion));
  }
  const std::uint32_t header_size = h.u32("header size");
  const std::uint64_t payload = h.u64("payload size");
  const std::uint32_t checksum = h.u32("checksum");
  const std::uint32_t flags = h.u32("flags");
  if (header_size != kHeaderSize) {
    refuse("header size " + std::to_string(header_size) + ", version " +
           std::to_string(kFormatVersion) + " has " + std::to_string(kHeaderSize));
  }
  if (flags != 0) refuse("unknown flags " + std::to_string(flags));
  const std::size_t after = blob.size() - kHeaderSize;
  if (payload > after) {
    refuse("truncated: the header says " + std::to_string(payload) + " bytes of payload, " +
           std::to_string(after) + " follow it");
  }
  if (payload < after) {
    refuse(std::to_string(after - payload) + " bytes after the payload of " +
           std::to_string(payload));
  }
  if (crc32(blob.data() + kHeaderSize, after) != checksum) {
    refuse("checksum mismatch (the payload is damaged)");
  }
  // The kernel first: one the CPU lacks is the caller's error, not the blob's.
  const Kernels& kernels = select_kernels(kernel);

  Reader r(blob.data() + kHeaderSize, after);
  auto data = std::make_shared<SamplerData>();
  SamplerData& d = *data;
  d.info.duration = r.f64("duration");
  d.info.fps = r.f64("fps");
  d.tolerance = r.f64("tolerance");
  d.fit_error = r.f64("fit error");
  // Per channel at least 4 + 4 + 1 + 1 + 4 bytes follow.
  const std::size_t n = r.count(14, "the channel count");
  const std::uint8_t named = r.u8("the names flag");
  if (named > 1) refuse("bad names flag " + std::to_string(named));
  if (named == 1) {
    d.info.channel_names.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t len = r.count(1, "a channel name");
      d.info.channel_names.push_back(r.bytes(len, "a channel name"));
    }
  }
  const auto u32 = [&](const char* what) { return r.u32(what); };
  const auto u8 = [&](const char* what) { return r.u8(what); };
  read_array(r, d.first, n + 1, 4, "the piece index", u32);
  read_array(r, d.coef_first, n + 1, 4, "the coefficient offsets", u32);
  read_array(r, d.coef_shape, n, 1, "the coefficient shapes", u8);
  read_array(r, d.slot, n, 1, "the time slots", u8);
  read_array(r, d.aux, n, 4, "the time map indices", u32);
  read_array(r, d.blocks, (n + kBlock - 1) / kBlock, 16, "the channel kinds",
             [&](const char* what) {
               SamplerBlockInfo b;
               b.wrapped = r.u64(what);
               b.mapped = r.u64(what);
               return b;
             });
  read_array(r, d.start, r.count(8, "the start times"), 8, "the start times",
             [&](const char* what) { return r.f64(what); });
  read_array(r, d.coef, r.count(4, "the coefficients"), 4, "the coefficients",
             [&](const char* what) { return r.f32(what); });
  read_array(r, d.slots, r.count(8, "the time slots' periods"), 8, "the time slots' periods",
             [&](const char* what) {
               return SamplerSlot{r.f64(what), 0.0, 0.0};
             });
  constexpr std::size_t kSpanBytes = 3 * 8 + 2;
  read_array(r, d.cycles, r.count(kSpanBytes + 8, "the time maps"), kSpanBytes + 8, "the time maps",
             [&](const char* what) {
               SamplerCycle c;
               c.span = r.span(what);
               c.offset = r.f64(what);
               return c;
             });
  read_array(r, d.wrapped_spans, r.count(kSpanBytes, "the wrapped time maps"), kSpanBytes,
             "the wrapped time maps", [&](const char* what) { return r.span(what); });
  read_array(r, d.quats, r.count(4, "the quaternion tracks"), 4, "the quaternion tracks", u32);
  std::vector<std::uint32_t> intervals;
  read_array(r, intervals, r.count(4, "the seek intervals"), 4, "the seek intervals", u32);
  if (r.left() != 0) refuse(std::to_string(r.left()) + " bytes after the last array");
  check(d);
  // The seek's index, derived from the checked pieces with the intervals the compiler chose.
  if (intervals.size() != d.slots.size() + 2) {
    refuse("seek intervals for " + std::to_string(intervals.size()) +
           " time-map groups, the blob has " + std::to_string(d.slots.size() + 2));
  }
  for (std::uint32_t g = 0; g < intervals.size(); ++g) {
    const std::uint64_t limit = seek_intervals_limit(d, g);
    if (!(intervals[g] >= 1 && intervals[g] <= limit)) {
      refuse("seek intervals " + std::to_string(intervals[g]) + " out of range (1 to " +
             std::to_string(limit) + ") in time-map group " + std::to_string(g));
    }
  }
  index_seek(d, intervals);
  d.kernels = &kernels;
  d.id = next_sampler_id();
  return detail::SamplerAccess::make(std::move(data));
}

}  // namespace animcurve
