// `animcurve plot`: the graph-editor SVG of a scene's channels (animcurve/plot/svg.hpp draws it).
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <animcurve/plot/svg.hpp>

#include "cli.hpp"

namespace animcurve::cli {

namespace {
// One panel per channel: beyond this the picture is unreadable and the file enormous.
constexpr std::size_t kMaxPanels = 500;

// The height attribute of the document's <svg> element, or 0 when it has none.
double svg_height(const std::string& svg) {
  const std::size_t element = svg.find("<svg ");
  if (element == std::string::npos) return 0;
  const std::size_t close = svg.find('>', element);
  const std::size_t attribute = svg.find(" height=\"", element);
  if (attribute == std::string::npos || attribute > close) return 0;
  return std::strtod(svg.c_str() + attribute + 9, nullptr);
}
}  // namespace

int run_plot(const PlotCommandOptions& o) {
  if ((o.start && !std::isfinite(*o.start)) || (o.end && !std::isfinite(*o.end))) {
    print_error("--start and --end must be finite numbers");
    return kExitInvalid;
  }
  Output out;  // checked and opened before any work
  if (!out.open(o.output, o.force)) return kExitInvalid;
  std::optional<LoadedScene> loaded = load_and_build(o.scene);
  if (!loaded) return kExitInvalid;
  const std::optional<std::vector<std::size_t>> picked =
      select_channels(loaded->channels, o.channels);
  if (!picked) return kExitInvalid;
  if (picked->size() > kMaxPanels) {
    print_error("the scene has " + std::to_string(picked->size()) +
                " channels; plot at most " + std::to_string(kMaxPanels) +
                " at once (choose them with --channels)");
    return kExitInvalid;
  }
  std::vector<Channel> shown;
  shown.reserve(picked->size());
  for (std::size_t i : *picked) shown.push_back(loaded->channels[i]);

  // By default the animation [0, L] and every key, with a margin that shows how each channel
  // continues beyond its keys.
  const double duration = loaded->scene.duration;
  double lo = 0.0, hi = duration;
  for (const Channel& c : shown) {
    lo = std::min(lo, c.start());
    hi = std::max(hi, c.end());
  }
  const double margin = 0.1 * (hi - lo);
  PlotOptions options;
  options.start = o.start.value_or(lo - margin);
  options.end = o.end.value_or(hi + margin);
  if (!(options.end > options.start)) {
    print_error("--end " + format_number(options.end) + " must be after --start " +
                format_number(options.start));
    return kExitInvalid;
  }
  options.loop_length = duration;
  options.loop = loaded->scene.loop;
  options.width = o.width;
  options.height = o.height;
  options.title = loaded->scene.name;

  set_stage("drawing the plot");
  const std::string svg = plot_svg(shown, options);
  // The panels' plot areas have a least height: a smaller --height is not silently overridden.
  if (const double drawn = svg_height(svg); o.height > 0 && drawn > o.height + 0.5) {
    print_error("--height " + std::to_string(o.height) + " is too small for " +
                std::to_string(shown.size()) + (shown.size() == 1 ? " panel" : " panels") +
                ": they need at least " + format_number(std::ceil(drawn)) +
                " pixels (--height 0 fits the picture to the panels; --channels shows fewer)");
    return kExitInvalid;
  }
  out.write(svg);
  return out.commit() ? kExitOk : kExitInvalid;
}

}  // namespace animcurve::cli
