// The plain description of a channel — what io/ fills from JSON and what a program fills in
// code — and the names of its options. Building a Channel from it validates everything.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

namespace animcurve {

enum class CurveType : std::uint8_t {
  linear,            // the polyline through the points
  step,              // θ_i on [t_i, t_{i+1})
  bezier,            // cubic groups P0..P3, P3..P6, …: keys and handles
  b_spline,          // uniform cubic B-spline, points are de Boor points
  catmull_rom,       // interpolating, D_i = τ (C_{i+1} − C_{i−1})
  c2_interpolating,  // natural (or periodic) C2 interpolating spline
  hermite,           // keys with slopes dθ/dt, cubic Hermite in t
};

// Extrapolation outside the keyed range of a channel that does not wrap.
enum class Extrapolation : std::uint8_t { hold, linear, cycle, cycle_offset, oscillate };

// What to do with a Bézier segment whose t(u) is not monotonic.
enum class RegressionMode : std::uint8_t { keep_ratio, contain, keep_start, error };

// Where hermite slopes come from.
enum class SlopeRule : std::uint8_t {
  given,      // ChannelSpec::slopes, one entry per point
  automatic,  // finite differences ("auto")
  monotone,   // Fritsch–Carlson: never overshoots between keys
};

// The names used in the scene format ("b-spline", "cycle-offset", "keep-ratio", "auto", …).
std::string_view to_string(CurveType c);
std::string_view to_string(Extrapolation e);
std::string_view to_string(RegressionMode r);
std::string_view to_string(SlopeRule s);
std::optional<CurveType> parse_curve_type(std::string_view name);
std::optional<Extrapolation> parse_extrapolation(std::string_view name);
std::optional<RegressionMode> parse_regression_mode(std::string_view name);

// Every curve type and extrapolation mode, in the order of the enums (to iterate over them).
inline constexpr CurveType kCurveTypes[] = {
    CurveType::linear,      CurveType::step,             CurveType::bezier, CurveType::b_spline,
    CurveType::catmull_rom, CurveType::c2_interpolating, CurveType::hermite};
inline constexpr Extrapolation kExtrapolations[] = {
    Extrapolation::hold, Extrapolation::linear, Extrapolation::cycle, Extrapolation::cycle_offset,
    Extrapolation::oscillate};

// Every curve name, in the order of the enum (for help texts and error messages).
inline constexpr std::string_view kCurveNames[] = {
    "linear", "step", "bezier", "b-spline", "catmull-rom", "c2-interpolating", "hermite"};
inline constexpr std::string_view kExtrapolationNames[] = {"hold", "linear", "cycle",
                                                           "cycle-offset", "oscillate"};
inline constexpr std::string_view kRegressionNames[] = {"keep-ratio", "contain", "keep-start",
                                                        "error"};

// dθ/dt on either side of a hermite key; a single number sets both.
struct KeySlope {
  double in = 0.0;
  double out = 0.0;
};

struct ChannelSpec {
  std::string name;
  CurveType curve = CurveType::linear;
  // Control points (t, θ) in order.
  std::vector<glm::dvec2> points;
  // Periodic with period `period`: θ(t + k·period) = θ(t).
  bool wrap = false;
  // The animation length L: the period of a wrapped channel. Must be finite and > 0 when wrap.
  double period = 1.0;
  Extrapolation pre = Extrapolation::hold;   // before the first key (no wrap only)
  Extrapolation post = Extrapolation::hold;  // after the last key (no wrap only)
  double tension = 0.5;                      // catmull-rom only, 0..1
  SlopeRule slope_rule = SlopeRule::automatic;  // hermite only
  std::vector<KeySlope> slopes;                 // hermite with SlopeRule::given: one per point
  RegressionMode regression = RegressionMode::keep_ratio;
};

// A located problem in a ChannelSpec. `where` is a JSON pointer relative to the channel
// ("/points/7", "/tension", "/slopes/2/1", "" for the channel as a whole), so io/ can prefix
// it with "/channels/3".
struct SpecError {
  std::string where;
  std::string message;
};

}  // namespace animcurve
