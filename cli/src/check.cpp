// `animcurve check`: validates a scene and prints its report (io/check.hpp: per channel what
// building it did — repairs, a dropped closing key — and, for a loop, how smooth the seam at
// t = L → 0 is) as text or JSON.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <animcurve/channels/report.hpp>
#include <animcurve/engine/continuity.hpp>
#include <animcurve/io/check.hpp>

#include "cli.hpp"

namespace animcurve::cli {

std::string repair_text(const Repair& r) {
  return "segment " + std::to_string(r.segment) + ", " + std::string(to_string(r.kind)) + ", " +
         std::string(to_string(r.mode)) + ": widths (" + format_readable(r.old_l1) + ", " +
         format_readable(r.old_l2) + ") → (" + format_readable(r.new_l1) + ", " +
         format_readable(r.new_l2) + ")";
}


namespace {

// Six significant digits: the text report is read by people (the JSON form keeps every digit).

// What a channel is made of, as the report names it: its curve label, with the interpolations
// its keys chose (a key-form channel).
std::string curve_text(const Channel& c, const ChannelCheck& verdict) {
  std::string text(curve_label(c));
  for (std::size_t i = 0; i < verdict.interpolations.size(); ++i) {
    text += i == 0 ? " (" : ", ";
    text += interpolation_name(verdict.interpolations[i]);
  }
  return verdict.interpolations.empty() ? text : text + ")";
}

std::string point_text(glm::dvec2 p) {
  return "(" + format_readable(p.x) + ", " + format_readable(p.y) + ")";
}

// `loop` is the command's --loop / --no-loop: a loop turned off is said, so that the reader
// knows the seam was not checked on purpose. A file of another tool has its notes (what reading
// it approximated or assumed: SceneLoad::notes) and its reader's warnings after the first line.
void print_text(const CheckReport& report, std::optional<bool> loop, const LoadedScene& scene) {
  const std::size_t count = report.channels.size();
  std::cout << (report.name.empty() ? std::string("scene") : '"' + report.name + '"') << ": "
            << count << " channel" << (count == 1 ? "" : "s") << ", duration "
            << format_readable(report.duration) << " s, " << format_readable(report.fps) << " fps"
            << (report.loop     ? ", played as a loop"
                : loop == false ? ", not played as a loop (--no-loop)"
                                : "")
            << '\n';
  for (const std::string& note : scene.notes) std::cout << "  note: " << note << '\n';
  for (const SceneError& w : scene.warnings) std::cout << "  " << w.message << '\n';
  for (const ChannelCheck& verdict : report.channels) {
    const Channel& c = *verdict.channel;
    const PointCount n = point_count(c);
    std::cout << "  " << c.name() << ": " << curve_text(c, verdict) << ", " << n.count
              << (n.control_points ? (n.count == 1 ? " control point" : " control points")
                                   : (n.count == 1 ? " key" : " keys"))
              << ", t in [" << format_readable(c.start()) << ", " << format_readable(c.end())
              << "]";
    if (c.wraps()) {
      std::cout << ", wraps with period " << format_readable(c.period());
    } else {
      std::cout << ", pre " << to_string(c.pre()) << ", post " << to_string(c.post());
    }
    std::cout << '\n';
    if (!verdict.warning.empty()) std::cout << "    warning: " << verdict.warning << '\n';
    if (const SeamReport* seam = verdict.seam ? &*verdict.seam : nullptr) {
      std::cout << "    seam: " << to_string(seam->continuity) << " (jumps: value "
                << format_readable(seam->value_jump) << ", slope "
                << format_readable(seam->slope_jump) << ", curvature "
                << format_readable(seam->curvature_jump) << ")";
      if (verdict.pops()) std::cout << "  <- pops";
      if (verdict.kinks()) std::cout << "  <- kinks";
      std::cout << '\n';
    }
    for (const HeldStretch& h : verdict.held) {
      std::cout << "    held: t in [" << format_readable(h.t0) << ", " << format_readable(h.t1)
                << "] at " << format_readable(h.value) << '\n';
    }
    for (const ValueJump& j : verdict.jumps) {
      std::cout << "    jump " << (j.after ? "right after" : "at")
                << " t = " << format_readable(j.t) << ": value " << format_readable(j.from) << " → "
                << format_readable(j.to) << '\n';
    }
    for (const Repair& r : c.repairs()) std::cout << "    repair: " << repair_text(r) << '\n';
    if (const auto& key = c.dropped_closing_key()) {
      std::cout << "    dropped closing key " << point_text(*key)
                << " (it repeats the first key one period later)\n";
    }
  }
  for (const SignFlip& f : report.sign_flips) {
    std::cout << "  sign flip: " << f.track << " between keys " << f.key - 1 << " and " << f.key
              << " (t = " << format_readable(f.t)
              << "): q and -q are the same rotation, not a pop\n";
  }
  const std::size_t pops = report.pops, kinks = report.kinks, repairs = report.repairs;
  const bool strict = report.strict;
  if (report.ok) {
    std::cout << "ok";
    if (report.loop) std::cout << ": the loop has no pop";
    if (report.loop && kinks) std::cout << " (" << kinks << " channel(s) kink at the seam)";
    if (repairs) std::cout << "; " << repairs << " repair(s) made";
    std::cout << '\n';
  } else {
    std::cout << "not ok:";
    if (pops) std::cout << ' ' << pops << " channel(s) pop at the loop seam";
    if (strict && kinks)
      std::cout << (pops ? ";" : "") << ' ' << kinks
                << " channel(s) kink at the loop seam (--strict)";
    if (strict && repairs)
      std::cout << ((pops || kinks) ? ";" : "") << ' ' << repairs << " repair(s) made (--strict)";
    std::cout << '\n';
  }
}

// The JSON report of one scene (one animation of a glTF file), without a final newline; a
// file read through assimp adds "notes" and "read_warnings" (assimp's), arrays of strings.
std::string json_report(const CheckReport& report, const LoadedScene& scene) {
  std::string text = "{\"ok\": ";
  text += report.ok ? "true" : "false";
  text += ", \"name\": " + json_string(report.name) +
          ", \"duration\": " + format_number(report.duration) +
          ", \"fps\": " + format_number(report.fps) +
          ", \"loop\": " + (report.loop ? "true" : "false") + ",\n \"channels\": [";
  for (std::size_t i = 0; i < report.channels.size(); ++i) {
    const ChannelCheck& verdict = report.channels[i];
    const Channel& c = *verdict.channel;
    text += i ? ",\n  " : "\n  ";
    text += "{\"name\": " + json_string(c.name()) + ", \"curve\": " + json_string(curve_label(c)) +
            (point_count(c).control_points ? ", \"control_points\": " : ", \"keys\": ") +
            std::to_string(point_count(c).count) + ", \"start\": " + format_number(c.start()) +
            ", \"end\": " + format_number(c.end()) +
            ", \"wraps\": " + (c.wraps() ? "true" : "false");
    if (!c.wraps()) {
      text += ", \"pre\": " + json_string(to_string(c.pre())) +
              ", \"post\": " + json_string(to_string(c.post()));
    }
    text += ", \"interpolations\": [";
    for (std::size_t k = 0; k < verdict.interpolations.size(); ++k) {
      text += (k ? ", " : "") + json_string(interpolation_name(verdict.interpolations[k]));
    }
    text += "], \"held\": [";
    for (std::size_t k = 0; k < verdict.held.size(); ++k) {
      const HeldStretch& h = verdict.held[k];
      text += std::string(k ? ", " : "") + "{\"t0\": " + format_number(h.t0) +
              ", \"t1\": " + format_number(h.t1) + ", \"value\": " + format_number(h.value) + "}";
    }
    text += "], \"repairs\": [";
    bool first = true;
    for (const Repair& r : c.repairs()) {
      text += first ? "" : ", ";
      first = false;
      text += "{\"segment\": " + std::to_string(r.segment) +
              ", \"kind\": " + json_string(to_string(r.kind)) +
              ", \"mode\": " + json_string(to_string(r.mode)) + ", \"old\": [" +
              format_number(r.old_l1) + ", " + format_number(r.old_l2) + "], \"new\": [" +
              format_number(r.new_l1) + ", " + format_number(r.new_l2) + "]}";
    }
    text += "], \"jumps\": [";
    first = true;
    for (const ValueJump& j : verdict.jumps) {
      text += first ? "" : ", ";
      first = false;
      text += "{\"t\": " + format_number(j.t) + ", \"from\": " + format_number(j.from) +
              ", \"to\": " + format_number(j.to) + ", \"after\": " + (j.after ? "true" : "false") +
              "}";
    }
    text += "], \"dropped_closing_key\": ";
    if (const auto& key = c.dropped_closing_key()) {
      text += "[" + format_number(key->x) + ", " + format_number(key->y) + "]";
    } else {
      text += "null";
    }
    if (const auto& seam = verdict.seam) {
      text += ", \"seam\": {\"continuity\": " + json_string(to_string(seam->continuity)) +
              ", \"value_jump\": " + format_number(seam->value_jump) +
              ", \"slope_jump\": " + format_number(seam->slope_jump) +
              ", \"curvature_jump\": " + format_number(seam->curvature_jump) + "}";
    }
    text += "}";
  }
  text += "],\n \"sign_flips\": [";
  for (std::size_t i = 0; i < report.sign_flips.size(); ++i) {
    const SignFlip& f = report.sign_flips[i];
    text += std::string(i ? ", " : "") + "{\"track\": " + json_string(f.track) + ", \"keys\": [" +
            std::to_string(f.key - 1) + ", " + std::to_string(f.key) +
            "], \"t\": " + format_number(f.t) + "}";
  }
  text += "],\n \"warnings\": [";
  bool first_warning = true;
  for (std::size_t i = 0; i < report.channels.size(); ++i) {
    const ChannelCheck& verdict = report.channels[i];
    if (verdict.warning.empty()) continue;
    text += first_warning ? "\n  " : ",\n  ";
    first_warning = false;
    text += "{\"channel\": " + json_string(verdict.channel->name()) +
            ", \"pointer\": " + json_string("/channels/" + std::to_string(i)) +
            ", \"message\": " + json_string(verdict.warning) + "}";
  }
  text += "]";
  const auto strings = [&](std::string_view key, const auto& items, const auto& text_of) {
    if (items.empty()) return;
    text += ",\n \"" + std::string(key) + "\": [";
    for (std::size_t i = 0; i < items.size(); ++i) {
      text += (i ? ",\n  " : "\n  ") + json_string(text_of(items[i]));
    }
    text += "]";
  };
  strings("notes", scene.notes, [](const std::string& n) { return n; });
  strings("read_warnings", scene.warnings, [](const SceneError& w) { return w.message; });
  text += "}";
  return text;
}

// The report of an invalid scene: its errors, located where the loader could (line and column
// in the text, or a JSON pointer to the member; null and "" where not).
void print_json_errors(const std::vector<SceneError>& errors) {
  std::string text = "{\"ok\": false, \"valid\": false, \"errors\": [";
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const SceneError& e = errors[i];
    text += i ? ",\n  " : "\n  ";
    text += "{\"file\": " + json_string(e.file) +
            ", \"line\": " + (e.line > 0 ? std::to_string(e.line) : std::string("null")) +
            ", \"column\": " + (e.line > 0 ? std::to_string(e.column) : std::string("null")) +
            ", \"pointer\": " + json_string(e.pointer) +
            ", \"message\": " + json_string(e.message) + "}";
  }
  text += "]}\n";
  std::cout << text;
}

// One loaded scene and its report (which points into the scene's channels: the scene is
// held here, unmoved, for as long as the report is printed).
struct Checked {
  LoadedScene scene;
  CheckReport report;
  int status() const { return report.ok ? kExitOk : kExitPop; }
};

std::unique_ptr<Checked> check_loaded(LoadedScene scene, const CheckOptions& o) {
  auto out = std::make_unique<Checked>();
  out->scene = std::move(scene);
  out->report = check_scene(out->scene.scene, out->scene.channels, o.loop, o.strict);
  return out;
}

}  // namespace

// One scene, or every animation of a glTF file or a file read through assimp unless --animation
// names one (each reported in turn; in JSON {"ok", "animations": [report, …]}); the exit status
// is the worst of them.
int run_check(const CheckOptions& o) {
  std::vector<SceneError> errors;
  std::optional<LoadedScene> loaded = load_and_build(o.scene, o.gltf, &errors, false);
  if (!loaded) {
    if (o.format == "json") print_json_errors(errors);
    std::cout.flush();
    return kExitInvalid;
  }
  const std::size_t animations = loaded->animations.size();
  const bool every = o.gltf.animation.empty() && animations > 1 && o.scene != "-";
  if (o.gltf.animation.empty() && animations > 1 && o.scene == "-") {
    print_warning("standard input holds " + std::to_string(animations) +
                  " animations; checking the first (name the file to check every one, or "
                  "choose one with --animation)");
  }
  std::vector<std::unique_ptr<Checked>> checked;
  checked.push_back(check_loaded(std::move(*loaded), o));
  for (std::size_t k = 1; every && k < animations; ++k) {
    CheckOptions one = o;
    one.gltf.animation = std::to_string(k);
    std::optional<LoadedScene> next = load_and_build(o.scene, one.gltf, &errors, false);
    if (!next) {
      if (o.format == "json") print_json_errors(errors);
      std::cout.flush();
      return kExitInvalid;
    }
    checked.push_back(check_loaded(std::move(*next), o));
  }
  int status = kExitOk;
  for (const auto& c : checked) status = std::max(status, c->status());
  if (o.format == "json") {
    if (!every) {
      std::cout << json_report(checked[0]->report, checked[0]->scene) << '\n';
    } else {
      std::string text =
          std::string("{\"ok\": ") + (status == kExitOk ? "true" : "false") + ", \"animations\": [";
      for (std::size_t k = 0; k < checked.size(); ++k) {
        text += (k ? ",\n" : "\n") + json_report(checked[k]->report, checked[k]->scene);
      }
      std::cout << text << "]}\n";
    }
  } else {
    for (std::size_t k = 0; k < checked.size(); ++k) {
      if (every) {
        std::cout << (k ? "\n" : "") << "animation " << k << " of " << animations << ":\n";
      }
      print_text(checked[k]->report, o.loop, checked[k]->scene);
    }
  }
  std::cout.flush();
  return std::cout ? status : kExitInvalid;
}

}  // namespace animcurve::cli
