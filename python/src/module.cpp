// The animcurve Python module: scenes (load, loads, save, to_json, eval), channels (value,
// derivative, built in code through the scene loader) and the located errors as SceneError.
// Sampler and check are bound in sampler.cpp and check.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <animcurve/channels/frames.hpp>
#include <animcurve/channels/track.hpp>
#include <animcurve/engine/number.hpp>

#include "common.hpp"

namespace animcurve::python {

std::string type_name(py::handle h) {
  return py::str(py::type::handle_of(h).attr("__name__")).cast<std::string>();
}

namespace {

using Array = py::array_t<double, py::array::c_style>;

// The first non-finite entry of `times`, as an error naming it.
void require_finite(const Times& times, const char* name) {
  const double* t = times.data();
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (std::isfinite(t[i])) continue;
    std::string where =
        times.scalar ? std::string(name) : std::string(name) + "[" + std::to_string(i) + "]";
    if (!times.scalar && times.array.ndim() != 1) {
      where = std::string(name) + ".flat[" + std::to_string(i) + "]";
    }
    throw py::value_error(std::string(name) + " must be finite numbers: " + where + " is " +
                          format_number(t[i]));
  }
}

bool is_array_like(py::handle t) {
  return py::isinstance<py::array>(t) || PyList_Check(t.ptr()) || PyTuple_Check(t.ptr());
}

// np.asarray(t, dtype=float64, order="C"): NumPy's own conversion, which refuses strings, None
// and the like, and keeps the shape (a 0-d array stays 0-d); nullptr (the Python error cleared)
// when it fails.
py::object as_float64_array(py::handle t) {
  try {
    return py::module_::import("numpy").attr("asarray")(t, py::arg("dtype") = "float64",
                                                        py::arg("order") = "C");
  } catch (py::error_already_set&) {
    return py::object();
  }
}

Times array_times(py::handle t, const char* name) {
  Times out;
  out.scalar = false;
  {
    // np.asarray(["0.5"], dtype=float64) would parse the strings: a number is refused as a
    // string everywhere, so the input's own dtype must be numeric (bool, int or float).
    py::object raw;
    try {
      raw = py::isinstance<py::array>(t) ? py::reinterpret_borrow<py::object>(t)
                                         : py::module_::import("numpy").attr("asarray")(t);
    } catch (py::error_already_set&) {
    }
    const std::string kind =
        raw ? py::str(raw.attr("dtype").attr("kind")).cast<std::string>() : std::string("O");
    if (kind != "b" && kind != "i" && kind != "u" && kind != "f") {
      throw py::type_error(std::string(name) + " must be a number or an array of numbers, got " +
                           (py::isinstance<py::array>(t)
                                ? "an array of " + py::str(t.attr("dtype")).cast<std::string>()
                                : "a " + type_name(t) + " that is not all numbers"));
    }
  }
  py::object converted = as_float64_array(t);
  if (!converted) {
    throw py::type_error(std::string(name) + " must be a number or an array of numbers, got " +
                         (py::isinstance<py::array>(t)
                              ? "an array of " + py::str(t.attr("dtype")).cast<std::string>()
                              : "a " + type_name(t) + " that is not all numbers"));
  }
  out.array = py::reinterpret_borrow<Array>(converted);
  return out;
}

}  // namespace

Times to_times(py::handle t, const char* name) {
  Times out;
  if (is_array_like(t)) {
    out = array_times(t, name);
  } else {
    if (PyUnicode_Check(t.ptr()) || PyBytes_Check(t.ptr())) {
      throw py::type_error(std::string(name) + " must be a number or an array of numbers, got a " +
                           type_name(t));
    }
    const double v = PyFloat_AsDouble(t.ptr());
    if (v == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      throw py::type_error(std::string(name) + " must be a number or an array of numbers, got a " +
                           type_name(t));
    }
    out.value = v;
  }
  require_finite(out, name);
  return out;
}

Times to_time_list(py::handle t, const char* name) {
  if (!is_array_like(t)) {
    throw py::type_error(std::string(name) + " must be a sequence or a 1-D array of times, got a " +
                         type_name(t));
  }
  Times out = array_times(t, name);
  if (out.array.ndim() != 1) {
    throw py::value_error(std::string(name) + " must be one-dimensional, got an array of " +
                          std::to_string(out.array.ndim()) + " dimensions");
  }
  require_finite(out, name);
  return out;
}

namespace {

// --- Python values to JSON, for channels built in code -------------------------------------

using ojson = nlohmann::ordered_json;

std::string child(const std::string& pointer, const std::string& key) {
  std::string escaped;
  for (char c : key) {
    if (c == '~') {
      escaped += "~0";
    } else if (c == '/') {
      escaped += "~1";
    } else {
      escaped += c;
    }
  }
  return pointer + "/" + escaped;
}

// A Python value as JSON. Non-finite numbers have no JSON form: they become errors at their
// place (the loader would report the null they turn into).
ojson to_json(py::handle h, const std::string& pointer, const std::string& file,
              std::vector<SceneError>& errors) {
  PyObject* o = h.ptr();
  if (o == Py_None) return nullptr;
  if (PyBool_Check(o)) return o == Py_True;
  if (PyLong_Check(o)) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(o, &overflow);
    if (overflow == 0 && !(v == -1 && PyErr_Occurred())) return v;
    PyErr_Clear();
    const double d = PyLong_AsDouble(o);
    if (d == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      errors.push_back(
          {ErrorKind::range, file, 0, 0, pointer, "the integer is too large for a number"});
      return nullptr;
    }
    return d;
  }
  if (PyFloat_Check(o)) {
    const double d = PyFloat_AsDouble(o);
    if (!std::isfinite(d)) {
      errors.push_back({ErrorKind::range, file, 0, 0, pointer,
                        "numbers must be finite, got " + format_number(d)});
      return nullptr;
    }
    return d;
  }
  if (PyUnicode_Check(o)) return h.cast<std::string>();
  if (PyDict_Check(o)) {
    ojson out = ojson::object();
    for (auto item : py::reinterpret_borrow<py::dict>(h)) {
      if (!PyUnicode_Check(item.first.ptr())) {
        throw py::type_error("the keys of a dict in a channel must be strings, got a " +
                             type_name(item.first) + " at " + (pointer.empty() ? "/" : pointer));
      }
      const std::string key = item.first.cast<std::string>();
      out[key] = to_json(item.second, child(pointer, key), file, errors);
    }
    return out;
  }
  if (py::hasattr(h, "tolist") && !PyList_Check(o) && !PyTuple_Check(o)) {
    // NumPy arrays and scalars.
    return to_json(h.attr("tolist")(), pointer, file, errors);
  }
  if (PyList_Check(o) || PyTuple_Check(o)) {
    ojson out = ojson::array();
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(h);
    for (std::size_t i = 0; i < seq.size(); ++i) {
      out.push_back(to_json(seq[i], pointer + "/" + std::to_string(i), file, errors));
    }
    return out;
  }
  const double d = PyFloat_AsDouble(o);  // numbers.Real such as Fraction
  if (!(d == -1.0 && PyErr_Occurred())) return to_json(py::float_(d), pointer, file, errors);
  PyErr_Clear();
  throw py::type_error("cannot use a " + type_name(h) + " in a channel (at " +
                       (pointer.empty() ? "/" : pointer) +
                       "): use numbers, strings, booleans, lists and dicts");
}

// Errors of a one-channel scene, made relative to the channel: "/channels/0/points/2" is
// "/points/2", the scene's "/duration" is the "period" option.
std::vector<SceneError> channel_relative(std::vector<SceneError> errors) {
  const std::string prefix = "/channels/0";
  for (SceneError& e : errors) {
    if (e.pointer.rfind(prefix, 0) == 0) {
      e.pointer = e.pointer.substr(prefix.size());
    } else if (e.pointer == "/duration") {
      e.pointer = "/period";
    }
  }
  return errors;
}

// Builds a channel from a JSON channel object and the options, through the scene loader so
// the validation and its messages are the file format's.
PyChannel build_in_code(ojson channel, const py::kwargs& options, const std::string& file) {
  std::vector<SceneError> errors;
  ojson scene = ojson::object();
  scene["animcurve"] = 2;
  scene["duration"] = 1.0;
  scene["fps"] = 30.0;
  const std::string scene_options[] = {"period", "fps", "time"};
  for (auto item : options) {
    const std::string key = item.first.cast<std::string>();
    ojson value = to_json(item.second, "/" + key, file, errors);
    bool scene_level = false;
    for (const std::string& s : scene_options) scene_level = scene_level || key == s;
    if (!scene_level) {
      channel[key] = std::move(value);
      continue;
    }
    if (key == "time") {
      scene["time"] = std::move(value);
      continue;
    }
    if (!value.is_number() || !(value.get<double>() > 0.0)) {
      errors.push_back(
          {value.is_number() ? ErrorKind::range : ErrorKind::type, file, 0, 0, "/" + key,
           "\"" + key + "\" must be a number > 0 (" +
               (key == "period" ? std::string("the period of a wrapped channel: a scene's "
                                              "duration")
                                : std::string("frames per second")) +
               "), got " + value.dump()});
      continue;
    }
    scene[key == "period" ? "duration" : "fps"] = std::move(value);
  }
  if (!channel.contains("name")) channel["name"] = "channel";
  if (!errors.empty()) throw SceneErrors(std::move(errors));
  scene["channels"] = ojson::array({std::move(channel)});
  const std::string text = scene.dump(-1, ' ', false, ojson::error_handler_t::replace);

  SceneLoad load = load_scene_text(text, file);
  if (!load.ok()) throw SceneErrors(channel_relative(std::move(load.errors)));
  SceneChannels built = build_channels(*load.scene, file);
  if (!built.ok()) throw SceneErrors(channel_relative(std::move(built.errors)));
  return PyChannel{std::make_shared<const Channel>(std::move(built.channels.front()))};
}

// --- Channels -------------------------------------------------------------------------------

// f(channel, t) over a float or an array of times: a float, or an array of their shape.
template <class F>
FloatOrArray map_times(const Channel& c, py::handle t, F f) {
  Times times = to_times(t, "t");
  if (times.scalar) return py::float_(f(c, times.value));
  std::vector<py::ssize_t> shape(times.array.shape(), times.array.shape() + times.array.ndim());
  Array out(shape);
  const double* in = times.array.data();
  double* o = out.mutable_data();
  const auto n = static_cast<std::size_t>(times.array.size());
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) o[i] = f(c, in[i]);
  }
  return out;
}

py::array_t<double> points_array(std::span<const glm::dvec2> points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    w(static_cast<py::ssize_t>(i), 0) = points[i].x;
    w(static_cast<py::ssize_t>(i), 1) = points[i].y;
  }
  return out;
}

// --- Scenes ---------------------------------------------------------------------------------

// Loads and builds into `s`, which is left as it was when the scene has errors.
void assign_scene(PyScene& s, SceneLoad load, const std::string& file) {
  if (!load.ok()) throw SceneErrors(std::move(load.errors));
  SceneChannels built = build_channels(*load.scene, file);
  if (!built.ok()) throw SceneErrors(std::move(built.errors));
  s.scene = std::move(*load.scene);
  s.file = file;
  s.channels = std::make_shared<const std::vector<Channel>>(std::move(built.channels));
  s.mapping = py::object();
  s.sampler.reset();
}

std::shared_ptr<PyScene> make_scene(SceneLoad load, const std::string& file) {
  auto s = std::make_shared<PyScene>();
  assign_scene(*s, std::move(load), file);
  return s;
}

// A new empty scene, validated by the loader like a file's header.
std::shared_ptr<PyScene> new_scene(const Number& duration, const Number& fps, bool loop,
                                   const std::string& name, const JsonArg& extras) {
  const std::string file = "<Scene>";
  std::vector<SceneError> errors;
  ojson scene = ojson::object();
  scene["animcurve"] = 1;
  scene["name"] = name;
  scene["duration"] = to_json(duration, "/duration", file, errors);
  scene["fps"] = to_json(fps, "/fps", file, errors);
  scene["loop"] = loop;
  if (!extras.is_none()) scene["extras"] = to_json(extras, "/extras", file, errors);
  scene["channels"] = ojson::array();
  if (!errors.empty()) throw SceneErrors(std::move(errors));
  return make_scene(
      load_scene_text(scene.dump(-1, ' ', false, ojson::error_handler_t::replace), file), file);
}

ChannelObject scene_item(PyScene& s, const NameArg& name) {
  if (!PyUnicode_Check(name.ptr())) {
    throw py::type_error("a scene's channels are named by str, got a " + type_name(name));
  }
  const std::string n = name.cast<std::string>();
  const std::optional<std::size_t> i = find_channel(*s.channels, n);
  if (!i) throw py::key_error(unknown_channel_message(*s.channels, n));
  // One Channel object per channel while the scene is unchanged: scene[n] is scene[n].
  if (!s.mapping) s.mapping = py::dict();
  py::dict cache = py::reinterpret_borrow<py::dict>(s.mapping);
  if (!cache.contains(name)) cache[name] = py::cast(s.channel(*i));
  return cache[name];
}

std::shared_ptr<PyScene> load_path(const PathArg& path) {
  const std::string p = py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
  SceneLoad load;
  {
    py::gil_scoped_release release;
    load = load_scene_file(p);
  }
  return make_scene(std::move(load), file_label(p));
}

std::shared_ptr<PyScene> load_text(const TextArg& text, const std::string& file) {
  std::string t;
  if (PyBytes_Check(text.ptr())) {
    t = text.cast<std::string>();
  } else if (PyUnicode_Check(text.ptr())) {
    t = text.cast<std::string>();
  } else {
    throw py::type_error("loads() takes the scene's JSON text as str or bytes, got a " +
                         type_name(text));
  }
  return make_scene(load_scene_text(t, file), file);
}

// The frames k/fps from start to end, both included (frames.hpp), as `animcurve eval` lists
// them.
std::vector<double> frames_of(double start, double end, double fps) {
  if (!std::isfinite(start) || !std::isfinite(end) || !std::isfinite(fps)) {
    throw py::value_error("frames(): fps, start and end must be finite numbers");
  }
  if (!(fps > 0)) throw py::value_error("frames(): fps must be > 0, got " + format_number(fps));
  if (end < start) {
    throw py::value_error("frames(): end " + format_number(end) + " is before start " +
                          format_number(start));
  }
  const double count = frame_count(start, end, fps);
  if (!(count <= kMaxFrames)) {
    throw py::value_error("frames(): " + format_number(count) + " frames; at most " +
                          format_number(kMaxFrames));
  }
  return frame_times(start, end, fps);
}

}  // namespace

std::vector<std::size_t> pick_channels(const PyScene& s, py::handle names) {
  const std::vector<Channel>& channels = *s.channels;
  std::vector<std::size_t> picked;
  if (names.is_none()) {
    for (std::size_t i = 0; i < channels.size(); ++i) picked.push_back(i);
    return picked;
  }
  std::vector<std::string> wanted;
  if (PyUnicode_Check(names.ptr())) {
    wanted.push_back(names.cast<std::string>());
  } else {
    for (py::handle n : py::iter(names)) {
      if (!PyUnicode_Check(n.ptr())) {
        throw py::type_error("channels must be channel names (str), got a " + type_name(n));
      }
      wanted.push_back(n.cast<std::string>());
    }
  }
  for (const std::string& name : wanted) {
    const std::optional<std::size_t> i = find_channel(channels, name);
    if (i) {
      picked.push_back(*i);
      continue;
    }
    // A track's name stands for its components, in order.
    const auto track = std::find_if(s.scene.tracks.begin(), s.scene.tracks.end(),
                                    [&](const Track& t) { return t.name == name; });
    if (track == s.scene.tracks.end()) throw py::key_error(unknown_channel_message(channels, name));
    for (std::size_t c = 0; c < component_count(track->type); ++c)
      picked.push_back(track->first + c);
  }
  return picked;
}

namespace {

// The quaternion track each picked channel belongs to (nullptr for the others): its values are
// the track's, normalised (docs/channels.md, "Tracks"), as `animcurve eval` prints them.
std::vector<const Track*> quaternion_tracks(const PyScene& s,
                                            const std::vector<std::size_t>& picked) {
  std::vector<const Track*> out(picked.size(), nullptr);
  for (std::size_t k = 0; k < picked.size(); ++k) {
    for (const Track& t : s.scene.tracks) {
      if (t.type == ValueType::quat && picked[k] >= t.first && picked[k] < t.first + 4) out[k] = &t;
    }
  }
  return out;
}

// out[f * width + k] = channel picked[k] at t[f], exact or from the runtime sampler; without
// the GIL. A quaternion track's component is the normalised track's.
void fill_values(const PyScene& s, const double* t, std::size_t count,
                 const std::vector<std::size_t>& picked, bool runtime, double* o) {
  const std::size_t width = picked.size();
  const std::vector<Channel>& channels = *s.channels;
  const std::vector<const Track*> quats = quaternion_tracks(s, picked);
  py::gil_scoped_release release;
  if (!runtime) {
    for (std::size_t f = 0; f < count; ++f) {
      for (std::size_t k = 0; k < width; ++k) {
        o[f * width + k] = quats[k] != nullptr
                               ? evaluate_track(channels, *quats[k],
                                                t[f])[static_cast<int>(picked[k] - quats[k]->first)]
                               : channels[picked[k]].value(t[f]);
      }
    }
    return;
  }
  // Every channel, so that each quaternion track is sampled whole and normalised; then the
  // picked ones.
  SamplerCursor cursor = s.sampler->make_cursor();
  std::vector<float> row(channels.size());
  for (std::size_t f = 0; f < count; ++f) {
    s.sampler->sample(t[f], cursor, row);
    for (std::size_t k = 0; k < width; ++k) {
      // A value beyond float's range cannot come from the sampler: the exact value stands in
      // for the infinity, as `animcurve eval --runtime` prints it.
      const float v = row[picked[k]];
      o[f * width + k] =
          std::isfinite(v) ? static_cast<double>(v) : channels[picked[k]].value(t[f]);
    }
  }
}

py::array_t<double> eval_scene(PyScene& s, const TimeList& times_arg, const NamesArg& names,
                               bool runtime) {
  std::vector<double> frames;
  Times times;
  if (times_arg.is_none()) {
    frames = frames_of(0.0, s.scene.duration, s.scene.fps);
  } else {
    times = to_time_list(times_arg, "times");
  }
  const double* t = times_arg.is_none() ? frames.data() : times.data();
  const std::size_t count = times_arg.is_none() ? frames.size() : times.size();
  const std::vector<std::size_t> picked = pick_channels(s, names);
  py::array_t<double> out(
      {static_cast<py::ssize_t>(count), static_cast<py::ssize_t>(picked.size())});
  if (runtime && !s.sampler) {
    py::gil_scoped_release release;
    s.sampler = std::make_shared<const Sampler>(SamplerBuilder::build(*s.channels, s.scene.tracks));
  }
  fill_values(s, t, count, picked, runtime, out.mutable_data());
  return out;
}

py::object json_to_python(const nlohmann::json& v) {
  if (v.is_null()) return py::none();
  return py::module_::import("json").attr("loads")(v.dump());
}

// An error's fields by their Python names.
py::dict error_dict(const SceneError& e) {
  py::dict d;
  d["kind"] = std::string(to_string(e.kind));
  d["file"] = e.file;
  d["line"] = e.line;
  d["column"] = e.column;
  d["where"] = e.pointer;
  d["pointer"] = e.pointer;
  d["message"] = e.message;
  return d;
}

std::string error_repr(const SceneError& e) {
  return "LocatedError(" + py::repr(py::str(e.format())).cast<std::string>() + ")";
}

}  // namespace

}  // namespace animcurve::python

namespace ap = animcurve::python;
using animcurve::Channel;
using animcurve::SceneError;
using ap::py::arg;

PYBIND11_MODULE(_animcurve, m) {
  namespace py = pybind11;
  m.doc() =
      "animcurve: keyframe-animation curves. Scenes load from the JSON scene format; channels "
      "evaluate exactly in double precision; the Sampler is the float runtime.";
  m.attr("__version__") = ANIMCURVE_VERSION;

  py::class_<SceneError>(m, "LocatedError",
                         "One located problem of a scene: what failed (kind, e.g. 'range'), "
                         "file, line and column (errors of the JSON text, 1-based, 0 when "
                         "unknown) or a JSON pointer such as '/channels/3/points/7' (where), "
                         "and the message.")
      .def_property_readonly("kind",
                             [](const SceneError& e) { return std::string(to_string(e.kind)); })
      .def_readonly("file", &SceneError::file)
      .def_readonly("line", &SceneError::line)
      .def_readonly("column", &SceneError::column)
      .def_readonly("where", &SceneError::pointer)
      .def_readonly("pointer", &SceneError::pointer, "The same as where.")
      .def_readonly("message", &SceneError::message)
      .def("format", &SceneError::format,
           "'FILE:LINE:COLUMN: message', 'FILE: /pointer: message' or 'FILE: message'.")
      .def("as_dict", &ap::error_dict)
      .def("__str__", &SceneError::format)
      .def("__repr__", &ap::error_repr);

  static py::handle scene_error_type = PyErr_NewExceptionWithDoc(
      "animcurve.SceneError",
      "An invalid scene or channel. `errors` lists every problem as a LocatedError; kind, "
      "where, line, column, file and message are the first one's; str() is their formatted "
      "messages, one per line.",
      PyExc_ValueError, nullptr);
  m.add_object("SceneError", scene_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ap::SceneErrors& e) {
      py::list items;
      std::string text;
      for (const SceneError& err : e.errors) {
        items.append(py::cast(err));
        text += (text.empty() ? "" : "\n") + err.format();
      }
      if (text.empty()) text = "invalid scene";
      py::object exc = scene_error_type(text);
      exc.attr("errors") = items;
      if (!e.errors.empty()) {
        for (const auto& [name, value] : ap::error_dict(e.errors.front())) {
          if (name.cast<std::string>() != "pointer") py::setattr(exc, name, value);
        }
      }
      PyErr_SetObject(scene_error_type.ptr(), exc.ptr());
    }
  });

  py::class_<ap::PyChannel>(
      m, "Channel",
      "One animated value θ(t). value() and derivative() are exact (double precision) for any "
      "finite time. Channels come from a Scene or are built in code by from_points / from_keys.")
      .def_property_readonly("name", [](const ap::PyChannel& c) { return c->name(); })
      .def_property_readonly(
          "curve", [](const ap::PyChannel& c) { return std::string(animcurve::curve_label(*c)); },
          "The curve type ('linear', 'bezier', …), 'keys' for a key-form "
          "channel.")
      .def_property_readonly("key_form", [](const ap::PyChannel& c) { return c->key_form(); })
      .def_property_readonly("wraps", [](const ap::PyChannel& c) { return c->wraps(); })
      .def_property_readonly("period", [](const ap::PyChannel& c) { return c->period(); })
      .def_property_readonly(
          "pre", [](const ap::PyChannel& c) { return std::string(to_string(c->pre())); })
      .def_property_readonly(
          "post", [](const ap::PyChannel& c) { return std::string(to_string(c->post())); })
      .def_property_readonly("start", [](const ap::PyChannel& c) { return c->start(); })
      .def_property_readonly("end", [](const ap::PyChannel& c) { return c->end(); })
      .def_property_readonly(
          "keys", [](const ap::PyChannel& c) { return ap::points_array(c->keys()); },
          "The keys (t, θ) the curve passes through, an (n, 2) float64 array.")
      .def_property_readonly(
          "points", [](const ap::PyChannel& c) { return ap::points_array(c->points()); },
          "The control points as used (repaired handles, no dropped closing key), (n, 2).")
      .def_property_readonly(
          "knots",
          [](const ap::PyChannel& c) {
            const auto point = [](const std::optional<glm::dvec2>& p) -> py::object {
              if (!p) return py::none();
              return py::make_tuple(p->x, p->y);
            };
            py::list out;
            for (const animcurve::Knot& k : c->knots()) {
              py::dict d;
              d["t"] = k.t;
              d["value"] = k.value;
              d["value_in"] = k.value_in;
              d["next"] =
                  k.next ? py::object(py::str(std::string(animcurve::interpolation_name(*k.next))))
                         : py::object(py::none());
              d["in_handle"] = point(k.in_handle);
              d["out_handle"] = point(k.out_handle);
              out.append(d);
            }
            return out;
          },
          "The built channel as knots, whatever its authoring form: per knot t, value, value_in "
          "(the value arriving: differs for a dual-valued key), next (the interpolation of the "
          "segment it starts, None for the last) and in_handle / out_handle ((t, θ) of its "
          "tangent handles where the form edits handles, else None).")
      .def_property_readonly(
          "pre_slope", [](const ap::PyChannel& c) { return c->pre_slope(); },
          "dθ/dt of linear extrapolation before the first key.")
      .def_property_readonly(
          "post_slope", [](const ap::PyChannel& c) { return c->post_slope(); },
          "dθ/dt of linear extrapolation after the last key.")
      .def_property_readonly(
          "control_points", [](const ap::PyChannel& c) { return c->control_points(); },
          "True when the points are control points the curve does not pass through (B-spline "
          "de Boor points), False when they are keys and handles.")
      .def(
          "value",
          [](const ap::PyChannel& c, const ap::FloatOrArray& t) {
            return ap::map_times(*c, t, [](const Channel& ch, double x) { return ch.value(x); });
          },
          arg("t"),
          "θ(t), exact: a float for a number, a float64 array of the same shape for an array. "
          "NaN or infinite times raise ValueError.")
      .def(
          "derivative",
          [](const ap::PyChannel& c, const ap::FloatOrArray& t, int order) {
            if (order == 1) {
              return ap::map_times(
                  *c, t, [](const Channel& ch, double x) { return ch.evaluate(x).slope; });
            }
            if (order == 2) {
              return ap::map_times(
                  *c, t, [](const Channel& ch, double x) { return ch.evaluate(x).curvature; });
            }
            throw py::value_error("derivative order must be 1 (dθ/dt) or 2 (d²θ/dt²), got " +
                                  std::to_string(order));
          },
          arg("t"), arg("order") = 1,
          "dθ/dt (order=1) or d²θ/dt² (order=2) at t, right limits at joints; ±inf at a "
          "vertical tangent, never NaN.")
      .def(
          "__call__",
          [](const ap::PyChannel& c, const ap::FloatOrArray& t) {
            return ap::map_times(*c, t, [](const Channel& ch, double x) { return ch.value(x); });
          },
          arg("t"), "The same as value(t).")
      .def_static(
          "from_points",
          [](const ap::NameArg& curve, const ap::PointsArg& points, const py::kwargs& options) {
            const std::string file = "<from_points>";
            std::vector<SceneError> errors;
            ap::ojson channel = ap::ojson::object();
            channel["curve"] = ap::to_json(curve, "/curve", file, errors);
            channel["points"] = ap::to_json(points, "/points", file, errors);
            if (!errors.empty()) throw ap::SceneErrors(std::move(errors));
            return ap::build_in_code(std::move(channel), options, file);
          },
          arg("curve"), arg("points"),
          "A channel of a curve type ('linear', 'step', 'bezier', 'b-spline', 'catmull-rom', "
          "'c2-interpolating', 'hermite') through points [(t, θ), …]. Options as in a scene "
          "file's channel: name, wrap, pre, post, tension, slopes, regression; and period (the "
          "scene's duration, default 1) and fps (default 30). Raises SceneError with the "
          "loader's messages, pointers relative to the channel ('/points/2').")
      .def_static(
          "from_keys",
          [](const ap::KeysArg& keys, const py::kwargs& options) {
            const std::string file = "<from_keys>";
            std::vector<SceneError> errors;
            ap::ojson channel = ap::ojson::object();
            channel["keys"] = ap::to_json(keys, "/keys", file, errors);
            if (!errors.empty()) throw ap::SceneErrors(std::move(errors));
            return ap::build_in_code(std::move(channel), options, file);
          },
          arg("keys"),
          "A key-form channel from keys as in a scene file: dicts with t, v and optionally "
          "v_in, interp, in, out, tangent, ease, back, amplitude, period. Options: name, wrap, "
          "pre, post, smoothing, regression, period (default 1), fps (default 30), time "
          "('seconds' or 'frames').")
      .def("__repr__", [](const ap::PyChannel& c) {
        return "<animcurve.Channel " + py::repr(py::str(c->name())).cast<std::string>() + ": " +
               std::string(animcurve::curve_label(*c)) + ", " + std::to_string(c->keys().size()) +
               " keys, t in [" + animcurve::format_number(c->start()) + ", " +
               animcurve::format_number(c->end()) + "]>";
      });

  py::class_<ap::PyScene, std::shared_ptr<ap::PyScene>>(
      m, "Scene",
      "A scene: its timing and its channels, built. Loaded by load() or loads(), or made empty "
      "by Scene(duration, fps, loop, name, extras) and filled by add_channel().")
      .def(py::init(&ap::new_scene), arg("duration") = 1.0, arg("fps") = 30.0, arg("loop") = false,
           arg("name") = "", arg("extras") = py::none(),
           "An empty scene; raises SceneError for a duration or fps the format refuses.")
      .def_property_readonly("name", [](const ap::PyScene& s) { return s.scene.name; })
      .def_property_readonly("duration", [](const ap::PyScene& s) { return s.scene.duration; })
      .def_property_readonly("fps", [](const ap::PyScene& s) { return s.scene.fps; })
      .def_property_readonly("loop", [](const ap::PyScene& s) { return s.scene.loop; })
      .def_property_readonly("version", [](const ap::PyScene& s) { return s.scene.version; })
      .def_property_readonly(
          "file", [](const ap::PyScene& s) { return s.file; },
          "The name the scene was loaded under (a path, or loads()' name).")
      .def_property_readonly("extras",
                             [](const ap::PyScene& s) {
                               if (s.scene.extras.empty()) return py::object(py::none());
                               return ap::json_to_python(nlohmann::json::parse(s.scene.extras));
                             })
      .def_property_readonly(
          "tracks",
          [](const ap::PyScene& s) {
            py::dict d;
            for (const animcurve::Track& t : s.scene.tracks) {
              py::list names;
              for (std::size_t c = 0; c < animcurve::component_count(t.type); ++c) {
                names.append((*s.channels)[t.first + c].name());
              }
              py::dict entry;
              entry["type"] = std::string(animcurve::to_string(t.type));
              entry["channels"] = names;
              d[py::str(t.name)] = entry;
            }
            return py::module_::import("types").attr("MappingProxyType")(d);
          },
          "Track name → {'type': 'vec3' | 'quat' | …, 'channels': its component channel names}, "
          "read-only, in file order. eval() gives a quaternion track's components normalised.")
      .def(
          "frames",
          [](const ap::PyScene& s, std::optional<double> fps, double start,
             std::optional<double> end) {
            const std::vector<double> t =
                ap::frames_of(start, end.value_or(s.scene.duration), fps.value_or(s.scene.fps));
            return py::array_t<double>(static_cast<py::ssize_t>(t.size()), t.data());
          },
          arg("fps") = py::none(), arg("start") = 0.0, arg("end") = py::none(),
          "The frame times start + k/fps up to end (both included), as `animcurve eval` "
          "lists them; fps defaults to the scene's, end to its duration.")
      .def("eval", &ap::eval_scene, arg("times") = py::none(), arg("channels") = py::none(),
           arg("runtime") = false,
           "The channels at the times: a float64 array of shape (len(times), channels). times "
           "defaults to frames(); channels is a list of channel or track names (a track gives its "
           "components; default: all channels, in file order). "
           "Exact double values by default; runtime=True gives what the float runtime Sampler "
           "returns, each float widened exactly to float64 (a value beyond float's range is "
           "the exact double instead of an infinity, as `animcurve eval --runtime` prints it).")
      .def(
          "to_json", [](const ap::PyScene& s) { return animcurve::save_scene(s.scene); },
          "The scene as JSON text (save_scene): every member explicit; loads() gives it back.")
      .def(
          "save",
          [](const ap::PyScene& s, const ap::PathArg& path) {
            const std::string text = animcurve::save_scene(s.scene);
            py::object f = py::module_::import("builtins")
                               .attr("open")(path, "w", py::arg("encoding") = "utf-8");
            try {
              f.attr("write")(text);
            } catch (...) {
              f.attr("close")();
              throw;
            }
            f.attr("close")();
          },
          arg("path"), "Writes to_json() to a file.")
      .def(
          "_assign",
          [](ap::PyScene& s, const ap::JsonArg& data) {
            std::vector<SceneError> errors;
            const ap::ojson scene = ap::to_json(data, "", s.file, errors);
            if (!errors.empty()) throw ap::SceneErrors(std::move(errors));
            ap::assign_scene(
                s,
                animcurve::load_scene_text(
                    scene.dump(-1, ' ', false, ap::ojson::error_handler_t::replace), s.file),
                s.file);
          },
          arg("data"),
          "Replaces the scene by its file form `data` (the dict to_dict() gives), validated by "
          "the loader and the channel builder; raises SceneError and leaves the scene as it "
          "was when it is invalid.")
      .def("__len__", [](const ap::PyScene& s) { return s.channels->size(); })
      .def(
          "__iter__",
          [](const ap::PyScene& s) {
            py::list names;
            for (const Channel& c : *s.channels) names.append(c.name());
            return py::iter(names);
          },
          "The channel names, in file order.")
      .def(
          "__contains__",
          [](const ap::PyScene& s, const ap::NameArg& name) {
            return PyUnicode_Check(name.ptr()) &&
                   animcurve::find_channel(*s.channels, name.cast<std::string>()).has_value();
          },
          arg("name"))
      .def("__getitem__", &ap::scene_item, arg("name"),
           "The channel of that name; KeyError says which names come close.")
      .def("__copy__", [](const ap::PyScene& s) { return std::make_shared<ap::PyScene>(s); })
      .def(
          "__deepcopy__",
          [](const ap::PyScene& s, const ap::JsonArg& /*memo*/) {
            return std::make_shared<ap::PyScene>(s);
          },
          arg("memo"))
      .def(py::pickle(
          [](const ap::PyScene& s) {
            return py::make_tuple(animcurve::save_scene(s.scene), s.file);
          },
          [](const py::tuple& state) {
            if (state.size() != 2) throw std::runtime_error("invalid Scene state");
            const std::string file = state[1].cast<std::string>();
            return ap::make_scene(animcurve::load_scene_text(state[0].cast<std::string>(), file),
                                  file);
          }))
      .def("__repr__", [](const ap::PyScene& s) {
        return "<animcurve.Scene " + py::repr(py::str(s.scene.name)).cast<std::string>() + ": " +
               std::to_string(s.channels->size()) + " channels, duration " +
               animcurve::format_number(s.scene.duration) + " s, " +
               animcurve::format_number(s.scene.fps) + " fps" + (s.scene.loop ? ", loop" : "") +
               ">";
      });

  m.def("load", &ap::load_path, arg("path"),
        "Loads a scene file (str or os.PathLike; '-' is standard input) and builds its "
        "channels. Raises SceneError.");
  m.def(
      "import_file",
      [](const ap::PathArg& path, const std::string& animation) {
        const std::string p =
            py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
        animcurve::GltfOptions gltf;
        gltf.animation = animation;
        animcurve::SceneLoad load;
        {
          py::gil_scoped_release release;
          load = animcurve::load_scene_file(p, animcurve::LoadLimits{}, gltf);
        }
        if (load.ok() && load.animations.empty() && !animcurve::is_maya_anim_file(p)) {
          throw py::value_error(animcurve::file_label(p) +
                                ": is an animcurve scene, not a glTF file: import_file reads "
                                ".gltf, .glb and .anim files and the formats read through "
                                "assimp (load() reads a scene file)");
        }
        return ap::make_scene(std::move(load), animcurve::file_label(p));
      },
      arg("path"), arg("animation") = "",
      "One animation of a glTF 2.0 file (.gltf or .glb), or of a file read through assimp "
      "(.fbx, .bvh, .dae, .x, ...), as a scene of tracks NODE.PATH, as `animcurve import` reads "
      "it; animation is its name or index ('' for the first). Raises SceneError with the glTF "
      "file's JSON pointers (the aiScene's for assimp).");
  m.def(
      "loads",
      [](const ap::TextArg& text, const std::string& file) { return ap::load_text(text, file); },
      arg("text"), arg("file") = "<string>",
      "Loads a scene from its JSON text (str or bytes); `file` names it in errors. Raises "
      "SceneError.");

  ap::bind_sampler(m);
  ap::bind_check(m);
  ap::bind_files(m);
}
