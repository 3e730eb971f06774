// The interactive view: one self-contained HTML page (data, script and style inline, no
// network access) showing every channel overlaid in a graph editor — a channel list grouped
// by node (show/hide, solo, filter), normalise, zoom and pan, a time cursor reading out θ,
// and a play head stepping whole frames over a play range.
//
// The curves are drawn from curve_pieces (animcurve/plot/pieces.hpp): cubic pieces as cubic
// Bézier path commands with the channel's own control points, other pieces as polylines;
// repetitions by whole periods (wrap, cycle, cycle-offset) are the keyed range's pieces moved
// as Channel::repetition moves them. The values read out come from the exact double evaluator
// (Channel::evaluate) sampled at every key time and on a fine grid, written by format_number,
// so the page's value at a key is the key's; between samples the page interpolates within
// 1e-9 of the channel's value range (docs/architecture.md, "The view page"). A quaternion
// track's components are the track's normalised rotation (rotation_pieces and
// DrawnRotation::evaluate) in the curves and the values alike.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/track.hpp>
#include <animcurve/plot/rotation.hpp>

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
  // The scene's tracks (channels/track.hpp) and the channels their Track::first indexes (the
  // scene's; empty: the channels shown). A shown channel named as a component of a quaternion
  // track (component_name) is drawn and read out as that component of the track's normalised
  // rotation, the value `animcurve eval` prints, up to the sign of the whole quaternion
  // (animcurve/plot/rotation.hpp). The channels must outlive the call.
  std::vector<Track> tracks;
  std::span<const Channel> track_channels;
  // Whether the page's data refine each channel's table of exact samples until its
  // interpolation is within the readout's bound everywhere (docs/architecture.md, "The view
  // page"). The editor, whose readout is the server's, leaves them out: half of an edited
  // channel's data, and most of the time the server takes to write them.
  bool refine_readout = true;
};

// The HTML document (UTF-8). Channel names and units may hold any bytes: they are escaped for
// HTML and JSON, and bytes that are not UTF-8 become U+FFFD.
std::string view_html(std::span<const Channel> channels, const ViewOptions& options);

// The parts of the page, for the editor (`animcurve edit`), which serves the same page and
// sends each rebuilt channel's data as it changes.
//
// The time ranges the page's data cover: the frame shown first [f0, f1], the range the curves
// and values are computed over [r0, r1] (half a frame more on either side), the shared grid of
// exact samples t_k = (k · grid_num) / grid_den for grid_k0 ≤ k ≤ grid_k1 (none when
// grid_k1 < grid_k0), and the special times (0, L and every key time in [r0, r1]) where every
// channel's exact value is given (view_data_json gives a channel with few keys its own).
struct ViewFrame {
  double f0 = 0, f1 = 1, r0 = 0, r1 = 1;
  double grid_k0 = 0, grid_k1 = -1, grid_num = 1, grid_den = 1;
  std::vector<double> specials;
};
ViewFrame view_frame(std::span<const Channel> channels, const ViewOptions& options);
// The page's data object (JSON): the scene's timing, the frame and every channel.
std::string view_data_json(std::span<const Channel> channels, const ViewOptions& options,
                           const ViewFrame& frame);
// One channel's entry of that data, with its control points ("points", Channel::points()).
// With `own_specials` (the editor's entries) it carries its own special times ("st": 0, L and
// its own key times in [r0, r1]) instead of the frame's, so that it stays valid when other
// channels' keys move, and no "points": the editor gives the document's own.
// A quaternion component's entry is that component of `rotation` (ViewOptions::tracks); the
// entry's "colour" is `colour` (view_data_json gives each channel its channel_colours one,
// animcurve/plot/palette.hpp), none when empty.
std::string view_channel_json(const Channel& channel, std::string_view unit,
                              const ViewOptions& options, const ViewFrame& frame, bool own_specials,
                              const DrawnRotation* rotation = nullptr, std::size_t component = 0,
                              std::string_view colour = {});
// The page around a data object: the view's page, or the editor's (the view's page plus the
// editing script, which talks to the server that served it).
enum class PageMode { view, editor };
std::string view_page_html(std::string_view data_json, PageMode mode);

}  // namespace animcurve
