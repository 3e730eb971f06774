// Easing functions: Robert Penner's equations as Blender's F-curves use them (BLI_easing), with
// their first two derivatives, for segments that ease from one value to another.
#pragma once

#include <cstdint>

namespace animcurve {

enum class EasingFunction : std::uint8_t {
  sine,
  quad,
  cubic,
  quart,
  quint,
  expo,
  circ,
  back,
  bounce,
  elastic,
};
enum class EasingSide : std::uint8_t { in, out, in_out };

struct Easing {
  EasingFunction function = EasingFunction::sine;
  EasingSide side = EasingSide::in;
  double back = 1.70158;  // back: overshoot
  // elastic: amplitude in value units; used as such when ≥ |change|, otherwise the swing has
  // amplitude |change| scaled by amplitude/|change| (Blender's rule)
  double amplitude = 0.8;
  // elastic: period in the time unit of `duration`; ≤ 0 gives Blender's 0.3·duration
  // (0.45·duration for in-out)
  double period = 0.0;
};

// θ, dθ/dx and d²θ/dx² of an easing from `begin` to `begin + change` over x in [0, duration]
// (x = t − t0). Exactly begin at x = 0 and begin + change at x = duration.
struct EasingValue {
  double value = 0.0;
  double d1 = 0.0;
  double d2 = 0.0;
};
EasingValue evaluate_easing(const Easing& e, double x, double begin, double change,
                            double duration);

}  // namespace animcurve
