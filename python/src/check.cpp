// animcurve.check: the report of `animcurve check --format json` (io/check.hpp, check_scene) as
// a dict — what building each channel did (repairs, value jumps, a dropped closing key) and,
// for a loop, the seam.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <animcurve/channels/report.hpp>
#include <animcurve/engine/continuity.hpp>
#include <animcurve/io/check.hpp>

#include "common.hpp"

namespace animcurve::python {

namespace {

py::list jumps(const std::vector<ValueJump>& found) {
  py::list out;
  for (const ValueJump& j : found) {
    py::dict d;
    d["t"] = j.t;
    d["from"] = j.from;
    d["to"] = j.to;
    d["after"] = j.after;
    out.append(d);
  }
  return out;
}

py::dict channel_report(const ChannelCheck& findings) {
  const Channel& c = *findings.channel;
  const std::optional<SeamReport>& seam = findings.seam;
  py::dict d;
  d["name"] = c.name();
  d["curve"] = std::string(curve_label(c));
  // A b-spline's de Boor points are its control points (as `animcurve check` reports them).
  const PointCount points = point_count(c);
  d[points.control_points ? "control_points" : "keys"] = points.count;
  d["start"] = c.start();
  d["end"] = c.end();
  d["wraps"] = c.wraps();
  if (!c.wraps()) {
    d["pre"] = std::string(to_string(c.pre()));
    d["post"] = std::string(to_string(c.post()));
  }
  py::list interpolations;
  for (SegmentKind kind : findings.interpolations)
    interpolations.append(std::string(interpolation_name(kind)));
  d["interpolations"] = interpolations;
  py::list held;
  for (const HeldStretch& h : findings.held) {
    py::dict hd;
    hd["t0"] = h.t0;
    hd["t1"] = h.t1;
    hd["value"] = h.value;
    held.append(hd);
  }
  d["held"] = held;
  py::list repairs;
  for (const Repair& r : c.repairs()) {
    py::dict rd;
    rd["segment"] = r.segment;
    rd["kind"] = std::string(to_string(r.kind));
    rd["mode"] = std::string(to_string(r.mode));
    rd["old"] = py::list(py::make_tuple(r.old_l1, r.old_l2));
    rd["new"] = py::list(py::make_tuple(r.new_l1, r.new_l2));
    repairs.append(rd);
  }
  d["repairs"] = repairs;
  d["jumps"] = jumps(findings.jumps);
  if (const auto& key = c.dropped_closing_key()) {
    d["dropped_closing_key"] = py::list(py::make_tuple(key->x, key->y));
  } else {
    d["dropped_closing_key"] = py::none();
  }
  if (seam) {
    py::dict sd;
    sd["continuity"] = std::string(to_string(seam->continuity));
    sd["value_jump"] = seam->value_jump;
    sd["slope_jump"] = seam->slope_jump;
    sd["curvature_jump"] = seam->curvature_jump;
    d["seam"] = sd;
  }
  return d;
}

py::dict check(const PyScene& s, std::optional<bool> loop, bool strict) {
  const CheckReport report = check_scene(s.scene, *s.channels, loop, strict);
  py::dict out;
  out["ok"] = report.ok;
  out["name"] = report.name;
  out["duration"] = report.duration;
  out["fps"] = report.fps;
  out["loop"] = report.loop;
  py::list list;
  for (const ChannelCheck& c : report.channels) list.append(channel_report(c));
  out["channels"] = list;
  py::list flips;
  for (const SignFlip& f : report.sign_flips) {
    py::dict d;
    d["track"] = f.track;
    d["keys"] = py::list(py::make_tuple(f.key - 1, f.key));
    d["t"] = f.t;
    flips.append(d);
  }
  out["sign_flips"] = flips;
  py::list warnings;
  for (std::size_t i = 0; i < report.channels.size(); ++i) {
    const ChannelCheck& c = report.channels[i];
    if (c.warning.empty()) continue;
    py::dict w;
    w["channel"] = c.channel->name();
    w["pointer"] = "/channels/" + std::to_string(i);
    w["message"] = c.warning;
    warnings.append(w);
  }
  out["warnings"] = warnings;
  return out;
}

}  // namespace

void bind_check(py::module_& m) {
  m.def("check", &check, py::arg("scene"), py::arg("loop") = py::none(), py::arg("strict") = false,
        "The report of `animcurve check --format json` as a dict: ok, name, duration, fps, loop "
        "and per channel name, curve, keys (the count), start, end, wraps, pre and post (open "
        "channels), repairs, jumps, dropped_closing_key and, when played as a loop, seam "
        "(continuity and the value, slope and curvature jumps from t = duration to 0); "
        "sign_flips (track, keys [k - 1, k], t) where consecutive keys of a quaternion track "
        "lie on opposite hemispheres (q and -q are the same rotation, not a pop); and "
        "warnings (channel, pointer, message) where double precision resolves a channel's "
        "times coarsely. "
        "loop=None checks the seam when the scene loops, True or False decide; ok is False "
        "when a looping channel pops (with strict=True also a C0 seam or any repair).");
}

}  // namespace animcurve::python
