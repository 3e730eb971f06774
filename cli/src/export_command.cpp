// `animcurve export`: a scene as a glTF 2.0 file (docs/interop.md, "Writing glTF"): the exact
// keys where glTF holds them, baked CUBICSPLINE keys within the tolerance elsewhere, and a
// report of what was written and how far it deviates.
#include "export_command.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <sstream>

#include <animcurve/io/gltf.hpp>
#include <animcurve/io/maya_anim.hpp>

#include "cli.hpp"

namespace animcurve::cli {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// A scene's scalar channels as Maya .anim curves, with the report of what was exact.
int write_maya_anim(const LoadedScene& loaded, const ExportCommandOptions& o, Output& out) {
  MayaAnimExportOptions options;
  options.tolerance = o.tolerance;
  options.maya_version = std::string("animcurve-") + ANIMCURVE_VERSION;
  set_stage("writing .anim");
  const MayaAnimExport result = export_maya_anim(loaded.scene, loaded.channels, options);
  const std::string file = file_label(o.scene);
  if (!result.ok()) {
    for (const SceneError& e : result.errors) print_error(file + ": " + e.message);
    return kExitInvalid;
  }
  if (!result.skipped.empty()) {
    if (o.strict) {
      print_error(file + ": --strict: not written to .anim: " + joined(result.skipped));
      return kExitInvalid;
    }
    std::cerr << "animcurve: warning: " << file << ": skipped " << joined(result.skipped) << '\n';
  }
  out.write(result.text);
  if (!out.commit()) return kExitInvalid;
  std::ostringstream report;
  std::size_t keys = 0;
  double worst = 0;
  for (const MayaAnimChannelReport& c : result.channels) {
    keys += c.keys;
    worst = std::max(worst, c.deviation / (1 + c.range));
  }
  const std::string shown = o.output.empty() || o.output == "-" ? "standard output" : o.output;
  report << "wrote " << shown << ": Maya .anim 1.1, " << result.channels.size()
         << (result.channels.size() == 1 ? " curve, " : " curves, ") << keys << " keys\n";
  for (const MayaAnimChannelReport& c : result.channels) {
    report << "  " << c.curve << (c.curve == c.name ? "" : " (from " + c.name + ")") << ": "
           << c.output << ", " << c.keys << " keys, "
           << (c.exact       ? "exact"
               : c.baked > 0 ? "baked"
                             : "inexact");
    if (!c.converted.empty()) report << " (the " << c.converted << "'s Bézier segments)";
    if (c.baked > 0) {
      report << " (" << c.baked << " easing or slerp segment" << (c.baked == 1 ? "" : "s")
             << ", deviation " << format_readable(c.deviation) << ", relative "
             << format_readable(c.deviation / (1 + c.range)) << ")";
    }
    report << '\n';
    for (double t : c.jumps) {
      report << "    a jump of the easing at t = " << format_number(t)
             << ": .anim has none, the curve passes it within a 1e-12th of the segment\n";
    }
    for (double t : c.dual_values) {
      report << "    a dual value at t = " << format_number(t)
             << ": .anim has none, the key's own value is written\n";
    }
  }
  report << "largest relative deviation of a baked segment " << format_readable(worst)
         << " (tolerance " << format_readable(o.tolerance) << ", relative to 1 + each channel's "
         << "value range)\n";
  (shown == "standard output" ? std::cerr : std::cout) << report.str();
  return kExitOk;
}

}  // namespace

// The range the tolerance may take: below 1e-7 float values cannot follow the curve.
constexpr double kMinTolerance = 1e-7;
constexpr double kMaxTolerance = 0.1;

int run_export(const ExportCommandOptions& o) {
  if (!(std::isfinite(o.tolerance) && o.tolerance >= kMinTolerance &&
        o.tolerance <= kMaxTolerance)) {
    print_error("--tolerance " + format_number(o.tolerance) + ": must be between " +
                format_number(kMinTolerance) + " (float's resolution) and " +
                format_number(kMaxTolerance));
    return kExitInvalid;
  }
  const std::optional<RotationOrder> order = parse_rotation_order(o.rotation_order);
  if (!order) {
    print_error("--rotation-order '" + o.rotation_order + "': one of xyz, xzy, yxz, yzx, zxy, zyx");
    return kExitInvalid;
  }
  static constexpr std::string_view kGltf[] = {".gltf"}, kGlb[] = {".glb"}, kAnim[] = {".anim"};
  static constexpr OutputFormat kFormats[] = {{"gltf", "glTF JSON", kGltf},
                                              {"glb", "binary glTF", kGlb},
                                              {"anim", "Maya animation curves", kAnim}};
  const std::optional<std::string_view> format =
      choose_output_format("export", o.output, kFormats, o.format);
  if (!format) return kExitInvalid;
  Output out;  // checked and opened before any work
  if (!out.open(o.output, o.force)) return kExitInvalid;
  std::optional<LoadedScene> loaded = load_and_build(o.scene, o.gltf);
  if (!loaded) return kExitInvalid;
  if (*format == "anim") return write_maya_anim(*loaded, o, out);

  GltfExportOptions options;
  options.tolerance = o.tolerance;
  options.rotation_order = *order;
  options.binary = *format == "glb";
  options.generator = std::string("animcurve ") + ANIMCURVE_VERSION;
  set_stage("writing glTF");
  const GltfExport result = export_gltf(loaded->scene, loaded->channels, options);
  const std::string file = file_label(o.scene);
  if (!result.ok()) {
    for (const SceneError& e : result.errors) print_error(file + ": " + e.message);
    return kExitInvalid;
  }
  if (!result.unmapped.empty()) {
    const std::string message =
        "channels that map to no node property (NODE.translate_x|y|z, "
        "rotate_x|y|z, scale_x|y|z or translation, rotation, scale "
        "tracks): " +
        joined(result.unmapped);
    if (o.strict) {
      print_error(file + ": --strict: " + message);
      return kExitInvalid;
    }
    std::cerr << "animcurve: warning: " << file << ": skipped " << message << '\n';
  }
  if (!result.weights.empty()) {
    if (o.strict) {
      print_error(file +
                  ": --strict: morph-target weights are not exported: " + joined(result.weights));
      return kExitInvalid;
    }
    std::cerr << "animcurve: warning: " << file
              << ": skipped morph-target weights (not exported): " << joined(result.weights)
              << '\n';
  }

  out.write(result.bytes);
  if (!out.commit()) return kExitInvalid;

  std::ostringstream report;
  std::size_t keys = 0;
  double worst = 0;
  for (const GltfPropertyReport& p : result.properties) {
    keys += p.keys;
    worst = std::max(worst, p.relative_deviation);
  }
  const std::string shown = o.output.empty() || o.output == "-" ? "standard output" : o.output;
  report << "wrote " << shown << ": glTF 2.0" << (options.binary ? " (binary)" : "") << ", "
         << result.nodes << (result.nodes == 1 ? " node, " : " nodes, ") << result.properties.size()
         << " animated properties, " << keys << " keys\n";
  for (const GltfPropertyReport& p : result.properties) {
    report << "  " << p.node << '.' << p.path << " (from " << joined(p.sources)
           << "): " << p.interpolation << ' ' << (p.exact ? "exact" : "baked") << ", " << p.keys
           << " keys (" << p.source_keys
           << (p.exact ? " in the scene" : " keys and joints of the scene in [0, L]")
           << "), deviation " << format_readable(p.deviation) << " (relative "
           << format_readable(p.relative_deviation) << ")\n";
    for (double t : p.jumps) {
      report << "    a jump at t = " << format_number(t)
             << ": two keys one float time step apart\n";
    }
  }
  report << "largest relative deviation " << format_readable(worst) << " (tolerance "
         << format_readable(o.tolerance) << ")\n";
  if (shown == "standard output") {
    std::cerr << report.str();
  } else {
    std::cout << report.str();
  }
  return kExitOk;
}

}  // namespace animcurve::cli
