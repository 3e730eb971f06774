// `animcurve eval`: the channels of a scene at frames or given times, as CSV or JSON: their exact
// double-precision values (Channel::value), or with --runtime what the float runtime Sampler
// returns (compiled from the scene, or loaded from a baked file). Every number is the shortest text
// that reads back to the same double (or float).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <animcurve/channels/frames.hpp>
#include <animcurve/channels/sampler.hpp>
#include <animcurve/channels/track.hpp>

#include "cli.hpp"

namespace animcurve::cli {

namespace {

// Frames × channels: a bound that keeps a long range of many channels from turning into minutes
// of output or gigabytes of memory (the frames alone are bounded by kMaxFrames, frames.hpp).
constexpr double kMaxValues = 2e7;

// A count as a whole number while doubles hold it exactly.
std::string count_text(double n) {
  return n < 0x1p53 ? std::to_string(static_cast<long long>(n)) : format_number(n);
}

// The frames of [start, end] at fps (frames.hpp), refused beyond kMaxFrames.
std::optional<std::vector<double>> frames_of(double start, double end, double fps) {
  const double count = frame_count(start, end, fps);
  if (!(count <= kMaxFrames)) {
    print_error("--start " + format_number(start) + " to --end " + format_number(end) + " at " +
                format_number(fps) + " fps is " + count_text(count) + " frames; at most " +
                count_text(kMaxFrames) + " (lower --fps or narrow the range)");
    return std::nullopt;
  }
  return frame_times(start, end, fps);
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

// The times to evaluate at: --times, or the frames from --start (0) to --end (the duration) at
// --fps (the scene's); nothing after saying why.
std::optional<std::vector<double>> eval_times(const EvalOptions& o, double duration, double fps) {
  if (o.times_given) return o.times;
  const double start = o.start.value_or(0.0);
  const double end = o.end.value_or(duration);
  if (end < start) {
    print_error("--end " + format_number(end) + " is before --start " + format_number(start));
    return std::nullopt;
  }
  return frames_of(start, end, o.fps.value_or(fps));
}

SamplerKernel kernel_of(const std::string& name) {
  return name == "avx512"     ? SamplerKernel::avx512
         : name == "avx2"     ? SamplerKernel::avx2
         : name == "portable" ? SamplerKernel::portable
                              : SamplerKernel::automatic;
}

// eval --runtime of a baked Sampler: its channels (or --channels, by the names it holds) at the
// times, as the loaded Sampler gives them.
int eval_baked(const EvalOptions& o, bool json, Output& out) {
  const std::string file = file_label(o.scene);
  std::optional<std::vector<std::byte>> bytes = read_baked_file(o.scene);
  if (!bytes) return kExitInvalid;
  Sampler sampler;
  try {
    sampler = Sampler::load(*bytes, kernel_of(o.kernel));
  } catch (const SamplerBlobError& e) {
    print_error(file + ": " + e.what());
    return kExitInvalid;
  } catch (const std::invalid_argument& e) {
    print_error(std::string("--kernel ") + o.kernel + ": " + e.what() +
                " (on the command line: --kernel auto)");
    return kExitInvalid;
  }
  const BakeInfo& info = sampler.info();
  const std::size_t n = sampler.channel_count();
  std::vector<std::string> names = info.channel_names;
  if (names.empty()) {
    for (std::size_t c = 0; c < n; ++c) names.push_back("channel " + std::to_string(c));
  }
  std::vector<std::size_t> picked;
  for (const std::string& name : o.channels) {
    const auto at = std::find(names.begin(), names.end(), name);
    if (at == names.end()) {
      std::vector<std::string_view> all(names.begin(), names.end());
      const std::string_view best = closest_name(name, all);
      print_error(file + ": the baked file has no channel '" + name + "'" +
                  (best.empty() ? std::string() : "; did you mean '" + std::string(best) + "'?"));
      return kExitInvalid;
    }
    picked.push_back(static_cast<std::size_t>(at - names.begin()));
  }
  if (o.channels.empty()) {
    for (std::size_t c = 0; c < n; ++c) picked.push_back(c);
  }
  if (!o.times_given && !o.fps && !(info.fps > 0.0)) {
    print_error(file + ": the baked file gives no fps: choose --fps or --times");
    return kExitInvalid;
  }
  std::optional<std::vector<double>> times = eval_times(o, info.duration, info.fps);
  if (!times) return kExitInvalid;
  if (static_cast<double>(times->size()) * static_cast<double>(picked.size()) > kMaxValues) {
    print_error(std::to_string(times->size()) + " times × " + std::to_string(picked.size()) +
                " channels is more than " + format_number(kMaxValues) +
                " values; narrow the range or choose channels with --channels");
    return kExitInvalid;
  }
  // Every channel of a frame at once (so that quaternion tracks come normalised), then the
  // picked ones: values[f * width + k] is channel picked[k] at times[f].
  const std::size_t width = picked.size();
  std::vector<float> values(times->size() * width), row(n);
  // Isolated times (--times) by the stateless seek; a range of frames plays through a cursor.
  SamplerCursor cursor = sampler.make_cursor();
  for (std::size_t f = 0; f < times->size(); ++f) {
    if (o.times_given)
      sampler.sample((*times)[f], row);
    else
      sampler.sample((*times)[f], cursor, row);
    for (std::size_t k = 0; k < width; ++k) values[f * width + k] = row[picked[k]];
  }
  std::string text;
  if (json) {
    text = "{\"times\": [";
    for (std::size_t f = 0; f < times->size(); ++f) {
      if (f) text += ", ";
      text += format_number((*times)[f]);
    }
    text += "],\n \"channels\": [";
    for (std::size_t k = 0; k < picked.size(); ++k) {
      text += k ? ",\n  " : "\n  ";
      text += "{\"name\": " + json_string(names[picked[k]]) + ", \"values\": [";
      for (std::size_t f = 0; f < times->size(); ++f) {
        if (f) text += ", ";
        text += format_number(values[f * width + k]);
      }
      text += "]}";
      out.write(text);
      text.clear();
    }
    out.write(text + "]}\n");
  } else {
    text = "time";
    for (const std::size_t c : picked) text += ',' + csv_field(names[c]);
    out.write(text + '\n');
    for (std::size_t f = 0; f < times->size(); ++f) {
      text = format_number((*times)[f]);
      for (std::size_t k = 0; k < width; ++k) {
        text += ',';
        text += format_number(values[f * width + k]);
      }
      text += '\n';
      out.write(text);
    }
  }
  return out.commit() ? kExitOk : kExitInvalid;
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
  static constexpr std::string_view kCsv[] = {".csv"}, kJson[] = {".json"};
  static constexpr OutputFormat kFormats[] = {{"csv", "CSV", kCsv}, {"json", "JSON", kJson}};
  const std::optional<std::string_view> format = choose_output_format(
      "eval", o.output, kFormats, o.format_given ? std::string_view(o.format) : std::string_view());
  if (!format) return kExitInvalid;
  const bool json = *format == "json";
  Output out;
  if (!out.open(o.output, o.force)) return kExitInvalid;
  // A baked Sampler holds runtime data only: without --runtime load_selected refuses it.
  if (o.runtime && is_baked_file(o.scene)) return eval_baked(o, json, out);
  std::optional<SelectedScene> selected = load_selected(o.scene, o.gltf, o.channels);
  if (!selected) return kExitInvalid;
  const LoadedScene* loaded = &selected->scene;
  const std::vector<std::size_t>* picked = &selected->picked;
  const std::vector<Track>& tracks = loaded->scene.tracks;

  std::optional<std::vector<double>> resolved =
      eval_times(o, loaded->scene.duration, loaded->scene.fps);
  if (!resolved) return kExitInvalid;
  const std::vector<double> times = std::move(*resolved);
  const std::size_t width = picked->size();
  if (static_cast<double>(times.size()) * static_cast<double>(width) > kMaxValues) {
    print_error(std::to_string(times.size()) + " times × " + std::to_string(width) +
                " channels is more than " + format_number(kMaxValues) +
                " values; narrow the range or choose channels with --channels");
    return kExitInvalid;
  }

  // The quaternion track of each picked column, if any: its exact values come normalised
  // from evaluate_track, and the Sampler gets the whole track so that it normalises it.
  std::vector<const Track*> rotation(width, nullptr);
  for (std::size_t k = 0; k < width; ++k) {
    const Track* t = track_of(tracks, (*picked)[k]);
    if (t != nullptr && t->type == ValueType::quat) rotation[k] = t;
  }

  // The runtime values, row-major: runtime[f * stride + column[k]] is channel picked[k] at
  // times[f]. The exact values need no table: each is evaluated where it is printed.
  std::vector<float> runtime;
  std::vector<std::size_t> column(width);
  std::size_t stride = width;
  // A value beyond float's range cannot come from the runtime sampler; the double value is
  // printed in its place rather than an infinity.
  std::unordered_map<std::size_t, double> beyond_float;
  if (o.runtime) {
    // The Sampler of the chosen channels only: one it refuses (beyond float's range) is an
    // error naming it, whichever other channels the scene has. A quaternion track is given
    // whole (all four components, consecutive), even when only some are printed, so that the
    // Sampler normalises it.
    std::vector<Channel> chosen;
    std::vector<std::size_t> chosen_index;  // the scene channel of each chosen channel
    std::vector<Track> chosen_tracks;
    chosen.reserve(width);
    for (std::size_t k = 0; k < width; ++k) {
      const std::size_t index = (*picked)[k];
      const auto at = std::find(chosen_index.begin(), chosen_index.end(), index);
      if (at != chosen_index.end()) {
        column[k] = static_cast<std::size_t>(at - chosen_index.begin());
        continue;
      }
      if (rotation[k] != nullptr) {
        const Track& t = *rotation[k];
        chosen_tracks.push_back({t.name, t.type, chosen.size()});
        column[k] = chosen.size() + (index - t.first);
        for (std::size_t c = 0; c < component_count(t.type); ++c) {
          chosen.push_back(loaded->channels[t.first + c]);
          chosen_index.push_back(t.first + c);
        }
        continue;
      }
      column[k] = chosen.size();
      chosen.push_back(loaded->channels[index]);
      chosen_index.push_back(index);
    }
    stride = chosen.size();
    Sampler sampler;
    SamplerSettings settings;
    settings.kernel = kernel_of(o.kernel);
    try {
      sampler = SamplerBuilder::build(chosen, chosen_tracks, settings);
    } catch (const SamplerRangeError& e) {
      for (const SamplerRefusal& r : e.refused()) {
        print_error("--runtime: the float runtime cannot represent channel '" + r.name +
                    "' (/channels/" + std::to_string(chosen_index[r.index]) + "): " + r.reason +
                    "; its exact values are printed without --runtime");
      }
      return kExitInvalid;
    } catch (const std::invalid_argument& e) {
      // A kernel this CPU lacks.
      print_error(std::string("--kernel ") + o.kernel + ": " + e.what() +
                  " (on the command line: --kernel auto)");
      return kExitInvalid;
    }
    // Outside the domain where the bound holds the values are still printed, never silently.
    if (sampler.fit_error() > Sampler::kDefaultTolerance) {
      std::cerr << "animcurve: warning: --runtime: the float runtime misses the exact values by "
                   "up to "
                << format_readable(sampler.fit_error())
                << " of (1 + the value range) here, beyond its bound of 1e-05 (times too large "
                   "for their key spacing: see 'animcurve check'); the exact values are printed "
                   "without --runtime\n";
    }
    // Isolated times (--times) by the stateless seek; a range of frames plays through a cursor.
    SamplerCursor cursor = sampler.make_cursor();
    runtime.resize(times.size() * stride);
    for (std::size_t f = 0; f < times.size(); ++f) {
      std::span<float> row(runtime.data() + f * stride, stride);
      if (o.times_given)
        sampler.sample(times[f], row);
      else
        sampler.sample(times[f], cursor, row);
      for (std::size_t k = 0; k < width; ++k) {
        // Saturated at float's largest magnitude: the exact value lies beyond float's range.
        if (!(std::abs(row[column[k]]) < std::numeric_limits<float>::max())) {
          beyond_float[f * width + k] = loaded->channels[(*picked)[k]].value(times[f]);
        }
      }
    }
  }
  // The exact value of column k at times[f]: a quaternion's component normalised (the
  // whole quaternion is evaluated once per time and track, for its columns printed in a row).
  const Track* cached_track = nullptr;
  std::size_t cached_f = 0;
  glm::dvec4 cached{};
  auto exact = [&](std::size_t f, std::size_t k) {
    if (rotation[k] == nullptr) return loaded->channels[(*picked)[k]].value(times[f]);
    if (cached_track != rotation[k] || cached_f != f) {
      cached = evaluate_track(loaded->channels, *rotation[k], times[f]);
      cached_track = rotation[k];
      cached_f = f;
    }
    return cached[static_cast<glm::length_t>((*picked)[k] - rotation[k]->first)];
  };
  auto value_text = [&](std::size_t f, std::size_t k) {
    if (!o.runtime) return format_number(exact(f, k));
    if (!beyond_float.empty()) {
      if (auto it = beyond_float.find(f * width + k); it != beyond_float.end()) {
        return format_number(it->second);
      }
    }
    return format_number(runtime[f * stride + column[k]]);
  };

  std::string text;
  if (json) {
    text = "{\"times\": [";
    for (std::size_t f = 0; f < times.size(); ++f) {
      if (f) text += ", ";
      text += format_number(times[f]);
    }
    text += "],\n \"channels\": [";
    out.write(text);
    // A whole track is one entry with its type and one array of components per time.
    const std::vector<OutputGroup> groups = output_groups(*picked, tracks);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const OutputGroup& group = groups[g];
      text = g ? ",\n  " : "\n  ";
      if (group.track == nullptr) {
        text += "{\"name\": " + json_string(loaded->channels[(*picked)[group.begin]].name()) +
                ", \"values\": [";
      } else {
        text += "{\"name\": " + json_string(group.track->name) +
                ", \"type\": " + json_string(to_string(group.track->type)) + ", \"values\": [";
      }
      for (std::size_t f = 0; f < times.size(); ++f) {
        if (f) text += ", ";
        if (group.track == nullptr) {
          text += value_text(f, group.begin);
          continue;
        }
        text += '[';
        for (std::size_t c = 0; c < group.count; ++c) {
          if (c) text += ", ";
          text += value_text(f, group.begin + c);
        }
        text += ']';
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
