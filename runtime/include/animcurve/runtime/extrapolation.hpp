// How a channel that does not wrap continues outside its keyed range, and where a time lies
// relative to that range: one definition each for the authoring side (ChannelSpec,
// <animcurve/channels/channel_spec.hpp>), the runtime's time map and the plot's pieces. A baked
// blob stores Extrapolation (docs/baked-format.md: the values below are its bytes).
#pragma once

#include <cstdint>

namespace animcurve {

enum class Extrapolation : std::uint8_t { hold, linear, cycle, cycle_offset, oscillate };

// Where a time lies for a channel: inside its keyed range [start, end] (or a repetition of it),
// or before or after it where the pre or post extrapolation applies. The time map
// (Channel::TimeMap, the Sampler's replay) and the plot's pieces (CurvePiece) all speak of it.
enum class TimeRegion : std::uint8_t { inside, before, after };

}  // namespace animcurve
