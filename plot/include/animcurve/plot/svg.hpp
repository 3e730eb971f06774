// SVG plots of channels: a graph-editor view with curves from the adaptive tessellation,
// control points and handles, faded phantom keys, the loop window [0, L] and labelled axes.
#pragma once

#include <span>
#include <string>

#include <animcurve/channels/channel.hpp>

namespace animcurve {

struct PlotOptions {
  double start = 0.0;    // time range shown
  double end = 1.0;
  double loop_length = 0.0;  // L: the window [0, L] is marked when > 0
  bool loop = false;         // the scene plays as a loop: [0, L] is labelled the loop window
  int width = 900;       // pixels
  int height = 0;        // 0: chosen from the number of panels
  std::string title;
};

// An SVG document plotting the channels.
std::string plot_svg(std::span<const Channel> channels, const PlotOptions& options);

}  // namespace animcurve
