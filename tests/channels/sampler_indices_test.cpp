// Kernels::indices, the list of set bits over a run of block masks that steady playback's fix-up
// iterates: every kernel this CPU runs against a bit-by-bit reference, for masks that are empty,
// full, single bits at the edges of each byte and 16-bit lane, and random densities, with runs of
// every length up to the longest group, from bases that are not multiples of a block.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cpu_kernels.hpp"
#include "kernels.hpp"

namespace {

using animcurve::SamplerKernel;
using animcurve::detail::kBlock;
using animcurve::detail::Kernels;
using animcurve::detail::kIndicesSlack;

std::vector<std::uint32_t> reference(const std::vector<std::uint64_t>& masks, std::uint32_t base) {
  std::vector<std::uint32_t> out;
  for (std::size_t k = 0; k < masks.size(); ++k) {
    for (std::uint32_t j = 0; j < 64; ++j) {
      if ((masks[k] >> j) & 1u) out.push_back(base + static_cast<std::uint32_t>(k) * kBlock + j);
    }
  }
  return out;
}

// Every test runs once per kernel (the ones this CPU lacks are skipped, saying so); kernel() is
// the instance's hot loops.
class SamplerIndices : public animcurve::testing_support::PerKernel {
 protected:
  const Kernels& kernel() const { return animcurve::detail::select_kernels(GetParam()); }
};

void expect_indices(const Kernels& k, const std::vector<std::uint64_t>& masks, std::uint32_t base,
                    const std::string& what) {
  // Filled with a marker, so that the slack the vector forms may write is told from the list.
  std::vector<std::uint32_t> out(masks.size() * kBlock + kIndicesSlack, 0xdeadbeefu);
  const std::uint32_t n =
      k.indices(masks.data(), static_cast<std::uint32_t>(masks.size()), base, out.data());
  const std::vector<std::uint32_t> want = reference(masks, base);
  ASSERT_EQ(n, want.size()) << k.name << ": " << what;
  for (std::uint32_t e = 0; e < n; ++e) {
    ASSERT_EQ(out[e], want[e]) << k.name << ": " << what << ", entry " << e;
  }
}

TEST_P(SamplerIndices, ListsTheSetBitsInOrder) {
  std::vector<std::vector<std::uint64_t>> cases = {
      {0},
      {~std::uint64_t{0}},
      {0, 0, 0},
      {~std::uint64_t{0}, 0, ~std::uint64_t{0}},
  };
  for (std::uint32_t j = 0; j < 64; ++j) cases.push_back({std::uint64_t{1} << j, 0});
  // The edges of every byte and of every 16-bit lane.
  cases.push_back({0x8001800180018001ull, 0x0180018001800180ull});
  cases.push_back({0xff00ff00ff00ff00ull, 0x00ff00ff00ff00ffull});
  std::mt19937_64 rng(20261221);
  for (int density : {1, 4, 16, 32, 60}) {
    for (std::uint32_t blocks = 1; blocks <= 16; ++blocks) {
      std::vector<std::uint64_t> masks(blocks, 0);
      for (auto& m : masks) {
        for (std::uint32_t j = 0; j < 64; ++j) {
          if (static_cast<int>(rng() % 64) < density) m |= std::uint64_t{1} << j;
        }
      }
      cases.push_back(masks);
    }
  }
  for (std::size_t c = 0; c < cases.size(); ++c) {
    for (std::uint32_t base : {0u, 64u, 4096u, 1u << 30}) {
      expect_indices(kernel(), cases[c], base,
                     "case " + std::to_string(c) + ", base " + std::to_string(base));
    }
  }
}

TEST_P(SamplerIndices, NoMasksListNothing) {
  std::uint32_t out[kIndicesSlack];
  EXPECT_EQ(kernel().indices(nullptr, 0, 0, out), 0u) << kernel().name;
}

INSTANTIATE_TEST_SUITE_P(Kernels, SamplerIndices,
                         ::testing::ValuesIn(animcurve::testing_support::kNamedKernels),
                         animcurve::testing_support::kernel_name);

}  // namespace
