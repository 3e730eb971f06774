// SVG plots of channels: a graph-editor view with the curves as the channels' own cubic Bézier
// segments (animcurve/plot/pieces.hpp; a quaternion track's components as its normalised
// rotation, flattened), keys, handles, B-spline control points, faded phantom
// keys, extrapolation dashed, the loop window [0, L] and labelled axes with units. One panel
// per channel, or every channel in one panel (overlay), each in its own colour.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/track.hpp>

namespace animcurve {

struct PlotOptions {
  double start = 0.0;  // time range shown
  double end = 1.0;
  double loop_length = 0.0;  // L: the window [0, L] is marked when > 0
  bool loop = false;         // the scene plays as a loop: [0, L] is labelled the loop window
  int width = 900;           // pixels
  int height = 0;            // 0: chosen from the number of panels
  std::string title;
  // All channels in one panel, each in its own colour, named in a legend.
  bool overlay = false;
  // The unit of each channel's values, parallel to the channels ("" or missing: none), shown
  // on the value axis.
  std::vector<std::string> units;
  // The scene's tracks (channels/track.hpp) and the channels their Track::first indexes (the
  // scene's; empty: the channels plotted). A plotted channel named as a component of a
  // quaternion track (component_name) is drawn as that component of the track's normalised
  // rotation, the value `animcurve eval` prints, up to the sign of the whole quaternion
  // (animcurve/plot/rotation.hpp). The channels must outlive the call.
  std::vector<Track> tracks;
  std::span<const Channel> track_channels;
};

// The time range a plot shows by default: the animation [0, duration] and every key and
// control point of the channels (handles included, so that none is left out at the edges),
// widened by a tenth on either side to show how each channel continues beyond its keys.
struct PlotRange {
  double start = 0.0;
  double end = 1.0;
};
PlotRange default_plot_range(std::span<const Channel> channels, double duration);

// The least height in pixels the picture needs for these channels and options (every plot
// area at its least height); plot_svg draws max(options.height, this) when options.height > 0.
double plot_least_height(std::span<const Channel> channels, const PlotOptions& options);

// An SVG document plotting the channels.
std::string plot_svg(std::span<const Channel> channels, const PlotOptions& options);

}  // namespace animcurve
