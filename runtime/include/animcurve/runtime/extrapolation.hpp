// How a channel that does not wrap continues outside its keyed range: one enum for the authoring
// side (ChannelSpec, <animcurve/channels/channel_spec.hpp>) and the runtime's time map, which a
// baked blob stores (docs/baked-format.md: the values below are its bytes).
#pragma once

#include <cstdint>

namespace animcurve {

enum class Extrapolation : std::uint8_t { hold, linear, cycle, cycle_offset, oscillate };

}  // namespace animcurve
