// `animcurve view`: one self-contained HTML page showing every channel of a scene in an
// interactive graph editor (animcurve/plot/view.hpp builds it).
#include "view_command.hpp"

#include <cmath>

#include <animcurve/plot/view.hpp>

#include "cli.hpp"

namespace animcurve::cli {

int run_view(const ViewCommandOptions& o) {
  if (!check_time_range(o.start, o.end)) return kExitInvalid;
  static constexpr std::string_view kHtml[] = {".html", ".htm"};
  static constexpr OutputFormat kFormats[] = {{"html", "HTML", kHtml}};
  if (!choose_output_format("view", o.output, kFormats, o.format)) return kExitInvalid;
  Output out;  // checked and opened before any work
  if (!out.open(o.output, o.force)) return kExitInvalid;
  std::optional<SelectedScene> selected = load_selected(o.scene, o.gltf, o.channels);
  if (!selected) return kExitInvalid;
  const LoadedScene* loaded = &selected->scene;
  const std::vector<std::size_t>* picked = &selected->picked;
  std::vector<Channel> shown;
  ViewOptions options;
  shown.reserve(picked->size());
  for (std::size_t i : *picked) {
    shown.push_back(loaded->channels[i]);
    options.units.push_back(channel_unit(loaded->scene, shown.back().name()));
  }
  options.title = loaded->scene.name.empty() ? file_label(o.scene) : loaded->scene.name;
  options.duration = loaded->scene.duration;
  options.loop = loaded->scene.loop;
  options.fps = loaded->scene.fps;
  options.start = o.start;
  options.end = o.end;
  // The quaternion tracks, drawn as the normalised rotation eval prints.
  options.tracks = loaded->scene.tracks;
  options.track_channels = loaded->channels;

  set_stage("writing the view");
  out.write(view_html(shown, options));
  return out.commit() ? kExitOk : kExitInvalid;
}

}  // namespace animcurve::cli
