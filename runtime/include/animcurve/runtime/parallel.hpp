// Sampling one frame with its channels split across threads (TBB): the library
// animcurve_parallel (CMake target animcurve::parallel; from an installed package:
// find_package(animcurve CONFIG REQUIRED COMPONENTS parallel)), the only part of animcurve that
// needs TBB. A program that never samples in parallel links animcurve::runtime (or
// animcurve::animcurve) alone and needs no TBB.
#pragma once

#include <span>

#include <animcurve/runtime/sampler.hpp>

namespace animcurve {

// All channels of `sampler` at time t, the same values as sampler.sample(t, cursor, out).
// Throws std::invalid_argument when out.size() != sampler.channel_count(), before anything is
// written.
void sample_parallel(const Sampler& sampler, double t, SamplerCursor& cursor, std::span<float> out);

}  // namespace animcurve
