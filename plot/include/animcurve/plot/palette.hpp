// The colours of channels in pictures: the curves of `animcurve plot --overlay` and of the HTML
// view (which receives each channel's colour in its data). One definition for both
// (README.md, "Using the command": the colours of channels).
//
// The channels of one node — the name before its first '.', "elbow" for "elbow.rotation.x" —
// share a hue family: the nodes' hues are spread evenly round the CIELAB hue circle (a golden
// angle apart beyond 12 nodes) and a node's channels vary lightness and hue about its hue. Each
// colour is then the sRGB colour nearest (CIEDE2000) to its channel's target among those that
// differ from the colours of the 23 channels before it by ΔE00 ≥ kPaletteMinDelta (so any 24
// consecutive channels, the first 24 among them, are told apart) and that stay visible on the
// view's dark background and the plot's white one.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <animcurve/channels/channel.hpp>

namespace animcurve {

// The least CIEDE2000 difference between any two of 24 consecutive channels' colours, and
// against the backgrounds (the view's #23262b, the plot's #ffffff).
inline constexpr double kPaletteMinDelta = 10.0;
inline constexpr double kPaletteMinDeltaDark = 30.0;
inline constexpr double kPaletteMinDeltaWhite = 15.0;
inline constexpr std::string_view kViewBackground = "#23262b";

// The node of a channel's name: the part before its first '.' (the whole name without one).
std::string_view palette_node(std::string_view channel_name);

// One colour per name, "#rrggbb", in the order of the names.
std::vector<std::string> channel_colours(std::span<const std::string> names);
std::vector<std::string> channel_colours(std::span<const Channel> channels);

// CIELAB (D65) of an sRGB colour "#rrggbb" (L* in [0, 100]); the CIEDE2000 colour difference.
std::array<double, 3> srgb_to_lab(std::string_view hex);
double ciede2000(const std::array<double, 3>& lab1, const std::array<double, 3>& lab2);

}  // namespace animcurve
