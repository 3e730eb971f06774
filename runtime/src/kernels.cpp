// The Sampler's hot loops (kernels.hpp), compiled once per instruction set by
// ANIMCURVE_SAMPLER_KERNELS: each instantiation is a namespace of five functions with that
// instruction set's target attribute and its Kernels table. Horner is written once, branch-free,
// for the compiler to vectorise across channels; the check, which turns comparisons into bit masks,
// and the gather of each channel's time are written with each instruction set's intrinsics
// (check_portable, check_avx2, check_avx512 and the same for gather). Adding an instruction set is
// those two functions, one instantiation line and the list of the CPU features it needs for
// select_kernels.
#include "kernels.hpp"

#include <algorithm>
#include <limits>

#include "data.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <bit>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace animcurve::detail {
namespace {

// The check compares doubles, a vector at a time, straight into the bit masks (a movemask, or
// AVX-512's mask registers), written with intrinsics per instruction set: the auto-vectorised
// byte-per-channel loops cost twice the instructions, packing the comparisons into bytes. Each
// vector function has its instruction set's target attribute, so that it inlines into that kernel
// only; the scalar loops finish a block's last channels (fewer than a vector).
//
// The comparisons are ordered, as C++'s are: a NaN time misses nothing.
template <bool kPerChannel>
[[gnu::always_inline]] inline void check_tail(const Block& b, const double* u, double step,
                                              std::uint32_t j, Flags& f) {
  for (; j < b.end - b.begin; ++j) {
    const double t = kPerChannel ? u[j] : u[0];
    const double lo = b.lo[b.begin + j], hi = b.hi[b.begin + j];
    f.miss |= static_cast<std::uint64_t>((t < lo) | (t >= hi)) << j;
    f.leave |= static_cast<std::uint64_t>(t + step >= hi) << j;
  }
}

template <bool kPerChannel>
[[gnu::always_inline]] inline Flags check_portable(const Block& b, const double* u, double step) {
  Flags f{0, 0};
  std::uint32_t j = 0;
#ifdef __SSE2__
  const double* lo = b.lo + b.begin;
  const double* hi = b.hi + b.begin;
  const std::uint32_t n = b.end - b.begin;
  const __m128d st = _mm_set1_pd(step);
  __m128d t = _mm_set1_pd(u[0]);
  for (; j + 2 <= n; j += 2) {
    if constexpr (kPerChannel) t = _mm_loadu_pd(u + j);
    const __m128d l = _mm_loadu_pd(lo + j), h = _mm_loadu_pd(hi + j);
    const int miss = _mm_movemask_pd(_mm_or_pd(_mm_cmplt_pd(t, l), _mm_cmpge_pd(t, h)));
    const int leave = _mm_movemask_pd(_mm_cmpge_pd(_mm_add_pd(t, st), h));
    f.miss |= static_cast<std::uint64_t>(miss) << j;
    f.leave |= static_cast<std::uint64_t>(leave) << j;
  }
#endif
  check_tail<kPerChannel>(b, u, step, j, f);
  return f;
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
template <bool kPerChannel>
[[gnu::always_inline, gnu::target("avx2,fma")]] inline Flags check_avx2(const Block& b,
                                                                        const double* u,
                                                                        double step) {
  Flags f{0, 0};
  const double* lo = b.lo + b.begin;
  const double* hi = b.hi + b.begin;
  const std::uint32_t n = b.end - b.begin;
  const __m256d st = _mm256_set1_pd(step);
  __m256d t = _mm256_set1_pd(u[0]);
  std::uint32_t j = 0;
  for (; j + 4 <= n; j += 4) {
    if constexpr (kPerChannel) t = _mm256_loadu_pd(u + j);
    const __m256d l = _mm256_loadu_pd(lo + j), h = _mm256_loadu_pd(hi + j);
    const int miss = _mm256_movemask_pd(
        _mm256_or_pd(_mm256_cmp_pd(t, l, _CMP_LT_OQ), _mm256_cmp_pd(t, h, _CMP_GE_OQ)));
    const int leave = _mm256_movemask_pd(_mm256_cmp_pd(_mm256_add_pd(t, st), h, _CMP_GE_OQ));
    f.miss |= static_cast<std::uint64_t>(miss) << j;
    f.leave |= static_cast<std::uint64_t>(leave) << j;
  }
  check_tail<kPerChannel>(b, u, step, j, f);
  return f;
}

#define ANIMCURVE_SAMPLER_AVX512_FEATURES "avx512f,avx512vl,avx512bw,avx512dq,avx2,fma"
template <bool kPerChannel>
[[gnu::always_inline, gnu::target(ANIMCURVE_SAMPLER_AVX512_FEATURES)]] inline Flags check_avx512(
    const Block& b, const double* u, double step) {
  Flags f{0, 0};
  const double* lo = b.lo + b.begin;
  const double* hi = b.hi + b.begin;
  const std::uint32_t n = b.end - b.begin;
  const __m512d st = _mm512_set1_pd(step);
  __m512d t = _mm512_set1_pd(u[0]);
  std::uint32_t j = 0;
  for (; j + 8 <= n; j += 8) {
    if constexpr (kPerChannel) t = _mm512_loadu_pd(u + j);
    const __m512d l = _mm512_loadu_pd(lo + j), h = _mm512_loadu_pd(hi + j);
    const unsigned miss = static_cast<unsigned>(_mm512_cmp_pd_mask(t, l, _CMP_LT_OQ)) |
                          static_cast<unsigned>(_mm512_cmp_pd_mask(t, h, _CMP_GE_OQ));
    const unsigned leave = _mm512_cmp_pd_mask(_mm512_add_pd(t, st), h, _CMP_GE_OQ);
    f.miss |= static_cast<std::uint64_t>(miss) << j;
    f.leave |= static_cast<std::uint64_t>(leave) << j;
  }
  check_tail<kPerChannel>(b, u, step, j, f);
  return f;
}

#endif

// Each channel's time from the call's table of slot times: a gather, or for a table that fits one
// register (AVX-512: eight slots) a permutation; the scalar loop finishes the block.
[[gnu::always_inline]] inline void gather_tail(const std::uint8_t* slot, std::uint32_t j,
                                               std::uint32_t n, const double* table,
                                               double* times) {
  for (; j < n; ++j) times[j] = table[slot[j]];
}

[[gnu::always_inline]] inline void gather_portable(const std::uint8_t* slot, std::uint32_t n,
                                                   const double* table, std::uint32_t,
                                                   double* times) {
  gather_tail(slot, 0, n, table, times);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
[[gnu::always_inline, gnu::target("avx2,fma")]] inline void gather_avx2(
    const std::uint8_t* slot, std::uint32_t n, const double* table, std::uint32_t, double* times) {
  std::uint32_t j = 0;
  for (; j + 4 <= n; j += 4) {
    std::int32_t four;
    std::memcpy(&four, slot + j, sizeof four);
    const __m256i idx = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(four));
    _mm256_storeu_pd(times + j, _mm256_i64gather_pd(table, idx, 8));
  }
  gather_tail(slot, j, n, table, times);
}

[[gnu::always_inline, gnu::target(ANIMCURVE_SAMPLER_AVX512_FEATURES)]] inline void gather_avx512(
    const std::uint8_t* slot, std::uint32_t n, const double* table, std::uint32_t size,
    double* times) {
  // The zero-masked forms: GCC 12 warns of the unmasked ones' undefined pass-through operand.
  constexpr __mmask8 kAll = 0xff;
  std::uint32_t j = 0;
  if (size <= 8) {
    const __m512d tab = _mm512_maskz_loadu_pd(static_cast<__mmask8>((1u << size) - 1u), table);
    for (; j + 8 <= n; j += 8) {
      const __m512i idx = _mm512_maskz_cvtepu8_epi64(
          kAll, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(slot + j)));
      _mm512_storeu_pd(times + j, _mm512_maskz_permutexvar_pd(kAll, idx, tab));
    }
  } else {
    for (; j + 8 <= n; j += 8) {
      const __m512i idx = _mm512_maskz_cvtepu8_epi64(
          kAll, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(slot + j)));
      _mm512_storeu_pd(times + j,
                       _mm512_mask_i64gather_pd(_mm512_setzero_pd(), kAll, idx, table, 8));
    }
  }
  gather_tail(slot, j, n, table, times);
}
#endif

// The set bits of a run of block masks as channel indices (Kernels::indices): the bit loop, whose
// exit after a data-dependent count of iterations the branch predictor mostly misses, per mask;
// with AVX2 a byte at a time from a table of each byte's bit positions, and with AVX-512 sixteen
// bits at a time by compressing a vector of indices, neither with a branch that depends on the
// bits.
[[gnu::always_inline]] inline std::uint32_t indices_portable(const std::uint64_t* masks,
                                                             std::uint32_t count,
                                                             std::uint32_t base,
                                                             std::uint32_t* out) {
  std::uint32_t n = 0;
  for (std::uint32_t k = 0; k < count; ++k) {
    for (std::uint64_t m = masks[k]; m != 0; m &= m - 1) {
      out[n++] = base + k * kBlock + static_cast<std::uint32_t>(__builtin_ctzll(m));
    }
  }
  return n;
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// Per byte value, the positions of its set bits, lowest first (the rest zero).
struct BitPositions {
  alignas(64) std::uint8_t at[256][8];
  constexpr BitPositions() : at{} {
    for (unsigned v = 0; v < 256; ++v) {
      unsigned n = 0;
      for (unsigned j = 0; j < 8; ++j) {
        if ((v >> j) & 1u) at[v][n++] = static_cast<std::uint8_t>(j);
      }
    }
  }
};
constexpr BitPositions kBitPositions;

[[gnu::always_inline, gnu::target("avx2,fma")]] inline std::uint32_t indices_avx2(
    const std::uint64_t* masks, std::uint32_t count, std::uint32_t base, std::uint32_t* out) {
  std::uint32_t n = 0;
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::uint64_t m = masks[k];
    for (std::uint32_t q = 0; q < 8; ++q) {
      const unsigned byte = static_cast<unsigned>(m >> (8 * q)) & 0xffu;
      const __m256i at = _mm256_cvtepu8_epi32(
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(kBitPositions.at[byte])));
      const __m256i first = _mm256_set1_epi32(static_cast<int>(base + k * kBlock + 8 * q));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + n), _mm256_add_epi32(at, first));
      n += static_cast<std::uint32_t>(std::popcount(byte));
    }
  }
  return n;
}

[[gnu::always_inline, gnu::target(ANIMCURVE_SAMPLER_AVX512_FEATURES)]] inline std::uint32_t
indices_avx512(const std::uint64_t* masks, std::uint32_t count, std::uint32_t base,
               std::uint32_t* out) {
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  std::uint32_t n = 0;
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::uint64_t m = masks[k];
    for (std::uint32_t q = 0; q < 4; ++q) {
      const auto bits = static_cast<__mmask16>(m >> (16 * q));
      const __m512i first = _mm512_set1_epi32(static_cast<int>(base + k * kBlock + 16 * q));
      // The register form: compressing straight to memory is microcoded and slow on some CPUs.
      const __m512i v = _mm512_maskz_compress_epi32(bits, _mm512_add_epi32(lanes, first));
      _mm512_storeu_si512(out + n, v);
      n += static_cast<std::uint32_t>(std::popcount(static_cast<unsigned>(bits)));
    }
  }
  return n;
}
#endif

template <bool kFma, bool kPerChannel>
[[gnu::always_inline]] inline void evaluate_body(const Block& b, const double* u,
                                                 float* __restrict out) {
  const std::size_t s = b.stride;
  const float* c = b.c;
  // The output is the caller's block, never the cursor's arrays: without the promise, the alias
  // checks of every input against it exceed what GCC versions a loop for, and it stays scalar.
  const float* __restrict pin = b.pin;
  for (std::uint32_t i = b.begin; i < b.end; ++i) {
    const double t = kPerChannel ? u[i - b.begin] : u[0];
    // Both ends loaded unconditionally, so the choice is a blend, not a branch.
    const double lo = b.lo[i], hi = b.hi[i];
    const float scale = b.scale[i];
    const double origin = scale > 0.0f ? lo : hi;
    // Clamped after narrowing (x ≥ 0 up to rounding): clamping the double as well as blending
    // defeats GCC's if-conversion, and the loop would not vectorise.
    float x = static_cast<float>(t - origin) * scale;
    x = x < kClampf ? x : kClampf;
    float v = c[(kCoefs - 1) * s + i];
    for (int k = kCoefs - 2; k >= 0; --k) {
      if constexpr (kFma)
        v = __builtin_fmaf(v, x, c[k * s + i]);
      else
        v = v * x + c[k * s + i];
    }
    // pin_end, as a bit mask: GCC if-converts neither a conjunction of the two tests nor, for
    // the baseline's SSE2, a float select, and the loop would stay scalar.
    const float e = pin[i];
    const float from = e == e ? kPinX : kNoPin;
    const std::uint32_t m = 0u - static_cast<std::uint32_t>(x >= from);
    v = std::bit_cast<float>((std::bit_cast<std::uint32_t>(e) & m) |
                             (std::bit_cast<std::uint32_t>(v) & ~m));
    // x ≥ 0 and finite coefficients: an overflow is ±inf, never NaN; it saturates.
    v = v < kMaxf ? v : kMaxf;
    v = v > -kMaxf ? v : -kMaxf;
    out[i - b.begin] = v;
  }
}

// The seek's coefficients of a piece for Horner: its own m, then zeros (as the cursor holds them),
// without a branch on m — AVX-512 and AVX2 load them under a mask (lanes past m are neither read
// nor faulted on), the baseline reads the piece's first coefficient in their place and drops it.
struct seek_coefs_portable {
  [[gnu::always_inline]] static inline void load(const float* c, std::uint32_t m, float* to) {
    for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(kCoefs); ++k) {
      const float v = c[k < m ? k : 0u];
      to[k] = k < m ? v : 0.0f;
    }
  }
};

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// Per coefficient count m, the lanes below m set.
struct LaneMasks {
  alignas(32) std::int32_t at[kCoefs + 1][kCoefs];
  constexpr LaneMasks() : at{} {
    for (int m = 0; m <= kCoefs; ++m) {
      for (int k = 0; k < kCoefs; ++k) at[m][k] = k < m ? -1 : 0;
    }
  }
};
constexpr LaneMasks kLaneMasks;

struct seek_coefs_avx2 {
  [[gnu::target("avx2,fma")]] static inline void load(const float* c, std::uint32_t m, float* to) {
    const __m256i mask = _mm256_load_si256(reinterpret_cast<const __m256i*>(kLaneMasks.at[m]));
    _mm256_store_ps(to, _mm256_maskload_ps(c, mask));
  }
};

struct seek_coefs_avx512 {
  [[gnu::target(ANIMCURVE_SAMPLER_AVX512_FEATURES)]] static inline void load(const float* c,
                                                                             std::uint32_t m,
                                                                             float* to) {
    _mm256_store_ps(to, _mm256_maskz_loadu_ps(static_cast<__mmask8>((1u << m) - 1u), c));
  }
};
#endif

// c ? a : b on the bit patterns, so that the compiler makes it a conditional move rather than a
// branch on data the predictor cannot learn (channels of every kind side by side).
template <class T>
[[gnu::always_inline]] inline T select(bool c, T a, T b) {
  using Bits = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
  const Bits mask = Bits{0} - static_cast<Bits>(c);
  return std::bit_cast<T>((std::bit_cast<Bits>(a) & mask) | (std::bit_cast<Bits>(b) & ~mask));
}

// The stateless seek (Kernels::seek), sixteen channels at a time in the caller's order. First,
// per channel: its group's time and bucket row, the entry's piece, two forward steps without a
// branch (then a loop for the rare rest), the piece's bounds (a mapped channel's clipped to the
// times that map to themselves, as the cursor's refill clips them), its end value (piece_end,
// without a branch) and its coefficients by a masked load into a row, zero past the channel's
// count. Then, vectorised across the sixteen like evaluate_body: the x scale (piece_scale), x,
// Horner over the rows, the end-value select, saturation — the same operations on the same
// values as a fresh cursor's refill and Horner, so the same floats. The piece kAhead channels on
// is prefetched from its entry.
template <bool kFma, class Coefs>
[[gnu::always_inline]] inline void seek_body(const SamplerData& d, const SeekFrame& f,
                                             std::uint32_t begin, std::uint32_t end,
                                             float* __restrict out) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  constexpr std::uint32_t kAhead = 16, kChunk = 16;
  const double* start = d.start.data();
  const std::uint32_t* first = d.first.data();
  const std::uint32_t* coef_first = d.coef_first.data();
  const std::uint8_t* shape = d.coef_shape.data();
  const float* coef = d.coef.data();
  const std::uint8_t* slot = d.slot.data();
  const std::uint32_t* rank = d.seek_rank.data();
  const SamplerBlockInfo* blocks = d.blocks.data();
  const SamplerRange open{-kInf, kInf};
  const auto mapped_at = [&](std::uint32_t i) {
    return ((blocks[i / kBlock].mapped >> (i % kBlock)) & 1u) != 0;
  };
  alignas(64) double u[kChunk], lo[kChunk], hi[kChunk], t0[kChunk], t1[kChunk];
  alignas(64) float e[kChunk];
  alignas(64) float rows[kChunk][kCoefs];
  for (std::uint32_t i0 = begin; i0 < end; i0 += kChunk) {
    const std::uint32_t n = std::min(kChunk, end - i0);
    for (std::uint32_t j = 0; j < n; ++j) {
      const std::uint32_t i = i0 + j;
      if (const std::uint32_t a = i + kAhead; a < end) {
        const std::uint32_t ga = select(mapped_at(a), f.mapped_group, std::uint32_t{slot[a]});
        const std::uint32_t pa = first[a] + f.row[ga][rank[a]];
        __builtin_prefetch(start + pa + 1);
        __builtin_prefetch(piece_coefs(d, pa, a));
      }
      const bool mapped = mapped_at(i);
      const std::uint32_t g = select(mapped, f.mapped_group, std::uint32_t{slot[i]});
      const double t = f.time[g];
      const std::uint32_t last = first[i + 1] - 2;
      std::uint32_t p = first[i] + f.row[g][rank[i]];
      // start[p + 1] exists for p ≤ last (the channel's end follows its last piece).
      p += static_cast<std::uint32_t>((p < last) & (t >= start[p + 1]));
      p += static_cast<std::uint32_t>((p < last) & (t >= start[p + 1]));
      while (p < last && t >= start[p + 1]) [[unlikely]]++ p;
      const double a = start[p], b = start[p + 1];
      const SamplerRange* r = mapped ? d.ranges.data() + d.aux[i] : &open;
      u[j] = t;
      t0[j] = a;
      t1[j] = b;
      lo[j] = std::max(a, r->lo);
      hi[j] = std::min(select(p == last, kInf, b), r->hi);
      // piece_end, its cases as selects.
      const std::uint8_t sh = shape[i];
      const std::uint32_t m = sh & SamplerData::kCountMask;
      const bool stored = (sh & SamplerData::kEndsStored) != 0;
      const bool cyclic = (sh & SamplerData::kCyclic) != 0;
      const bool not_last = p + 2 < first[i + 1];
      const std::uint32_t ci = coef_first[i] + (p - first[i]) * (m + (stored ? 1u : 0u));
      const float next = coef[(stored | not_last) ? ci + m : coef_first[i]];
      const bool held = !stored & (m == 1);
      const bool none = !stored & (m != 1) & ((a == -kInf) | (!not_last & !cyclic));
      e[j] = select(none, kNaN, select(held, coef[ci], next));
      Coefs::load(coef + ci, m, rows[j]);
    }
    // A short chunk's other lanes: a piece [0, 1) at 0, never stored.
    for (std::uint32_t j = n; j < kChunk; ++j) {
      u[j] = t0[j] = lo[j] = 0.0;
      t1[j] = hi[j] = 1.0;
      e[j] = kNaN;
      for (int k = 0; k < kCoefs; ++k) rows[j][k] = 0.0f;
    }
    alignas(64) float values[kChunk];
    for (std::uint32_t j = 0; j < kChunk; ++j) {
      // piece_scale: −1 before the keys, 1 after them, else float(1 / length), FLT_MAX where that
      // is not finite.
      float scale = static_cast<float>(1.0 / (t1[j] - t0[j]));
      scale = scale <= kMaxf ? scale : kMaxf;
      scale = t1[j] == kInf ? 1.0f : scale;
      scale = t0[j] == -kInf ? -1.0f : scale;
      const double origin = scale > 0.0f ? lo[j] : hi[j];
      float x = static_cast<float>(u[j] - origin) * scale;
      x = x < kClampf ? x : kClampf;
      float v = rows[j][kCoefs - 1];
#pragma GCC unroll 8
      for (int k = kCoefs - 2; k >= 0; --k) {
        if constexpr (kFma)
          v = __builtin_fmaf(v, x, rows[j][k]);
        else
          v = v * x + rows[j][k];
      }
      const float pin = e[j];
      const float from = pin == pin ? kPinX : kNoPin;
      const std::uint32_t mask = 0u - static_cast<std::uint32_t>(x >= from);
      v = std::bit_cast<float>((std::bit_cast<std::uint32_t>(pin) & mask) |
                               (std::bit_cast<std::uint32_t>(v) & ~mask));
      v = v < kMaxf ? v : kMaxf;
      v = v > -kMaxf ? v : -kMaxf;
      values[j] = v;
    }
    std::copy_n(values, n, out + (i0 - begin));
  }
}

}  // namespace

// One instruction set's Kernels table: NAME (the namespace and Sampler::kernel()'s name), TARGET
// (the functions' attribute, empty for the baseline), FMA (fused multiply-adds in Horner).
#define ANIMCURVE_SAMPLER_KERNELS(NAME, TARGET, FMA)                                             \
  namespace NAME {                                                                               \
  TARGET Flags check(const Block& b, const double* u, double step) {                             \
    return check_##NAME<false>(b, u, step);                                                      \
  }                                                                                              \
  TARGET Flags check_each(const Block& b, const double* u, double step) {                        \
    return check_##NAME<true>(b, u, step);                                                       \
  }                                                                                              \
  TARGET void evaluate(const Block& b, const double* u, float* out) {                            \
    evaluate_body<FMA, false>(b, u, out);                                                        \
  }                                                                                              \
  TARGET void evaluate_each(const Block& b, const double* u, float* out) {                       \
    evaluate_body<FMA, true>(b, u, out);                                                         \
  }                                                                                              \
  TARGET void gather(const std::uint8_t* slot, std::uint32_t n, const double* table,             \
                     std::uint32_t size, double* times) {                                        \
    gather_##NAME(slot, n, table, size, times);                                                  \
  }                                                                                              \
  TARGET std::uint32_t indices(const std::uint64_t* masks, std::uint32_t count,                  \
                               std::uint32_t base, std::uint32_t* out) {                         \
    return indices_##NAME(masks, count, base, out);                                              \
  }                                                                                              \
  TARGET void seek(const SamplerData& d, const SeekFrame& f, std::uint32_t begin,                \
                   std::uint32_t end, float* out) {                                              \
    seek_body<FMA, seek_coefs_##NAME>(d, f, begin, end, out);                                    \
  }                                                                                              \
  const Kernels table{check, check_each, evaluate, evaluate_each, gather, indices, seek, #NAME}; \
  }

namespace {
ANIMCURVE_SAMPLER_KERNELS(portable, , false)
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ANIMCURVE_SAMPLER_X86 1
ANIMCURVE_SAMPLER_KERNELS(avx2, [[gnu::target("avx2,fma")]], true)
// GCC vectorises with 512-bit registers only when told to prefer them (its tuning otherwise keeps
// 256 bits, and this loop would be the AVX2 one with EVEX encodings); clang's generic tuning uses
// the widest vectors the target has.
#if defined(__clang__)
#define ANIMCURVE_SAMPLER_AVX512_TARGET \
  [[gnu::target("avx512f,avx512vl,avx512bw,avx512dq,avx2,fma")]]
#else
#define ANIMCURVE_SAMPLER_AVX512_TARGET \
  [[gnu::target("avx512f,avx512vl,avx512bw,avx512dq,avx2,fma,prefer-vector-width=512")]]
#endif
ANIMCURVE_SAMPLER_KERNELS(avx512, ANIMCURVE_SAMPLER_AVX512_TARGET, true)
#endif

// The instruction-set extensions a kernel needs that this CPU lacks, comma-separated ("" when it
// has them all).
std::string missing(std::initializer_list<const char*> features) {
  std::string out;
#ifdef ANIMCURVE_SAMPLER_X86
  __builtin_cpu_init();
  for (const char* f : features) {
    // __builtin_cpu_supports takes a string literal only: one call per name.
    const std::string_view name = f;
    const bool has = name == "avx2"       ? __builtin_cpu_supports("avx2")
                     : name == "fma"      ? __builtin_cpu_supports("fma")
                     : name == "avx512f"  ? __builtin_cpu_supports("avx512f")
                     : name == "avx512vl" ? __builtin_cpu_supports("avx512vl")
                     : name == "avx512bw" ? __builtin_cpu_supports("avx512bw")
                     : name == "avx512dq" ? __builtin_cpu_supports("avx512dq")
                                          : false;
    if (!has) out += (out.empty() ? "" : ", ") + std::string(name);
  }
#else
  for (const char* f : features) out += (out.empty() ? "" : ", ") + std::string(f);
#endif
  return out;
}

constexpr std::initializer_list<const char*> kAvx512Features = {"avx512f",  "avx512vl", "avx512bw",
                                                                "avx512dq", "avx2",     "fma"};
constexpr std::initializer_list<const char*> kAvx2Features = {"avx2", "fma"};

[[noreturn]] void refuse(const char* what, const std::string& lacks) {
  throw std::invalid_argument(std::string("the Sampler's kernel ") + what + ": the CPU has no " +
                              lacks + ": use SamplerKernel::automatic");
}

}  // namespace

const Kernels& portable_kernels() { return portable::table; }

const Kernels& select_kernels(SamplerKernel kernel) {
  switch (kernel) {
    case SamplerKernel::portable: return portable::table;
    case SamplerKernel::avx2: {
      const std::string lacks = missing(kAvx2Features);
      if (!lacks.empty()) refuse("avx2", lacks);
#ifdef ANIMCURVE_SAMPLER_X86
      return avx2::table;
#else
      break;
#endif
    }
    case SamplerKernel::avx512: {
      const std::string lacks = missing(kAvx512Features);
      if (!lacks.empty()) refuse("avx512", "AVX-512 (" + lacks + ")");
#ifdef ANIMCURVE_SAMPLER_X86
      return avx512::table;
#else
      break;
#endif
    }
    case SamplerKernel::automatic:
#ifdef ANIMCURVE_SAMPLER_X86
      if (missing(kAvx512Features).empty()) return avx512::table;
      if (missing(kAvx2Features).empty()) return avx2::table;
#endif
      return portable::table;
  }
  throw std::invalid_argument("the Sampler's kernel " + std::to_string(static_cast<int>(kernel)) +
                              " is none of automatic, avx512, avx2, portable");
}

}  // namespace animcurve::detail

namespace animcurve {

const char* to_string(SamplerKernel kernel) {
  switch (kernel) {
    case SamplerKernel::automatic: return "automatic";
    case SamplerKernel::avx512: return "avx512";
    case SamplerKernel::avx2: return "avx2";
    case SamplerKernel::portable: return "portable";
  }
  return "unknown";
}

}  // namespace animcurve
