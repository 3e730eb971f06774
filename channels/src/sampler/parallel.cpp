// Sampler::sample_parallel: a frame's channels split across threads with TBB. The one file of the
// Sampler that includes TBB, in its own library (animcurve_parallel, CMake target
// animcurve::parallel; the installed package's optional component "parallel"), so that a program
// that never samples in parallel needs no TBB to build or link.
#include <cstdint>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <animcurve/channels/sampler.hpp>

#include "data.hpp"
#include "kernels.hpp"
#include "runtime.hpp"

namespace animcurve {

void Sampler::sample_parallel(double t, SamplerCursor& cursor, std::span<float> out) const {
  using detail::SamplerRuntime;
  const detail::SamplerData& d = SamplerRuntime::data(*this);
  SamplerRuntime::check_channels("sample_parallel", out.size(), d.channel_count());
  SamplerRuntime::prepare(d, cursor);
  const double next = SamplerRuntime::advance(t, cursor);
  const auto n = static_cast<std::uint32_t>(d.channel_count());
  // Below a few thousand channels a frame is shorter than waking a second thread. A multiple of the
  // block, so every thread's blocks are whole.
  constexpr std::uint32_t kGrain = 32 * detail::kBlock;
  tbb::parallel_for(
      tbb::blocked_range<std::uint32_t>(0, n, kGrain),
      [&](const tbb::blocked_range<std::uint32_t>& r) {
        SamplerRuntime::sample_range(d, t, next, r.begin(), r.end(), cursor, out);
      },
      tbb::static_partitioner());
  SamplerRuntime::normalise_all(d, out.data());
}

}  // namespace animcurve
