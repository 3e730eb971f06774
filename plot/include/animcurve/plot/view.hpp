// The interactive view: one self-contained HTML page (data, script and style inline, no
// network access) showing every channel overlaid in a graph editor — show/hide, filter,
// normalise, zoom and pan, a time cursor reading out θ, and a play head over [0, L].
//
// The curves are drawn from curve_pieces (animcurve/plot/pieces.hpp): cubic pieces as cubic
// Bézier path commands with the channel's own control points, other pieces as polylines. The
// values read out come from the exact double evaluator (Channel::evaluate) sampled at every key
// time and on a fine grid, written by format_number, so the page's value at a key is the key's.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <animcurve/channels/channel.hpp>

namespace animcurve {

struct ViewOptions {
  std::string title;      // shown as the page title and heading
  double duration = 1.0;  // the scene's length L: the window [0, L] and the play head's range
  bool loop = false;      // the scene plays as a loop: the seam at L is marked and classified
  double fps = 30.0;      // frames per second: the cursor also reads out the frame
  // The time range shown at first (and by "frame all"); unset: [0, L] and every key with a
  // margin. The page holds the curves and values for half that width again on either side.
  std::optional<double> start, end;
  // Per channel, in the order of the channels: the unit of its values ("deg", "m"), or ""
  // (also for channels past the end of the vector).
  std::vector<std::string> units;
};

// The HTML document (UTF-8). Channel names and units may hold any bytes: they are escaped for
// HTML and JSON, and bytes that are not UTF-8 become U+FFFD.
std::string view_html(std::span<const Channel> channels, const ViewOptions& options);

}  // namespace animcurve
