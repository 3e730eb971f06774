// The continuity classes of the joint of two segments: C0 (points coincide), G1 (velocities
// have the same direction), C1 (velocities coincide), C2 (second derivatives coincide too).
// Classifying a joint of two Bézier segments is the lecture's (engine/lecture.hpp).
#pragma once

#include <string_view>

namespace animcurve {

// Ordered: each class implies the ones before it.
enum class Continuity { discontinuous, C0, G1, C1, C2 };

std::string_view to_string(Continuity c);

}  // namespace animcurve
