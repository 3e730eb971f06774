// Saving scenes (format 2 when a channel has keys, else 1): every member is written explicitly (the
// resolved "wrap", "pre", "post", "regression", and "tension" / "slopes" where they apply), so the
// file loads back to the same specs whatever the defaults become. The text is laid out by hand to
// keep points on one line per channel when short; numbers are the shortest text that reads back to
// the same double (format_number), strings are quoted by json_string; "extras" is re-indented by
// nlohmann.
#include <animcurve/io/scene.hpp>

#include <animcurve/engine/number.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <span>
#include <string_view>

#include <nlohmann/json.hpp>

namespace animcurve {
namespace {

using nlohmann::json;

std::string text_of(const json& v, int indent = -1) {
  // Names set in code may hold invalid UTF-8: replace it rather than throw.
  return v.dump(indent, ' ', false, json::error_handler_t::replace);
}

// JSON has no infinities or NaN: null, which the loader rejects, as nlohmann writes them. A
// JSON reader takes "-0" for the integer 0, so a negative zero is written as a float.
std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  if (v == 0 && std::signbit(v)) return "-0.0";
  return format_number(v);
}

std::string point(double t, double theta) { return "[" + number(t) + ", " + number(theta) + "]"; }

std::string slope(const KeySlope& s) {
  if (s.in == s.out) return number(s.in);
  return point(s.in, s.out);
}

// A list on one line when it fits, else one entry per line at `indent`.
std::string list(const std::vector<std::string>& items, const std::string& indent) {
  constexpr std::size_t kLine = 80;
  std::size_t length = 0;
  for (const std::string& item : items) length += item.size() + 2;
  std::string out = "[";
  if (length <= kLine) {
    for (std::size_t i = 0; i < items.size(); ++i) out += (i > 0 ? ", " : "") + items[i];
    return out + "]";
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i > 0 ? ",\n" : "\n") + indent + "  " + items[i];
  }
  return out + "\n" + indent + "]";
}

std::string tangent(const Tangent& t) {
  if (t.rule != TangentRule::given) return json_string(to_string(t.rule));
  std::string out = "{\"slope\": " + number(t.slope);
  if (t.width) out += ", \"width\": " + number(*t.width);
  return out + "}";
}

// A track's values at one key: [x, y, ...] from its component specs `parts`.
template <class Get>
std::string components(std::span<const ChannelSpec> parts, Get get) {
  std::string out = "[";
  for (std::size_t c = 0; c < parts.size(); ++c) out += (c > 0 ? ", " : "") + number(get(parts[c]));
  return out + "]";
}

std::string tangent(const Tangent& t, std::span<const ChannelSpec> parts, std::size_t index,
                    bool in) {
  if (t.rule != TangentRule::given || parts.size() <= 1) return tangent(t);
  std::string out = "{\"slope\": " + components(parts, [&](const ChannelSpec& c) {
                      const Key& k = c.keys[index];
                      return (in ? k.in : k.out).slope;
                    });
  if (t.width) out += ", \"width\": " + number(*t.width);
  return out + "}";
}

// One key on one line, every member that applies written (times in seconds). `parts` holds
// the component specs of a track (the key's values become arrays), or just the channel's.
std::string key(std::span<const ChannelSpec> parts, std::size_t index) {
  const Key& k = parts[0].keys[index];
  const bool track = parts.size() > 1;
  std::string out = "{\"t\": " + number(k.t) + ", \"v\": ";
  out += track ? components(parts, [&](const ChannelSpec& c) { return c.keys[index].v; })
               : number(k.v);
  const bool dual = std::any_of(parts.begin(), parts.end(), [&](const ChannelSpec& c) {
    return c.keys[index].v_in.has_value();
  });
  if (dual) {
    out += ", \"v_in\": ";
    out += track ? components(parts,
                              [&](const ChannelSpec& c) {
                                const Key& ck = c.keys[index];
                                return ck.v_in.value_or(ck.v);
                              })
                 : number(*k.v_in);
  }
  out += ", \"interp\": " + json_string(to_string(k.interp));
  if (is_easing(k.interp)) {
    out += ", \"ease\": " + json_string(to_string(k.ease));
    if (k.interp == Interp::back) out += ", \"back\": " + number(k.back);
    if (k.interp == Interp::elastic) {
      out += ", \"amplitude\": " + number(k.amplitude);
      if (k.period) out += ", \"period\": " + number(*k.period);
    }
  }
  out += ", \"in\": " + tangent(k.in, parts, index, true) +
         ", \"out\": " + tangent(k.out, parts, index, false);
  return out + "}";
}

// A channel object: one spec, or a track's component specs (`track` its entry) regrouped.
std::string channel(std::span<const ChannelSpec> parts, const Track* track) {
  const ChannelSpec& c = parts[0];
  const std::string indent = "      ";
  std::string out = "    {\n";
  const auto add = [&](std::string_view key, const std::string& value, bool last = false) {
    out += indent + json_string(key) + ": " + value + (last ? "\n" : ",\n");
  };
  add("name", json_string(track != nullptr ? track->name : c.name));
  if (track != nullptr) add("type", json_string(to_string(track->type)));
  if (c.key_form()) {
    std::vector<std::string> keys;
    keys.reserve(c.keys.size());
    for (std::size_t i = 0; i < c.keys.size(); ++i) keys.push_back(key(parts, i));
    out += indent + "\"keys\": [";
    for (std::size_t i = 0; i < keys.size(); ++i) {
      out += (i > 0 ? ",\n" : "\n") + indent + "  " + keys[i];
    }
    out += "\n" + indent + "],\n";
    add("wrap", c.wrap ? "true" : "false");
    if (!c.wrap) {
      add("pre", json_string(to_string(c.pre)));
      add("post", json_string(to_string(c.post)));
    }
    add("smoothing", json_string(to_string(c.smoothing)));
    add("regression", json_string(to_string(c.regression)), true);
    return out + "    }";
  }
  add("curve", json_string(to_string(c.curve)));
  std::vector<std::string> points;
  points.reserve(c.points.size());
  for (const auto& p : c.points) points.push_back(point(p.x, p.y));
  add("points", list(points, indent));
  add("wrap", c.wrap ? "true" : "false");
  if (!c.wrap) {
    add("pre", json_string(to_string(c.pre)));
    add("post", json_string(to_string(c.post)));
  }
  if (c.curve == CurveType::catmull_rom) add("tension", number(c.tension));
  if (c.curve == CurveType::hermite) {
    if (c.slope_rule == SlopeRule::given) {
      std::vector<std::string> slopes;
      slopes.reserve(c.slopes.size());
      for (const KeySlope& s : c.slopes) slopes.push_back(slope(s));
      add("slopes", list(slopes, indent));
    } else {
      add("slopes", json_string(to_string(c.slope_rule)));
    }
  }
  add("regression", json_string(to_string(c.regression)), true);
  return out + "    }";
}

}  // namespace

std::string save_scene(const Scene& scene) {
  std::string out = "{\n";
  // Format 2 exactly when a channel needs it, so version-1 readers keep reading what they can.
  const bool keys = std::any_of(scene.channels.begin(), scene.channels.end(),
                                [](const ChannelSpec& c) { return c.key_form(); });
  out += "  \"animcurve\": " + std::string(keys ? "2" : "1") + ",\n";
  out += "  \"name\": " + json_string(scene.name) + ",\n";
  out += "  \"duration\": " + number(scene.duration) + ",\n";
  out += "  \"fps\": " + number(scene.fps) + ",\n";
  out += std::string("  \"loop\": ") + (scene.loop ? "true" : "false") + ",\n";
  out += "  \"channels\": [";
  // A track is written once, as one channel object, at its first component.
  std::map<std::size_t, const Track*> tracks;
  for (const Track& t : scene.tracks) {
    const std::size_t n = component_count(t.type);
    if (t.type == ValueType::scalar || t.first + n > scene.channels.size()) continue;
    const bool same_keys = std::all_of(
        scene.channels.begin() + static_cast<std::ptrdiff_t>(t.first),
        scene.channels.begin() + static_cast<std::ptrdiff_t>(t.first + n),
        [&](const ChannelSpec& c) { return c.keys.size() == scene.channels[t.first].keys.size(); });
    if (same_keys && scene.channels[t.first].key_form()) tracks.emplace(t.first, &t);
  }
  const std::span<const ChannelSpec> all(scene.channels);
  for (std::size_t i = 0; i < scene.channels.size();) {
    out += (i > 0 ? ",\n" : "\n");
    const auto it = tracks.find(i);
    const std::size_t n = it != tracks.end() ? component_count(it->second->type) : 1;
    out += channel(all.subspan(i, n), it != tracks.end() ? it->second : nullptr);
    i += n;
  }
  out += scene.channels.empty() ? "]" : "\n  ]";
  if (!scene.extras.empty()) {
    std::string extras = text_of(json::parse(scene.extras, nullptr, false), 2);
    for (std::size_t at = extras.find('\n'); at != std::string::npos;
         at = extras.find('\n', at + 3)) {
      extras.insert(at + 1, "  ");
    }
    out += ",\n  \"extras\": " + extras;
  }
  return out + "\n}\n";
}

}  // namespace animcurve
