// `animcurve plot`: the graph-editor SVG of a scene's channels (animcurve/plot/svg.hpp draws it).
#include <algorithm>
#include <cmath>

#include <animcurve/plot/svg.hpp>

#include "cli.hpp"

namespace animcurve::cli {

namespace {
// One panel per channel: beyond this the picture is unreadable and the file enormous.
constexpr std::size_t kMaxPanels = 500;
// One colour and one legend entry per channel: beyond this nobody can tell them apart.
constexpr std::size_t kMaxOverlay = 60;

std::string panels_text(std::size_t channels, bool overlay) {
  if (overlay) {
    return "the overlay of " + std::to_string(channels) +
           (channels == 1 ? " channel" : " channels");
  }
  return std::to_string(channels) + (channels == 1 ? " panel" : " panels");
}
}  // namespace

int run_plot(const PlotCommandOptions& o) {
  if (!check_time_range(o.start, o.end)) return kExitInvalid;
  static constexpr std::string_view kSvg[] = {".svg"};
  static constexpr OutputFormat kFormats[] = {{"svg", "SVG", kSvg}};
  if (!choose_output_format("plot", o.output, kFormats, o.format)) return kExitInvalid;
  Output out;  // checked and opened before any work
  if (!out.open(o.output, o.force)) return kExitInvalid;
  std::optional<SelectedScene> selected = load_selected(o.scene, o.gltf, o.channels);
  if (!selected) return kExitInvalid;
  const LoadedScene* loaded = &selected->scene;
  const std::vector<std::size_t>* picked = &selected->picked;
  if (!o.overlay && picked->size() > kMaxPanels) {
    print_error("the scene has " + std::to_string(picked->size()) + " channels; plot at most " +
                std::to_string(kMaxPanels) + " at once (choose them with --channels)");
    return kExitInvalid;
  }
  if (o.overlay && picked->size() > kMaxOverlay) {
    print_error("--overlay of " + std::to_string(picked->size()) + " channels: at most " +
                std::to_string(kMaxOverlay) +
                " can be told apart in one panel (choose them with --channels)");
    return kExitInvalid;
  }
  std::vector<Channel> shown;
  shown.reserve(picked->size());
  for (std::size_t i : *picked) shown.push_back(loaded->channels[i]);

  const double duration = loaded->scene.duration;
  const PlotRange range = default_plot_range(shown, duration);
  PlotOptions options;
  options.start = o.start.value_or(range.start);
  options.end = o.end.value_or(range.end);
  if (!(options.end > options.start)) {
    print_error("--end " + format_number(options.end) + " must be after --start " +
                format_number(options.start));
    return kExitInvalid;
  }
  if (!std::isfinite(options.end - options.start)) {
    print_error("--start " + format_number(options.start) + " to --end " +
                format_number(options.end) + " is too long a time range to draw");
    return kExitInvalid;
  }
  options.loop_length = duration;
  options.loop = loaded->scene.loop;
  options.width = o.width;
  options.height = o.height;
  options.title = o.title.value_or(loaded->scene.name);
  options.overlay = o.overlay;
  for (const Channel& c : shown) options.units.push_back(channel_unit(loaded->scene, c.name()));
  // The quaternion tracks, drawn as the normalised rotation eval prints.
  options.tracks = loaded->scene.tracks;
  options.track_channels = loaded->channels;

  // The plot areas have a least height: a smaller --height is refused, never overridden.
  if (const double least = std::ceil(plot_least_height(shown, options) - 1e-9);
      o.height > 0 && least > o.height) {
    print_error("--height " + std::to_string(o.height) + " is too small for " +
                panels_text(shown.size(), o.overlay) +
                (o.overlay ? ": it needs at least " : ": they need at least ") +
                format_number(least) +
                " pixels (--height 0 fits the picture to the panels; --channels shows fewer)");
    return kExitInvalid;
  }
  set_stage("drawing the plot");
  out.write(plot_svg(shown, options));
  return out.commit() ? kExitOk : kExitInvalid;
}

}  // namespace animcurve::cli
