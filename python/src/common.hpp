// What the parts of the Python module share: the Python-side objects (a loaded scene, a
// channel, times given as a float or an array) and the located errors raised as
// animcurve.SceneError.
#pragma once

#include <cstddef>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>
#include <animcurve/io/scene.hpp>

namespace animcurve::python {

namespace py = pybind11;

// Thrown by the bindings, raised in Python as animcurve.SceneError with the errors in `.errors`.
struct SceneErrors : std::exception {
  explicit SceneErrors(std::vector<SceneError> e) : errors(std::move(e)) {}
  const char* what() const noexcept override { return "invalid scene"; }
  std::vector<SceneError> errors;
};

// A channel as Python sees it: immutable and shared (with its scene, or alone when built in
// code).
struct PyChannel {
  std::shared_ptr<const Channel> channel;
  const Channel& operator*() const { return *channel; }
  const Channel* operator->() const { return channel.get(); }
};

// A loaded scene with its channels built.
struct PyScene {
  Scene scene;
  std::string file;  // the name errors and reports use
  std::shared_ptr<const std::vector<Channel>> channels;
  py::object mapping;                      // the Channel objects scene[name] gave, by name
  std::shared_ptr<const Sampler> sampler;  // Scene.eval(runtime=True), compiled on first use

  PyChannel channel(std::size_t i) const {
    // Shares ownership of the scene's channel vector, so a Channel outlives its Scene.
    return PyChannel{std::shared_ptr<const Channel>(channels, &(*channels)[i])};
  }
};

// Times given to an evaluation: a single number, or an array (of any shape) of float64.
struct Times {
  bool scalar = true;
  double value = 0.0;
  py::array_t<double, py::array::c_style> array;
  const double* data() const { return scalar ? &value : array.data(); }
  std::size_t size() const { return scalar ? 1 : static_cast<std::size_t>(array.size()); }
};
// Converts `t` (a float, an int, a NumPy scalar, a sequence or an array), raising TypeError
// for anything else and ValueError for a NaN or an infinity. `name` is the argument's name.
Times to_times(py::handle t, const char* name);
// The same, requiring a one-dimensional sequence or array.
Times to_time_list(py::handle t, const char* name);

// A Python type's name, for messages.
std::string type_name(py::handle h);

// The indices of the scene's channels that `names` names (None: all; a str or an iterable of
// str), a track's name standing for its components in order; KeyError with "did you mean" for
// an unknown name, TypeError for a name that is not a str.
std::vector<std::size_t> pick_channels(const PyScene& s, py::handle names);

void bind_check(py::module_& m);
void bind_sampler(py::module_& m);
void bind_files(py::module_& m);

}  // namespace animcurve::python

// Arguments and results the bindings check and convert themselves (with messages naming the
// argument), shown in help() and the signatures as the Python types they take, not "handle".
namespace animcurve::python {
inline bool any_python_object(PyObject* /*unused*/) { return true; }
}  // namespace animcurve::python
#define ANIMCURVE_PY_TYPED(Name, text)                                 \
  namespace animcurve::python {                                        \
  struct Name : py::object {                                           \
    PYBIND11_OBJECT_DEFAULT(Name, py::object, any_python_object)       \
  };                                                                   \
  }                                                                    \
  template <>                                                          \
  struct pybind11::detail::handle_type_name<animcurve::python::Name> { \
    static constexpr auto name = pybind11::detail::const_name(text);   \
  };
ANIMCURVE_PY_TYPED(FloatOrArray, "float | numpy.ndarray")
ANIMCURVE_PY_TYPED(TimeList, "Sequence[float] | numpy.ndarray")
ANIMCURVE_PY_TYPED(Number, "float")
ANIMCURVE_PY_TYPED(PathArg, "str | os.PathLike")
ANIMCURVE_PY_TYPED(NamesArg, "str | Sequence[str]")
ANIMCURVE_PY_TYPED(TextArg, "str | bytes")
ANIMCURVE_PY_TYPED(NameArg, "str")
ANIMCURVE_PY_TYPED(PointsArg, "Sequence[Sequence[float]] | numpy.ndarray")
ANIMCURVE_PY_TYPED(KeysArg, "Sequence[dict]")
ANIMCURVE_PY_TYPED(JsonArg, "dict")
ANIMCURVE_PY_TYPED(SamplerSource, "Scene | Iterable[Channel]")
ANIMCURVE_PY_TYPED(BlobSource, "str | os.PathLike | bytes")
ANIMCURVE_PY_TYPED(OutArray, "numpy.ndarray")
ANIMCURVE_PY_TYPED(ChannelObject, "Channel")
#undef ANIMCURVE_PY_TYPED
