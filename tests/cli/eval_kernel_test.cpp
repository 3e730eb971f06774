// `animcurve eval --runtime --kernel NAME`: the float runtime's hot loop by name. The two FMA
// kernels print the same floats, the portable one values within the runtime's accuracy of the
// exact ones; a kernel the CPU lacks, a --kernel without --runtime and an unknown name are usage
// errors (exit 2).
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

bool cpu_has(const std::string& kernel) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (kernel == "avx2") return avx2;
  if (kernel == "avx512") {
    return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
  }
  return true;
#else
  return kernel == "portable" || kernel == "auto";
#endif
}

const std::string kWalk = kSamples + "walk_cycle.json";

constexpr const char* kKernels[] = {"auto", "avx512", "avx2", "portable"};

// Once per kernel name; the instances of kernels this CPU lacks are skipped, saying so (their
// refusal is the next test's).
class CliEvalKernel : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!cpu_has(GetParam())) {
      GTEST_SKIP() << "this CPU lacks the " << GetParam() << " kernel's instructions";
    }
  }
};

TEST_P(CliEvalKernel, PrintsTheRuntimesValues) {
  const CliRun exact = run_cli({"eval", kWalk, "--fps", "30"});
  ASSERT_EQ(exact.exit, 0) << exact.err;
  const auto reference = parse_csv(exact.out);
  const CliRun r = run_cli({"eval", kWalk, "--fps", "30", "--runtime", "--kernel", GetParam()});
  ASSERT_EQ(r.exit, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), reference.size());
  ASSERT_EQ(rows[0], reference[0]);  // the header
  for (std::size_t f = 1; f < rows.size(); ++f) {
    ASSERT_EQ(rows[f].size(), reference[f].size());
    EXPECT_EQ(rows[f][0], reference[f][0]);  // the time
    for (std::size_t k = 1; k < rows[f].size(); ++k) {
      const double got = std::strtod(rows[f][k].c_str(), nullptr);
      const double want = std::strtod(reference[f][k].c_str(), nullptr);
      // The walk cycle's channels span less than 100: 1e-5 × (1 + 100), and float rounding.
      EXPECT_LE(std::abs(got - want), 1e-5 * 101 + 1e-6 * std::abs(want))
          << reference[0][k] << " at " << rows[f][0];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, CliEvalKernel,
                         ::testing::Values("auto", "avx512", "avx2", "portable"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

TEST(CliEvalKernels, AKernelTheCpuLacksIsAUsageError) {
  int lacking = 0;
  for (const std::string kernel : kKernels) {
    if (cpu_has(kernel)) continue;  // the kernels it has are the test above's
    ++lacking;
    SCOPED_TRACE(kernel);
    const CliRun r = run_cli({"eval", kWalk, "--fps", "30", "--runtime", "--kernel", kernel});
    EXPECT_EQ(r.exit, 2);
    EXPECT_NE(r.err.find("--kernel " + kernel), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--kernel auto"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  if (lacking == 0) GTEST_SKIP() << "this CPU has every kernel: none to refuse";
}

TEST(CliEvalKernels, TheTwoFmaKernelsPrintTheSameFloats) {
  if (!cpu_has("avx512") || !cpu_has("avx2")) {
    GTEST_SKIP() << "needs both FMA kernels (AVX-512 and AVX2) on this CPU";
  }
  const CliRun a = run_cli({"eval", kWalk, "--fps", "30", "--runtime", "--kernel", "avx512"});
  const CliRun b = run_cli({"eval", kWalk, "--fps", "30", "--runtime", "--kernel", "avx2"});
  ASSERT_EQ(a.exit, 0) << a.err;
  ASSERT_EQ(b.exit, 0) << b.err;
  EXPECT_EQ(a.out, b.out) << "avx512 and avx2 differ";
}

TEST(CliEvalKernels, KernelNeedsRuntimeAndAKnownName) {
  const CliRun alone = run_cli({"eval", kWalk, "--kernel", "portable"});
  EXPECT_EQ(alone.exit, 2);
  EXPECT_NE(alone.err.find("--runtime"), std::string::npos) << alone.err;
  const CliRun unknown = run_cli({"eval", kWalk, "--runtime", "--kernel", "sse9"});
  EXPECT_EQ(unknown.exit, 2);
  EXPECT_NE(unknown.err.find("sse9"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace animcurve::cli_test
