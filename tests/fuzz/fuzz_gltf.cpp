// Fuzz target: the glTF 2.0 reader on arbitrary bytes (.gltf JSON or .glb), with the default
// LoadLimits. looks_like_gltf and load_gltf must never crash, hang, leak or throw; a refused
// file must say why in every error; an accepted one must build into channels (or be refused by
// build_channels with messages) whose tracks evaluate to finite values, each quaternion of
// unit length, anywhere in time.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include <animcurve/channels/track.hpp>
#include <animcurve/io/scene.hpp>

#include "../../io/src/gltf.hpp"

namespace {

using namespace animcurve;

[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "fuzz violation: %s\n%s\n", what, detail.c_str());
  std::abort();
}

void check_errors(const std::vector<SceneError>& errors, const LoadLimits& limits) {
  if (errors.size() > limits.max_errors + 1) {
    fail("more errors than LoadLimits::max_errors + 1", std::to_string(errors.size()));
  }
  for (const SceneError& e : errors) {
    if (e.message.empty()) fail("an error without a message", e.format());
  }
}

void run(std::string_view bytes) {
  const bool looks = detail::looks_like_gltf(bytes);
  const LoadLimits limits;
  // External buffers resolve below a directory that does not exist: the target reads no file.
  const SceneLoad load =
      detail::load_gltf(bytes, "fuzz.gltf", "/nonexistent/animcurve-fuzz-gltf", {}, limits);
  check_errors(load.errors, limits);
  if (!load.ok()) {
    if (load.errors.empty()) fail("a refused file came without any error");
    return;
  }
  if (!load.errors.empty()) fail("an accepted file came with errors", load.errors[0].format());
  if (!looks) fail("a file loaded as glTF that looks_like_gltf does not recognise");
  const Scene& scene = *load.scene;
  if (scene.channels.empty()) fail("an accepted animation without channels");
  if (!(scene.duration > 0) || !std::isfinite(scene.duration)) fail("a bad duration");
  const SceneChannels built = build_channels(scene, "fuzz.gltf", limits);
  check_errors(built.errors, limits);
  if (!built.ok()) return;
  const double L = scene.duration;
  const double times[] = {-1.0, 0.0, L / 3, L / 2, L * 0.999, L, L + 1.0};
  for (const Track& track : scene.tracks) {
    for (const double t : times) {
      const glm::dvec4 v = evaluate_track(built.channels, track, t);
      for (int c = 0; c < 4; ++c) {
        if (!std::isfinite(v[c])) fail("a track value that is not finite", track.name);
      }
      if (track.type == ValueType::quat) {
        const double length = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z + v.w * v.w);
        if (std::abs(length - 1.0) > 1e-9) fail("a quaternion not of unit length", track.name);
      }
    }
  }
  for (const Channel& c : built.channels) {
    for (const double t : times) {
      if (!std::isfinite(c.value(t))) fail("a channel value that is not finite", c.name());
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    run(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception& e) {
    fail("an exception escaped the public API", e.what());
  } catch (...) {
    fail("a non-standard exception escaped the public API");
  }
  return 0;
}
