// The plain description of a channel — what io/ fills from JSON and what a program fills in
// code — and the names of its options. Building a Channel from it validates everything.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

// Extrapolation outside the keyed range of a channel that does not wrap (shared with the runtime).
#include <animcurve/runtime/extrapolation.hpp>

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
inline constexpr CurveType kCurveTypes[] = {CurveType::linear,      CurveType::step,
                                            CurveType::bezier,      CurveType::b_spline,
                                            CurveType::catmull_rom, CurveType::c2_interpolating,
                                            CurveType::hermite};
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

// --- Key-form channels: curves as animation tools store them (docs/channels.md, "Keys") ---

// How the segment that starts at a key goes to the next key.
enum class Interp : std::uint8_t {
  held,       // θ = v until the next key
  held_next,  // θ = the next key's value right after t (Maya's stepnext)
  linear,     // straight to the next key
  bezier,     // cubic Bézier with the keys' out and in handles
  hermite,    // cubic Hermite in t: the slopes only, widths one third of the interval
  // Blender's easing interpolations (Robert Penner's equations), from v to the next value.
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
  // Spherical linear interpolation of a quaternion track's component (docs/channels.md,
  // "Tracks"): produced by prepare_tracks only, never read from a scalar channel's file.
  slerp,
};
// Which end of an easing segment eases; automatic: out for back, bounce and elastic, else in.
enum class Ease : std::uint8_t { automatic, in, out, in_out };

// Where a key's tangent on one side comes from.
enum class TangentRule : std::uint8_t {
  given,         // Tangent::slope (and width)
  flat,          // slope 0
  linear,        // toward the neighbouring key on that side ("vector" in Blender)
  automatic,     // Blender's automatic F-curve handles (HD_AUTO)
  auto_clamped,  // Blender's auto-clamped handles (HD_AUTO_ANIM)
  spline,        // chord between the two neighbouring keys (Maya's spline tangent)
  auto_ease,     // Maya's auto tangent as AnimX computes it (OpenUSD's AutoEase)
  monotone,      // Fritsch–Carlson
};

// How Blender's automatic handles are smoothed across a run of auto keys.
enum class Smoothing : std::uint8_t { none, continuous_acceleration };

// One side of a key: dθ/dt (per second) and the handle's width in seconds. The Bézier handle is
// at (t − width, v − slope·width) for `in` and (t + width, v + slope·width) for `out`.
struct Tangent {
  TangentRule rule = TangentRule::auto_clamped;
  double slope = 0.0;           // TangentRule::given only
  std::optional<double> width;  // TangentRule::given only; unset: a third of the interval
};

struct Key {
  double t = 0.0;
  double v = 0.0;
  std::optional<double> v_in;  // the value approached from the left (a dual-valued key)
  Interp interp = Interp::bezier;
  Tangent in, out;
  // Easing interpolations only.
  Ease ease = Ease::automatic;
  double back = 1.70158;         // back: overshoot
  double amplitude = 0.8;        // elastic: amplitude in value units
  std::optional<double> period;  // elastic: period in seconds; unset: 4.1 frames at `fps`
  // Interp::slerp only: the angle Ω (radians, 0 ≤ Ω ≤ π) between the segment's normalised end
  // quaternions after the shorter-arc flip (set by prepare_tracks).
  double arc = 0.0;
};

// The interpolation names of the scene format (Interp::slerp, produced by prepare_tracks, is
// not among them; to_string gives "slerp").
inline constexpr std::string_view kInterpNames[] = {
    "held",  "held-next", "linear", "bezier", "hermite", "sine",   "quad",   "cubic",
    "quart", "quint",     "expo",   "circ",   "back",    "bounce", "elastic"};
inline constexpr std::string_view kEaseNames[] = {"auto", "in", "out", "in-out"};
// "vector" is accepted as an alias of "linear" when parsing.
inline constexpr std::string_view kTangentRuleNames[] = {
    "given", "flat", "linear", "auto", "auto-clamped", "spline", "auto-ease", "monotone"};
inline constexpr std::string_view kSmoothingNames[] = {"none", "continuous-acceleration"};

std::string_view to_string(Interp i);
std::string_view to_string(Ease e);
std::string_view to_string(TangentRule r);
std::string_view to_string(Smoothing s);
std::optional<Interp> parse_interp(std::string_view name);
std::optional<Ease> parse_ease(std::string_view name);
// A rule name as written in a file: every name but "given" (an explicit tangent is an object),
// and "vector" for linear.
std::optional<TangentRule> parse_tangent_rule(std::string_view name);
std::optional<Smoothing> parse_smoothing(std::string_view name);
// The name among `names` that `name` most likely meant (a typo: case-insensitive edit distance
// of at most 1, or 2 for names of six letters or more), or "" — for "did you mean".
std::string_view closest_name(std::string_view name, std::span<const std::string_view> names);

// True for the easing interpolations (sine … elastic).
constexpr bool is_easing(Interp i) { return i >= Interp::sine && i <= Interp::elastic; }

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
  Extrapolation pre = Extrapolation::hold;      // before the first key (no wrap only)
  Extrapolation post = Extrapolation::hold;     // after the last key (no wrap only)
  double tension = 0.5;                         // catmull-rom only, 0..1
  SlopeRule slope_rule = SlopeRule::automatic;  // hermite only
  std::vector<KeySlope> slopes;                 // hermite with SlopeRule::given: one per point
  RegressionMode regression = RegressionMode::keep_ratio;

  // Key form (instead of curve + points): the keys, strictly increasing in t. A spec has
  // either points or keys; `curve` is ignored when keys are given.
  std::vector<Key> keys;
  Smoothing smoothing = Smoothing::none;  // Blender's auto handles
  double fps = 30.0;  // frames per second for defaults given in frames (elastic period)

  bool key_form() const { return !keys.empty(); }
};

// What an error is about, so that a program can act on it without reading the message. The
// same codes classify channels' SpecError and io's SceneError; channels/ never produces
// syntax or io, which are problems of a file.
enum class ErrorKind : std::uint8_t {
  syntax,        // not JSON text: a syntax error, a NUL byte, invalid UTF-8, a byte order mark
  type,          // a value of the wrong JSON type: a string where a number goes
  missing,       // a required member or value is absent: no "name", no points
  unknown_name,  // a member, option or channel name that is not one of the known names
  duplicate,     // given twice: a member of an object, a channel name
  range,         // a number outside its domain: ≤ 0, not finite, beyond the numeric domain
  order,         // key times that do not strictly increase or do not fit in one period
  conflict,      // members or options that do not go together: "back" on a bezier key
  mismatch,      // values that must agree and do not: a closing key, a track's components
  regression,    // a Bézier segment making θ(t) multi-valued under regression mode "error"
  unsupported,   // a format version or a glTF feature this library does not read or write
  limit,         // a LoadLimits limit was exceeded (or the error count reached its cap)
  io,            // the file cannot be opened, read or written
};
// The enumerators' names ("unknown_name", …), in the order of the enum.
inline constexpr std::string_view kErrorKindNames[] = {
    "syntax",   "type",     "missing",    "unknown_name", "duplicate", "range", "order",
    "conflict", "mismatch", "regression", "unsupported",  "limit",     "io"};
std::string_view to_string(ErrorKind k);

// A located problem in a ChannelSpec. `where` is a JSON pointer relative to the channel
// ("/points/7", "/tension", "/slopes/2/1", "" for the channel as a whole), so io/ can prefix
// it with "/channels/3".
struct SpecError {
  ErrorKind kind = ErrorKind::range;
  std::string where;
  std::string message;
};

}  // namespace animcurve
