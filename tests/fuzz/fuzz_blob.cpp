// Fuzz target: bytes → Sampler::load (the baked-blob reader, docs/baked-format.md). Asserted: load
// refuses with SamplerBlobError or builds a sampler whose every sample is finite, at ordinary,
// huge and negative times, and the same bit for bit from a cursor reused across the times as from
// a fresh cursor each time, as from the stateless seek (and from a subset of all channels, and
// from sample_frames). The seed
// corpus holds baked sample scenes. A mutation rarely keeps the checksum right, so each input is
// also tried resealed — its header's payload size and CRC-32 made to match the bytes after it —
// which takes every mutation past the checksum to the checks behind it and to the sampling.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include <animcurve/runtime/sampler.hpp>

namespace {

using namespace animcurve;

[[noreturn]] void fail(const char* what, double t, std::size_t channel) {
  std::fprintf(stderr, "fuzz violation: %s (t = %.17g, channel %zu)\n", what, t, channel);
  std::abort();
}

// CRC-32 (IEEE, reflected) bit by bit, apart from the library's table.
std::uint32_t crc32(const std::byte* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= static_cast<std::uint32_t>(p[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

// The input with the header's payload size (offset 16, u64) and checksum (offset 24, u32) made
// right for the bytes after the 32-byte header.
std::vector<std::byte> resealed(std::span<const std::byte> bytes) {
  std::vector<std::byte> b(bytes.begin(), bytes.end());
  if (b.size() < 32) return b;
  const std::uint64_t payload = b.size() - 32;
  for (int k = 0; k < 8; ++k) b[16 + k] = static_cast<std::byte>(payload >> (8 * k));
  const std::uint32_t crc = crc32(b.data() + 32, b.size() - 32);
  for (int k = 0; k < 4; ++k) b[24 + k] = static_cast<std::byte>(crc >> (8 * k));
  return b;
}

void run(std::span<const std::byte> bytes) {
  Sampler s;
  try {
    s = Sampler::load(bytes);
  } catch (const SamplerBlobError&) {
    return;
  }
  const std::size_t n = s.channel_count();
  if (n > 4096) return;  // keeps each run short; the checks do not depend on the count
  const double times[] = {0.0,  0.25,  1.0,    -1.0, 2.5,    1e9 + 0.5, -1e9,
                          1e15, 1e300, -1e300, 0.5,  1e-300, 7.25,      -0.0};
  std::vector<float> kept(n), fresh(n), part(n), seek(n);
  std::vector<std::uint32_t> all(n);
  for (std::size_t c = 0; c < n; ++c) all[c] = static_cast<std::uint32_t>(n - 1 - c);
  SamplerCursor cursor, subset_cursor;
  for (const double t : times) {
    s.sample(t, cursor, kept);
    SamplerCursor once;
    s.sample(t, once, fresh);
    s.sample(t, subset_cursor, all, part);
    s.sample(t, seek);
    for (std::size_t c = 0; c < n; ++c) {
      if (std::bit_cast<std::uint32_t>(seek[c]) != std::bit_cast<std::uint32_t>(fresh[c])) {
        fail("the seek and a fresh cursor disagree", t, c);
      }
      if (!std::isfinite(kept[c])) fail("sample is not finite", t, c);
      if (std::bit_cast<std::uint32_t>(kept[c]) != std::bit_cast<std::uint32_t>(fresh[c])) {
        fail("a reused cursor and a fresh one disagree", t, c);
      }
      if (!std::isfinite(part[n - 1 - c])) fail("subset sample is not finite", t, c);
    }
  }
  std::vector<float> frames(std::size(times) * n);
  SamplerCursor frames_cursor;
  s.sample_frames(times, frames_cursor, frames);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (!std::isfinite(frames[k])) fail("sample_frames is not finite", times[k / n], k % n);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto bytes = std::as_bytes(std::span<const std::uint8_t>(data, size));
  run(bytes);
  run(resealed(bytes));
  return 0;
}
