// The Sampler's hot loops (kernels.hpp), written once as always-inline bodies and compiled once per
// instruction set by ANIMCURVE_SAMPLER_KERNELS: each instantiation is a namespace of five functions
// with that instruction set's target attribute and its Kernels table. The loops are branch-free so
// that the compiler vectorises them across channels. Adding an instruction set is one instantiation
// line and one test of the CPU in select_kernels.
#include "kernels.hpp"

#include <cstdlib>
#include <cstring>

namespace animcurve::detail {
namespace {

template <bool kPerChannel>
[[gnu::always_inline]] inline unsigned check_body(const Block& b, const double* u, double step,
                                                  std::uint8_t* __restrict flags) {
  const double* __restrict lo = b.lo + b.begin;
  const double* __restrict hi = b.hi + b.begin;
  const std::uint32_t n = b.end - b.begin;
  for (std::uint32_t j = 0; j < n; ++j) {
    const double t = kPerChannel ? u[j] : u[0];
    const double h = hi[j];
    const bool miss = (t < lo[j]) | (t >= h);
    const bool leave = t + step >= h;
    flags[j] = static_cast<std::uint8_t>(miss | (leave << 1));
  }
  // The union, a word at a time (the reduction inside the loop above would stop it from
  // vectorising); flags is padded to whole words with zeros.
  std::uint64_t any = 0;
  for (std::uint32_t j = 0; j < n; j += 8) {
    std::uint64_t w;
    std::memcpy(&w, flags + j, 8);
    any |= w;
  }
  any |= any >> 32;
  any |= any >> 16;
  any |= any >> 8;
  return static_cast<unsigned>(any & 3u);
}

[[gnu::always_inline]] inline bool outside_body(const double* __restrict in_lo,
                                                const double* __restrict in_hi, std::uint32_t n,
                                                double t, double* __restrict times,
                                                std::uint8_t* __restrict outside) {
  for (std::uint32_t j = 0; j < n; ++j) {
    times[j] = t;
    outside[j] = static_cast<std::uint8_t>((t < in_lo[j]) | (t > in_hi[j]));
  }
  std::memset(outside + n, 0, 8);
  std::uint64_t any = 0;
  for (std::uint32_t j = 0; j < n; j += 8) {
    std::uint64_t w;
    std::memcpy(&w, outside + j, 8);
    any |= w;
  }
  return any != 0;
}

template <bool kFma, bool kPerChannel>
[[gnu::always_inline]] inline void evaluate_body(const Block& b, const double* u, float* out) {
  const std::size_t s = b.stride;
  const float* c = b.c;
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
  TARGET unsigned check(const Block& b, const double* u, double step, std::uint8_t* f) {      \
    return check_body<false>(b, u, step, f);                                                  \
  }                                                                                           \
  TARGET unsigned check_each(const Block& b, const double* u, double step, std::uint8_t* f) { \
    return check_body<true>(b, u, step, f);                                                   \
  }                                                                                           \
  TARGET void evaluate(const Block& b, const double* u, float* out) {                         \
    evaluate_body<FMA, false>(b, u, out);                                                     \
  }                                                                                           \
  TARGET void evaluate_each(const Block& b, const double* u, float* out) {                    \
    evaluate_body<FMA, true>(b, u, out);                                                      \
  }                                                                                           \
  TARGET bool outside(const double* lo, const double* hi, std::uint32_t n, double t,          \
                      double* times, std::uint8_t* flags) {                                   \
    return outside_body(lo, hi, n, t, times, flags);                                          \
  }                                                                                           \
  const Kernels table{check, check_each, evaluate, evaluate_each, outside, #NAME};            \
  }

namespace {
ANIMCURVE_SAMPLER_KERNELS(portable, , false)
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ANIMCURVE_SAMPLER_AVX2 1
ANIMCURVE_SAMPLER_KERNELS(avx2, [[gnu::target("avx2,fma")]], true)
#endif
}  // namespace

const Kernels& portable_kernels() { return portable::table; }

const Kernels& select_kernels() {
  const char* force = std::getenv("ANIMCURVE_SAMPLER_PORTABLE");
  if (force != nullptr && *force != '\0' && *force != '0') return portable::table;
#ifdef ANIMCURVE_SAMPLER_AVX2
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return avx2::table;
#endif
  return portable::table;
}

}  // namespace animcurve::detail
