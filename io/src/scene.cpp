// Scene errors, building a scene's channels (Channel::build checks the curve semantics of
// each spec; its channel-relative pointers get the channel's "/channels/N" prefix here), the
// file label, and the units read from "extras".
#include <animcurve/io/scene.hpp>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <new>
#include <utility>

#include <nlohmann/json.hpp>

#include "error_sink.hpp"

namespace animcurve {

std::string SceneError::format() const {
  if (line > 0) {
    return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
  }
  if (!pointer.empty()) return file + ": " + pointer + ": " + message;
  return file + ": " + message;
}

namespace detail {

std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if (c < 0x80) return 1;
  if ((c >> 5) == 0x6) {
    n = 2;
    cp = c & 0x1Fu;
  } else if ((c >> 4) == 0xE) {
    n = 3;
    cp = c & 0x0Fu;
  } else if ((c >> 3) == 0x1E) {
    n = 4;
    cp = c & 0x07u;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3Fu);
  }
  constexpr std::uint32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < smallest[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

std::string printable(std::string_view text) {
  static constexpr char hex[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0 || c < 0x20 || c == 0x7F) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 0xF];
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

bool ErrorSink::admit() {
  ++count_;
  if (stopped_) return false;
  if (errors_.size() >= max_errors_) {
    errors_.push_back({ErrorKind::limit, file_, 0, 0, "",
                       "stopping after " + std::to_string(max_errors_) +
                           " errors (LoadLimits::max_errors); fix these and load again"});
    stopped_ = true;
    return false;
  }
  return true;
}

void ErrorSink::at(ErrorKind kind, std::string_view pointer, std::string_view message) {
  if (admit()) errors_.push_back({kind, file_, 0, 0, printable(pointer), printable(message)});
}

void ErrorSink::at_line(ErrorKind kind, std::size_t line, std::size_t column,
                        std::string_view message) {
  if (admit()) errors_.push_back({kind, file_, line, column, "", printable(message)});
}

}  // namespace detail

namespace {

// Where each spec of a scene stands in its file: the index of the channel object (a track's
// components share their track's) and the component (-1 for a scalar channel), as save_scene
// writes the scene. Tracks that do not fit the specs are ignored here (prepare_tracks reports
// them).
struct FilePlace {
  std::size_t channel = 0;
  int component = -1;
};
std::vector<FilePlace> file_places(const Scene& scene) {
  std::vector<const Track*> starting(scene.channels.size(), nullptr);
  for (const Track& t : scene.tracks) {
    if (t.type != ValueType::scalar && t.first < scene.channels.size() &&
        component_count(t.type) <= scene.channels.size() - t.first) {
      starting[t.first] = &t;
    }
  }
  std::vector<FilePlace> places(scene.channels.size());
  std::size_t file = 0;
  for (std::size_t i = 0; i < scene.channels.size(); ++file) {
    const std::size_t n = starting[i] != nullptr ? component_count(starting[i]->type) : 1;
    for (std::size_t c = 0; c < n; ++c) {
      places[i + c] = {file, n > 1 ? static_cast<int>(c) : -1};
    }
    i += n;
  }
  return places;
}

bool ends_with(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}

// A component spec's error as the file locates it: the channel object's pointer, and the
// component's element of an array value ("/keys/3/v" → "/keys/3/v/1").
std::string file_pointer(const FilePlace& place, const std::string& where) {
  std::string out = "/channels/" + std::to_string(place.channel) + where;
  if (place.component >= 0 &&
      (ends_with(where, "/v") || ends_with(where, "/v_in") || ends_with(where, "/slope"))) {
    out += "/" + std::to_string(place.component);
  }
  return out;
}

// prepare_tracks locates its errors as "/channels/K..." with K a spec index: K becomes the
// index of the channel object in the file.
std::string track_pointer(const std::vector<FilePlace>& places, const std::string& where) {
  constexpr std::string_view head = "/channels/";
  if (where.compare(0, head.size(), head) != 0) return where;
  std::size_t end = head.size();
  std::size_t k = 0;
  while (end < where.size() && where[end] >= '0' && where[end] <= '9' && k < places.size()) {
    k = k * 10 + static_cast<std::size_t>(where[end] - '0');
    ++end;
  }
  if (end == head.size() || k >= places.size()) return where;
  return "/channels/" + std::to_string(places[k].channel) + where.substr(end);
}

}  // namespace

SceneChannels build_channels(const Scene& scene, std::string_view file, const LoadLimits& limits) {
  SceneChannels out;
  detail::ErrorSink sink(out.errors, file, limits.max_errors);
  try {
    std::vector<ChannelSpec> specs = scene.channels;
    for (ChannelSpec& spec : specs) apply_scene_timing(scene, spec);
    const std::vector<FilePlace> places = file_places(scene);
    const std::vector<SpecError> track_errors = prepare_tracks(specs, scene.tracks);
    for (const SpecError& e : track_errors) {
      sink.at(e.kind, track_pointer(places, e.where), e.message);
    }
    std::vector<Channel> built;
    built.reserve(specs.size());
    // A track's components often fail alike (a key time out of order): each message once.
    std::vector<std::pair<std::string, std::string>> reported;
    for (std::size_t i = 0; i < specs.size() && !sink.stopped() && track_errors.empty(); ++i) {
      if (places[i].component <= 0) reported.clear();
      ChannelBuild build = Channel::build(specs[i]);
      for (const SpecError& e : build.errors) {
        std::pair<std::string, std::string> error{file_pointer(places[i], e.where), e.message};
        if (std::find(reported.begin(), reported.end(), error) != reported.end()) continue;
        sink.at(e.kind, error.first, error.second);
        reported.push_back(std::move(error));
      }
      if (build.ok()) built.push_back(std::move(*build.channel));
    }
    if (sink.count() == 0) out.channels = std::move(built);
  } catch (const std::bad_alloc&) {
    throw;  // out of memory is the caller's to report, as what it is
  } catch (const std::exception& e) {
    // Only a size beyond what a container can hold (std::length_error) can get here; the
    // scene is refused rather than half built.
    out.channels.clear();
    out.errors.push_back({ErrorKind::limit, std::string(file), 0, 0, "",
                          std::string("cannot build the channels: ") + e.what()});
  }
  return out;
}

void apply_scene_timing(const Scene& scene, ChannelSpec& spec) {
  spec.period = scene.duration;
  spec.fps = scene.fps;
}

std::string file_label(std::string_view path) {
  return path == "-" ? std::string("<stdin>") : std::string(path);
}

std::string channel_unit(const Scene& scene, std::string_view channel_name) {
  if (scene.extras.empty()) return {};
  const nlohmann::json extras = nlohmann::json::parse(scene.extras, nullptr, false);
  if (!extras.is_object()) return {};
  const auto units = extras.find("units");
  if (units == extras.end() || !units->is_object()) return {};
  const std::size_t dot = channel_name.rfind('.');
  const std::string_view attribute =
      dot == std::string_view::npos ? channel_name : channel_name.substr(dot + 1);
  std::string unit;
  std::size_t best = 0;
  bool found = false;
  for (const auto& [key, value] : units->items()) {
    if (!value.is_string() || !attribute.starts_with(key)) continue;
    if (!found || key.size() > best) {
      unit = value.get<std::string>();
      best = key.size();
      found = true;
    }
  }
  return unit;
}

std::vector<std::string> LoadedChannels::names() const {
  std::vector<std::string> out;
  out.reserve(channels.size());
  for (const Channel& c : channels) out.push_back(c.name());
  return out;
}

LoadedChannels load_channels(const std::string& path, const LoadLimits& limits) {
  LoadedChannels out;
  SceneLoad load = load_scene_file(path, limits);
  if (!load.ok()) {
    out.errors = std::move(load.errors);
    return out;
  }
  SceneChannels built = build_channels(*load.scene, file_label(path), limits);
  out.scene = std::move(load.scene);
  out.channels = std::move(built.channels);
  if (built.ok()) out.tracks = out.scene->tracks;
  out.errors = std::move(built.errors);
  return out;
}

}  // namespace animcurve
