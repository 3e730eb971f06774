// `animcurve eval`: the channels of a scene at frames or given times, as CSV or JSON: their exact
// double-precision values (Channel::value), or with --runtime what the float runtime Sampler
// returns. Every number is the shortest text that reads back to the same double (or float).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <string>
#include <unordered_map>

#include <animcurve/channels/sampler.hpp>

#include "cli.hpp"

namespace animcurve::cli {

namespace {

// Bounds that keep a mistyped --fps from turning into minutes of output or gigabytes of memory.
constexpr double kMaxFrames = 1e7;
constexpr double kMaxValues = 2e7;

// A count as a whole number while doubles hold it exactly.
std::string count_text(double n) {
  return n < 0x1p53 ? std::to_string(static_cast<long long>(n)) : format_number(n);
}

// The frames k/fps from start to end, both ends included (end when it falls on a frame,
// allowing for the rounding of (end − start)·fps: 1e-9 of the span, but never more than a
// thousandth of a frame, so that a long range gains no frame past its end).
std::optional<std::vector<double>> frame_times(double start, double end, double fps) {
  const double span = (end - start) * fps;
  const double tolerance = std::min(1e-9 * std::max(1.0, std::abs(span)), 1e-3);
  const double last = std::floor(span + tolerance);
  if (!(last + 1 <= kMaxFrames)) {
    print_error("--start " + format_number(start) + " to --end " + format_number(end) + " at " +
                format_number(fps) + " fps is " + count_text(last + 1) + " frames; at most " +
                count_text(kMaxFrames) + " (lower --fps or narrow the range)");
    return std::nullopt;
  }
  std::vector<double> times;
  const auto count = static_cast<std::size_t>(last) + 1;
  times.reserve(count);
  for (std::size_t k = 0; k < count; ++k) times.push_back(start + static_cast<double>(k) / fps);
  return times;
}

bool finite_option(const std::optional<double>& value, const char* name) {
  if (value && !std::isfinite(*value)) {
    print_error(std::string(name) + " must be a finite number");
    return false;
  }
  return true;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

int run_eval(const EvalOptions& o) {
  if (!finite_option(o.fps, "--fps") || !finite_option(o.start, "--start") ||
      !finite_option(o.end, "--end")) {
    return kExitInvalid;
  }
  if (o.fps && !(*o.fps > 0)) {
    print_error("--fps must be > 0 (got " + format_number(*o.fps) + ")");
    return kExitInvalid;
  }
  if (o.times_given && (o.start || o.end || o.fps)) {
    print_error("--times cannot be combined with --start, --end or --fps");
    return kExitInvalid;
  }
  for (double t : o.times) {
    if (!std::isfinite(t)) {
      print_error("--times must be finite numbers (got " + format_number(t) + ")");
      return kExitInvalid;
    }
  }
  if (o.times_given && o.times.empty()) {
    print_error("--times needs at least one time");
    return kExitInvalid;
  }

  // The output is checked and opened before any work: a path that cannot be written is
  // refused at once.
  Output out;
  if (!out.open(o.output, o.force)) return kExitInvalid;
  std::optional<SelectedScene> selected = load_selected(o.scene, o.channels);
  if (!selected) return kExitInvalid;
  const LoadedScene* loaded = &selected->scene;
  const std::vector<std::size_t>* picked = &selected->picked;

  std::vector<double> times = o.times;
  if (!o.times_given) {
    const double start = o.start.value_or(0.0);
    const double end = o.end.value_or(loaded->scene.duration);
    if (end < start) {
      print_error("--end " + format_number(end) + " is before --start " + format_number(start));
      return kExitInvalid;
    }
    std::optional<std::vector<double>> frames =
        frame_times(start, end, o.fps.value_or(loaded->scene.fps));
    if (!frames) return kExitInvalid;
    times = std::move(*frames);
  }
  const std::size_t width = picked->size();
  if (static_cast<double>(times.size()) * static_cast<double>(width) > kMaxValues) {
    print_error(std::to_string(times.size()) + " times × " + std::to_string(width) +
                " channels is more than " + format_number(kMaxValues) +
                " values; narrow the range or choose channels with --channels");
    return kExitInvalid;
  }

  // The runtime values, row-major: runtime[f * width + k] is channel picked[k] at times[f].
  // The exact values need no table: each is evaluated where it is printed.
  std::vector<float> runtime;
  // A value beyond float's range cannot come from the runtime sampler; the double value is
  // printed in its place rather than an infinity.
  std::unordered_map<std::size_t, double> beyond_float;
  if (o.runtime) {
    // The Sampler of the chosen channels only: one it refuses (beyond float's range) is an
    // error naming it, whichever other channels the scene has.
    std::vector<Channel> chosen;
    chosen.reserve(width);
    for (const std::size_t index : *picked) chosen.push_back(loaded->channels[index]);
    Sampler sampler;
    try {
      sampler = Sampler(chosen);
    } catch (const SamplerRangeError& e) {
      for (const SamplerRefusal& r : e.refused()) {
        print_error("--runtime: the float runtime cannot represent channel '" + r.name +
                    "' (/channels/" + std::to_string((*picked)[r.index]) + "): " + r.reason +
                    "; its exact values are printed without --runtime");
      }
      return kExitInvalid;
    }
    // Outside the domain where the bound holds the values are still printed, never silently.
    if (sampler.fit_error() > Sampler::kAccuracyBound) {
      std::cerr << "animcurve: warning: --runtime: the float runtime misses the exact values by "
                   "up to "
                << format_readable(sampler.fit_error())
                << " of (1 + the value range) here, beyond its bound of 1e-05 (times too large "
                   "for their key spacing: see 'animcurve check'); the exact values are printed "
                   "without --runtime\n";
    }
    SamplerCursor cursor = sampler.make_cursor();
    runtime.resize(times.size() * width);
    for (std::size_t f = 0; f < times.size(); ++f) {
      std::span<float> row(runtime.data() + f * width, width);
      sampler.sample(times[f], cursor, row);
      for (std::size_t k = 0; k < width; ++k) {
        // Saturated at float's largest magnitude: the exact value lies beyond float's range.
        if (!(std::abs(row[k]) < std::numeric_limits<float>::max())) {
          beyond_float[f * width + k] = loaded->channels[(*picked)[k]].value(times[f]);
        }
      }
    }
  }
  auto value_text = [&](std::size_t f, std::size_t k) {
    if (!o.runtime) return format_number(loaded->channels[(*picked)[k]].value(times[f]));
    const std::size_t index = f * width + k;
    if (!beyond_float.empty()) {
      if (auto it = beyond_float.find(index); it != beyond_float.end()) {
        return format_number(it->second);
      }
    }
    return format_number(runtime[index]);
  };

  std::string text;
  if (o.format == "json") {
    text = "{\"times\": [";
    for (std::size_t f = 0; f < times.size(); ++f) {
      if (f) text += ", ";
      text += format_number(times[f]);
    }
    text += "],\n \"channels\": [";
    out.write(text);
    for (std::size_t k = 0; k < width; ++k) {
      text = k ? ",\n  " : "\n  ";
      text += "{\"name\": " + json_string(loaded->channels[(*picked)[k]].name()) +
              ", \"values\": [";
      for (std::size_t f = 0; f < times.size(); ++f) {
        if (f) text += ", ";
        text += value_text(f, k);
      }
      text += "]}";
      out.write(text);
    }
    out.write("]}\n");
  } else {
    text = "time";
    for (std::size_t k = 0; k < width; ++k) {
      text += ',' + csv_field(loaded->channels[(*picked)[k]].name());
    }
    out.write(text + '\n');
    for (std::size_t f = 0; f < times.size(); ++f) {
      text.clear();
      text += format_number(times[f]);
      for (std::size_t k = 0; k < width; ++k) {
        text += ',';
        text += value_text(f, k);
      }
      text += '\n';
      out.write(text);
    }
  }
  return out.commit() ? kExitOk : kExitInvalid;
}

}  // namespace animcurve::cli
