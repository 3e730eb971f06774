// Display of Bézier segments as polylines: the lecture's adaptive DisplayBezier (subdivide by
// de Casteljau until the control polygon is flat enough, then draw the chord) and fixed-density
// sampling. Flatness is affine-dependent: transform the control points to screen space first.
#pragma once

#include <vector>

#include <glm/vec2.hpp>

#include <animcurve/engine/bezier.hpp>

namespace animcurve {

struct DisplayOptions {
  // FlatEnough: (|V0V1| + |V1V2| + |V2V3|) / |V0V3| < 1 + epsilon.
  double epsilon = 1e-3;
  // Subdivision stops at this depth whatever the flatness (at most 2^max_depth chords).
  int max_depth = 16;
  // A chord shorter than this (absolute) counts as degenerate (V0 = V3): the segment is then
  // flat when its whole control polygon is shorter than this too.
  double degenerate_length = 1e-12;
};

// True when the control polygon is flat enough to be drawn as its chord.
bool flat_enough(const CubicBezier& b, const DisplayOptions& options = {});

// Appends the polyline of b to out: V0 first unless out already ends at V0, then each chord end.
void display_bezier(const CubicBezier& b, std::vector<glm::dvec2>& out,
                    const DisplayOptions& options = {});

// count + 1 points at u = k / count, k = 0..count; a count below 1 is taken as 1.
std::vector<glm::dvec2> sample_uniform(const CubicBezier& b, int count);

}  // namespace animcurve
