// The Sampler's named kernels, and whether this CPU has what each needs — asked here with the
// compiler's CPU probes, independently of the library's own choice — for tests that run once per
// kernel and skip, saying why, the kernels this CPU lacks.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include <animcurve/channels/sampler.hpp>

namespace animcurve::testing_support {

inline constexpr SamplerKernel kNamedKernels[] = {SamplerKernel::avx512, SamplerKernel::avx2,
                                                  SamplerKernel::portable};

inline bool cpu_has(SamplerKernel k) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  switch (k) {
    case SamplerKernel::portable:
    case SamplerKernel::automatic: return true;
    case SamplerKernel::avx2: return avx2;
    case SamplerKernel::avx512:
      return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
  }
  return false;
#else
  return k == SamplerKernel::portable || k == SamplerKernel::automatic;
#endif
}

// A test suite run once per named kernel: TEST_P(Suite, …) with GetParam() the kernel; the
// instances of kernels this CPU lacks are skipped with the reason.
class PerKernel : public ::testing::TestWithParam<SamplerKernel> {
 protected:
  void SetUp() override {
    if (!cpu_has(GetParam())) {
      GTEST_SKIP() << "this CPU lacks the " << to_string(GetParam()) << " kernel's instructions";
    }
  }
};

// Names the instances "avx512", "avx2", "portable".
inline std::string kernel_name(const ::testing::TestParamInfo<SamplerKernel>& info) {
  return to_string(info.param);
}

}  // namespace animcurve::testing_support
