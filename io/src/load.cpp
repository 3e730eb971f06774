// Loading scenes in two passes: (1) the JSON tree with the text's own problems located by
// line and column (json_tree.cpp); (2) here, the validation pass that turns the tree into
// channel specs and reports every member's type, range and applicability problem with its
// JSON pointer — all of them, up to LoadLimits::max_errors.
#include <animcurve/io/scene.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <new>
#include <span>
#include <system_error>
#include <utility>

#include "error_sink.hpp"
#include "assimp.hpp"
#include "gltf.hpp"
#include "maya_anim.hpp"
#include "json_tree.hpp"

namespace animcurve {
namespace {

using detail::child;
using detail::describe;
using detail::ErrorSink;
using nlohmann::json;

std::string joined(std::span<const std::string_view> names) {
  std::string out;
  for (const std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

// The component values of one key of a track (component 0 also stands in Key::v etc.).
struct KeyValues {
  std::array<double, 4> v{};
  std::optional<std::array<double, 4>> v_in;
  std::array<double, 4> in{}, out{};  // explicit tangents' slopes
};

// A channel object as read: one spec, and for a track ("type" other than float) its type and
// each key's component values, expanded into component specs by Validator::channels.
struct ParsedChannel {
  ChannelSpec spec;
  ValueType type = ValueType::scalar;
  std::vector<KeyValues> values;  // one per key of a track
};

// Who holds a name in a scene: the channel object at `channel`, with its own name (`track`
// empty) or as a component of the track `track` of type `type`.
struct NameOwner {
  std::size_t channel = 0;
  std::string track;
  ValueType type = ValueType::scalar;
};

class Validator {
 public:
  Validator(ErrorSink& sink, const LoadLimits& limits) : sink_(sink), limits_(limits) {}

  std::optional<Scene> scene(const json& root) {
    const std::size_t before = sink_.count();
    if (!root.is_object()) {
      sink_.at(ErrorKind::type, "",
               "a scene must be a JSON object {\"animcurve\": 1, \"duration\": ..., "
               "\"channels\": [...]}, got " +
                   describe(root));
      return std::nullopt;
    }
    unknown_members(root, "", kSceneMembers, "a scene");
    Scene scene;

    if (const json* v = required(root, "", "animcurve", "the format version, 1 or 2")) {
      if (v->is_number() && (v->get<double>() == 1.0 || v->get<double>() == 2.0)) {
        scene.version = static_cast<int>(v->get<double>());
      } else {
        sink_.at(v->is_number() ? ErrorKind::unsupported : ErrorKind::type, "/animcurve",
                 "\"animcurve\" must be the format version 1 or 2 (the "
                 "versions this loader reads), got " +
                     describe(*v));
      }
    }
    version_ = scene.version;
    if (const json* v = member(root, "name")) {
      if (v->is_string()) {
        scene.name = v->get<std::string>();
      } else {
        sink_.at(ErrorKind::type, "/name", "\"name\" must be a string, got " + describe(*v));
      }
    }
    if (const json* v =
            required(root, "", "duration", "the animation length in seconds, a number > 0")) {
      scene.duration = positive(*v, "/duration", "\"duration\"", "the animation length in seconds")
                           .value_or(scene.duration);
    }
    if (const json* v = member(root, "fps")) {
      scene.fps = positive(*v, "/fps", "\"fps\"", "frames per second").value_or(scene.fps);
    }
    if (const json* v = member(root, "loop")) {
      scene.loop = boolean(*v, "/loop", "\"loop\"").value_or(false);
    }
    if (const json* v = member(root, "time")) {
      if (needs_version_2("/time", "\"time\"")) {
        if (v->is_string() && (*v == "seconds" || *v == "frames")) {
          frames_ = *v == "frames";
        } else {
          sink_.at(v->is_string() ? ErrorKind::unknown_name : ErrorKind::type, "/time",
                   "\"time\" must be one of seconds, frames (the unit of key times "
                   "and tangent widths), got " +
                       describe(*v));
        }
      }
    }
    fps_ = scene.fps;
    if (const json* v = member(root, "extras")) {
      if (!v->is_null()) scene.extras = v->dump(-1, ' ', false, json::error_handler_t::replace);
    }

    if (const json* v = required(root, "", "channels", "an array of channel objects")) {
      channels(*v, scene);
    }
    if (sink_.count() != before) return std::nullopt;
    return scene;
  }

 private:
  static const json* member(const json& object, std::string_view name) {
    const auto it = object.find(name);
    return it == object.end() ? nullptr : &*it;
  }

  const json* required(const json& object, const std::string& pointer, std::string_view name,
                       std::string_view what) {
    const json* v = member(object, name);
    if (v == nullptr) {
      sink_.at(ErrorKind::missing, child(pointer, name),
               "missing required member \"" + std::string(name) + "\" (" + std::string(what) + ")");
    }
    return v;
  }

  void unknown_members(const json& object, const std::string& pointer,
                       std::span<const std::string_view> allowed, std::string_view what) {
    for (const auto& item : object.items()) {
      if (sink_.stopped()) return;
      const std::string& key = item.key();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string message = "unknown member " + describe(json(key)) + " in " + std::string(what);
      const std::string_view guess = closest_name(key, allowed);
      if (!guess.empty()) message += "; did you mean \"" + std::string(guess) + "\"?";
      message += " (its members are " + joined(allowed) + ")";
      sink_.at(ErrorKind::unknown_name, child(pointer, key), message);
    }
  }

  std::optional<double> positive(const json& v, const std::string& pointer, std::string_view name,
                                 std::string_view what) {
    if (v.is_number() && v.get<double>() > 0.0) return v.get<double>();
    sink_.at(v.is_number() ? ErrorKind::range : ErrorKind::type, pointer,
             std::string(name) + " must be a number > 0 (" + std::string(what) + "), got " +
                 describe(v));
    return std::nullopt;
  }

  std::optional<bool> boolean(const json& v, const std::string& pointer, std::string_view name) {
    if (v.is_boolean()) return v.get<bool>();
    sink_.at(ErrorKind::type, pointer,
             std::string(name) + " must be true or false, got " + describe(v));
    return std::nullopt;
  }

  // A member naming one of `names`, parsed by `parse` (a parse_* of channel_spec.hpp).
  template <class Parse>
  auto keyword(const json& v, const std::string& pointer, std::string_view name,
               std::span<const std::string_view> names, Parse parse)
      -> decltype(parse(std::string_view{})) {
    if (v.is_string()) {
      if (auto parsed = parse(v.get_ref<const std::string&>())) return parsed;
    }
    std::string message =
        std::string(name) + " must be one of " + joined(names) + ", got " + describe(v);
    if (v.is_string()) {
      const std::string_view guess = closest_name(v.get_ref<const std::string&>(), names);
      if (!guess.empty()) message += "; did you mean \"" + std::string(guess) + "\"?";
    }
    sink_.at(v.is_string() ? ErrorKind::unknown_name : ErrorKind::type, pointer, message);
    return std::nullopt;
  }

  void channels(const json& v, Scene& scene) {
    if (!v.is_array()) {
      sink_.at(ErrorKind::type, "/channels",
               "\"channels\" must be an array of channel objects, got " + describe(v));
      return;
    }
    if (v.size() > limits_.max_channels) {
      sink_.at(ErrorKind::limit, "/channels",
               std::to_string(v.size()) + " channels exceed the limit of " +
                   std::to_string(limits_.max_channels) + " (LoadLimits::max_channels)");
      return;
    }
    std::map<std::string, NameOwner, std::less<>> owners;
    std::size_t components = 0;
    bool over = false;
    for (std::size_t i = 0; i < v.size() && !sink_.stopped(); ++i) {
      const std::string pointer = child("/channels", i);
      std::optional<ParsedChannel> parsed = channel(v[i], pointer, scene);
      if (!parsed) continue;
      if (!claim_names(*parsed, i, child(pointer, "name"), owners)) continue;
      const std::size_t n = component_count(parsed->type);
      components += n;
      if (components > limits_.max_channels) {
        if (!over) {
          sink_.at(ErrorKind::limit, "/channels",
                   "the channels and track components exceed the limit of " +
                       std::to_string(limits_.max_channels) +
                       " (LoadLimits::max_channels; a track counts each "
                       "component)");
        }
        over = true;
        continue;
      }
      if (parsed->type == ValueType::scalar) {
        scene.channels.push_back(std::move(parsed->spec));
        continue;
      }
      scene.tracks.push_back({parsed->spec.name, parsed->type, scene.channels.size()});
      for (std::size_t c = 0; c < n; ++c) {
        ChannelSpec component = parsed->spec;
        component.name = component_name(parsed->spec.name, c);
        for (std::size_t k = 0; k < component.keys.size(); ++k) {
          Key& key = component.keys[k];
          const KeyValues& values = parsed->values[k];
          key.v = values.v[c];
          if (values.v_in) key.v_in = (*values.v_in)[c];
          if (key.in.rule == TangentRule::given) key.in.slope = values.in[c];
          if (key.out.rule == TangentRule::given) key.out.slope = values.out[c];
        }
        scene.channels.push_back(std::move(component));
      }
    }
  }

  // Records the names a channel object gives the scene's outputs — its own name, and for a
  // track each component's — or reports the first one another channel object already has.
  bool claim_names(const ParsedChannel& parsed, std::size_t index, const std::string& pointer,
                   std::map<std::string, NameOwner, std::less<>>& owners) {
    const std::string& name = parsed.spec.name;
    std::vector<std::pair<std::string, NameOwner>> names{{name, {index, "", parsed.type}}};
    for (std::size_t c = 0; parsed.type != ValueType::scalar && c < component_count(parsed.type);
         ++c) {
      names.push_back({component_name(name, c), {index, name, parsed.type}});
    }
    for (const auto& [claimed, owner] : names) {
      const auto it = owners.find(claimed);
      if (it == owners.end()) continue;
      const NameOwner& held = it->second;
      const std::string there = child("/channels", held.channel);
      const auto track_text = [](const NameOwner& o) {
        return "the " + std::string(to_string(o.type)) + " track " + describe(json(o.track));
      };
      if (!held.track.empty()) {
        sink_.at(ErrorKind::duplicate, pointer,
                 describe(json(claimed)) + " is also a component of " + track_text(held) + " (" +
                     there + ")");
      } else if (!owner.track.empty()) {
        sink_.at(ErrorKind::duplicate, pointer,
                 describe(json(claimed)) + ", a component of " + track_text(owner) +
                     ", is also the name of " + there);
      } else {
        sink_.at(ErrorKind::duplicate, pointer,
                 "duplicate channel name " + describe(json(claimed)) + ": " + there +
                     " has it already; channel names must be unique in a scene");
      }
      return false;
    }
    for (auto& [claimed, owner] : names) owners.emplace(std::move(claimed), std::move(owner));
    return true;
  }

  std::optional<ParsedChannel> channel(const json& v, const std::string& pointer,
                                       const Scene& scene) {
    if (!v.is_object()) {
      sink_.at(ErrorKind::type, pointer,
               "a channel must be an object {\"name\": ..., \"curve\": ..., "
               "\"points\": [...]}, got " +
                   describe(v));
      return std::nullopt;
    }
    const std::size_t before = sink_.count();
    unknown_members(v, pointer, kChannelMembers, "a channel");
    ParsedChannel parsed;
    ChannelSpec& spec = parsed.spec;
    apply_scene_timing(scene, spec);

    if (const json* name = required(v, pointer, "name", "a non-empty string")) {
      if (name->is_string() && !name->get_ref<const std::string&>().empty()) {
        spec.name = name->get<std::string>();
      } else {
        sink_.at(name->is_string() ? ErrorKind::missing : ErrorKind::type, child(pointer, "name"),
                 "a channel's \"name\" must be a non-empty string, got " + describe(*name));
      }
    }
    std::optional<CurveType> curve;
    const json* keys_member = member(v, "keys");
    bool keys_known = true;
    if (const json* t = member(v, "type")) {
      if (keys_member == nullptr) {
        sink_.at(ErrorKind::conflict, child(pointer, "type"),
                 "\"type\" applies only to key-form channels "
                 "(\"keys\"); a curve channel is a float; remove it");
      } else {
        const std::optional<ValueType> type =
            keyword(*t, child(pointer, "type"), "\"type\"", kValueTypeNames, parse_value_type);
        parsed.type = type.value_or(ValueType::scalar);
        // The keys' values are read for a type; without one they would only add errors.
        if (!type) keys_known = false;
      }
    }
    if (keys_member != nullptr) {
      if (member(v, "curve") != nullptr || member(v, "points") != nullptr) {
        sink_.at(ErrorKind::conflict,
                 child(pointer, member(v, "curve") != nullptr ? "curve" : "points"),
                 "a channel has either \"curve\" + \"points\" or \"keys\", never both; "
                 "remove one");
      }
      if (needs_version_2(child(pointer, "keys"), "\"keys\"") && keys_known) {
        keys(*keys_member, child(pointer, "keys"), parsed);
      }
    } else {
      if (const json* c = required(v, pointer, "curve",
                                   "one of " + joined(kCurveNames) + ", or use \"keys\"")) {
        curve = keyword(*c, child(pointer, "curve"), "\"curve\"", kCurveNames, parse_curve_type);
        spec.curve = curve.value_or(spec.curve);
      }
      if (const json* p = required(v, pointer, "points", "an array of points [t, θ]")) {
        points(*p, child(pointer, "points"), spec);
      }
    }
    if (const json* s = member(v, "smoothing")) {
      if (keys_member == nullptr) {
        sink_.at(ErrorKind::conflict, child(pointer, "smoothing"),
                 "\"smoothing\" applies only to key-form "
                 "channels (\"keys\"); remove it");
      } else {
        spec.smoothing = keyword(*s, child(pointer, "smoothing"), "\"smoothing\"", kSmoothingNames,
                                 parse_smoothing)
                             .value_or(spec.smoothing);
      }
    }

    const json* wrap = member(v, "wrap");
    const json* pre = member(v, "pre");
    const json* post = member(v, "post");
    spec.wrap = scene.loop && pre == nullptr && post == nullptr;
    if (wrap != nullptr) {
      const std::optional<bool> w = boolean(*wrap, child(pointer, "wrap"), "\"wrap\"");
      spec.wrap = w.value_or(false);
      if (spec.wrap && (pre != nullptr || post != nullptr)) {
        sink_.at(ErrorKind::conflict, child(pointer, "wrap"),
                 "\"wrap\": true cannot be combined with \"pre\" or \"post\": a wrapped "
                 "channel repeats with the scene's period and is never extrapolated");
      }
    }
    if (pre != nullptr) {
      spec.pre =
          keyword(*pre, child(pointer, "pre"), "\"pre\"", kExtrapolationNames, parse_extrapolation)
              .value_or(spec.pre);
    }
    if (post != nullptr) {
      spec.post = keyword(*post, child(pointer, "post"), "\"post\"", kExtrapolationNames,
                          parse_extrapolation)
                      .value_or(spec.post);
    }
    if (parsed.type == ValueType::quat) {
      for (const auto& [side, mode] : {std::pair{"pre", spec.pre}, std::pair{"post", spec.post}}) {
        if (mode != Extrapolation::linear && mode != Extrapolation::cycle_offset) continue;
        sink_.at(ErrorKind::conflict, child(pointer, side),
                 "\"" + std::string(side) +
                     "\" of a quat track must be hold, cycle or "
                     "oscillate, got \"" +
                     std::string(to_string(mode)) +
                     "\" (a rotation has no linear continuation or offset)");
      }
    }

    if (const json* t = member(v, "tension")) {
      if (keys_member != nullptr) {
        sink_.at(ErrorKind::conflict, child(pointer, "tension"),
                 "\"tension\" applies only to catmull-rom "
                 "channels, not to key-form channels; remove it");
      } else if (curve && *curve != CurveType::catmull_rom) {
        not_applicable(child(pointer, "tension"), "tension", "catmull-rom", *curve);
      } else if (t->is_number() && t->get<double>() >= 0.0 && t->get<double>() <= 1.0) {
        spec.tension = t->get<double>();
      } else {
        sink_.at(t->is_number() ? ErrorKind::range : ErrorKind::type, child(pointer, "tension"),
                 "\"tension\" must be a number from 0 to 1, got " + describe(*t));
      }
    }
    if (const json* s = member(v, "slopes")) {
      if (keys_member != nullptr) {
        sink_.at(ErrorKind::conflict, child(pointer, "slopes"),
                 "\"slopes\" applies only to hermite channels; a "
                 "key-form channel gives each key's \"in\" and "
                 "\"out\" tangents instead");
      } else if (curve && *curve != CurveType::hermite) {
        not_applicable(child(pointer, "slopes"), "slopes", "hermite", *curve);
      } else {
        slopes(*s, child(pointer, "slopes"), spec);
      }
    }
    if (const json* r = member(v, "regression")) {
      spec.regression = keyword(*r, child(pointer, "regression"), "\"regression\"",
                                kRegressionNames, parse_regression_mode)
                            .value_or(spec.regression);
    }
    if (sink_.count() != before) return std::nullopt;
    return parsed;
  }

  // Members that only format 2 has: an error in a file that declares version 1.
  bool needs_version_2(const std::string& pointer, std::string_view what) {
    if (version_ >= 2) return true;
    sink_.at(ErrorKind::unsupported, pointer,
             std::string(what) + " needs format version 2: declare \"animcurve\": 2");
    return false;
  }

  std::optional<double> number_member(const json& object, const std::string& pointer,
                                      std::string_view name, std::string_view what, bool needed) {
    const json* v = needed ? required(object, pointer, name, what) : member(object, name);
    if (v == nullptr) return std::nullopt;
    if (v->is_number()) return v->get<double>();
    sink_.at(ErrorKind::type, child(pointer, name),
             "\"" + std::string(name) + "\" must be a number (" + std::string(what) + "), got " +
                 describe(*v));
    return std::nullopt;
  }

  // A track key's "v" or "v_in" (or a tangent's "slope"): an array of exactly n numbers.
  std::optional<std::array<double, 4>> numbers(const json& v, const std::string& pointer,
                                               ValueType type, std::string_view what) {
    const std::size_t n = component_count(type);
    const std::string head = "a " + std::string(to_string(type)) + " " + std::string(what);
    if (!v.is_array()) {
      sink_.at(ErrorKind::type, pointer,
               head + " needs an array of " + std::to_string(n) + " numbers, got " + describe(v));
      return std::nullopt;
    }
    if (v.size() != n) {
      sink_.at(ErrorKind::type, pointer,
               head + " needs " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
      return std::nullopt;
    }
    std::array<double, 4> out{};
    bool ok = true;
    for (std::size_t c = 0; c < n; ++c) {
      if (v[c].is_number()) {
        out[c] = v[c].get<double>();
      } else {
        sink_.at(ErrorKind::type, child(pointer, c),
                 head + "'s " + std::string(kComponentNames[c]) + " must be a number, got " +
                     describe(v[c]));
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return out;
  }

  void keys(const json& v, const std::string& pointer, ParsedChannel& parsed) {
    ChannelSpec& spec = parsed.spec;
    const bool track = parsed.type != ValueType::scalar;
    if (!v.is_array() || v.empty()) {
      sink_.at(v.is_array() ? ErrorKind::missing : ErrorKind::type, pointer,
               "\"keys\" must be an array of at least one key {\"t\": ..., \"v\": "
               "...}, got " +
                   describe(v));
      return;
    }
    if (v.size() > limits_.max_points) {
      sink_.at(ErrorKind::limit, pointer,
               std::to_string(v.size()) + " keys exceed the limit of " +
                   std::to_string(limits_.max_points) + " per channel (LoadLimits::max_points)");
      return;
    }
    spec.keys.reserve(v.size());
    for (std::size_t i = 0; i < v.size() && !sink_.stopped(); ++i) {
      const json& k = v[i];
      const std::string at = child(pointer, i);
      if (!k.is_object()) {
        sink_.at(ErrorKind::type, at,
                 "a key must be an object {\"t\": ..., \"v\": ...}, got " + describe(k));
        continue;
      }
      unknown_members(k, at, kKeyMembers, "a key");
      Key key;
      KeyValues values;
      const char* unit = frames_ ? "the time in frames" : "the time in seconds";
      if (auto t = number_member(k, at, "t", unit, true)) key.t = seconds(*t, child(at, "t"));
      if (!track) {
        if (auto x = number_member(k, at, "v", "the value", true)) key.v = *x;
        if (auto x = number_member(k, at, "v_in", "the value approached from the left", false)) {
          key.v_in = *x;
        }
      } else {
        if (const json* x = required(k, at, "v", "the value, an array of numbers")) {
          if (auto a = numbers(*x, child(at, "v"), parsed.type, "key")) values.v = *a;
        }
        if (const json* x = member(k, "v_in")) {
          values.v_in = numbers(*x, child(at, "v_in"), parsed.type, "key");
          if (values.v_in) key.v_in = (*values.v_in)[0];
        }
        key.v = values.v[0];
      }
      if (const json* m = member(k, "interp")) {
        key.interp = keyword(*m, child(at, "interp"), "\"interp\"", kInterpNames, parse_interp)
                         .value_or(key.interp);
      }
      const bool easing = is_easing(key.interp);
      const auto only = [&](std::string_view name, bool applies, std::string_view to) {
        if (member(k, name) == nullptr || applies) return true;
        sink_.at(ErrorKind::conflict, child(at, name),
                 "\"" + std::string(name) + "\" applies only to keys whose " + "\"interp\" is " +
                     std::string(to) + ", not " + std::string(to_string(key.interp)) +
                     "; remove it");
        return false;
      };
      if (only("ease", easing, "an easing (sine … elastic)")) {
        if (const json* m = member(k, "ease")) {
          key.ease =
              keyword(*m, child(at, "ease"), "\"ease\"", kEaseNames, parse_ease).value_or(key.ease);
        }
      }
      if (only("back", key.interp == Interp::back, "back")) {
        if (auto x = number_member(k, at, "back", "the overshoot", false)) key.back = *x;
      }
      if (only("amplitude", key.interp == Interp::elastic, "elastic")) {
        if (auto x = number_member(k, at, "amplitude", "in value units, ≥ 0", false)) {
          key.amplitude = *x;
        }
      }
      if (only("period", key.interp == Interp::elastic, "elastic")) {
        if (auto x = number_member(k, at, "period", frames_ ? "in frames, > 0" : "in seconds, > 0",
                                   false)) {
          key.period = seconds(*x, child(at, "period"));
        }
      }
      const json* both = member(k, "tangent");
      const json* in = member(k, "in");
      const json* out = member(k, "out");
      if (both != nullptr && (in != nullptr || out != nullptr)) {
        sink_.at(ErrorKind::conflict, child(at, "tangent"),
                 "\"tangent\" sets both sides; it cannot be combined "
                 "with \"in\" or \"out\"");
      } else if (both != nullptr) {
        key.in = key.out = tangent(*both, child(at, "tangent"), parsed.type, values.in);
        values.out = values.in;
      } else {
        if (in != nullptr) key.in = tangent(*in, child(at, "in"), parsed.type, values.in);
        if (out != nullptr) key.out = tangent(*out, child(at, "out"), parsed.type, values.out);
      }
      spec.keys.push_back(key);
      if (track) parsed.values.push_back(values);
    }
  }

  // A key time, width or period as written, in seconds: with "time": "frames" divided by fps
  // (a division, not a multiplication by 1/fps, so that 23 frames at 30 fps is exactly 23/30).
  // A quotient that overflows is an error here, so every loaded scene can be saved.
  double seconds(double x, const std::string& pointer) {
    if (!frames_) return x;
    const double s = x / fps_;
    if (!std::isfinite(s)) {
      sink_.at(ErrorKind::range, pointer,
               describe(json(x)) + " frames at " + describe(json(fps_)) +
                   " fps overflows to infinity in seconds; numbers must be finite");
    }
    return s;
  }

  // A tangent; for a track, an explicit tangent's "slope" is an array of one slope per
  // component, stored in `slopes` (the first also in Tangent::slope).
  Tangent tangent(const json& v, const std::string& pointer, ValueType type,
                  std::array<double, 4>& slopes) {
    Tangent t;
    static constexpr std::string_view kRules[] = {
        "flat", "linear", "vector", "auto", "auto-clamped", "spline", "auto-ease", "monotone"};
    if (v.is_string()) {
      if (auto rule = parse_tangent_rule(v.get_ref<const std::string&>())) {
        t.rule = *rule;
        return t;
      }
      std::string message = "a tangent rule must be one of " + joined(kRules) +
                            " (or an "
                            "object {\"slope\": S, \"width\": W}), got " +
                            describe(v);
      const std::string_view guess = closest_name(v.get_ref<const std::string&>(), kRules);
      if (!guess.empty()) message += "; did you mean \"" + std::string(guess) + "\"?";
      sink_.at(ErrorKind::unknown_name, pointer, message);
      return t;
    }
    if (!v.is_object()) {
      sink_.at(ErrorKind::type, pointer,
               "a tangent must be a rule name (" + joined(kRules) +
                   ") or an object {\"slope\": S, \"width\": W}, got " + describe(v));
      return t;
    }
    unknown_members(v, pointer, kTangentMembers, "a tangent");
    t.rule = TangentRule::given;
    if (type == ValueType::scalar) {
      if (auto s = number_member(v, pointer, "slope", "dθ/dt per second", true)) t.slope = *s;
    } else if (const json* s =
                   required(v, pointer, "slope", "dθ/dt per second, an array of numbers")) {
      if (auto a = numbers(*s, child(pointer, "slope"), type, "tangent's \"slope\"")) {
        slopes = *a;
        t.slope = slopes[0];
      }
    }
    if (auto w = number_member(
            v, pointer, "width",
            frames_ ? "the handle width in frames, ≥ 0" : "the handle width in seconds, ≥ 0",
            false)) {
      if (*w >= 0.0) {
        t.width = seconds(*w, child(pointer, "width"));
      } else {
        sink_.at(ErrorKind::range, child(pointer, "width"),
                 "\"width\" must be a number ≥ 0 (the handle width), "
                 "got " +
                     describe(json(*w)));
      }
    }
    return t;
  }

  void not_applicable(const std::string& pointer, std::string_view name,
                      std::string_view applies_to, CurveType curve) {
    sink_.at(ErrorKind::conflict, pointer,
             "\"" + std::string(name) + "\" applies only to " + std::string(applies_to) +
                 " channels, not to " + std::string(to_string(curve)) + "; remove it");
  }

  void points(const json& v, const std::string& pointer, ChannelSpec& spec) {
    if (!v.is_array() || v.empty()) {
      sink_.at(v.is_array() ? ErrorKind::missing : ErrorKind::type, pointer,
               "\"points\" must be an array of at least one point [t, θ], got " + describe(v));
      return;
    }
    if (v.size() > limits_.max_points) {
      sink_.at(ErrorKind::limit, pointer,
               std::to_string(v.size()) + " points exceed the limit of " +
                   std::to_string(limits_.max_points) + " per channel (LoadLimits::max_points)");
      return;
    }
    spec.points.reserve(v.size());
    for (std::size_t i = 0; i < v.size() && !sink_.stopped(); ++i) {
      const json& p = v[i];
      const std::string at = child(pointer, i);
      if (!p.is_array() || p.size() != 2) {
        sink_.at(ErrorKind::type, at,
                 "a point must be an array [t, θ] of two numbers, got " + describe(p));
        continue;
      }
      bool ok = true;
      if (!p[0].is_number()) {
        sink_.at(ErrorKind::type, child(at, 0),
                 "t must be a number (the time in seconds), got " + describe(p[0]));
        ok = false;
      }
      if (!p[1].is_number()) {
        sink_.at(ErrorKind::type, child(at, 1),
                 "θ must be a number (the value), got " + describe(p[1]));
        ok = false;
      }
      if (ok) spec.points.emplace_back(p[0].get<double>(), p[1].get<double>());
    }
  }

  void slopes(const json& v, const std::string& pointer, ChannelSpec& spec) {
    if (v.is_string()) {
      const auto& rule = v.get_ref<const std::string&>();
      if (rule == to_string(SlopeRule::automatic)) {
        spec.slope_rule = SlopeRule::automatic;
        return;
      }
      if (rule == to_string(SlopeRule::monotone)) {
        spec.slope_rule = SlopeRule::monotone;
        return;
      }
    }
    if (!v.is_array()) {
      sink_.at(v.is_string() ? ErrorKind::unknown_name : ErrorKind::type, pointer,
               "\"slopes\" must be \"auto\", \"monotone\" or an array with one slope "
               "per point, got " +
                   describe(v));
      return;
    }
    if (v.size() > limits_.max_points) {
      sink_.at(ErrorKind::limit, pointer,
               std::to_string(v.size()) + " slopes exceed the limit of " +
                   std::to_string(limits_.max_points) + " per channel (LoadLimits::max_points)");
      return;
    }
    spec.slope_rule = SlopeRule::given;
    spec.slopes.reserve(v.size());
    for (std::size_t i = 0; i < v.size() && !sink_.stopped(); ++i) {
      const json& s = v[i];
      if (s.is_number()) {
        spec.slopes.push_back({s.get<double>(), s.get<double>()});
      } else if (s.is_array() && s.size() == 2 && s[0].is_number() && s[1].is_number()) {
        spec.slopes.push_back({s[0].get<double>(), s[1].get<double>()});
      } else {
        sink_.at(ErrorKind::type, child(pointer, i),
                 "a slope must be a number (dθ/dt on both sides of the "
                 "key) or an [in, out] pair of numbers, got " +
                     describe(s));
      }
    }
  }

  ErrorSink& sink_;
  const LoadLimits& limits_;
  int version_ = 1;
  bool frames_ = false;  // "time": "frames"
  double fps_ = 30.0;
};

}  // namespace

SceneLoad load_scene_text(std::string_view text, std::string_view file, const LoadLimits& limits) {
  SceneLoad out;
  ErrorSink sink(out.errors, file, limits.max_errors);
  try {
    detail::JsonTree tree;
    if (!detail::parse_json_tree(text, limits, sink, tree)) return out;
    Validator validator(sink, limits);
    std::optional<Scene> scene = validator.scene(tree.root);
    if (scene && sink.count() == 0) out.scene = std::move(scene);
  } catch (const std::bad_alloc&) {
    throw;  // out of memory is the caller's to report, as what it is
  } catch (const std::exception& e) {
    // Only a size beyond what a container can hold (std::length_error) can get here; the
    // scene is refused, not half loaded.
    out.scene.reset();
    out.errors.push_back({ErrorKind::limit, std::string(file), 0, 0, "",
                          std::string("cannot load the scene: ") + e.what()});
  }
  return out;
}

bool is_maya_anim_file(std::string_view path) {
  if (path.size() < 5) return false;
  std::string tail(path.substr(path.size() - 5));
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == ".anim";
}

SceneLoad load_scene_file(const std::string& path, const LoadLimits& limits) {
  return load_scene_file(path, limits, GltfOptions{});
}

SceneLoad load_scene_file(const std::string& path, const LoadLimits& limits,
                          const GltfOptions& gltf) {
  const bool standard_input = path == "-";
  const std::string name = file_label(path);
  SceneLoad out;
  const auto fail = [&](ErrorKind kind, const std::string& message) {
    out.errors.push_back({kind, name, 0, 0, "", message});
    return out;
  };
  std::error_code ec;
  if (!standard_input && std::filesystem::is_directory(path, ec)) {
    return fail(ErrorKind::io, "is a directory, not a scene file");
  }
  std::FILE* f = standard_input ? stdin : std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return fail(ErrorKind::io, "cannot open the file: " + std::generic_category().message(errno));
  }
  std::string text;
  std::array<char, 1 << 16> buffer{};
  bool over = false;
  std::size_t n = 0;
  // Read at most one chunk past the limit: a huge file is refused without holding it.
  while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) {
    if (text.size() + n > limits.max_file_bytes) {
      over = true;
      break;
    }
    text.append(buffer.data(), n);
  }
  const bool failed = std::ferror(f) != 0;
  const int error = errno;
  if (!standard_input) std::fclose(f);
  if (over) return fail(ErrorKind::limit, detail::file_too_large(limits.max_file_bytes));
  if (failed)
    return fail(ErrorKind::io, "cannot read the file: " + std::generic_category().message(error));
  if (is_maya_anim_file(path)) {
    if (!gltf.animation.empty()) {
      return fail(ErrorKind::conflict, "is a Maya .anim file: it has no animation '" +
                                           gltf.animation +
                                           "' to choose (--animation is for "
                                           ".gltf and .glb files)");
    }
    return detail::load_maya_anim(text, name, limits);
  }
  if (const auto wrong = detail::not_gltf(text, path)) return fail(ErrorKind::syntax, *wrong);
  if (detail::looks_like_gltf(text)) {
    const std::string base_dir =
        standard_input ? std::string() : std::filesystem::path(path).parent_path().string();
    return detail::load_gltf(text, name, base_dir, gltf, limits);
  }
  // FBX, BVH, Collada, .x, …: assimp reads the file itself, by its name (and what it names).
  if (!standard_input && detail::reads_with_assimp(path)) {
    return detail::load_assimp(path, name, gltf, limits);
  }
  // An animation asked for by name or index where there is none to choose is a mistake (the
  // wrong file, say), not something to ignore.
  if (!gltf.animation.empty()) {
    return fail(ErrorKind::conflict,
                "is an animcurve scene, not a glTF file: it has no animation '" + gltf.animation +
                    "' to choose (--animation is for glTF files and the formats read through "
                    "assimp)");
  }
  return load_scene_text(text, name, limits);
}

}  // namespace animcurve
