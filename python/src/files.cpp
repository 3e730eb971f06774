// The module's file writers: export() (glTF), plot() (SVG) and view() (HTML), calling the
// library as the `animcurve` command does, on a scene's built channels.
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <animcurve/engine/number.hpp>
#include <animcurve/io/gltf.hpp>
#include <animcurve/io/maya_anim.hpp>
#include <animcurve/plot/svg.hpp>
#include <animcurve/plot/view.hpp>

#include "common.hpp"

namespace animcurve::python {

namespace {

std::string fspath(py::handle path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    PyErr_SetFromErrnoWithFilename(PyExc_OSError, path.c_str());
    throw py::error_already_set();
  }
}

// The scene's channels named by `names` (pick_channels' rule), as copies for the writers.
std::vector<Channel> picked_channels(const PyScene& s, py::handle names) {
  std::vector<Channel> out;
  for (std::size_t i : pick_channels(s, names)) out.push_back((*s.channels)[i]);
  return out;
}

std::vector<std::string> units_of(const PyScene& s, const std::vector<Channel>& channels) {
  std::vector<std::string> units;
  for (const Channel& c : channels) units.push_back(channel_unit(s.scene, c.name()));
  return units;
}

}  // namespace

void bind_files(py::module_& m) {
  using py::arg;
  m.def(
      "export",
      [](const PyScene& s, const PathArg& path, double tolerance,
         const std::string& rotation_order) {
        const std::string p = fspath(path);
        if (ends_with(p, ".anim")) {
          MayaAnimExportOptions anim;
          anim.tolerance = tolerance;
          anim.maya_version = std::string("animcurve-") + ANIMCURVE_VERSION;
          MayaAnimExport out;
          {
            py::gil_scoped_release release;
            out = export_maya_anim(s.scene, *s.channels, anim);
          }
          if (!out.ok()) {
            for (SceneError& e : out.errors) e.file = s.file;
            throw SceneErrors(std::move(out.errors));
          }
          write_file(p, out.text);
          py::list curves;
          for (const MayaAnimChannelReport& r : out.channels) curves.append(r.curve);
          return curves;
        }
        GltfExportOptions options;
        options.tolerance = tolerance;
        const std::optional<RotationOrder> order = parse_rotation_order(rotation_order);
        if (!order) {
          throw py::value_error(
              "rotation_order must be one of xyz, xzy, yxz, yzx, zxy, zyx, got '" + rotation_order +
              "'");
        }
        options.rotation_order = *order;
        if (ends_with(p, ".glb")) {
          options.binary = true;
        } else if (!ends_with(p, ".gltf")) {
          throw py::value_error(p + ": export writes .gltf, .glb or .anim files");
        }
        options.generator = std::string("animcurve ") + ANIMCURVE_VERSION;
        GltfExport out;
        {
          py::gil_scoped_release release;
          out = export_gltf(s.scene, *s.channels, options);
        }
        if (!out.ok()) {
          for (SceneError& e : out.errors) e.file = s.file;
          throw SceneErrors(std::move(out.errors));
        }
        write_file(p, out.bytes);
        py::list props;
        for (const GltfPropertyReport& r : out.properties) props.append(r.node + "." + r.path);
        return props;
      },
      arg("scene"), arg("path"), arg("tolerance") = 1e-5, arg("rotation_order") = "xyz",
      "Writes the scene's animation as glTF 2.0: .glb binary, .gltf JSON (by the extension), "
      "as `animcurve export` does. Returns the animated node properties written "
      "('NODE.translation', …). Raises SceneError for what glTF cannot hold. A path ending "
      "in .anim writes Maya animation curves instead and returns the curves written "
      "('NODE.ATTRIBUTE', …).");
  m.def(
      "plot",
      [](const PyScene& s, const PathArg& path, const NamesArg& channels,
         std::optional<double> start, std::optional<double> end, int width, int height,
         const std::string& title, bool overlay) {
        const std::string p = fspath(path);
        const std::vector<Channel> picked = picked_channels(s, channels);
        PlotOptions options;
        const PlotRange range = default_plot_range(picked, s.scene.duration);
        options.start = start.value_or(range.start);
        options.end = end.value_or(range.end);
        if (!(options.end > options.start) || !std::isfinite(options.end - options.start)) {
          throw py::value_error("plot(): end " + format_number(options.end) +
                                " must be after start " + format_number(options.start) +
                                ", both finite");
        }
        if (width <= 0 || height < 0) {
          throw py::value_error("plot(): width must be > 0 and height >= 0");
        }
        options.loop_length = s.scene.duration;
        options.loop = s.scene.loop;
        options.width = width;
        options.height = height;
        options.title = title.empty() ? s.scene.name : title;
        options.overlay = overlay;
        options.units = units_of(s, picked);
        options.tracks = s.scene.tracks;
        options.track_channels = *s.channels;
        // The plot areas have a least height: a smaller height is refused, as the command
        // refuses it.
        if (const double least = std::ceil(plot_least_height(picked, options) - 1e-9);
            height > 0 && least > height) {
          throw py::value_error("plot(): height " + std::to_string(height) +
                                " is too small: the panels need at least " + format_number(least) +
                                " pixels (0 fits the picture to them)");
        }
        write_file(p, plot_svg(picked, options));
      },
      arg("scene"), arg("path"), arg("channels") = py::none(), arg("start") = py::none(),
      arg("end") = py::none(), arg("width") = 900, arg("height") = 0, arg("title") = "",
      arg("overlay") = false,
      "Draws the channels (names, tracks standing for their components; default all) as an "
      "SVG file over [start, end] (default: [0, duration] and every key, with a margin), one "
      "panel each or overlaid, as `animcurve plot` draws them.");
  m.def(
      "view",
      [](const PyScene& s, const PathArg& path, const NamesArg& channels,
         std::optional<double> start, std::optional<double> end, const std::string& title) {
        const std::string p = fspath(path);
        const std::vector<Channel> picked = picked_channels(s, channels);
        ViewOptions options;
        options.title = title.empty() ? s.scene.name : title;
        options.duration = s.scene.duration;
        options.loop = s.scene.loop;
        options.fps = s.scene.fps;
        options.start = start;
        options.end = end;
        if (start && end && !(*end > *start)) {
          throw py::value_error("view(): end must be after start");
        }
        options.units = units_of(s, picked);
        options.tracks = s.scene.tracks;
        options.track_channels = *s.channels;
        write_file(p, view_html(picked, options));
      },
      arg("scene"), arg("path"), arg("channels") = py::none(), arg("start") = py::none(),
      arg("end") = py::none(), arg("title") = "",
      "Writes the interactive view of the channels (default all) as one self-contained HTML "
      "page, as `animcurve view` does.");
}

}  // namespace animcurve::python
