// Fuzz target: the Maya .anim reader on arbitrary bytes, with the default LoadLimits. It must
// never crash, hang, leak or throw; a refused file must say why at one line and column; an
// accepted one is a scene whose channels build, and the .anim export_maya_anim writes of it
// reads back (or is refused with a located message: a time that rounds onto its neighbour in
// frames), never anything else; the writer refuses only a scene whose every channel it skips.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include <animcurve/io/maya_anim.hpp>
#include <animcurve/io/scene.hpp>

#include "maya_anim.hpp"

namespace {

using namespace animcurve;

[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "fuzz violation: %s\n%s\n", what, detail.c_str());
  std::abort();
}

void check_refusal(const SceneLoad& load) {
  if (load.errors.size() != 1) fail("a refused .anim file came without exactly one error");
  const SceneError& e = load.errors.front();
  if (e.message.empty()) fail("an error without a message", e.format());
  if (e.line == 0 || e.column == 0) fail("an error of a .anim file without its place", e.format());
  if (!load.notes.empty()) fail("a refused file came with notes", e.format());
}

void run(std::string_view text) {
  const LoadLimits limits;
  const SceneLoad load = detail::load_maya_anim(text, "fuzz.anim", limits);
  if (!load.ok()) {
    check_refusal(load);
    return;
  }
  if (!load.errors.empty()) fail("an accepted file came with errors", load.errors[0].format());
  const Scene& scene = *load.scene;
  if (scene.version != 2 || scene.channels.empty()) fail("an accepted file is no scene of keys");
  const SceneChannels built = build_channels(scene, "fuzz.anim", limits);
  if (!built.ok()) fail("an accepted file's channels do not build", built.errors[0].format());

  const MayaAnimExport written = export_maya_anim(scene, built.channels);
  if (!written.ok()) {
    // Refused only when every channel was skipped (a node or attribute .anim cannot hold).
    if (written.skipped.size() != scene.channels.size())
      fail("the scene of an accepted file cannot be written", written.errors[0].message);
    return;
  }
  const SceneLoad again = detail::load_maya_anim(written.text, "written.anim", limits);
  if (again.ok()) {
    if (again.scene->channels.size() != written.channels.size())
      fail("the written file reads back with another number of curves", written.text);
  } else {
    check_refusal(again);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    run(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception& e) {
    fail("an exception escaped the reader or the writer", e.what());
  } catch (...) {
    fail("a non-standard exception escaped the reader or the writer");
  }
  return 0;
}
