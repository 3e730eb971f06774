// The drawable pieces of a channel over a time range, in the (t, θ) plane: what a picture of the
// channel draws, shared by the SVG plot and the HTML view.
//
// Every Bézier, Hermite, linear and step segment is one cubic with the channel's own control
// points (after repair), clipped to the range by de Casteljau subdivision at the u whose t is
// the range's edge; repetitions outside the keyed range (cycle, cycle-offset, oscillate, wrap)
// are the same cubics moved affinely as Channel::map_time maps them; hold and linear
// extrapolation are straight cubics. Only what is not a cubic is flattened: easing and slerp
// segments and a quaternion track's normalised components (rotation_pieces), to within a
// tolerance in pixels, and a far zoom-out with very many repetitions, sampled per pixel. Value
// jumps (a step, a held key, a dual-valued key, a cycle that does not close) are vertical
// pieces of their own.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec2.hpp>

#include <animcurve/channels/channel.hpp>

namespace animcurve {

struct CurvePiece {
  enum class Kind : std::uint8_t {
    cubic,     // `cubic` holds the piece's control points, t(u) monotonic non-decreasing
    polyline,  // `points` holds a flattened non-cubic piece (easing, slerp, or sampled), t
               // increasing
  };
  // before / after: extrapolation, or a repetition outside [start(), end()] (drawn dashed).
  using Region = TimeRegion;
  Kind kind = Kind::cubic;
  Region region = Region::inside;
  bool phantom = false;  // a repetition of a wrapped channel outside its period
  // A vertical riser at one time from the value before it to the value after it (a polyline of
  // two points with equal t); it does not follow θ(t), which takes one of its ends.
  bool jump = false;
  std::array<glm::dvec2, 4> cubic{};  // Kind::cubic: exact (t, θ) control points
  std::vector<glm::dvec2> points;     // Kind::polyline
};

struct PieceOptions {
  double t0 = 0, t1 = 1;                    // the time range drawn
  double t_per_px = 1e-3, v_per_px = 1e-3;  // the picture's scale: seconds and θ per pixel
  double tolerance_px = 0.25;               // how far a flattened piece may stray, in pixels
};

// The pieces in time order (a jump between the pieces it joins). Empty for a bad range
// (non-finite, or t1 ≤ t0). Never NaN from finite input.
std::vector<CurvePiece> curve_pieces(const Channel& channel, const PieceOptions& options);

// A function of time θ(t) (or its left limit at t) drawn over the pieces of `layout` (their
// regions, repetitions and times): polylines flattened to within the tolerance, with a jump
// wherever one piece ends at a value the next does not start at.
std::vector<CurvePiece> function_pieces(const Channel& layout,
                                        const std::function<double(double t, bool left)>& value,
                                        const PieceOptions& options);

class DrawnRotation;  // animcurve/plot/rotation.hpp
// Component `component` (0..3: x, y, z, w) of a quaternion track as the pictures draw it
// (animcurve/plot/rotation.hpp): over the component channel's pieces (their regions,
// repetitions and times), polylines of the drawn rotation's component flattened to within the
// tolerance, with a jump wherever the drawn value jumps — none where only the sign of the
// stored quaternion flipped. No piece is a cubic: a normalised cubic is none.
std::vector<CurvePiece> rotation_pieces(const DrawnRotation& rotation, std::size_t component,
                                        const PieceOptions& options);

// The time and value of a piece at its start and end (the ends of the cubic or polyline).
glm::dvec2 piece_start(const CurvePiece& piece);
glm::dvec2 piece_end(const CurvePiece& piece);

}  // namespace animcurve
