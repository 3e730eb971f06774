// The scene `animcurve edit` holds and the API the page calls (edit_session.hpp,
// docs/editor.md). Each channel object is validated and built by the loader itself, as a scene
// of that one channel, so the page's errors are the loader's, located in the document; a save
// validates the whole document again and writes save_scene's canonical text by the -o rules.
#include "edit_session.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include <animcurve/channels/track.hpp>
#include <animcurve/engine/number.hpp>
#include <animcurve/plot/palette.hpp>
#include <animcurve/plot/rotation.hpp>
#include <animcurve/plot/view.hpp>

#include "cli.hpp"
#include "output.hpp"

namespace animcurve::cli {

namespace {

using json = nlohmann::ordered_json;

// A number as JSON: the shortest round-trip text, null when not finite.
void number(std::string& out, double x) { out += std::isfinite(x) ? format_number(x) : "null"; }

// One channel object of the document, built.
struct Object {
  std::uint64_t id = 0;
  json channel;                     // the object as the scene format writes it
  std::vector<Channel> components;  // its channels: one, or a track's components in order
  std::optional<Track> track;       // a track's type (first = 0: indices into `components`)
  std::vector<std::string> data;    // each component's entry of the page's data
};
using ObjectPtr = std::shared_ptr<const Object>;

// A located error for the page.
struct Problem {
  std::string pointer, message, text;
};

std::string problems_body(const std::vector<Problem>& problems) {
  std::string out = "{\"error\":";
  out += json_string(problems.empty() ? std::string("invalid edit") : problems.front().text);
  out += ",\"errors\":[";
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (i) out += ',';
    out += "{\"pointer\":" + json_string(problems[i].pointer) +
           ",\"message\":" + json_string(problems[i].message) +
           ",\"text\":" + json_string(problems[i].text) + '}';
  }
  out += "]}";
  return out;
}

EditResponse error_response(int status, std::string_view message,
                            std::string_view extra_members = {}) {
  std::string body = "{\"error\":" + json_string(message);
  if (!extra_members.empty()) {
    body += ',';
    body += extra_members;
  }
  body += '}';
  return {status, body};
}

// The file's bytes, or nothing when it cannot be read (missing).
std::optional<std::string> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return std::move(text).str();
}

// What a file held when it was read or written: its bytes' hash and size ("" when missing).
std::string digest(const std::optional<std::string>& bytes) {
  if (!bytes) return "";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%016zx-%zx", std::hash<std::string>{}(*bytes),
                bytes->size());
  return buffer;
}

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

}  // namespace

struct EditSession::State {
  EditSessionOptions options;
  std::string label;   // SCENE as messages name it
  std::string target;  // where saves go
  bool saveable = true;
  std::string note;  // why a save needs --save-as, when it does
  json header;       // the scene object but its channels
  std::vector<ObjectPtr> objects;
  std::uint64_t next_id = 1;
  std::uint64_t revision = 1;
  std::uint64_t saves = 0;
  std::string disk;  // digest() of the target at load or the last save
  bool existed = false;
  ViewFrame frame;
  std::mutex mutex;

  std::string version() const { return disk + "." + std::to_string(saves); }

  // The scene object of the header and these channel objects, as text.
  std::string document_text(const json& head, const std::vector<json>& channels) const {
    json doc = head;
    bool keys = false;
    for (const json& c : channels) keys = keys || c.contains("keys");
    if (keys) doc["animcurve"] = 2;
    doc["channels"] = json::array();
    for (const json& c : channels) doc["channels"].push_back(c);
    return doc.dump();
  }

  Scene unit_scene(const json& head) const {
    Scene s;
    if (head.contains("extras")) s.extras = head["extras"].dump();
    return s;
  }

  ViewOptions view_options(const json& head) const {
    ViewOptions o;
    o.refine_readout = false;  // (the readout is /api/values)
    o.title = head.value("name", std::string());
    if (o.title.empty()) o.title = file_label(label);
    o.duration = head.value("duration", 1.0);
    o.fps = head.value("fps", 30.0);
    o.loop = head.value("loop", false);
    return o;
  }

  // Builds channel object `index` of a document with header `head`: the loader reads it as a
  // scene of that one channel, so every error is the loader's, its pointer moved to the
  // object's place in the document.
  std::optional<Object> build(const json& head, const json& channel, std::size_t index,
                              std::vector<Problem>& problems) const {
    const std::string where = "/channels/" + std::to_string(index);
    auto locate = [&](const SceneError& e) {
      SceneError moved = e;
      if (moved.pointer.rfind("/channels/0", 0) == 0) {
        moved.pointer = where + moved.pointer.substr(11);
      } else if (moved.pointer.empty()) {
        moved.pointer = where;
      }
      moved.line = moved.column = 0;
      problems.push_back({moved.pointer, moved.message, moved.format()});
    };
    if (!channel.is_object()) {
      problems.push_back({where, "a channel is an object", label + ": " + where +
                                                               ": a channel is an object"});
      return std::nullopt;
    }
    const std::string text = document_text(head, {channel});
    const SceneLoad load = load_scene_text(text, label);
    if (!load.ok()) {
      for (const SceneError& e : load.errors) locate(e);
      return std::nullopt;
    }
    const SceneChannels built = build_channels(*load.scene, label);
    if (!built.ok()) {
      for (const SceneError& e : built.errors) locate(e);
      return std::nullopt;
    }
    Object o;
    o.channel = channel;
    o.components = built.channels;
    if (!load.scene->tracks.empty()) o.track = load.scene->tracks.front();
    return o;
  }

  // The page's entry of each component of `o`, in `colours` (one per component: the view's
  // palette over the document's channels). A quaternion track's components are drawn and
  // read out as its normalised rotation, as the view draws them.
  void draw(Object& o, const json& head, std::span<const std::string> colours) const {
    const ViewOptions view = view_options(head);
    const Scene units = unit_scene(head);
    std::optional<DrawnRotation> rotation;
    if (o.track && o.track->type == ValueType::quat) {
      rotation.emplace(o.components, *o.track);
      if (!rotation->valid()) rotation.reset();
    }
    o.data.clear();
    for (std::size_t k = 0; k < o.components.size(); ++k) {
      const Channel& c = o.components[k];
      std::string entry = view_channel_json(c, channel_unit(units, c.name()), view, frame, true,
                                            rotation ? &*rotation : nullptr, k,
                                            k < colours.size() ? colours[k] : std::string_view());
      entry.pop_back();  // the closing brace: the editor's members follow
      entry += ",\"id\":" + json_string(std::to_string(o.id) + "." + std::to_string(k));
      entry += ",\"component\":" + std::to_string(k);
      // The object's own points, in its order: a curve channel's points (a B-spline's de Boor
      // points), a key-form channel's keys (this component's value).
      entry += ",\"points\":[";
      bool first = true;
      auto point = [&](double t, double v) {
        if (!first) entry += ',';
        first = false;
        number(entry, t);
        entry += ',';
        number(entry, v);
      };
      if (o.channel.contains("points") && o.channel["points"].is_array()) {
        for (const json& p : o.channel["points"]) {
          if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number())
            point(p[0].get<double>(), p[1].get<double>());
        }
      } else if (o.channel.contains("keys") && o.channel["keys"].is_array()) {
        for (const json& key : o.channel["keys"]) {
          if (!key.is_object() || !key.contains("t") || !key.contains("v")) continue;
          const json& v = key["v"];
          const json& vk = v.is_array() ? (k < v.size() ? v[k] : json()) : v;
          if (key["t"].is_number() && vk.is_number()) point(key["t"].get<double>(), vk.get<double>());
        }
      }
      entry += "],\"repairs\":[";
      for (std::size_t r = 0; r < c.repairs().size(); ++r) {
        if (r) entry += ',';
        entry += json_string(repair_text(c.repairs()[r]));
      }
      entry += "]";
      if (const auto& key = c.dropped_closing_key()) {
        entry += ",\"notes\":[" +
                 json_string("dropped closing key (" + format_readable(key->x) + ", " +
                             format_readable(key->y) +
                             "): it repeats the first key one period later") +
                 "]";
      } else {
        entry += ",\"notes\":[]";
      }
      entry += '}';
      o.data.push_back(std::move(entry));
    }
  }

  // The palette's colour of every component of the objects, in order; computed again only
  // when the names change (the palette's search takes tens of milliseconds for a big scene,
  // more than an edit's whole rebuild).
  mutable std::vector<std::string> palette_names, palette;
  const std::vector<std::string>& colours_of(const std::vector<ObjectPtr>& objects) const {
    std::vector<std::string> names;
    for (const ObjectPtr& o : objects) {
      for (const Channel& c : o->components) names.push_back(c.name());
    }
    if (names != palette_names || palette.size() != names.size()) {
      palette = channel_colours(names);
      palette_names = std::move(names);
    }
    return palette;
  }
  static std::span<const std::string> slice(const std::vector<std::string>& colours,
                                            std::size_t& at, const Object& o) {
    const std::size_t n = std::min(o.components.size(), colours.size() - std::min(at, colours.size()));
    std::span<const std::string> out(colours.data() + std::min(at, colours.size()), n);
    at += o.components.size();
    return out;
  }

  // Names used twice among the objects: located at the object that is not one of `kept` (the
  // one just edited) where there is one, else at the later.
  std::vector<Problem> name_problems(const std::vector<ObjectPtr>& objects,
                                     const std::vector<ObjectPtr>& kept) const {
    std::set<const Object*> unchanged;
    for (const ObjectPtr& o : kept) unchanged.insert(o.get());
    std::vector<Problem> problems;
    std::vector<std::pair<std::string, std::size_t>> names;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const Object& o = *objects[i];
      names.emplace_back(o.channel.value("name", std::string()), i);
      for (const Channel& c : o.components) {
        if (c.name() != names.back().first) names.emplace_back(c.name(), i);
      }
    }
    std::sort(names.begin(), names.end());
    for (std::size_t j = 1; j < names.size(); ++j) {
      if (names[j].first != names[j - 1].first || names[j].second == names[j - 1].second)
        continue;
      std::size_t a = std::min(names[j].second, names[j - 1].second);
      std::size_t b = std::max(names[j].second, names[j - 1].second);
      if (!unchanged.count(objects[a].get()) && unchanged.count(objects[b].get())) std::swap(a, b);
      const std::string pointer = "/channels/" + std::to_string(b) + "/name";
      const std::string message = json_string(names[j].first) +
                                  " is also a channel name of /channels/" + std::to_string(a) +
                                  ": names are unique in a scene";
      problems.push_back({pointer, message, label + ": " + pointer + ": " + message});
    }
    return problems;
  }

  std::string objects_json(const std::vector<ObjectPtr>& objects,
                           const std::vector<ObjectPtr>* before) const {
    std::set<const Object*> old;
    if (before) {
      for (const ObjectPtr& o : *before) old.insert(o.get());
    }
    std::string out = "\"objects\":[";
    std::string drawn = "\"drawn\":[";
    bool first_drawn = true;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const Object& o = *objects[i];
      const bool same = old.count(&o) > 0;
      if (i) out += ',';
      out += "{\"id\":" + std::to_string(o.id);
      if (!same) out += ",\"channel\":" + o.channel.dump();
      out += '}';
      for (std::size_t k = 0; k < o.data.size(); ++k) {
        if (!first_drawn) drawn += ',';
        first_drawn = false;
        drawn += "{\"id\":" + json_string(std::to_string(o.id) + "." + std::to_string(k));
        if (!same) drawn += ",\"data\":" + o.data[k];
        drawn += '}';
      }
    }
    return out + "]," + drawn + "]";
  }

  std::string header_json() const {
    json h = header;
    h.erase("animcurve");
    return h.dump();
  }

  // GET /api/scene: everything.
  EditResponse scene_response() const {
    std::vector<Channel> all;
    std::vector<std::string> units;
    const Scene unit_source = unit_scene(header);
    for (const ObjectPtr& o : objects) {
      for (const Channel& c : o->components) {
        all.push_back(c);
        units.push_back(channel_unit(unit_source, c.name()));
      }
    }
    ViewOptions view = view_options(header);
    view.units = units;
    std::string body = "{\"file\":" + json_string(label) + ",\"target\":" + json_string(target);
    body += ",\"revision\":" + std::to_string(revision);
    body += ",\"version\":" + json_string(version());
    body += existed ? ",\"exists\":true" : ",\"exists\":false";
    body += saveable ? ",\"saveable\":true" : ",\"saveable\":false";
    body += ",\"note\":" + (note.empty() ? std::string("null") : json_string(note));
    body += ",\"header\":" + header_json();
    body += ',' + objects_json(objects, nullptr);
    // The page's data object: the frame, with every channel's entry (the editor's).
    std::string data = view_data_json(std::span<const Channel>(), view, frame);
    const std::size_t channels_at = data.rfind("\"channels\":[]");
    data.resize(channels_at);
    data += "\"channels\":[";
    bool first = true;
    for (const ObjectPtr& o : objects) {
      for (const std::string& entry : o->data) {
        if (!first) data += ',';
        first = false;
        data += entry;
      }
    }
    data += "],\"editor\":true}";
    body += ",\"data\":" + data + '}';
    return {200, body};
  }
};

std::unique_ptr<EditSession> EditSession::open(const EditSessionOptions& options) {
  auto state = std::make_unique<State>();
  state->options = options;
  state->label = file_label(options.scene);
  if (options.scene == "-") {
    print_error("edit needs a file to edit, not standard input");
    return nullptr;
  }
  std::optional<Scene> scene;
  if (file_exists(options.scene)) {
    std::optional<LoadedScene> loaded = load_and_build(options.scene, options.gltf);
    if (!loaded) return nullptr;
    state->existed = true;
    // One rule for every file that is not an animcurve scene: it is read for viewing and
    // editing, and saved only as a new scene file.
    const bool scene_file = loaded->animations.empty() && !is_maya_anim_file(options.scene);
    if (!scene_file) {
      state->saveable = options.save_as.has_value();
      state->note = state->label +
                    " is not an animcurve scene file: the editor saves it only as a new scene "
                    "file (animcurve edit " +
                    state->label + " --save-as NEW.json)";
    }
    scene = std::move(loaded->scene);
  } else {
    if (!options.gltf.animation.empty()) {
      print_error(state->label + " does not exist: --animation needs a file to choose from");
      return nullptr;
    }
    scene = Scene{};
    scene->version = 2;
  }
  state->target = options.save_as.value_or(options.scene);
  if (options.save_as && file_exists(*options.save_as)) {
    // Saving over another existing file is what --save-as asks for; its content is kept as
    // FILE~ like SCENE's.
  }
  state->disk = digest(read_bytes(state->target));

  // The document: the scene as save_scene writes it.
  json doc = json::parse(save_scene(*scene), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) {
    print_error("internal error: the scene's text does not read back");
    return nullptr;
  }
  json channels = doc["channels"];
  doc.erase("channels");
  state->header = doc;
  std::vector<Channel> all;
  std::vector<Problem> problems;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    std::optional<Object> o = state->build(state->header, channels[i], i, problems);
    if (!o) {
      for (const Problem& p : problems) print_error(p.text);
      return nullptr;
    }
    o->id = state->next_id++;
    for (const Channel& c : o->components) all.push_back(c);
    state->objects.push_back(std::make_shared<Object>(std::move(*o)));
  }
  state->frame = view_frame(all, state->view_options(state->header));
  const std::vector<std::string> colours = state->colours_of(state->objects);
  std::size_t at = 0;
  for (std::size_t i = 0; i < state->objects.size(); ++i) {
    auto o = std::make_shared<Object>(*state->objects[i]);
    state->draw(*o, state->header, State::slice(colours, at, *o));
    state->objects[i] = o;
  }
  return std::unique_ptr<EditSession>(new EditSession(std::move(state)));
}

EditSession::EditSession(std::unique_ptr<State> state) : state_(std::move(state)) {}
EditSession::~EditSession() = default;

const std::string& EditSession::target() const { return state_->target; }

EditResponse EditSession::scene() {
  std::lock_guard lock(state_->mutex);
  return state_->scene_response();
}

EditResponse EditSession::reload() {
  EditSessionOptions options;
  {
    std::lock_guard lock(state_->mutex);
    options = state_->options;
  }
  std::unique_ptr<EditSession> fresh = open(options);
  if (!fresh) return error_response(422, state_->label + " cannot be read now (see the terminal)");
  std::lock_guard lock(state_->mutex);
  const std::uint64_t revision = state_->revision + 1;
  const std::uint64_t next_id = state_->next_id;
  const std::uint64_t saves = state_->saves;
  State& s = *fresh->state_;
  state_->header = s.header;
  state_->frame = s.frame;
  state_->disk = s.disk;
  state_->existed = s.existed;
  state_->objects.clear();
  // Fresh ids, so that the page never takes a reloaded object for one it holds.
  for (const ObjectPtr& o : s.objects) {
    auto copy = std::make_shared<Object>(*o);
    copy->id = state_->next_id = std::max(state_->next_id, next_id) + 1;
    state_->objects.push_back(copy);
  }
  const std::vector<std::string> colours = state_->colours_of(state_->objects);
  std::size_t at = 0;
  for (std::size_t i = 0; i < state_->objects.size(); ++i) {
    auto o = std::make_shared<Object>(*state_->objects[i]);
    state_->draw(*o, state_->header, State::slice(colours, at, *o));
    state_->objects[i] = o;
  }
  state_->revision = revision;
  state_->saves = saves + 1;
  return state_->scene_response();
}

EditResponse EditSession::edit(std::string_view body) {
  const json request = json::parse(body, nullptr, false);
  if (request.is_discarded() || !request.is_object())
    return error_response(400, "the request is not a JSON object");
  std::lock_guard lock(state_->mutex);
  State& s = *state_;
  if (!request.contains("revision") || !request["revision"].is_number_unsigned() ||
      request["revision"].get<std::uint64_t>() != s.revision) {
    return error_response(409,
                          "the scene was changed elsewhere (another tab, or a reload) since this "
                          "page read it: reload the page",
                          "\"revision\":" + std::to_string(s.revision));
  }
  if (!request.contains("ops") || !request["ops"].is_array())
    return error_response(400, "the request has no \"ops\" array");

  std::vector<ObjectPtr> next = s.objects;
  json header = s.header;
  bool all_changed = false;
  std::vector<Problem> problems;
  auto problem = [&](const std::string& pointer, const std::string& message) {
    problems.push_back({pointer, message, s.label + ": " + pointer + ": " + message});
  };
  auto index_of = [&](const json& op, std::size_t limit, std::size_t& index) {
    if (!op.contains("index") || !op["index"].is_number_unsigned() ||
        op["index"].get<std::uint64_t>() >= limit) {
      problem("/channels", "the edit names no channel object (an \"index\" below " +
                               std::to_string(limit) + ")");
      return false;
    }
    index = op["index"].get<std::size_t>();
    return true;
  };
  for (const json& op : request["ops"]) {
    const std::string kind = op.is_object() ? op.value("op", std::string()) : std::string();
    std::size_t index = 0;
    if (kind == "set" || kind == "insert") {
      if (!index_of(op, next.size() + (kind == "insert" ? 1 : 0), index)) break;
      if (!op.contains("channel")) {
        problem("/channels/" + std::to_string(index), "the edit has no \"channel\"");
        break;
      }
      std::optional<Object> o = s.build(header, op["channel"], index, problems);
      if (!o) break;
      o->id = kind == "set" ? next[index]->id : s.next_id++;
      auto ptr = std::make_shared<Object>(std::move(*o));
      if (kind == "set") {
        next[index] = ptr;
      } else {
        next.insert(next.begin() + static_cast<std::ptrdiff_t>(index), ptr);
      }
    } else if (kind == "delete") {
      if (!index_of(op, next.size(), index)) break;
      next.erase(next.begin() + static_cast<std::ptrdiff_t>(index));
    } else if (kind == "scene") {
      for (const char* member : {"name", "duration", "fps", "loop"}) {
        if (op.contains(member)) header[member] = op[member];
      }
      all_changed = true;
    } else if (kind == "insert-key") {
      if (!index_of(op, next.size(), index)) break;
      const Object& o = *next[index];
      const std::string where = "/channels/" + std::to_string(index);
      if (!op.contains("t") || !op["t"].is_number() || !std::isfinite(op["t"].get<double>())) {
        problem(where, "a key is inserted at a finite time \"t\"");
        break;
      }
      const double t = op["t"].get<double>();
      json channel = o.channel;
      // The curve's value at t: each component's, a quaternion normalised as eval prints it.
      std::vector<double> value;
      if (o.track) {
        const glm::dvec4 v = evaluate_track(o.components, *o.track, t);
        for (std::size_t k = 0; k < o.components.size(); ++k) value.push_back(v[static_cast<int>(k)]);
      } else {
        value.push_back(o.components.front().value(t));
      }
      if (channel.contains("keys")) {
        json& keys = channel["keys"];
        std::size_t at = 0;
        while (at < keys.size() && keys[at].value("t", 0.0) < t) ++at;
        if (at < keys.size() && keys[at].value("t", 0.0) == t) {
          problem(where + "/keys/" + std::to_string(at) + "/t",
                  "there is a key at t = " + format_number(t) + " already");
          break;
        }
        json key = json::object();
        key["t"] = t;
        if (o.track) {
          key["v"] = value;
        } else {
          key["v"] = value.front();
        }
        // The segment the key splits keeps its interpolation on both sides; the tangents are
        // the channel's rule (the format's default), as a key inserted into an F-curve.
        if (at > 0) {
          for (const char* member : {"interp", "ease", "back", "amplitude", "period"}) {
            if (keys[at - 1].contains(member)) key[member] = keys[at - 1][member];
          }
        }
        keys.insert(keys.begin() + static_cast<std::ptrdiff_t>(at), key);
      } else {
        json& points = channel["points"];
        std::size_t at = 0;
        while (at < points.size() && points[at].is_array() && !points[at].empty() &&
               points[at][0].get<double>() < t)
          ++at;
        points.insert(points.begin() + static_cast<std::ptrdiff_t>(at), json::array({t, value.front()}));
      }
      std::optional<Object> built = s.build(header, channel, index, problems);
      if (!built) break;
      built->id = o.id;
      next[index] = std::make_shared<Object>(std::move(*built));
    } else {
      problem("/channels", "unknown edit " + json(kind).dump() +
                               " (set, insert, delete, scene, insert-key)");
      break;
    }
  }
  if (problems.empty() && all_changed) {
    // The scene's timing is every channel's: validate the header, rebuild them all.
    std::vector<ObjectPtr> rebuilt;
    for (std::size_t i = 0; i < next.size() && problems.empty(); ++i) {
      std::optional<Object> o = s.build(header, next[i]->channel, i, problems);
      if (!o) break;
      o->id = next[i]->id;
      rebuilt.push_back(std::make_shared<Object>(std::move(*o)));
    }
    if (next.empty()) {
      // No channel to carry the header to the loader: an empty scene of it.
      const SceneLoad load = load_scene_text(s.document_text(header, {}), s.label);
      for (const SceneError& e : load.errors)
        problems.push_back({e.pointer, e.message, e.format()});
    }
    next = std::move(rebuilt);
  }
  if (problems.empty()) {
    std::vector<Problem> names = s.name_problems(next, s.objects);
    problems.insert(problems.end(), names.begin(), names.end());
  }
  if (!problems.empty()) return {422, problems_body(problems)};

  if (all_changed) {
    std::vector<Channel> all;
    for (const ObjectPtr& o : next) all.insert(all.end(), o->components.begin(), o->components.end());
    s.frame = view_frame(all, s.view_options(header));
  }
  // The page's entries of the objects that changed (an entry names its object by id, so one
  // that only moved keeps its entries).
  // (An entry kept keeps the colour it was given, even where an inserted channel shifts the
  // palette's order.)
  std::set<const Object*> old;
  for (const ObjectPtr& o : s.objects) old.insert(o.get());
  const std::vector<std::string> colours = s.colours_of(next);
  std::size_t at = 0;
  for (std::size_t i = 0; i < next.size(); ++i) {
    const std::span<const std::string> own = State::slice(colours, at, *next[i]);
    if (!all_changed && old.count(next[i].get())) continue;
    auto o = std::make_shared<Object>(*next[i]);
    s.draw(*o, header, own);
    next[i] = o;
  }
  std::vector<ObjectPtr> before = std::move(s.objects);
  s.objects = std::move(next);
  s.header = std::move(header);
  ++s.revision;
  std::string out = "{\"revision\":" + std::to_string(s.revision);
  out += ",\"header\":" + s.header_json();
  out += ',' + s.objects_json(s.objects, &before) + '}';
  return {200, out};
}

EditResponse EditSession::values(std::string_view body) {
  const json request = json::parse(body, nullptr, false);
  if (request.is_discarded() || !request.is_object() || !request.contains("t") ||
      !request["t"].is_array())
    return error_response(400, "the request is not {\"t\": [times]}");
  std::vector<double> times;
  for (const json& t : request["t"]) {
    if (!t.is_number() || !std::isfinite(t.get<double>()))
      return error_response(422, "every time is a finite number");
    times.push_back(t.get<double>());
  }
  if (times.size() > 100000) return error_response(413, "at most 100000 times at once");
  std::lock_guard lock(state_->mutex);
  std::string out = "{\"values\":[";
  bool first = true;
  for (const ObjectPtr& o : state_->objects) {
    for (std::size_t k = 0; k < o->components.size(); ++k) {
      if (!first) out += ',';
      first = false;
      out += '[';
      for (std::size_t j = 0; j < times.size(); ++j) {
        if (j) out += ',';
        // What eval prints: a track's components from the whole track (a quaternion
        // normalised), every other channel its own value.
        const double v = o->track ? evaluate_track(o->components, *o->track, times[j])[static_cast<int>(k)]
                                  : o->components[k].value(times[j]);
        number(out, v);
      }
      out += ']';
    }
  }
  return {200, out + "]}"};
}

EditResponse EditSession::save(std::string_view body, std::string_view if_match) {
  const json request = body.empty() ? json::object() : json::parse(body, nullptr, false);
  if (request.is_discarded() || !request.is_object())
    return error_response(400, "the request is not a JSON object");
  const bool overwrite = request.value("overwrite", false);
  std::lock_guard lock(state_->mutex);
  State& s = *state_;
  if (!s.saveable) return error_response(403, s.note);
  if (!overwrite && if_match != s.version()) {
    return error_response(409,
                          "this page's copy is not the last one saved (another tab saved, or the "
                          "file was reloaded): reload, or overwrite",
                          "\"conflict\":\"version\"");
  }
  const std::optional<std::string> on_disk = read_bytes(s.target);
  if (!overwrite && digest(on_disk) != s.disk) {
    return error_response(409,
                          file_label(s.target) +
                              " changed on disk since it was read: reload it, or overwrite it",
                          "\"conflict\":\"disk\"");
  }
  // The whole document, validated as the loader reads it.
  std::vector<json> channels;
  for (const ObjectPtr& o : s.objects) channels.push_back(o->channel);
  const std::string text = s.document_text(s.header, channels);
  const SceneLoad load = load_scene_text(text, file_label(s.target));
  std::vector<Problem> problems;
  if (load.ok()) {
    const SceneChannels built = build_channels(*load.scene, file_label(s.target));
    for (const SceneError& e : built.errors) problems.push_back({e.pointer, e.message, e.format()});
  } else {
    for (const SceneError& e : load.errors) problems.push_back({e.pointer, e.message, e.format()});
  }
  if (!problems.empty()) return {422, problems_body(problems)};
  const std::string saved = save_scene(*load.scene);
  // Read-only as the -o rules read it: no write permission bit (docs/robustness.md).
  struct stat st {};
  if (on_disk && !s.options.force && ::stat(s.target.c_str(), &st) == 0 && (st.st_mode & 0222) == 0) {
    return error_response(403, file_label(s.target) +
                                   " is read-only: nothing was written (start the editor with "
                                   "--force to replace it)");
  }
  // The previous content as FILE~, then the new one, each replaced atomically.
  if (on_disk) {
    Output backup;
    if (!backup.open(s.target + "~", s.options.force))
      return error_response(500, "cannot write " + file_label(s.target + "~") +
                                     ": nothing was saved (the terminal says why)");
    backup.write(*on_disk);
    if (!backup.commit())
      return error_response(500, "cannot write " + file_label(s.target + "~") +
                                     ": nothing was saved (the terminal says why)");
  }
  Output out;
  if (!out.open(s.target, s.options.force))
    return error_response(500, "cannot write " + file_label(s.target) + " (the terminal says why)");
  out.write(saved);
  if (!out.commit())
    return error_response(500, "cannot write " + file_label(s.target) + " (the terminal says why)");
  s.disk = digest(std::optional<std::string>(saved));
  s.existed = true;
  ++s.saves;
  return {200, "{\"version\":" + json_string(s.version()) + ",\"file\":" +
                   json_string(file_label(s.target)) + ",\"bytes\":" +
                   std::to_string(saved.size()) + '}'};
}

}  // namespace animcurve::cli
