// animcurve.Sampler and animcurve.Cursor: the float runtime, sampling into caller-owned float32
// buffers (the buffer protocol, no copy) with the GIL released.
#include <cmath>
#include <cstring>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <animcurve/engine/number.hpp>

#include "common.hpp"

namespace animcurve::python {

namespace {

struct PySampler {
  std::shared_ptr<const Sampler> sampler;
  std::vector<std::string> names;
  double duration = 0.0, fps = 0.0;  // the scene's, for save (and what a loaded blob says)
};

// A playback's state. `busy` is set, under the GIL, while a sample call that released the GIL
// uses the cursor: a second thread passing the same cursor gets an error instead of a race.
struct PyCursor {
  SamplerCursor cursor;
  bool busy = false;
  std::size_t channels = 0;  // of the sampler that made it, for repr
};

class CursorUse {
 public:
  explicit CursorUse(PyCursor& c) : c_(c) {
    if (c_.busy) {
      throw std::runtime_error(
          "this Cursor is in use by another thread; each thread needs its "
          "own cursor (Sampler.cursor())");
    }
    c_.busy = true;
  }
  ~CursorUse() { c_.busy = false; }
  CursorUse(const CursorUse&) = delete;
  CursorUse& operator=(const CursorUse&) = delete;

 private:
  PyCursor& c_;
};

// A writable, C-contiguous buffer of exactly `count` C floats, held for the duration of a call.
class FloatBuffer {
 public:
  FloatBuffer(py::handle obj, std::size_t count, const std::string& expected) {
    if (!PyObject_CheckBuffer(obj.ptr())) {
      throw py::type_error("out must be a float32 array (a writable buffer of C floats) of " +
                           expected + ", got a " + type_name(obj));
    }
    if (PyObject_GetBuffer(obj.ptr(), &view_.v, PyBUF_RECORDS_RO) != 0) {
      PyErr_Clear();
      throw py::type_error("out must be a float32 array of " + expected +
                           ": its buffer cannot be read as strided records");
    }
    view_.held = true;
    const char* format = view_.v.format != nullptr ? view_.v.format : "B";
    const bool is_float = std::strcmp(format, "f") == 0 || std::strcmp(format, "=f") == 0 ||
                          std::strcmp(format, "@f") == 0 ||
                          (std::strcmp(format, "<f") == 0 && little_endian());
    if (!is_float || view_.v.itemsize != 4) {
      throw py::type_error(
          "out must be float32 (native C float, buffer format 'f'), got buffer format '" +
          std::string(format) + "' of " + std::to_string(view_.v.itemsize) +
          "-byte items; allocate it with numpy.empty(" + expected + ", dtype=numpy.float32)");
    }
    if (view_.v.readonly) throw py::value_error("out is read-only; pass a writable array");
    if (PyBuffer_IsContiguous(&view_.v, 'C') == 0) {
      throw py::value_error(
          "out must be C-contiguous (a slice with steps or a transposed "
          "array is not); pass numpy.ascontiguousarray(out) or a fresh array");
    }
    const auto n = static_cast<std::size_t>(view_.v.len / 4);
    if (n != count) {
      throw py::value_error("out has " + std::to_string(n) + " elements; it must have " + expected +
                            " = " + std::to_string(count));
    }
  }
  std::span<float> span() const {
    return {static_cast<float*>(view_.v.buf), static_cast<std::size_t>(view_.v.len / 4)};
  }

 private:
  static bool little_endian() {
    const std::uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    return first == 1;
  }
  // Released by its own destructor, so also when the constructor above throws.
  struct View {
    Py_buffer v{};
    bool held = false;
    View() = default;
    View(const View&) = delete;
    View& operator=(const View&) = delete;
    ~View() {
      if (held) PyBuffer_Release(&v);
    }
  } view_;
};

double finite_time(py::handle t) {
  // A one-element array of strings converts to float as its parsed text would: refused too.
  const bool text_array =
      py::isinstance<py::array>(t) &&
      std::string("biuf").find(py::str(t.attr("dtype").attr("kind")).cast<std::string>()) ==
          std::string::npos;
  if (PyUnicode_Check(t.ptr()) || PyBytes_Check(t.ptr()) || text_array) {
    throw py::type_error("t must be a number, got a " + type_name(t));
  }
  const double v = PyFloat_AsDouble(t.ptr());
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::type_error("t must be a number, got a " + type_name(t));
  }
  if (!std::isfinite(v)) throw py::value_error("t must be finite, got " + format_number(v));
  return v;
}

// kernel= of Sampler(): "auto", "avx512", "avx2" or "portable".
SamplerKernel kernel_named(const std::string& name) {
  if (name == "auto") return SamplerKernel::automatic;
  if (name == "avx512") return SamplerKernel::avx512;
  if (name == "avx2") return SamplerKernel::avx2;
  if (name == "portable") return SamplerKernel::portable;
  throw py::value_error("kernel must be 'auto', 'avx512', 'avx2' or 'portable', got '" + name +
                        "'");
}

std::unique_ptr<PySampler> make_sampler(const SamplerSource& source, double tolerance,
                                        const std::string& kernel) {
  const SamplerSettings settings{tolerance, kernel_named(kernel)};
  auto out = std::make_unique<PySampler>();
  std::vector<Channel> copies;
  const std::vector<Channel>* channels = &copies;
  std::shared_ptr<const std::vector<Channel>> keep;
  std::vector<Track> tracks;  // a scene's: quaternion tracks come out normalised
  if (py::isinstance<PyScene>(source)) {
    const PyScene& scene = source.cast<const PyScene&>();
    keep = scene.channels;
    channels = keep.get();
    tracks = scene.scene.tracks;
    out->duration = scene.scene.duration;
    out->fps = scene.scene.fps;
  } else {
    if (!py::isinstance<py::iterable>(source) || PyUnicode_Check(source.ptr())) {
      throw py::type_error("Sampler() takes a Scene or a list of Channels, got a " +
                           type_name(source));
    }
    for (py::handle item : py::iter(source)) {
      if (!py::isinstance<PyChannel>(item)) {
        throw py::type_error("Sampler() takes a Scene or a list of Channels; the list holds a " +
                             type_name(item));
      }
      copies.push_back(*item.cast<const PyChannel&>());
    }
  }
  for (const Channel& c : *channels) out->names.push_back(c.name());
  std::string refused;
  {
    py::gil_scoped_release release;
    try {
      out->sampler =
          std::make_shared<const Sampler>(SamplerBuilder::build(*channels, tracks, settings));
    } catch (const SamplerRangeError& e) {
      refused = e.what();  // raised once the GIL is held again
    } catch (const std::invalid_argument& e) {
      refused = e.what();  // a tolerance out of range, a kernel the CPU lacks
    }
  }
  // A channel beyond the float runtime's range, a bad setting: ValueError naming it (Channel still
  // evaluates the channel).
  if (!refused.empty()) throw py::value_error(refused);
  return out;
}

// Where one frame of `count` values goes: `out` when given, else a new float32 array.
py::object frame_target(const OutArray& out, std::size_t count) {
  if (!out.is_none()) return py::reinterpret_borrow<py::object>(out);
  return py::array_t<float>(static_cast<py::ssize_t>(count));
}

FloatOrArray sample(const PySampler& s, const FloatOrArray& t_arg, PyCursor& cursor,
                    const OutArray& out) {
  const double t = finite_time(t_arg);
  const std::size_t count = s.sampler->channel_count();
  py::object target = frame_target(out, count);
  const FloatBuffer buffer(target, count, "channel_count elements");
  const CursorUse use(cursor);
  {
    py::gil_scoped_release release;
    s.sampler->sample(t, cursor.cursor, buffer.span());
  }
  return target;
}

// The stateless seek: no cursor to guard, so any number of threads may call it at once.
FloatOrArray seek(const PySampler& s, const FloatOrArray& t_arg, const OutArray& out) {
  const double t = finite_time(t_arg);
  const std::size_t count = s.sampler->channel_count();
  py::object target = frame_target(out, count);
  const FloatBuffer buffer(target, count, "channel_count elements");
  {
    py::gil_scoped_release release;
    s.sampler->sample(t, buffer.span());
  }
  return target;
}

OutArray sample_frames(const PySampler& s, const TimeList& times_arg, PyCursor& cursor,
                       const OutArray& out) {
  const Times times = to_time_list(times_arg, "times");
  const std::size_t count = s.sampler->channel_count();
  const std::size_t frames = times.size();
  py::object target = out.is_none()
                          ? py::object(py::array_t<float>({static_cast<py::ssize_t>(frames),
                                                           static_cast<py::ssize_t>(count)}))
                          : py::reinterpret_borrow<py::object>(out);
  const FloatBuffer buffer(target, frames * count, "len(times) × channel_count elements");
  const CursorUse use(cursor);
  {
    py::gil_scoped_release release;
    s.sampler->sample_frames(std::span<const double>(times.data(), frames), cursor.cursor,
                             buffer.span());
  }
  return target;
}

// Sampler.load: a baked blob (animcurve bake, Sampler.save) from bytes or a file path. A refused
// blob raises ValueError with load's reason.
std::unique_ptr<PySampler> load_sampler(const BlobSource& source, const std::string& kernel) {
  std::vector<std::byte> bytes;
  std::string label = "<bytes>";
  if (py::isinstance<py::bytes>(source) || py::isinstance<py::bytearray>(source) ||
      PyMemoryView_Check(source.ptr())) {
    const std::string data = py::bytes(py::reinterpret_borrow<py::object>(source));
    const auto view = std::as_bytes(std::span<const char>(data));
    bytes.assign(view.begin(), view.end());
  } else {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(source));
    label = path;
    const py::bytes data = py::module_::import("pathlib").attr("Path")(path).attr("read_bytes")();
    const std::string text = data;
    const auto view = std::as_bytes(std::span<const char>(text));
    bytes.assign(view.begin(), view.end());
  }
  auto out = std::make_unique<PySampler>();
  try {
    out->sampler = std::make_shared<const Sampler>(Sampler::load(bytes, kernel_named(kernel)));
  } catch (const SamplerBlobError& e) {
    throw py::value_error(label + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  const BakeInfo& info = out->sampler->info();
  out->names = info.channel_names;
  if (out->names.empty()) {
    for (std::size_t c = 0; c < out->sampler->channel_count(); ++c) {
      out->names.push_back("channel " + std::to_string(c));
    }
  }
  out->duration = info.duration;
  out->fps = info.fps;
  return out;
}

}  // namespace

void bind_sampler(py::module_& m) {
  py::class_<PyCursor>(m, "Cursor",
                       "A playback's state for a Sampler: one per playback and per thread. A "
                       "cursor made by another sampler is accepted and rebuilt on first use "
                       "(it can never make a sample wrong); sharing one cursor between threads "
                       "at the same time raises RuntimeError.")
      .def("__repr__", [](const PyCursor& c) {
        return "<animcurve.Cursor: playback state of a sampler of " + std::to_string(c.channels) +
               " channels" + (c.busy ? ", in use" : "") + ">";
      });

  py::class_<PySampler>(
      m, "Sampler",
      "The float runtime, compiled once from a Scene or a list of Channels. sample() writes "
      "float32 values into a caller-owned array without copying and releases the GIL, so "
      "threads with their own cursors sample in parallel.")
      .def(py::init(&make_sampler), py::arg("source"), py::kw_only(),
           py::arg("tolerance") = SamplerSettings{}.tolerance, py::arg("kernel") = "auto",
           "Compiles the channels. tolerance: the relative accuracy bound the pieces are fitted "
           "to (1e-7 to 1e-2); kernel: the hot loop's instruction set, 'auto' (the best the CPU "
           "has), 'avx512', 'avx2' or 'portable' (ValueError for one the CPU lacks).")
      .def_static("load", &load_sampler, py::arg("source"), py::kw_only(),
                  py::arg("kernel") = "auto",
                  "A Sampler from a baked blob (animcurve bake, Sampler.save): source is a path "
                  "(str or os.PathLike) or bytes. Every index and value is checked first: a "
                  "damaged or hostile blob raises ValueError with the reason ('checksum "
                  "mismatch', 'truncated: …'). Samples equal the saved Sampler's bit for bit.")
      .def(
          "save",
          [](const PySampler& s) {
            const std::vector<std::byte> blob =
                s.sampler->save(BakeInfo{s.names, s.duration, s.fps});
            return py::bytes(reinterpret_cast<const char*>(blob.data()), blob.size());
          },
          "The compiled data as a baked blob (bytes) that Sampler.load reads, with the channel "
          "names and, for a Sampler of a Scene, its duration and fps.")
      .def_property_readonly(
          "duration", [](const PySampler& s) { return s.duration; },
          "The scene's duration (a loaded blob's; 0 when unknown).")
      .def_property_readonly(
          "fps", [](const PySampler& s) { return s.fps; },
          "The scene's frames per second (a loaded blob's; 0 when unknown).")
      .def_property_readonly("channel_count",
                             [](const PySampler& s) { return s.sampler->channel_count(); })
      .def_property_readonly(
          "channel_names", [](const PySampler& s) { return s.names; },
          "The channels' names, in the order sample() writes them.")
      .def_property_readonly(
          "kernel", [](const PySampler& s) { return s.sampler->kernel(); },
          "'avx512', 'avx2' or 'portable': the instruction set of the hot "
          "loop.")
      .def_property_readonly(
          "tolerance", [](const PySampler& s) { return s.sampler->tolerance(); },
          "The relative accuracy bound the pieces were fitted to.")
      .def_property_readonly(
          "segment_count", [](const PySampler& s) { return s.sampler->segment_count(); },
          "The number of compiled pieces.")
      .def_property_readonly("memory_bytes",
                             [](const PySampler& s) { return s.sampler->memory_bytes(); })
      .def_property_readonly("fit_error", [](const PySampler& s) { return s.sampler->fit_error(); })
      .def(
          "cursor",
          [](const PySampler& s) {
            auto c = std::make_unique<PyCursor>();
            c->cursor = s.sampler->make_cursor();
            c->channels = s.sampler->channel_count();
            return c;
          },
          "A new playback cursor.")
      .def("sample", &sample, py::arg("t"), py::arg("cursor"), py::arg("out") = py::none(),
           "Every channel at time t (finite) into out — a writable, C-contiguous float32 array "
           "of exactly channel_count elements (TypeError for another dtype, ValueError for "
           "another size, a strided view or a read-only array) — and returns out; with "
           "out=None a new float32 array.")
      .def("sample", &seek, py::arg("t"), py::arg("out") = py::none(),
           "Every channel at time t (finite) without a cursor (a seek: random access, "
           "scrubbing; safe from many threads at once) into out, as sample(t, cursor, out) "
           "checks it, and returns out (with out=None a new float32 array): bit for bit what a "
           "new cursor gives at t.")
      .def("sample_frames", &sample_frames, py::arg("times"), py::arg("cursor"),
           py::arg("out") = py::none(),
           "Every channel at each time into out, a C-contiguous float32 array of len(times) × "
           "channel_count elements (row f is times[f]); returns out, or with out=None a new "
           "(len(times), channel_count) float32 array.")
      .def("__repr__", [](const PySampler& s) {
        return "<animcurve.Sampler: " + std::to_string(s.sampler->channel_count()) + " channels, " +
               std::to_string(s.sampler->segment_count()) + " pieces, " + s.sampler->kernel() + ">";
      });
}

}  // namespace animcurve::python
