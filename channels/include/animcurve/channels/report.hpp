// What `animcurve check` (and Python's animcurve.check) reports about a built channel beyond
// its repairs: the value jumps inside its keyed range, how many points define it, and whether
// double precision resolves its times well (docs/channels.md, "Numeric domain").
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/track.hpp>

namespace animcurve {

// A value jump inside the keyed range: a dual-valued key, the end of a held segment whose next
// key has another value, or the step right after a held-next key.
struct ValueJump {
  double t = 0.0, from = 0.0, to = 0.0;
  bool after = false;  // the jump is just after t (held-next), not at t
};
// In time order; at one time the jump at t comes before the one just after it.
std::vector<ValueJump> value_jumps(const Channel& channel);

// A quaternion track's components (x, y, z, w, channels/track.hpp) may all change sign at a
// key — q and −q are the same rotation — where the rotation does not jump. True when the four
// components `rotation` on the two sides of `jump` (a value jump of one of them) are the same
// rotation: |q̂_from · q̂_to| ≥ 1 − 1e-9.
bool is_sign_flip(std::span<const Channel> rotation, const ValueJump& jump);

// Consecutive keys of a quaternion track on opposite hemispheres, q̂_{k−1} · q̂_k < 0 (the keys'
// leaving values, x, y, z, w): the track's components change sign from one key to the next
// though the rotation need not (q and −q are the same rotation). A slerp between them takes
// the shorter arc, so its components arrive at key k as −q_k and jump to q_k there, a sign flip
// that is_sign_flip recognises and no pop. In track order, then key order.
struct SignFlip {
  std::string track;
  std::size_t key = 0;  // between keys key − 1 and key
  double t = 0.0;       // key `key`'s time
};
std::vector<SignFlip> sign_flips(std::span<const Channel> channels, std::span<const Track> tracks);

// The loop seam of each component of a quaternion track (`rotation`: x, y, z, w), as
// analyze_loop_seam reports it, with the left side's sign flipped when the rotation arrives
// at the seam as −q (q̂_left · q̂_right < 0): the seam of the rotation, written with one sign.
std::array<SeamReport, 4> analyze_rotation_seam(std::span<const Channel> rotation, double length,
                                                double tol = 1e-6);

// The interpolations a channel's keys choose, each once, in the order bezier, hermite, linear,
// held, held-next, easing, slerp (named as the scene format names them: interpolation_name).
// Empty for a channel of a curve type, whose type decides every segment.
std::vector<SegmentKind> key_interpolations(const Channel& channel);
// Where a key holds its value until the next key (held interpolation), in time order. Empty for
// a step curve, all of whose segments hold (its curve type says so).
struct HeldStretch {
  double t0 = 0.0, t1 = 0.0, value = 0.0;
};
std::vector<HeldStretch> held_stretches(const Channel& channel);

// What a check reports about channel `index` of a scene's `channels` (with its `tracks`): its
// value jumps less a quaternion track's sign flips (is_sign_flip), and, for a loop of
// `loop_length`, its seam — a quaternion component's as analyze_rotation_seam gives it,
// every other channel's as analyze_loop_seam does. `animcurve check` and the Python check
// both report this.
struct ChannelFindings {
  std::vector<SegmentKind> interpolations;  // key_interpolations
  std::vector<HeldStretch> held;            // held_stretches
  std::vector<ValueJump> jumps;
  std::optional<SeamReport> seam;
  // A loop pops at a discontinuous seam and kinks at a C0 one.
  bool pops() const { return seam && seam->continuity == Continuity::discontinuous; }
  bool kinks() const { return seam && seam->continuity == Continuity::C0; }
};
ChannelFindings channel_findings(std::span<const Channel> channels, std::span<const Track> tracks,
                                 std::size_t index, std::optional<double> loop_length);

// The findings of every channel of a scene and the check's verdict (README, "Using the
// command"): a loop fails where a channel pops; a strict check also where one kinks or was
// repaired.
struct SceneFindings {
  std::vector<ChannelFindings> channels;
  bool pops = false, kinks = false, repairs = false;
  bool ok(bool strict) const { return !(pops || (strict && (kinks || repairs))); }
};
SceneFindings scene_findings(std::span<const Channel> channels, std::span<const Track> tracks,
                             std::optional<double> loop_length);

// How many points define a channel, as reports name them: a b-spline's de Boor points are
// "control points" (its keys, the joints of its segments, are more: the ends are tripled);
// every other curve counts its keys.
struct PointCount {
  std::size_t count = 0;
  bool control_points = false;
};
PointCount point_count(const Channel& channel);

// Double precision at the channel's largest time resolves its shortest segment to worse than
// this fraction of its length: time_resolution_warning says so.
inline constexpr double kTimeResolutionWarning = 1e-9;
// The warning for a channel whose times are so large for its key spacing that double
// precision resolves its shortest segment coarsely (ulp(max |t|) / shortest segment >
// kTimeResolutionWarning), "" when there is none.
std::string time_resolution_warning(const Channel& channel);

}  // namespace animcurve
