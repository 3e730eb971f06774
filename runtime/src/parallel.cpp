// sample_parallel (<animcurve/runtime/parallel.hpp>): a frame's channels split across threads with
// TBB. The one file of the Sampler that includes TBB, in its own library (animcurve_parallel, CMake
// target animcurve::parallel; the installed package's optional component "parallel"), so that a
// program that never samples in parallel needs no TBB to build or link.
#include <algorithm>
#include <cstdint>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <animcurve/runtime/parallel.hpp>

#include "data.hpp"
#include "kernels.hpp"
#include "runtime.hpp"

namespace animcurve {

void sample_parallel(const Sampler& sampler, double t, SamplerCursor& public_cursor,
                     std::span<float> out) {
  using detail::SamplerRuntime;
  const detail::SamplerData& d = SamplerRuntime::data(sampler);
  SamplerRuntime::check_channels("sample_parallel", out.size(), d.channel_count());
  detail::CursorState& cursor = SamplerRuntime::prepare(d, public_cursor);
  const double next = SamplerRuntime::advance(t, cursor);
  const auto n = static_cast<std::uint32_t>(d.channel_count());
  // Each thread takes a share of the caller's channels, in units of 64 (so that shares meet at
  // cache-line edges of out and no line is written by two threads); below a few thousand
  // channels a frame is shorter than waking a second thread.
  constexpr std::uint32_t kUnit = detail::kBlock, kGrain = 32;
  const std::uint32_t units = (n + kUnit - 1) / kUnit;
  tbb::parallel_for(
      tbb::blocked_range<std::uint32_t>(0, units, kGrain),
      [&](const tbb::blocked_range<std::uint32_t>& r) {
        SamplerRuntime::sample_range(d, t, next, r.begin() * kUnit, std::min(n, r.end() * kUnit),
                                     cursor, out);
      },
      tbb::static_partitioner());
  SamplerRuntime::normalise_all(d, out.data());
}

}  // namespace animcurve
