// The Sampler's hot loops (kernels.hpp), written once as always-inline bodies and compiled once per
// instruction set by ANIMCURVE_SAMPLER_KERNELS: each instantiation is a namespace of five functions
// with that instruction set's target attribute and its Kernels table. The loops are branch-free so
// that the compiler vectorises them across channels. Adding an instruction set is one instantiation
// line and the list of the CPU features it needs for select_kernels.
#include "kernels.hpp"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <bit>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

namespace animcurve::detail {
namespace {

// Bit j of the result: bit `bit` of bytes[j], for the kBlock bytes (SSE2: a movemask per 16).
[[gnu::always_inline]] inline std::uint64_t bits_of(const std::uint8_t* bytes, int bit) {
  std::uint64_t out = 0;
#ifdef __SSE2__
  for (std::uint32_t j = 0; j < kBlock; j += 16) {
    const __m128i v = _mm_load_si128(reinterpret_cast<const __m128i*>(bytes + j));
    // The chosen bit of each byte to its top (a 16-bit shift: what crosses into the next byte's low
    // bits is not looked at).
    const __m128i top = _mm_slli_epi16(v, 7 - bit);
    out |= static_cast<std::uint64_t>(static_cast<std::uint16_t>(_mm_movemask_epi8(top))) << j;
  }
#else
  for (std::uint32_t j = 0; j < kBlock; ++j) {
    out |= static_cast<std::uint64_t>((bytes[j] >> bit) & 1u) << j;
  }
#endif
  return out;
}

template <bool kPerChannel>
[[gnu::always_inline]] inline Flags check_body(const Block& b, const double* u, double step) {
  const double* __restrict lo = b.lo + b.begin;
  const double* __restrict hi = b.hi + b.begin;
  const std::uint32_t n = b.end - b.begin;
  // A byte per channel from the vectorised loop (past n: zero), then two bit masks of them.
  alignas(16) std::uint8_t flags[kBlock] = {};
  std::uint8_t* __restrict f = flags;
  for (std::uint32_t j = 0; j < n; ++j) {
    const double t = kPerChannel ? u[j] : u[0];
    const double h = hi[j];
    const bool miss = (t < lo[j]) | (t >= h);
    const bool leave = t + step >= h;
    f[j] = static_cast<std::uint8_t>(miss | (leave << 1));
  }
  return Flags{bits_of(flags, 0), bits_of(flags, 1)};
}

[[gnu::always_inline]] inline std::uint64_t outside_body(const double* __restrict in_lo,
                                                         const double* __restrict in_hi,
                                                         std::uint32_t n, double t,
                                                         double* __restrict times) {
  alignas(16) std::uint8_t flags[kBlock] = {};
  std::uint8_t* __restrict f = flags;
  for (std::uint32_t j = 0; j < n; ++j) {
    times[j] = t;
    f[j] = static_cast<std::uint8_t>((t < in_lo[j]) | (t > in_hi[j]));
  }
  return bits_of(flags, 0);
}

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

}  // namespace

// One instruction set's Kernels table: NAME (the namespace and Sampler::kernel()'s name), TARGET
// (the functions' attribute, empty for the baseline), FMA (fused multiply-adds in Horner).
#define ANIMCURVE_SAMPLER_KERNELS(NAME, TARGET, FMA)                                          \
  namespace NAME {                                                                            \
  TARGET Flags check(const Block& b, const double* u, double step) {                          \
    return check_body<false>(b, u, step);                                                     \
  }                                                                                           \
  TARGET Flags check_each(const Block& b, const double* u, double step) {                     \
    return check_body<true>(b, u, step);                                                      \
  }                                                                                           \
  TARGET void evaluate(const Block& b, const double* u, float* out) {                         \
    evaluate_body<FMA, false>(b, u, out);                                                     \
  }                                                                                           \
  TARGET void evaluate_each(const Block& b, const double* u, float* out) {                    \
    evaluate_body<FMA, true>(b, u, out);                                                      \
  }                                                                                           \
  TARGET std::uint64_t outside(const double* lo, const double* hi, std::uint32_t n, double t, \
                               double* times) {                                               \
    return outside_body(lo, hi, n, t, times);                                                 \
  }                                                                                           \
  const Kernels table{check, check_each, evaluate, evaluate_each, outside, #NAME};            \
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

constexpr std::initializer_list<const char*> kAvx512Features = {"avx512f", "avx512vl", "avx512bw",
                                                                "avx512dq", "avx2", "fma"};
constexpr std::initializer_list<const char*> kAvx2Features = {"avx2", "fma"};

[[noreturn]] void refuse(const char* what, const std::string& lacks) {
  throw std::invalid_argument(std::string("the Sampler's kernel ") + what + ": the CPU has no " +
                              lacks + ": use SamplerKernel::automatic");
}

}  // namespace

const Kernels& portable_kernels() { return portable::table; }

const Kernels& select_kernels(SamplerKernel kernel) {
  switch (kernel) {
    case SamplerKernel::portable:
      return portable::table;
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
    case SamplerKernel::automatic:
      return "automatic";
    case SamplerKernel::avx512:
      return "avx512";
    case SamplerKernel::avx2:
      return "avx2";
    case SamplerKernel::portable:
      return "portable";
  }
  return "unknown";
}

}  // namespace animcurve
