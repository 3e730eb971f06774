// Fuzz target: scene text → load_scene_text → build_channels → Sampler → evaluation. The input
// is the scene's JSON text, optionally followed by a NUL byte and extra evaluation times as
// raw 8-byte doubles (JSON never contains NUL, so the text part stays a plain scene file and
// the seed corpus is just scenes). Asserted: nothing throws past the public API, a refused
// scene says why, and every built channel passes fuzz::check_channels (finite values, no NaN
// derivatives, the Sampler within its accuracy bound of Channel::value).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string_view>
#include <vector>

#include <animcurve/io/scene.hpp>

#include "fuzz_checks.hpp"

namespace {

using namespace animcurve;

void run(std::string_view input) {
  const std::size_t nul = input.find('\0');
  const std::string_view text = input.substr(0, nul);
  std::vector<double> times;
  if (nul != std::string_view::npos) {
    const std::string_view tail = input.substr(nul + 1);
    for (std::size_t i = 0; i + sizeof(double) <= tail.size() && times.size() < 64;
         i += sizeof(double)) {
      double t;
      std::memcpy(&t, tail.data() + i, sizeof t);
      times.push_back(t);
    }
  }

  const SceneLoad load = load_scene_text(text, "fuzz.json");
  if (!load.ok()) {
    if (load.errors.empty()) {
      std::fprintf(stderr, "fuzz violation: a refused scene came without any error\n");
      std::abort();
    }
    return;
  }
  const SceneChannels built = build_channels(*load.scene, "fuzz.json");
  if (!built.ok()) {
    for (const SceneError& e : built.errors) {
      if (e.message.empty() || (!e.pointer.empty() && !e.pointer.starts_with("/channels/"))) {
        std::fprintf(stderr, "fuzz violation: a channel error without message or place: %s\n",
                     e.format().c_str());
        std::abort();
      }
    }
    return;
  }
  if (built.channels.size() != load.scene->channels.size()) {
    std::fprintf(stderr, "fuzz violation: %zu specs built into %zu channels\n",
                 load.scene->channels.size(), built.channels.size());
    std::abort();
  }
  fuzz::check_channels(built.channels, times);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    run(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz violation: an exception escaped the public API: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz violation: a non-standard exception escaped the public API\n");
    std::abort();
  }
  return 0;
}
